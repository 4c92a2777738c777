//! Every threshold is invariant to the choice of units: the sample scaled
//! by 1e-4 (a 50 µm micro-hexapod) and by 1e3 (`tests/geometries/
//! sample-micro.toml`, `sample-large.toml`; `hexgen_tests::scaling`) gets
//! the sample's own verdicts from every engine (second formulation,
//! reference, symbolic interpreter, the code `hexapod!` generates, in f64
//! and f32), and answers that scale as they must.
//!
//! The sample's states reach the stroke and the platform's torsion
//! singularity; the U-joint and mass-matrix thresholds are crossed by the
//! scaled walks of `singularities.rs`.

use hexgen::Geometry;
use hexgen::limits::Check;
use hexgen::model;
use hexgen::reference::Reference;
use hexgen::state::{
    DdmInput, DdmOutput, IdmInput, IdmOutput, PlatformState, WorkspaceSampler, rpy_to_rotation,
};
use hexgen::{Engine, ModelError};
use hexgen_tests::{assert_close, engines, example, flat, generated, scaling, workspace_root};

/// The scaled samples: file name and factor.
const SCALES: [(&str, f64); 2] = [("sample-micro", 1e-4), ("sample-large", 1e3)];

fn scaled_sample(name: &str) -> Geometry {
    let path = workspace_root().join(format!("tests/geometries/{name}.toml"));
    Geometry::from_path(path).unwrap_or_else(|e| panic!("{e}"))
}

fn close_idm(what: &str, a: &IdmOutput, e: &IdmOutput, tol: f64) {
    assert_close(&format!("{what} forces"), &a.forces, &e.forces, tol);
    for (name, x, y) in [
        ("q", &a.joint_positions, &e.joint_positions),
        ("qd", &a.joint_velocities, &e.joint_velocities),
        ("qdd", &a.joint_accelerations, &e.joint_accelerations),
        ("f_S", &a.spherical_forces, &e.spherical_forces),
    ] {
        assert_close(&format!("{what} {name}"), &flat(x), &flat(y), tol);
    }
}

fn close_ddm(what: &str, a: &DdmOutput, e: &DdmOutput, tol: f64) {
    let (x, y) = (&a.accel, &e.accel);
    assert_close(&format!("{what} a"), &x.acceleration, &y.acceleration, tol);
    let alpha = (&x.angular_acceleration, &y.angular_acceleration);
    assert_close(&format!("{what} alpha"), alpha.0, alpha.1, tol);
    let joints = (&a.joint_accelerations, &e.joint_accelerations);
    assert_close(
        &format!("{what} qdd"),
        &flat(joints.0),
        &flat(joints.1),
        tol,
    );
}

/// A refusal without its numbers (which scale with the units).
fn verdict<T>(answer: &Result<T, ModelError>) -> String {
    match answer {
        Ok(_) => "answered".into(),
        Err(ModelError::OutOfStroke { legs }) => {
            let legs: Vec<usize> = legs.iter().map(|miss| miss.leg).collect();
            format!("legs {legs:?} out of stroke")
        }
        Err(ModelError::UJointSingular { leg, .. }) => format!("leg {leg} U joint singular"),
        Err(ModelError::PlatformSingular { .. }) => "platform singular".into(),
        Err(e) => format!("{e}"),
    }
}

/// The sample's states: its workspace, a pose out of stroke, a non-finite
/// velocity, and the platform turned toward its torsion singularity (90°
/// about z at 0.45 m: `geometry_file.rs`) to within 1e-2 to 1e-13 rad.
fn states(sample: &Geometry) -> Vec<IdmInput> {
    let mut sampler = WorkspaceSampler::new(sample, 9);
    let mut states: Vec<IdmInput> = (0..40).map(|_| sampler.idm_input()).collect();
    let moving = states[0];
    let at = |position: [f64; 3], rpy: [f64; 3]| IdmInput {
        state: PlatformState {
            position,
            rotation: rpy_to_rotation(rpy),
            ..moving.state
        },
        ..moving
    };
    states.push(at([0.0, 0.0, 0.95], [0.0; 3]));
    let mut non_finite = moving;
    non_finite.state.velocity[1] = f64::NAN;
    states.push(non_finite);
    // rcond ≈ 1.2 × the yaw to go: on both sides of the f32 threshold
    // (1e-4) and of the f64 one (1e-9), and at least a decade from each.
    for to_go in [1e-2, 1e-3, 1e-5, 1e-7, 1e-11, 1e-13] {
        let yaw = std::f64::consts::FRAC_PI_2 - to_go;
        states.push(at([0.0, 0.0, 0.45], [0.0, 0.0, yaw]));
    }
    states
}

