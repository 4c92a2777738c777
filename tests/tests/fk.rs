//! The forward kinematics in every engine that computes it (the reference,
//! the symbolic interpreter, generated code): Pinocchio's golden files from
//! home, round trips from the IDM's joint coordinates, tracking along
//! `simulate`'s manoeuvre, the basin, and the refusals, each at the same
//! step as the reference's (`docs/fk.md` has the numbers and the basin).

use hexgen::limits;
use hexgen::reference::Reference;
use hexgen::state::{FkInput, Pose, rpy_to_rotation};
use hexgen::{Engine, Geometry, ModelError};
use hexgen_tests::physics::golden;
use hexgen_tests::{EXAMPLES, LEG_KIND_EXAMPLES, engines, example, fk};

#[test]
fn fk_matches_golden_from_home() {
    for name in EXAMPLES {
        for (engine_name, engine) in engines::fk(&example(name)) {
            let worst = golden::fk(engine.as_ref(), name, 1e-9);
            eprintln!("{engine_name}, {name} fk vs golden: worst {worst}");
        }
    }
}

/// The FK from home on 10,000 workspace states of `geometry` (the IDM's
/// joint coordinates turned round): the pose to 1e-10 m and rad, the twist
/// and accelerations to 1e-10 of their scale.
fn round_trip(engine_name: &str, engine: &dyn Engine, geometry: &Geometry) -> fk::Agreement {
    let a = fk::round_trip(engine, geometry, 10_000, 31)
        .unwrap_or_else(|e| panic!("{engine_name}: {e}"));
    eprintln!(
        "{engine_name}, {} round trip: {:.1e} m, {:.1e} rad, rates {}, steps {}",
        geometry.name,
        a.position,
        a.angle,
        a.worst_rate(),
        a.iterations
    );
    assert!(a.position <= 1e-10 && a.angle <= 1e-10, "{a:?}");
    assert!(a.worst_rate().relative() <= 1e-10, "{}", a.worst_rate());
    a
}

/// Along `simulate`'s manoeuvre at 1 kHz from the previous sample's pose:
/// at most 3 steps, the pose to 1e-10 m and rad.
fn tracking(engine_name: &str, engine: &dyn Engine, geometry: &Geometry) -> fk::Agreement {
    let a =
        fk::tracking(engine, geometry, 4.0, 1e-3).unwrap_or_else(|e| panic!("{engine_name}: {e}"));
    eprintln!(
        "{engine_name}, {} tracking: {:.1e} m, {:.1e} rad, steps {}",
        geometry.name, a.position, a.angle, a.iterations
    );
    assert_eq!(a.iterations.total(), 4001);
    assert!(a.iterations.max() <= Some(3), "{}", a.iterations);
    assert!(a.position <= 1e-10 && a.angle <= 1e-10, "{a:?}");
    a
}

#[test]
fn fk_from_home_gives_back_every_workspace_state() {
    for name in EXAMPLES {
        let geometry = example(name);
        for (engine_name, engine) in engines::fk(&geometry) {
            let a = round_trip(engine_name, engine.as_ref(), &geometry);
            assert!(a.iterations.max() <= Some(4), "{}", a.iterations);
        }
    }
}

#[test]
fn fk_tracks_the_manoeuvre_at_1_khz_in_at_most_3_steps() {
    for name in EXAMPLES {
        let geometry = example(name);
        for (engine_name, engine) in engines::fk(&geometry) {
            let a = tracking(engine_name, engine.as_ref(), &geometry);
            // Every step's residual is within the FK's own tolerance: 1e-12 m
            // for the longest legs of these examples.
            assert!(a.residual <= 1e-12, "{}", a.residual);
        }
    }
}

