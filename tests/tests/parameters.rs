//! The dynamic parameters: the reference's regressor against its IDM, the
//! base parameters (their number is the rank, the same from two state
//! sets), and identification from measured forces.

use hexgen::Engine;
use hexgen::parameters::{self, Base, Standard};
use hexgen::reference::Reference;
use hexgen::state::WorkspaceSampler;
use hexgen_tests::{example, relative_deviation};
use nalgebra::DMatrix;

const EXAMPLES: [&str; 2] = ["sample", "asymmetric"];

/// `W χ_file` is the reference IDM's forces on 10,000 random workspace
/// states of every example geometry, to 1e-10 relative; so is `W_b χ_b`.
#[test]
fn the_regressor_times_the_file_s_parameters_is_the_idm() {
    for name in EXAMPLES {
        let geometry = example(name);
        let reference = Reference::new(geometry.clone());
        let chi = nalgebra::DVector::from_row_slice(&Standard::of(&geometry).values());
        let base = Base::of(&geometry, 1).expect("base parameters");
        let chi_b = nalgebra::DVector::from_vec(base.values(&Standard::of(&geometry)));
        let mut sampler = WorkspaceSampler::new(&geometry, 7);
        let mut worst = [0.0f64; 2];
        for _ in 0..10_000 {
            let input = sampler.idm_input();
            let idm = reference.idm(&input).expect("a workspace state").forces;
            let w = reference.regressor(&input).expect("the same state");
            let standard = &w * &chi;
            let reduced = base.reduce(&w) * &chi_b;
            worst[0] = worst[0].max(relative_deviation(standard.as_slice(), &idm));
            worst[1] = worst[1].max(relative_deviation(reduced.as_slice(), &idm));
        }
        assert!(worst[0] <= 1e-10 && worst[1] <= 1e-10, "{name}: {worst:?}");
    }
}

/// The singular values of `w` with its columns scaled to unit norm (zero
/// columns left out), largest first.
fn scaled_singular_values(w: &DMatrix<f64>) -> Vec<f64> {
    let columns: Vec<_> = w
        .column_iter()
        .filter(|c| c.norm() > 0.0)
        .map(|c| c.normalize())
        .collect();
    let scaled = DMatrix::from_columns(&columns);
    let mut values: Vec<f64> = scaled.singular_values().iter().copied().collect();
    values.sort_by(|a, b| b.total_cmp(a));
    values
}

/// The number of base parameters is the rank of the stacked regressor (by
/// SVD, not the QR that chose them): `W_b` has full column rank, and `W`
/// has no more; two independent state sets give the same parameters, the
/// same combinations to 1e-9; and a parameter the file sets to zero (the
/// sample has no friction) is still one.
#[test]
fn base_parameters_are_the_rank_and_do_not_depend_on_the_states() {
    let names = parameters::names();
    for name in EXAMPLES {
        let geometry = example(name);
        let base = Base::of(&geometry, 1).expect("base parameters");
        let again = Base::of(&geometry, 2).expect("base parameters");
        assert_eq!(base.columns(), again.columns(), "{name}");
        assert_eq!(base.no_effect, again.no_effect, "{name}");
        for (a, b) in base.combinations.iter().zip(&again.combinations) {
            let terms = |c: &Vec<(usize, f64)>| c.iter().map(|t| t.0).collect::<Vec<_>>();
            assert_eq!(terms(a), terms(b), "{name}");
            for (x, y) in a.iter().zip(b) {
                assert!(
                    (x.1 - y.1).abs() <= 1e-9 * x.1.abs().max(1.0),
                    "{name}: {a:?} {b:?}"
                );
            }
        }
        // A third, fresh set of states: the rank by SVD.
        let w = parameters::stacked_regressor(&geometry, 3, parameters::STATES).expect("states");
        let all = scaled_singular_values(&w);
        let reduced = scaled_singular_values(&base.reduce(&w));
        let tolerance = parameters::RANK_TOLERANCE * all[0];
        let rank = all.iter().filter(|&&s| s > tolerance).count();
        assert_eq!(rank, base.len(), "{name}: rank {rank}");
        assert_eq!(reduced.len(), base.len());
        let smallest = reduced[reduced.len() - 1];
        assert!(
            smallest > 1e3 * tolerance,
            "{name}: W_b is nearly singular ({smallest:e})"
        );
        for leg in 1..=6 {
            for friction in parameters::LEG_PARAMETERS {
                let wanted = format!("leg{leg}.{friction}");
                let column = names.iter().position(|n| *n == wanted).expect("a name");
                assert!(
                    base.columns().contains(&column),
                    "{name}: {wanted} is a base parameter"
                );
            }
        }
    }
}

