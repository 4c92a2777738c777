//! The dynamic parameters: the reference's regressor against its IDM, the
//! base parameters (their number is the rank, the same from two state
//! sets), and identification from measured forces, on every leg kind.

use hexgen::expand::Interpreted;
use hexgen::geometry::LegKind;
use hexgen::parameters::{self, Base, Standard};
use hexgen::reference::Reference;
use hexgen::state::WorkspaceSampler;
use hexgen::{Engine, Geometry};
use hexgen_tests::{
    EXAMPLES, LEG_KIND_EXAMPLES, example, mixed_examples, other_robot, relative_deviation,
};
use nalgebra::DMatrix;

/// Every example: the Gough-Stewart ones, the rotary and the hexaglide,
/// and those two with a U-P-S leg among theirs.
fn robots() -> Vec<Geometry> {
    let mut all: Vec<Geometry> = EXAMPLES
        .iter()
        .chain(&LEG_KIND_EXAMPLES)
        .map(|name| example(name))
        .collect();
    all.extend(mixed_examples());
    all
}

/// `W χ_file` is the reference IDM's forces on 10,000 random workspace
/// states of every example geometry, to 1e-10 relative; so is `W_b χ_b`.
#[test]
fn the_regressor_times_the_file_s_parameters_is_the_idm() {
    for geometry in robots() {
        let name = geometry.name.clone();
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
        eprintln!("{name}: W χ {:.1e}, W_b χ_b {:.1e}", worst[0], worst[1]);
        assert!(worst[0] <= 1e-10 && worst[1] <= 1e-10, "{name}: {worst:?}");
    }
}

/// The symbolic model's regressor (its graph run by the interpreter, the
/// standard parameters as unit vectors folded into it) is the reference's,
/// written independently, column by column to 1e-10 of the column's own
/// size on 300 states of every example (a column is forces per unit of
/// its parameter: each has its own unit), and a column the reference gives
/// as zero to rounding (a crank's `XX`, through `(s × J s)·s`) is so too,
/// by the largest column of the same unit of its body. And `W χ_file` from the graph
/// is the symbolic IDM's forces on 10,000 states, to 1e-10 relative.
#[test]
fn the_symbolic_regressor_is_the_reference_s() {
    for geometry in robots() {
        let name = geometry.name.clone();
        let reference = Reference::new(geometry.clone());
        let symbolic = Interpreted::new(geometry.clone());
        let mut sampler = WorkspaceSampler::new(&geometry, 11);
        let mut size = vec![0.0f64; parameters::COUNT];
        let mut deviation = vec![0.0f64; parameters::COUNT];
        for _ in 0..300 {
            let input = sampler.idm_input();
            let expected = reference.regressor(&input).expect("a workspace state");
            let got = symbolic.regressor(&input).expect("the same state");
            for j in 0..parameters::COUNT {
                for i in 0..6 {
                    size[j] = size[j].max(expected[(i, j)].abs());
                    deviation[j] = deviation[j].max((got[(i, j)] - expected[(i, j)]).abs());
                }
            }
        }
        let names = parameters::names(&geometry);
        let mut worst = 0.0f64;
        for j in 0..parameters::COUNT {
            let like = like_columns(j).map(|k| size[k]).fold(0.0, f64::max);
            let rounding = size[j] <= 1e-12 * like && deviation[j] <= 1e-12 * like;
            if !rounding {
                worst = worst.max(deviation[j] / size[j]);
            }
            assert!(
                rounding || deviation[j] <= 1e-10 * size[j],
                "{name}: {}: {:.1e} of {:.1e}",
                names[j],
                deviation[j],
                size[j]
            );
        }
        let chi = nalgebra::DVector::from_row_slice(&Standard::of(&geometry).values());
        let mut identity = 0.0f64;
        for _ in 0..10_000 {
            let input = sampler.idm_input();
            let idm = symbolic.idm(&input).expect("a workspace state").forces;
            let forces = symbolic.regressor(&input).expect("the same state") * &chi;
            identity = identity.max(relative_deviation(forces.as_slice(), &idm));
        }
        eprintln!("{name}: columns {worst:.1e}, W χ {identity:.1e}");
        assert!(identity <= 1e-10, "{name}: W χ_file {identity:.1e}");
    }
}