#[test]
fn fk_from_home_reaches_the_true_pose_over_the_box_twice_the_workspace() {
    for name in EXAMPLES {
        let geometry = example(name);
        // The strokes opened: no generated module has these models.
        for (engine_name, engine) in engines::fk(&fk::opened(&geometry)) {
            let trials = fk::basin_box(engine.as_ref(), &geometry, 2.0, 1000, 42);
            for trial in &trials {
                assert_eq!(
                    trial.outcome,
                    fk::Outcome::True,
                    "{engine_name}, {name}: {trial:?}"
                );
                assert!(trial.iterations < limits::FK_MAX_ITERATIONS / 2);
            }
        }
    }
}

/// The outcome of a search, as the engines are compared: the answer's
/// steps, or the refusal with the step it came at.
fn outcome(result: &Result<hexgen::state::FkOutput, ModelError>) -> String {
    match result {
        Ok(out) => format!("answer after {} steps", out.iterations),
        Err(ModelError::FkSingular { iteration, .. }) => format!("singular at step {iteration}"),
        Err(ModelError::FkNotConverged { iterations, .. }) => {
            format!("no convergence after {iterations} steps")
        }
        Err(ModelError::OutOfStroke { legs }) => {
            let legs: Vec<usize> = legs.iter().map(|miss| miss.leg).collect();
            format!("legs {legs:?} out of stroke")
        }
        Err(error) => format!("{error}"),
    }
}

/// Each leg's length at `pose` (the symbolic model's errors for zero
/// measurements: the IDM refuses a singular pose).
fn positions(geometry: &Geometry, pose: Pose) -> [f64; 6] {
    let start = hexgen::state::FkSearchInput {
        actuator_positions: [0.0; 6],
        guess_position: pose.position,
        guess_rotation: pose.rotation,
    };
    hexgen::model::fk::fk_step(geometry, &start).output.errors
}

/// Every engine refuses as the reference does, at the same step: a leg
/// out of its stroke, positions no pose has (inside the strokes), a guess
/// on the torsion singularity, and along a walk towards it from the guess
/// (where the IDM's own measure crosses its threshold), with the rates.
#[test]
fn fk_refuses_where_the_reference_does_in_every_engine() {
    let geometry: Geometry = example("sample");
    let reference = Reference::new(geometry.clone());
    let base = FkInput {
        actuator_positions: [0.7; 6],
        actuator_rates: Some([0.01; 6]),
        actuator_accelerations: Some([0.1; 6]),
        guess: None,
    };
    let mut cases = vec![("home", base)];
    let mut out = base;
    out.actuator_positions[2] = 0.95;
    out.actuator_positions[4] = 0.45;
    cases.push(("two legs out of stroke", out));
    // |q1 − q2| ≤ |A1 A2| + |B1 B2| for every pose: 0.63 m is more than
    // the stroke allows, so the positions are pulled apart otherwise.
    let mut apart = base;
    apart.actuator_positions = [0.5, 0.9, 0.9, 0.5, 0.5, 0.9];
    cases.push(("positions no pose has", apart));
    // The torsion singularity, low enough for every leg to be in its stroke.
    let yaw = |angle: f64, guess: bool| {
        let pose = Pose {
            position: [0.0, 0.0, 0.45],
            rotation: rpy_to_rotation([0.0, 0.0, angle]),
        };
        let mut input = base;
        input.actuator_positions = positions(&geometry, pose);
        input.guess = guess.then_some(pose);
        input
    };
    let quarter = std::f64::consts::FRAC_PI_2;
    cases.push(("singular from itself", yaw(quarter, true)));
    for exponent in 1..=12 {
        cases.push(("near singular", yaw(quarter - 10f64.powi(-exponent), true)));
    }
    let mut seen = Vec::new();
    for (engine_name, engine) in engines::fk(&geometry) {
        for (what, input) in &cases {
            let want = outcome(&reference.fk(input));
            let got = outcome(&engine.fk(input));
            assert_eq!(got, want, "{engine_name}, {what}: {input:?}");
            seen.push(want);
        }
    }
    seen.sort();
    seen.dedup();
    eprintln!("outcomes: {seen:?}");
    for kind in [
        "answer",
        "out of stroke",
        "no convergence",
        "singular at step 0",
    ] {
        assert!(
            seen.iter().any(|s| s.contains(kind)),
            "no case gives {kind}: {seen:?}"
        );
    }
}