/// Moderate forces for the DDM: the reference IDM's for the `k`-th
/// workspace state (near the torsion singularity the IDM's own forces grow
/// as 1/rcond, and the DDM would have to cancel them back).
fn ddm_input(sample: &Geometry, input: &IdmInput, k: usize) -> DdmInput {
    let mut sampler = WorkspaceSampler::new(sample, 9);
    let workspace = (0..=k % 40).map(|_| sampler.idm_input()).last();
    let forces = workspace
        .and_then(|x| Reference::new(sample.clone()).idm(&x).ok())
        .expect("a workspace state")
        .forces;
    DdmInput {
        state: input.state,
        forces,
    }
}

/// The measures of a model's checks that the tests compare.
struct Measures {
    leg_lengths: [f64; 6],
    u_joint_sines: [f64; 6],
    /// The platform's rcond (IDM) or the mass matrix's pivot ratio (DDM).
    conditioning: f64,
}

impl Measures {
    fn of(checks: &[(Check, f64)]) -> Self {
        let mut measures = Measures {
            leg_lengths: [f64::NAN; 6],
            u_joint_sines: [f64::NAN; 6],
            conditioning: f64::NAN,
        };
        for &(check, x) in checks {
            match check {
                Check::Stroke { leg, .. } => measures.leg_lengths[leg] = x,
                Check::UJoint { leg } => measures.u_joint_sines[leg] = x,
                Check::Platform | Check::MassMatrix => measures.conditioning = x,
                Check::Reach { .. } | Check::Rail { .. } | Check::Crank { .. } => {
                    panic!("the sample's legs are U-P-S legs: {check:?}")
                }
            }
        }
        measures
    }
}

/// The symbolic model's checks of the IDM at `x`, run over f64.
fn idm_checks(g: &Geometry, x: &IdmInput) -> Measures {
    Measures::of(&model::idm(g, x).checks)
}

/// The same for the DDM at the pose and twist of `x`.
fn ddm_checks(g: &Geometry, x: &IdmInput, forces: [f64; 6]) -> Measures {
    let input = DdmInput {
        state: x.state,
        forces,
    };
    Measures::of(&model::ddm(g, &input).checks)
}

/// How closely an f64 IDM answer can follow its scaled inputs (rounded
/// once): a few ε times the platform's conditioning.
fn idm_tolerance(sample: &Geometry, x: &IdmInput) -> f64 {
    1e-12 + 64.0 * f64::EPSILON / idm_checks(sample, x).conditioning
}

#[test]
fn the_scaled_files_are_the_sample_scaled() {
    let sample = example("sample");
    for (name, s) in SCALES {
        let mut expected = scaling::geometry(&sample, s);
        let file = scaled_sample(name);
        expected.name.clone_from(&file.name);
        // The file's decimal numbers are the scaled ones rounded once.
        let numbers = |g: &Geometry| format!("{g:?}");
        let parse = |text: String| -> Vec<f64> {
            text.split(|c: char| !(c.is_ascii_digit() || "+-.e".contains(c)))
                .filter_map(|t| t.parse().ok())
                .collect()
        };
        let (a, e) = (parse(numbers(&file)), parse(numbers(&expected)));
        assert_eq!(a.len(), e.len(), "{name}: the same numbers");
        for (x, y) in a.iter().zip(&e) {
            assert!((x - y).abs() <= 2e-15 * y.abs(), "{name}: {x} vs {y}");
        }
    }
}