/// The graph of the forces with base parameters as inputs
/// (`expand::idm_with_parameters`, what run-time parameters in generated
/// code would emit), interpreted: with the file's base values it is the
/// IDM's forces, with another robot's that robot's, to 1e-10 relative on
/// 1,000 states of every example. Its operations are printed beside the
/// folded forces' (`docs/parameters.md`).
#[test]
fn forces_of_run_time_base_parameters_are_the_robot_s() {
    use hexgen::symbolic::{Program, Rules};
    for file in robots() {
        let name = file.name.clone();
        let base = Base::of(&file, 1).expect("base parameters");
        let graph = hexgen::expand::idm_with_parameters(&file, &base, Rules::all());
        let folded = hexgen::expand::idm(&file, Rules::all()).keep(&["forces"]);
        let mut program = Program::new(&graph.dag);
        let truth = other_robot(&file);
        let robots = [
            (
                Reference::new(file.clone()),
                base.values(&Standard::of(&file)),
            ),
            (
                Reference::new(truth.clone()),
                base.values(&Standard::of(&truth)),
            ),
        ];
        let mut sampler = WorkspaceSampler::new(&file, 17);
        let mut worst = 0.0f64;
        for _ in 0..1_000 {
            let input = sampler.idm_input();
            for (robot, values) in &robots {
                let expected = robot.idm(&input).expect("a workspace state").forces;
                let mut numbers = hexgen::numbers::Numbers::to_numbers(&input);
                numbers.extend(values);
                let out = program.eval(&numbers);
                worst = worst.max(relative_deviation(&out[..6], &expected));
            }
        }
        let (with, without) = (graph.dag.op_counts(), folded.dag.op_counts());
        eprintln!(
            "{name}: {worst:.1e}; {} base parameters; operations {} against {} folded",
            base.len(),
            with.operations(),
            without.operations()
        );
        assert!(worst <= 1e-10, "{name}: {worst:.1e}");
    }
}

/// The columns whose parameters have the unit of parameter `j`'s and
/// belong to its body: the six of its inertia tensor, the three of its
/// first moment, or itself (a mass, a friction).
fn like_columns(j: usize) -> std::ops::Range<usize> {
    let (start, offset) = match j.checked_sub(10) {
        None => (0, j),
        Some(k) => {
            let leg = 10 + k / parameters::PER_LEG * parameters::PER_LEG;
            match k % parameters::PER_LEG {
                o if o < 20 => (leg + o / 10 * 10, o % 10),
                _ => return j..j + 1,
            }
        }
    };
    match offset {
        0..6 => start..start + 6,
        6..9 => start + 6..start + 9,
        _ => j..j + 1,
    }
}

/// A column under this share of the largest column's norm is a zero one
/// to rounding: a crank's `XX` acts through `(s × J s)·s`, which is zero
/// only to rounding (scaled to unit norm, it would be noise of full rank).
const ROUNDING: f64 = 1e-12;

