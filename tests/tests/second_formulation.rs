//! The second formulation against the golden files (Pinocchio's answers).

use hexgen::Engine;
use hexgen::state::{DdmInput, DdmOutput, IdmInput, IdmOutput};
use hexgen_tests::second_formulation::SecondFormulation;
use hexgen_tests::{EXAMPLES, assert_close, example, flat, golden};

#[test]
fn idm_matches_golden() {
    for name in EXAMPLES {
        let engine = SecondFormulation::new(example(name));
        for (k, (input, expected)) in golden::<IdmInput, IdmOutput>(name, "idm")
            .iter()
            .enumerate()
        {
            let out = engine.idm(input).unwrap();
            let what = |w: &str| format!("{name} idm #{k} {w}");
            assert_close(&what("forces"), &out.forces, &expected.forces, 1e-9);
            assert_close(
                &what("spherical"),
                &flat(&out.spherical_forces),
                &flat(&expected.spherical_forces),
                1e-9,
            );
            assert_close(
                &what("q"),
                &flat(&out.joint_positions),
                &flat(&expected.joint_positions),
                1e-9,
            );
            assert_close(
                &what("qd"),
                &flat(&out.joint_velocities),
                &flat(&expected.joint_velocities),
                1e-9,
            );
            assert_close(
                &what("qdd"),
                &flat(&out.joint_accelerations),
                &flat(&expected.joint_accelerations),
                1e-9,
            );
        }
    }
}

#[test]
fn ddm_matches_golden() {
    for name in EXAMPLES {
        let engine = SecondFormulation::new(example(name));
        for (k, (input, expected)) in golden::<DdmInput, DdmOutput>(name, "ddm")
            .iter()
            .enumerate()
        {
            let out = engine.ddm(input).unwrap();
            let what = |w: &str| format!("{name} ddm #{k} {w}");
            assert_close(
                &what("a"),
                &out.accel.acceleration,
                &expected.accel.acceleration,
                1e-9,
            );
            assert_close(
                &what("alpha"),
                &out.accel.angular_acceleration,
                &expected.accel.angular_acceleration,
                1e-9,
            );
            assert_close(
                &what("qdd"),
                &flat(&out.joint_accelerations),
                &flat(&expected.joint_accelerations),
                1e-9,
            );
        }
    }
}
