//! The reference against the golden files (Pinocchio's answers): 1e-9
//! relative on every line and every output array.

use hexgen::Engine;
use hexgen::reference::Reference;
use hexgen::state::{DdmInput, DdmOutput, IdmInput, IdmOutput};
use hexgen_tests::{EXAMPLES, assert_close, example, flat, golden};

const TOLERANCE: f64 = 1e-9;

/// `max |actual − expected| / max |expected|`, for the report.
fn deviation(actual: &[f64], expected: &[f64]) -> f64 {
    let scale = expected.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let worst = actual
        .iter()
        .zip(expected)
        .fold(0.0f64, |m, (a, e)| m.max((a - e).abs()));
    worst / scale
}

#[test]
fn idm_matches_golden() {
    for name in EXAMPLES {
        let reference = Reference::new(example(name));
        let mut worst = 0.0f64;
        for (line, (input, expected)) in golden::<IdmInput, IdmOutput>(name, "idm")
            .into_iter()
            .enumerate()
        {
            let actual = reference
                .idm(&input)
                .unwrap_or_else(|e| panic!("{name}.idm line {}: {e}", line + 1));
            let arrays = [
                ("forces", actual.forces.to_vec(), expected.forces.to_vec()),
                (
                    "joint_positions",
                    flat(&actual.joint_positions),
                    flat(&expected.joint_positions),
                ),
                (
                    "joint_velocities",
                    flat(&actual.joint_velocities),
                    flat(&expected.joint_velocities),
                ),
                (
                    "joint_accelerations",
                    flat(&actual.joint_accelerations),
                    flat(&expected.joint_accelerations),
                ),
                (
                    "spherical_forces",
                    flat(&actual.spherical_forces),
                    flat(&expected.spherical_forces),
                ),
            ];
            for (what, a, e) in &arrays {
                let what = format!("{name}.idm line {} {what}", line + 1);
                assert_close(&what, a, e, TOLERANCE);
                worst = worst.max(deviation(a, e));
            }
        }
        println!("{name}.idm: worst relative deviation {worst:e}");
    }
}

#[test]
fn ddm_matches_golden() {
    for name in EXAMPLES {
        let reference = Reference::new(example(name));
        let mut worst = 0.0f64;
        for (line, (input, expected)) in golden::<DdmInput, DdmOutput>(name, "ddm")
            .into_iter()
            .enumerate()
        {
            let actual = reference
                .ddm(&input)
                .unwrap_or_else(|e| panic!("{name}.ddm line {}: {e}", line + 1));
            let arrays = [
                (
                    "acceleration",
                    actual.accel.acceleration.to_vec(),
                    expected.accel.acceleration.to_vec(),
                ),
                (
                    "angular_acceleration",
                    actual.accel.angular_acceleration.to_vec(),
                    expected.accel.angular_acceleration.to_vec(),
                ),
                (
                    "joint_accelerations",
                    flat(&actual.joint_accelerations),
                    flat(&expected.joint_accelerations),
                ),
            ];
            for (what, a, e) in &arrays {
                let what = format!("{name}.ddm line {} {what}", line + 1);
                assert_close(&what, a, e, TOLERANCE);
                worst = worst.max(deviation(a, e));
            }
        }
        println!("{name}.ddm: worst relative deviation {worst:e}");
    }
}