/// The groupings mechanics predicts: a rod's mass sits at its origin, the
/// S joint's centre, which moves with the platform, so it joins the
/// platform's mass (and, times `b`, its first moment); rod and cylinder
/// turn together, so their inertias about the U joint's axes add; a
/// cylinder turns about the fixed `A`, so its mass alone does nothing.
#[test]
fn base_parameters_group_as_mechanics_says() {
    for name in EXAMPLES {
        let geometry = example(name);
        let base = Base::of(&geometry, 1).expect("base parameters");
        let names = base.names();
        let has = |text: &str| {
            assert!(
                names.iter().any(|n| n == text),
                "{name}: no {text}\n{names:#?}"
            )
        };
        has(
            "platform.M + leg1.rod.M + leg2.rod.M + leg3.rod.M + leg4.rod.M + leg5.rod.M + leg6.rod.M",
        );
        for leg in 1..=6 {
            for p in ["XX", "XY", "XZ", "YY", "YZ", "ZZ"] {
                has(&format!("leg{leg}.cylinder.{p} + leg{leg}.rod.{p}"));
            }
        }
        let standard = parameters::names();
        let no_effect: Vec<&str> = base
            .no_effect
            .iter()
            .map(|&j| standard[j].as_str())
            .collect();
        let cylinders: Vec<String> = (1..=6).map(|leg| format!("leg{leg}.cylinder.M")).collect();
        assert_eq!(no_effect, cylinders, "{name}");
        // platform.MX's combination: each rod's mass times its b_x.
        let mx = &base.combinations[6];
        assert_eq!(standard[mx[0].0], "platform.MX");
        for (leg, spec) in geometry.legs.iter().enumerate() {
            let rod_m = standard
                .iter()
                .position(|n| *n == format!("leg{}.rod.M", leg + 1));
            let coefficient = mx.iter().find(|t| Some(t.0) == rod_m).map_or(0.0, |t| t.1);
            assert!(
                (coefficient - spec.platform[0]).abs() < 1e-9,
                "{name} leg {leg}: {coefficient}"
            );
        }
    }
}

/// The sample with other inertial parameters and friction than its file:
/// the same kinematics, a heavier, off-centre platform, other legs, and
/// friction everywhere.
fn other_robot() -> hexgen::Geometry {
    let mut robot = example("sample");
    robot.platform.mass = 21.3;
    robot.platform.com = [0.012, -0.008, 0.071];
    robot.platform.inertia = [
        [0.52, 0.011, -0.004],
        [0.011, 0.47, 0.006],
        [-0.004, 0.006, 0.83],
    ];
    for (i, leg) in robot.legs.iter_mut().enumerate() {
        let k = i as f64;
        leg.cylinder.mass = 2.2 + 0.1 * k;
        leg.cylinder.com = [0.003, -0.002, 0.16];
        leg.rod.mass = 1.1 + 0.05 * k;
        leg.rod.com = [-0.001, 0.002, -0.19];
        leg.rod.inertia[0][0] = 0.013;
        leg.actuator.inertia = 0.3 + 0.01 * k;
        leg.actuator.viscous = 11.0 + k;
        leg.actuator.coulomb = 3.0 + 0.2 * k;
        leg.u_joint_viscous = [0.7, 0.4 + 0.05 * k];
    }
    robot
}