/// The symbolic model's own measures: sines and conditioning are the same
/// numbers, leg lengths scale.
#[test]
fn the_measures_do_not_change_with_the_units() {
    let sample = example("sample");
    for (name, s) in SCALES {
        let geometry = scaled_sample(name);
        for input in states(&sample) {
            let scaled = scaling::idm_input(&input, s);
            if input.state.velocity.iter().any(|v| v.is_nan()) {
                continue;
            }
            let (plain, other) = (idm_checks(&sample, &input), idm_checks(&geometry, &scaled));
            let lengths = plain.leg_lengths.map(|l| s * l);
            assert_close(name, &other.leg_lengths, &lengths, 1e-14);
            assert_close(name, &other.u_joint_sines, &plain.u_joint_sines, 1e-12);
            // rcond to what rounding the scaled inputs moves it by.
            let rcond = (other.conditioning, plain.conditioning);
            assert!(
                (rcond.0 - rcond.1).abs() <= 1e-14,
                "{name}: rcond {rcond:?}"
            );
            let plain = ddm_checks(&sample, &input, [100.0; 6]).conditioning;
            let other = ddm_checks(&geometry, &scaled, [100.0 * s.powi(4); 6]).conditioning;
            assert!(
                (other - plain).abs() <= 1e-12 * plain,
                "{name}: pivot {other} vs {plain}"
            );
        }
    }
}

/// Every engine, f64: the verdicts of the unscaled sample, and the answers
/// scaled.
#[test]
fn every_engine_gives_the_samples_verdicts_and_scaled_answers() {
    let sample = example("sample");
    let plain = engines::all(&sample);
    let states = states(&sample);
    let mut seen = std::collections::BTreeSet::new();
    for (name, s) in SCALES {
        let geometry = scaled_sample(name);
        let scaled = engines::all(&geometry);
        let names = |list: &[(&str, Box<dyn Engine>)]| -> Vec<String> {
            list.iter()
                .map(|(n, _)| n.replace(" (macro)", ""))
                .collect()
        };
        assert_eq!(names(&plain), names(&scaled), "{name}");
        assert!(
            names(&scaled).iter().any(|n| n == "generated"),
            "{name}: its generated code ran"
        );
        for ((engine, e0), (_, e1)) in plain.iter().zip(&scaled) {
            for (k, input) in states.iter().enumerate() {
                let at = format!("{engine} on {name}, state {k}");
                let (y0, y1) = (e0.idm(input), e1.idm(&scaling::idm_input(input, s)));
                assert_eq!(verdict(&y1), verdict(&y0), "{at}: IDM");
                seen.insert(verdict(&y0));
                if let (Ok(y0), Ok(y1)) = (&y0, &y1) {
                    let tol = idm_tolerance(&sample, input);
                    close_idm(&at, y1, &scaling::idm_output(y0, s), tol);
                }
                let x = ddm_input(&sample, input, k);
                let (z0, z1) = (e0.ddm(&x), e1.ddm(&scaling::ddm_input(&x, s)));
                assert_eq!(verdict(&z1), verdict(&z0), "{at}: DDM");
                if let (Ok(z0), Ok(z1)) = (&z0, &z1) {
                    close_ddm(&at, z1, &scaling::ddm_output(z0, s), 1e-9);
                }
            }
        }
    }
    // Both sides of the thresholds the sample reaches.
    for expected in [
        "answered",
        "legs [0, 1, 2, 3, 4, 5] out of stroke",
        "platform singular",
        "non-finite number in velocity",
    ] {
        assert!(seen.contains(expected), "{expected} not in {seen:?}");
    }
}

/// The generated f32 functions, against their own thresholds: the same
/// verdicts at every scale, and answers that agree to f32's precision.
#[test]
fn the_f32_code_gives_the_samples_verdicts_and_scaled_answers() {
    let sample = example("sample");
    let plain = generated::example("sample", &sample).expect("the sample's module");
    let mut refused = 0;
    for (name, s) in SCALES {
        let geometry = scaled_sample(name);
        let scaled = generated::example(name, &geometry).expect("a generated module");
        for (k, input) in states(&sample).iter().enumerate() {
            let at = format!("f32 on {name}, state {k}");
            let (y0, y1) = (
                plain.idm_f32(input),
                scaled.idm_f32(&scaling::idm_input(input, s)),
            );
            assert_eq!(y1.as_ref().err(), y0.as_ref().err(), "{at}: IDM");
            refused += usize::from(y0 == Err(generated::Refusal::PlatformSingular));
            if let (Ok(y0), Ok(y1)) = (&y0, &y1) {
                close_idm(&at, y1, &scaling::idm_output(y0, s), 1e-3);
            }
            let x = ddm_input(&sample, input, k);
            let (z0, z1) = (
                plain.ddm_f32(&x),
                scaled.ddm_f32(&scaling::ddm_input(&x, s)),
            );
            assert_eq!(z1.as_ref().err(), z0.as_ref().err(), "{at}: DDM");
            if let (Ok(z0), Ok(z1)) = (&z0, &z1) {
                close_ddm(&at, z1, &scaling::ddm_output(z0, s), 1e-3);
            }
        }
    }
    assert!(refused > 0, "the f32 platform threshold is crossed");
}