/// f32's unit roundoff.
const U: f64 = f32::EPSILON as f64 / 2.0;

/// The longest chain of operations from an input to any of `outputs`.
fn depth(dag: &hexgen::symbolic::Dag, outputs: std::ops::Range<usize>) -> usize {
    use hexgen::symbolic::Node;
    let mut depth = vec![0usize; dag.nodes().len()];
    for (i, node) in dag.nodes().iter().enumerate() {
        depth[i] = match node {
            Node::Const(_) | Node::Input(_) => 0,
            _ => 1 + node.operands().map(|a| depth[a.index()]).max().unwrap_or(0),
        };
    }
    dag.outputs()[outputs]
        .iter()
        .map(|&(_, id)| depth[id.index()])
        .max()
        .unwrap_or(0)
}

/// The pose as two arrays, each compared relative to its own scale.
fn pose_arrays(found: &hexgen::model::fk::Search) -> [Vec<f64>; 2] {
    [
        found.position.to_vec(),
        found.rotation.as_flattened().to_vec(),
    ]
}

/// `fk_f32` from home, against `fk` in f64, within the bound derived in
/// `docs/fk.md`: `(FK_TOLERANCE_F32 / u + d + 1) · u · κ`, `d` the depth of
/// a leg's error in the step's graph and `κ` the pose's sensitivity to a
/// relative `u` on the measured positions (measured with `fk` in f64, four
/// perturbations, floored at 1); and `fk_rates_f32` at that pose within
/// `depth · u · κ` as the models (`generated_vs_reference.rs`).
#[test]
fn fk_f32_is_within_its_derived_bound() {
    use hexgen::model::{FkRates, FkStep};
    use hexgen::numbers::Numbers;
    use hexgen::state::{FkRatesInput, FkSearchInput, WorkspaceSampler};
    use hexgen::symbolic::Rules;
    use hexgen_tests::generated::{self, Precision, answer};
    use hexgen_tests::relative_deviation;
    use rand::{RngExt, SeedableRng};

    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    for name in EXAMPLES {
        let geometry = example(name);
        let module = generated::example(name, &geometry).expect("a generated module");
        let step = hexgen::expand::expand::<FkStep>(&geometry, Rules::all());
        let d = depth(&step.dag, 0..6);
        let factor = limits::f32::FK_TOLERANCE / U + d as f64 + 1.0;
        let rates_dag = hexgen::expand::expand::<FkRates>(&geometry, Rules::all());
        let rates_depth = depth(&rates_dag.dag, 0..rates_dag.outputs) as f64;
        let reference = Reference::new(geometry.clone());
        let mut sampler = WorkspaceSampler::new(&geometry, 12);
        let (mut worst, mut worst_rates, mut steps) = (0.0f64, 0.0f64, fk::Histogram::default());
        let mut residual = 0.0f64;
        for k in 0..1000 {
            let truth = sampler.idm_input();
            let input =
                fk::measured(&reference, &geometry, &truth, None).expect("a workspace state");
            let start = FkSearchInput {
                actuator_positions: input.actuator_positions,
                guess_position: geometry.home.position,
                guess_rotation: rpy_to_rotation(geometry.home.rpy_deg.map(f64::to_radians)),
            };
            let want = generated::search(module.as_ref(), Precision::F64, &start).expect("f64");
            let want = pose_arrays(&want);
            let mut kappa = [1.0f64; 2];
            for _ in 0..4 {
                let mut perturbed = start;
                for q in &mut perturbed.actuator_positions {
                    *q *= 1.0 + U * (2.0 * rng.random::<f64>() - 1.0);
                }
                let moved = generated::search(module.as_ref(), Precision::F64, &perturbed)
                    .expect("a perturbed workspace state");
                for (j, (a, b)) in pose_arrays(&moved).iter().zip(&want).enumerate() {
                    kappa[j] = kappa[j].max(relative_deviation(a, b) / U);
                }
            }
            let got = generated::search(module.as_ref(), Precision::F32, &start)
                .unwrap_or_else(|e| panic!("{name} #{k}: fk_f32 refuses: {e:?}"));
            steps.add(got.iterations);
            residual = residual.max(got.residual);
            for (j, (a, b)) in pose_arrays(&got).iter().zip(&want).enumerate() {
                let ratio = relative_deviation(a, b) / (U * kappa[j]);
                assert!(
                    ratio <= factor,
                    "{name} #{k}: fk_f32 {} off by {ratio:.1} u κ > {factor:.1} (κ {:.1})",
                    ["position", "rotation"][j],
                    kappa[j]
                );
                worst = worst.max(ratio);
            }
            // The rate maps at the true pose, as a model.
            let at = FkRatesInput {
                position: truth.state.position,
                rotation: truth.state.rotation,
                actuator_rates: input.actuator_rates.expect("given"),
                actuator_accelerations: input.actuator_accelerations.expect("given"),
            };
            let f64_rates = answer::<FkRates, _>(module.as_ref(), Precision::F64, &at)
                .expect("f64 rates")
                .to_numbers();
            let arrays = |n: &[f64]| {
                [
                    n[0..3].to_vec(),
                    n[3..6].to_vec(),
                    n[6..9].to_vec(),
                    n[9..12].to_vec(),
                ]
            };
            let want = arrays(&f64_rates);
            let mut kappa = [1.0f64; 4];
            for _ in 0..4 {
                let mut p = at.to_numbers();
                for x in &mut p {
                    *x *= 1.0 + U * (2.0 * rng.random::<f64>() - 1.0);
                }
                let p = FkRatesInput::from_numbers(p).expect("same layout");
                let moved = answer::<FkRates, _>(module.as_ref(), Precision::F64, &p)
                    .expect("perturbed rates")
                    .to_numbers();
                for (j, (a, b)) in arrays(&moved).iter().zip(&want).enumerate() {
                    kappa[j] = kappa[j].max(relative_deviation(a, b) / U);
                }
            }
            let got = answer::<FkRates, _>(module.as_ref(), Precision::F32, &at)
                .unwrap_or_else(|e| panic!("{name} #{k}: fk_rates_f32 refuses: {e:?}"))
                .to_numbers();
            for (j, (a, b)) in arrays(&got).iter().zip(&want).enumerate() {
                let ratio = relative_deviation(a, b) / (U * kappa[j]);
                assert!(
                    ratio <= rates_depth,
                    "{name} #{k}: fk_rates_f32 array {j}: {ratio:.1} u κ"
                );
                worst_rates = worst_rates.max(ratio);
            }
        }
        eprintln!(
            "{name}: fk_f32 worst {worst:.2} u κ (bound {factor:.1}, d = {d}), residual up to \
             {residual:.1e}, steps {steps}; fk_rates_f32 worst {worst_rates:.2} u κ (bound {rates_depth})"
        );
    }
}

/// The rotary and hexaglide hexapods: every engine's FK gives back
/// workspace states from home and tracks the manoeuvre, as for the U-P-S
/// examples (their actuators read q1, `legs.md`).
#[test]
fn fk_round_trips_and_tracks_on_the_other_leg_kinds() {
    for name in LEG_KIND_EXAMPLES {
        let geometry = example(name);
        for (engine_name, engine) in engines::fk(&geometry) {
            round_trip(engine_name, engine.as_ref(), &geometry);
            tracking(engine_name, engine.as_ref(), &geometry);
        }
    }
}