/// `count` random workspace motions of `geometry` with the forces `truth`
/// needs for them, plus `noise` (uniform in ±noise·√3: standard deviation
/// `noise`).
fn measurements(
    truth: &hexgen::Geometry,
    seed: u64,
    count: usize,
    noise: f64,
) -> Vec<parameters::Measurement> {
    use rand::{RngExt, SeedableRng};
    let reference = Reference::new(truth.clone());
    let mut sampler = WorkspaceSampler::new(truth, seed);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed ^ 0x5eed);
    (0..count)
        .map(|_| {
            let input = sampler.idm_input();
            let forces = reference.idm(&input).expect("a workspace state").forces;
            let forces =
                forces.map(|f| f + noise * 3f64.sqrt() * (2.0 * rng.random::<f64>() - 1.0));
            parameters::Measurement { input, forces }
        })
        .collect()
}

/// From noise-free forces of [`other_robot`], the identified parameters
/// predict its IDM forces on fresh states to 1e-8 relative, and they are
/// its base parameters (the file's values play no part).
#[test]
fn identification_recovers_another_robot_exactly() {
    let file = example("sample");
    let truth = other_robot();
    let base = Base::of(&file, 1).expect("base parameters");
    let samples = measurements(&truth, 11, 200, 0.0);
    let estimate = parameters::identify(&file, &base, &samples).expect("identified");
    let expected = base.values(&Standard::of(&truth));
    let deviation = relative_deviation(&estimate.values, &expected);
    assert!(
        deviation <= 1e-8,
        "the base parameters are off by {deviation:e}"
    );
    let reference = Reference::new(file.clone());
    let robot = Reference::new(truth.clone());
    let chi = nalgebra::DVector::from_vec(estimate.values.clone());
    let mut worst = 0.0f64;
    for sample in measurements(&truth, 12, 1000, 0.0) {
        let w = reference
            .regressor(&sample.input)
            .expect("a workspace state");
        let predicted = base.reduce(&w) * &chi;
        let forces = robot.idm(&sample.input).expect("the same").forces;
        worst = worst.max(relative_deviation(predicted.as_slice(), &forces));
    }
    assert!(worst <= 1e-8, "predicted forces off by {worst:e}");
    assert!(estimate.residual_rms <= 1e-9, "{}", estimate.residual_rms);

    // The DDM follows from the base parameters alone: with the estimate it
    // is the other robot's, for the forces of another motion.
    let identified = parameters::WithParameters::new(&file, base.clone(), &estimate.values);
    let mut worst = 0.0f64;
    for sample in measurements(&truth, 13, 300, 0.0) {
        let input = hexgen::state::DdmInput {
            state: sample.input.state,
            forces: sample.forces,
        };
        let ours = identified.ddm(&input).expect("computable");
        let theirs = robot.ddm(&input).expect("computable");
        let flat = |a: &hexgen::state::PlatformAcceleration| {
            [a.acceleration, a.angular_acceleration].concat()
        };
        worst = worst.max(relative_deviation(&flat(&ours.accel), &flat(&theirs.accel)));
        // And it undoes the motion the forces came from.
        let back = relative_deviation(&flat(&ours.accel), &flat(&sample.input.accel));
        assert!(back <= 1e-8, "{back:e}");
    }
    assert!(worst <= 1e-8, "DDM accelerations off by {worst:e}");
}