/// The micro-hexapod of issue 9 (lengths × 1e-4, masses × 1e-12, inertias
/// × 1e-20) under Earth's gravity, which the old pivot ratio refused at
/// every state: every engine answers it, and agrees with the second
/// formulation, an independent model.
#[test]
fn the_micro_hexapod_under_earth_gravity_is_answered() {
    let mut geometry = scaled_sample("sample-micro");
    geometry.gravity = [0.0, 0.0, -9.81];
    let engines = engines::all(&geometry);
    let (oracle, others) = engines.split_first().expect("engines");
    assert_eq!(oracle.0, "second formulation");
    let sample = example("sample");
    let mut sampler = WorkspaceSampler::new(&sample, 4);
    for k in 0..20 {
        let input = scaling::idm_input(&sampler.idm_input(), 1e-4);
        let want = oracle.1.idm(&input).unwrap_or_else(|e| panic!("{e}"));
        let x = DdmInput {
            state: input.state,
            forces: want.forces,
        };
        let back = oracle.1.ddm(&x).unwrap_or_else(|e| panic!("{e}"));
        for (name, engine) in others {
            let at = format!("{name}, state {k}");
            let got = engine.idm(&input).unwrap_or_else(|e| panic!("{at}: {e}"));
            close_idm(&at, &got, &want, 1e-9);
            let got = engine.ddm(&x).unwrap_or_else(|e| panic!("{at}: {e}"));
            close_ddm(&at, &got, &back, 1e-9);
        }
    }
}

/// The geometry file bounds every number to 0 or [1e-50, 1e50] (validate.rs)
/// so that the models' products cannot overflow: bodies at either bound
/// are computed, by every engine, with finite answers.
#[test]
fn bodies_at_the_bounds_of_the_file_are_computed() {
    let text = std::fs::read_to_string(hexgen_tests::geometry_path("sample")).expect("sample");
    let moments = replace_spans(
        &text,
        "inertia = {",
        "}",
        "inertia = { xx = M, yy = M, zz = M }",
    );
    for bound in ["1e50", "1e-50"] {
        let edited = moments.replace("= M", &format!("= {bound}"));
        let edited = edited
            .lines()
            .map(|line| {
                if line.starts_with("mass = ") {
                    format!("mass = {bound}")
                } else {
                    line.to_string()
                }
            })
            .collect::<Vec<_>>()
            .join("\n");
        let geometry =
            Geometry::from_toml_str(&edited, "bounds.toml").unwrap_or_else(|e| panic!("{e}"));
        let mut sampler = WorkspaceSampler::new(&geometry, 3);
        for (name, engine) in engines::all(&geometry) {
            for _ in 0..5 {
                let input = sampler.idm_input();
                let idm = engine
                    .idm(&input)
                    .unwrap_or_else(|e| panic!("{name} at {bound}: {e}"));
                let x = DdmInput {
                    state: input.state,
                    forces: idm.forces,
                };
                let ddm = engine
                    .ddm(&x)
                    .unwrap_or_else(|e| panic!("{name} at {bound}: {e}"));
                assert_close(
                    name,
                    &ddm.accel.acceleration,
                    &input.accel.acceleration,
                    1e-9,
                );
            }
        }
    }
}

/// `text` with each span from `start` to the next `end` replaced by `with`.
fn replace_spans(text: &str, start: &str, end: &str, with: &str) -> String {
    let mut out = String::new();
    let mut rest = text;
    while let Some(at) = rest.find(start) {
        out.push_str(&rest[..at]);
        out.push_str(with);
        let after = &rest[at..];
        rest = after
            .find(end)
            .map_or("", |close| &after[close + end.len()..]);
    }
    out.push_str(rest);
    out
}