/// The singular values of `w` with its columns scaled to unit norm (zero
/// columns, to [`ROUNDING`], left out), largest first.
fn scaled_singular_values(w: &DMatrix<f64>) -> Vec<f64> {
    let largest = w.column_iter().map(|c| c.norm()).fold(0.0, f64::max);
    let columns: Vec<_> = w
        .column_iter()
        .filter(|c| c.norm() > ROUNDING * largest)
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
/// sample has no friction) is still one: every friction is a base
/// parameter, and the actuator's inertia is one or is in one.
#[test]
fn base_parameters_are_the_rank_and_do_not_depend_on_the_states() {
    for geometry in robots() {
        let name = geometry.name.as_str();
        let names = parameters::names(&geometry);
        let base = Base::of(&geometry, 1).expect("base parameters");
        let again = Base::of(&geometry, 2).expect("base parameters");
        assert_eq!(base.columns(), again.columns(), "{name}");
        assert_eq!(base.no_effect, again.no_effect, "{name}");
        for (a, b) in base.combinations.iter().zip(&again.combinations) {
            let terms = |c: &Vec<(usize, f64)>| c.iter().map(|t| t.0).collect::<Vec<_>>();
            assert_eq!(terms(a), terms(b), "{name}");
            for (x, y) in a.iter().zip(b) {
                assert!((x.1 - y.1).abs() <= 1e-9 * x.1.abs(), "{name}: {a:?} {b:?}");
            }
        }
        // A third, fresh set of states: the rank by SVD. The columns of no
        // effect are zero there too, and the others are not.
        let w = parameters::stacked_regressor(&geometry, 3, parameters::STATES).expect("states");
        let norms: Vec<f64> = w.column_iter().map(|c| c.norm()).collect();
        let largest = norms.iter().copied().fold(0.0, f64::max);
        let zero: Vec<usize> = (0..norms.len())
            .filter(|&j| norms[j] <= ROUNDING * largest)
            .collect();
        assert_eq!(zero, base.no_effect, "{name}");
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
        eprintln!("{name}: {} base parameters", base.len());
        for leg in 1..=6 {
            for friction in parameters::LEG_PARAMETERS {
                let wanted = format!("leg{leg}.{friction}");
                let column = names.iter().position(|n| *n == wanted).expect("a name");
                let within = base
                    .combinations
                    .iter()
                    .any(|c| c.iter().any(|t| t.0 == column));
                // A crank's rotor inertia joins its ZZ, a slider's on a
                // level rail its mass (`base_parameters_group_as_mechanics_says`);
                // a U-P-S leg's is a base parameter of its own.
                let ups = matches!(geometry.legs[leg - 1].kind, LegKind::Ups);
                if friction == "actuator.inertia" && !ups {
                    assert!(within, "{name}: {wanted} is in a base parameter");
                } else {
                    assert!(
                        base.columns().contains(&column),
                        "{name}: {wanted} is a base parameter"
                    );
                }
            }
        }
    }
}

/// `β` of standard parameter `term` in the base parameter named after
/// `own` (0 when it is not there), by their names.
fn coefficient(base: &Base, names: &[String], own: &str, term: &str) -> f64 {
    let index = |n: &str| names.iter().position(|x| x == n).expect("a name");
    let (own, term) = (index(own), index(term));
    let combination = base
        .combinations
        .iter()
        .find(|c| c[0].0 == own)
        .unwrap_or_else(|| panic!("{} is no base parameter", names[own]));
    combination
        .iter()
        .find(|t| t.0 == term)
        .map_or(0.0, |t| t.1)
}

/// The groupings mechanics predicts, leg by leg after its kind. A U-P-S
/// leg: the rod's mass sits at its origin, the S joint's centre, which
/// moves with the platform, so it joins the platform's mass (and, times
/// `b`, its first moment); rod and cylinder turn together, so their
/// inertias about the U joint's axes add; a cylinder turns about the fixed
/// `A`, so its mass alone does nothing. A RUS or PUS leg's rod, origin `C`,
/// is as two point masses, `MZ/ℓ` at `B` (the platform's: `1/ℓ` in its
/// mass, `b/ℓ` in its first moment, `ℓ` off its own `XX`, `YY`) and the
/// rest at `C` (the crank's tip: `r²` in its `ZZ`, `r` in its `MX`; or
/// the slider's: its mass). A crank turns about its own `z`: only `ZZ`,
/// `MX`, `MY` act, and the rotor's inertia adds to `ZZ`; a slider only
/// translates: only its mass acts, and on a level rail the actuator's
/// reflected inertia is the same column. Nothing else has no effect.
#[test]
fn base_parameters_group_as_mechanics_says() {
    for geometry in robots() {
        let name = geometry.name.as_str();
        let base = Base::of(&geometry, 1).expect("base parameters");
        let names = base.names(&geometry);
        let standard = parameters::names(&geometry);
        let has = |text: &str| {
            assert!(
                names.iter().any(|n| n == text),
                "{name}: no {text}\n{names:#?}"
            )
        };
        let close = |own: &str, term: &str, expected: f64| {
            let found = coefficient(&base, &standard, own, term);
            assert!(
                (found - expected).abs() <= 1e-9 * expected.abs(),
                "{name}: {term} in {own}: {found}, not {expected}"
            );
        };
        let mut no_effect = Vec::new();
        for (i, spec) in geometry.legs.iter().enumerate() {
            let leg = format!("leg{}", i + 1);
            let b_x = spec.platform[0];
            // The rod of a RUS or PUS leg, of length `l`: `MZ/ℓ` at `B`.
            let chain_rod = |l: f64| {
                let mz = format!("{leg}.rod.MZ");
                close("platform.M", &mz, 1.0 / l);
                close("platform.MX", &mz, b_x / l);
                close(&format!("{leg}.rod.XX"), &mz, -l);
                close(&format!("{leg}.rod.YY"), &mz, -l);
            };
            match &spec.kind {
                LegKind::Ups => {
                    for p in ["XX", "XY", "XZ", "YY", "YZ", "ZZ"] {
                        has(&format!("{leg}.cylinder.{p} + {leg}.rod.{p}"));
                    }
                    close("platform.M", &format!("{leg}.rod.M"), 1.0);
                    close("platform.MX", &format!("{leg}.rod.M"), b_x);
                    no_effect.push(format!("{leg}.cylinder.M"));
                }
                LegKind::Rus(rus) => {
                    let (r, l) = (rus.crank_length, rus.rod_length);
                    chain_rod(l);
                    let zz = format!("{leg}.crank.ZZ");
                    close(&zz, &format!("{leg}.actuator.inertia"), 1.0);
                    close(&zz, &format!("{leg}.rod.M"), r * r);
                    close(&zz, &format!("{leg}.rod.MZ"), -r * r / l);
                    close(&format!("{leg}.crank.MX"), &format!("{leg}.rod.M"), r);
                    close(&format!("{leg}.crank.MX"), &format!("{leg}.rod.MZ"), -r / l);
                    for p in ["XX", "XY", "XZ", "YY", "YZ", "MZ", "M"] {
                        no_effect.push(format!("{leg}.crank.{p}"));
                    }
                }
                LegKind::Pus(pus) => {
                    let (l, s, g) = (pus.rod_length, pus.slide_axis, geometry.gravity);
                    chain_rod(l);
                    let m = format!("{leg}.slider.M");
                    close(&m, &format!("{leg}.rod.M"), 1.0);
                    close(&m, &format!("{leg}.rod.MZ"), -1.0 / l);
                    let along: f64 = (0..3).map(|k| s[k] * g[k]).sum();
                    let level = along.abs() <= 1e-12 * g.iter().map(|x| x.abs()).sum::<f64>();
                    if level {
                        close(&m, &format!("{leg}.actuator.inertia"), 1.0);
                    }
                    for p in ["XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ"] {
                        no_effect.push(format!("{leg}.slider.{p}"));
                    }
                }
            }
        }
        let found: Vec<&str> = base
            .no_effect
            .iter()
            .map(|&j| standard[j].as_str())
            .collect();
        assert_eq!(found, no_effect, "{name}");
        if geometry.legs.iter().all(|l| l.kind == LegKind::Ups) {
            has(
                "platform.M + leg1.rod.M + leg2.rod.M + leg3.rod.M + leg4.rod.M + leg5.rod.M + leg6.rod.M",
            );
        }
        // platform.MX is the seventh standard parameter and a base one.
        assert_eq!(standard[base.combinations[6][0].0], "platform.MX");
    }
}

/// `count` random workspace motions of `geometry` with the forces `truth`
/// needs for them, plus noise of standard deviation `noise` times the
/// forces' RMS over these motions (uniform in ±√3 of that: the same share
/// of the forces in any units).
fn measurements(
    truth: &Geometry,
    seed: u64,
    count: usize,
    noise: f64,
) -> Vec<parameters::Measurement> {
    use rand::{RngExt, SeedableRng};
    let reference = Reference::new(truth.clone());
    let mut sampler = WorkspaceSampler::new(truth, seed);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed ^ 0x5eed);
    let mut samples: Vec<parameters::Measurement> = (0..count)
        .map(|_| {
            let input = sampler.idm_input();
            let forces = reference.idm(&input).expect("a workspace state").forces;
            parameters::Measurement { input, forces }
        })
        .collect();
    let squares: f64 = samples.iter().flat_map(|s| s.forces).map(|f| f * f).sum();
    let rms = (squares / (6 * count).max(1) as f64).sqrt();
    for sample in &mut samples {
        for f in &mut sample.forces {
            *f += noise * rms * 3f64.sqrt() * (2.0 * rng.random::<f64>() - 1.0);
        }
    }
    samples
}