/// With 0.5 N of noise on every force, the estimate's error is what its
/// covariance `C` says: `eᵀ C⁻¹ e` is a χ² of 112 degrees of freedom (mean
/// 112, standard deviation 15), here within 4 standard deviations of its
/// mean, and no parameter is more than 4σ off (a chance of 0.7 % over 112;
/// "every one within 3σ" fails one seed in four). The predicted forces are
/// within 1e-2 relative (of each state's force vector) on fresh states, the
/// DDM's accelerations within 1e-1.
#[test]
fn identification_under_noise_is_within_its_sigma() {
    let file = example("sample");
    let truth = other_robot();
    let base = Base::of(&file, 1).expect("base parameters");
    let samples = measurements(&truth, 21, 2000, 0.5);
    let estimate = parameters::identify(&file, &base, &samples).expect("identified");
    let expected = base.values(&Standard::of(&truth));
    let names = base.names();
    let error = nalgebra::DVector::from_fn(base.len(), |k, _| estimate.values[k] - expected[k]);
    let solved = estimate
        .covariance
        .clone()
        .cholesky()
        .expect("a covariance is positive definite")
        .solve(&error);
    let chi2 = error.dot(&solved);
    let dof = base.len() as f64;
    let spread = (2.0 * dof).sqrt();
    assert!(
        (chi2 - dof).abs() <= 4.0 * spread,
        "eᵀ C⁻¹ e = {chi2} for {dof} parameters"
    );
    for k in 0..base.len() {
        let z = error[k] / estimate.sigma[k];
        assert!(z.abs() <= 4.0, "{}: {z} σ off", names[k]);
    }
    let reference = Reference::new(file.clone());
    let robot = Reference::new(truth.clone());
    let chi = nalgebra::DVector::from_vec(estimate.values.clone());
    for sample in measurements(&truth, 22, 1000, 0.0) {
        let w = reference
            .regressor(&sample.input)
            .expect("a workspace state");
        let predicted = base.reduce(&w) * &chi;
        let forces = robot.idm(&sample.input).expect("the same").forces;
        let deviation = relative_deviation(predicted.as_slice(), &forces);
        assert!(deviation <= 1e-2, "predicted forces off by {deviation:e}");
    }
    // The DDM with the estimate: the accelerations to 1e-1 relative on each
    // state (an error in the weight shows in a small acceleration).
    let identified = parameters::WithParameters::new(&file, base.clone(), &estimate.values);
    for sample in measurements(&truth, 23, 300, 0.0) {
        let input = hexgen::state::DdmInput {
            state: sample.input.state,
            forces: sample.forces,
        };
        let flat = |a: &hexgen::state::PlatformAcceleration| {
            [a.acceleration, a.angular_acceleration].concat()
        };
        let ours = flat(&identified.ddm(&input).expect("computable").accel);
        let theirs = flat(&robot.ddm(&input).expect("computable").accel);
        let deviation = relative_deviation(&ours, &theirs);
        assert!(deviation <= 1e-1, "DDM accelerations off by {deviation:e}");
    }
}

/// Too few samples, and samples that never move (friction and inertia
/// unexcited), are refused by name.
#[test]
fn identification_refuses_what_cannot_determine_the_parameters() {
    let file = example("sample");
    let base = Base::of(&file, 1).expect("base parameters");
    let few = measurements(&file, 31, base.len() / 6, 0.0);
    match parameters::identify(&file, &base, &few) {
        Err(parameters::IdentifyError::TooFewSamples { given, needed }) => {
            assert_eq!((given, needed), (base.len() / 6, base.len() / 6 + 1));
        }
        other => panic!("{other:?}"),
    }
    let mut still = measurements(&file, 32, 200, 0.0);
    for sample in &mut still {
        sample.input.state.velocity = [0.0; 3];
        sample.input.state.angular_velocity = [0.0; 3];
        sample.input.accel.acceleration = [0.0; 3];
        sample.input.accel.angular_acceleration = [0.0; 3];
    }
    match parameters::identify(&file, &base, &still) {
        Err(error @ parameters::IdentifyError::PoorlyExcited { .. }) => {
            let message = error.to_string();
            assert!(message.contains("do not excite"), "{message}");
        }
        other => panic!("{other:?}"),
    }
}