fn flat(a: &hexgen::state::PlatformAcceleration) -> Vec<f64> {
    [a.acceleration, a.angular_acceleration].concat()
}

/// From noise-free forces of [`other_robot`](hexgen_tests::other_robot), the parameters identified on
/// each example's file predict the other robot's IDM forces on fresh
/// states to 1e-8 relative, and they are its base parameters (the file's
/// values play no part); the DDM with them is the other robot's, on
/// either engine's regressor.
#[test]
fn identification_recovers_another_robot_exactly() {
    for file in robots() {
        let name = file.name.as_str();
        let truth = other_robot(&file);
        let base = Base::of(&file, 1).expect("base parameters");
        let samples = measurements(&truth, 11, 200, 0.0);
        let estimate = parameters::identify(&file, &base, &samples).expect("identified");
        let expected = base.values(&Standard::of(&truth));
        let deviation = relative_deviation(&estimate.values, &expected);
        assert!(
            deviation <= 1e-8,
            "{name}: the base parameters are off by {deviation:e}"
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
        assert!(worst <= 1e-8, "{name}: predicted forces off by {worst:e}");
        // The residual, relative to the forces it fits.
        let squares: f64 = samples.iter().flat_map(|s| s.forces).map(|f| f * f).sum();
        let rms = (squares / (6 * samples.len()) as f64).sqrt();
        assert!(
            estimate.residual_rms <= 1e-9 * rms,
            "{name}: {} of {rms}",
            estimate.residual_rms
        );

        // The DDM follows from the base parameters alone: with the estimate
        // it is the other robot's, for the forces of another motion.
        let identified = parameters::WithParameters::new(&file, base.clone(), &estimate.values);
        let mut ddm = 0.0f64;
        for sample in measurements(&truth, 13, 300, 0.0) {
            let input = hexgen::state::DdmInput {
                state: sample.input.state,
                forces: sample.forces,
            };
            let ours = identified.ddm(&input).expect("computable");
            let theirs = robot.ddm(&input).expect("computable");
            ddm = ddm.max(relative_deviation(&flat(&ours.accel), &flat(&theirs.accel)));
            // And it undoes the motion the forces came from.
            let back = relative_deviation(&flat(&ours.accel), &flat(&sample.input.accel));
            assert!(back <= 1e-8, "{name}: {back:e}");
        }
        assert!(ddm <= 1e-8, "{name}: DDM accelerations off by {ddm:e}");
        // The same on the symbolic engine's regressor (`eval --engine
        // symbolic --parameters`), fewer states: its graph is interpreted.
        let symbolic = parameters::WithParameters::on(
            Box::new(Interpreted::new(file.clone())),
            &file,
            base.clone(),
            &estimate.values,
        );
        let mut symbolic_ddm = 0.0f64;
        for sample in measurements(&truth, 14, 30, 0.0) {
            let input = hexgen::state::DdmInput {
                state: sample.input.state,
                forces: sample.forces,
            };
            let ours = symbolic.ddm(&input).expect("computable");
            let theirs = robot.ddm(&input).expect("computable");
            let off = relative_deviation(&flat(&ours.accel), &flat(&theirs.accel));
            symbolic_ddm = symbolic_ddm.max(off);
        }
        assert!(
            symbolic_ddm <= 1e-8,
            "{name}: the symbolic engine's DDM off by {symbolic_ddm:e}"
        );
        eprintln!(
            "{name}: exact identification: parameters {deviation:.1e}, forces {worst:.1e}, \
             DDM {ddm:.1e} (symbolic {symbolic_ddm:.1e}), condition {:.0}",
            estimate.condition_number
        );
    }
}

/// With noise of 1 % of the forces' RMS on every force, the estimate's
/// error is what its covariance `C` says: `eᵀ C⁻¹ e` is a χ² of `b`
/// degrees of freedom (mean `b`, standard deviation `√(2b)`), here within 4
/// standard deviations of its mean, and no parameter is more than
/// [`Z_BOUND`] σ off. The issue's "every true base parameter within 3σ of
/// its estimate" is a statement per parameter: a correct estimator has
/// each outside with a chance of 0.27 %, so some of 112 are outside in one
/// seed of four, and more together than a binomial count would say, for
/// the estimates are correlated (the six legs' like parameters move
/// together: the sample's seed 21 has 6 beyond 3σ while its χ² is 125 for
/// 112, well inside its spread of 15). A bound on the largest `|z|` holds
/// whatever the correlation (the union bound), and the χ² tests the whole
/// covariance; the count is printed. The predicted forces are within 1e-2
/// relative (of each state's force vector) on fresh states, the DDM's
/// accelerations within 1e-1. (The noise relative to the forces, so that
/// it means the same in N and N·m, leaves every `z` as a fixed 0.5 N
/// would: estimate errors and σ scale with it alike.)
#[test]
fn identification_under_noise_is_within_its_sigma() {
    for file in robots() {
        let name = file.name.as_str();
        let truth = other_robot(&file);
        let base = Base::of(&file, 1).expect("base parameters");
        let samples = measurements(&truth, 21, 2000, NOISE);
        let estimate = parameters::identify(&file, &base, &samples).expect("identified");
        let expected = base.values(&Standard::of(&truth));
        let names = base.names(&file);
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
            "{name}: eᵀ C⁻¹ e = {chi2} for {dof} parameters"
        );
        let mut worst_z = 0.0f64;
        let mut beyond = 0;
        for k in 0..base.len() {
            let z = error[k] / estimate.sigma[k];
            worst_z = worst_z.max(z.abs());
            beyond += usize::from(z.abs() > 3.0);
            assert!(z.abs() <= Z_BOUND, "{name}: {}: {z} σ off", names[k]);
        }
        let reference = Reference::new(file.clone());
        let robot = Reference::new(truth.clone());
        let chi = nalgebra::DVector::from_vec(estimate.values.clone());
        let mut forces_off = 0.0f64;
        for sample in measurements(&truth, 22, 1000, 0.0) {
            let w = reference
                .regressor(&sample.input)
                .expect("a workspace state");
            let predicted = base.reduce(&w) * &chi;
            let forces = robot.idm(&sample.input).expect("the same").forces;
            let deviation = relative_deviation(predicted.as_slice(), &forces);
            forces_off = forces_off.max(deviation);
            assert!(
                deviation <= 1e-2,
                "{name}: predicted forces off by {deviation:e}"
            );
        }
        // The DDM with the estimate: the accelerations to 1e-1 relative on
        // each state (an error in the weight shows in a small acceleration).
        let identified = parameters::WithParameters::new(&file, base.clone(), &estimate.values);
        let mut ddm = 0.0f64;
        for sample in measurements(&truth, 23, 300, 0.0) {
            let input = hexgen::state::DdmInput {
                state: sample.input.state,
                forces: sample.forces,
            };
            let ours = flat(&identified.ddm(&input).expect("computable").accel);
            let theirs = flat(&robot.ddm(&input).expect("computable").accel);
            let deviation = relative_deviation(&ours, &theirs);
            ddm = ddm.max(deviation);
            assert!(
                deviation <= 1e-1,
                "{name}: DDM accelerations off by {deviation:e}"
            );
        }
        eprintln!(
            "{name}: noisy identification: χ² {chi2:.1} for {dof}, worst {worst_z:.2}σ \
             ({beyond} beyond 3σ), forces {forces_off:.1e}, DDM {ddm:.1e}"
        );
    }
}

/// The noise of [`identification_under_noise_is_within_its_sigma`]: 1 %
/// of the forces' RMS.
const NOISE: f64 = 0.01;

/// How many σ a correct estimate's parameter may be off: `P(|z| > 4.5) =
/// 6.8e-6`, so that over the ~600 base parameters of the six robots a
/// correct estimator fails with a chance of 0.4 % (4σ, 0.7 % over the
/// sample's 112 alone, is 4 % over 600: the asymmetric example's seed 21
/// has one parameter at 4.2σ while its χ² is 114 for 112, and its other
/// seeds' worst are 2.2σ to 2.8σ).
const Z_BOUND: f64 = 4.5;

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
