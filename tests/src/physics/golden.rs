//! Agreement with the golden files (Pinocchio's answers), every output.

use hexgen::Engine;
use hexgen::state::{DdmInput, DdmOutput, FkInput, IdmInput, IdmOutput};

use super::Worst;
use crate::{flat, golden};

/// The IDM on `tests/golden/NAME.idm.*`: forces, spherical forces and the
/// joint positions, velocities and accelerations, each array relative to its
/// own scale. Panics beyond `tol`.
pub fn idm(engine: &dyn Engine, name: &str, tol: f64) -> Worst {
    let mut worst = Worst::default();
    for (k, (input, expected)) in golden::<IdmInput, IdmOutput>(name, "idm")
        .iter()
        .enumerate()
    {
        let out = engine
            .idm(input)
            .unwrap_or_else(|e| panic!("{name} idm #{k}: {e}"));
        let at = |what: &'static str| move || format!("{name} idm #{k} {what}");
        worst.compare(at("forces"), &out.forces, &expected.forces);
        let pairs = [
            (
                "spherical_forces",
                &out.spherical_forces,
                &expected.spherical_forces,
            ),
            (
                "joint_positions",
                &out.joint_positions,
                &expected.joint_positions,
            ),
            (
                "joint_velocities",
                &out.joint_velocities,
                &expected.joint_velocities,
            ),
            (
                "joint_accelerations",
                &out.joint_accelerations,
                &expected.joint_accelerations,
            ),
        ];
        for (what, actual, expected) in pairs {
            worst.compare(at(what), &flat(actual), &flat(expected));
        }
    }
    worst.assert_within(&format!("{name} idm vs golden"), tol);
    worst
}

/// The DDM on `tests/golden/NAME.ddm.*`: linear and angular acceleration
/// (each relative to its own scale) and the joint accelerations.
pub fn ddm(engine: &dyn Engine, name: &str, tol: f64) -> Worst {
    let mut worst = Worst::default();
    for (k, (input, expected)) in golden::<DdmInput, DdmOutput>(name, "ddm")
        .iter()
        .enumerate()
    {
        let out = engine
            .ddm(input)
            .unwrap_or_else(|e| panic!("{name} ddm #{k}: {e}"));
        let at = |what: &'static str| move || format!("{name} ddm #{k} {what}");
        worst.compare(
            at("acceleration"),
            &out.accel.acceleration,
            &expected.accel.acceleration,
        );
        worst.compare(
            at("angular_acceleration"),
            &out.accel.angular_acceleration,
            &expected.accel.angular_acceleration,
        );
        worst.compare(
            at("joint_accelerations"),
            &flat(&out.joint_accelerations),
            &flat(&expected.joint_accelerations),
        );
    }
    worst.assert_within(&format!("{name} ddm vs golden"), tol);
    worst
}

/// The forward kinematics on `tests/golden/NAME.fk.*`, from home (the files
/// give no guess): position, rotation, twist and acceleration, each array
/// relative to its own scale. Panics beyond `tol`.
pub fn fk(engine: &dyn Engine, name: &str, tol: f64) -> Worst {
    let mut worst = Worst::default();
    for (k, (input, expected)) in golden::<FkInput, IdmInput>(name, "fk").iter().enumerate() {
        assert!(input.guess.is_none() && input.actuator_accelerations.is_some());
        let out = engine
            .fk(input)
            .unwrap_or_else(|e| panic!("{name} fk #{k}: {e}"));
        let at = |what: &'static str| move || format!("{name} fk #{k} {what}");
        let (twist, accel) = (out.twist.expect("rates given"), out.accel.expect("given"));
        let state = &expected.state;
        let pairs: [(&'static str, &[f64], &[f64]); 6] = [
            ("position", &out.pose.position, &state.position),
            (
                "rotation",
                out.pose.rotation.as_flattened(),
                state.rotation.as_flattened(),
            ),
            ("velocity", &twist.velocity, &state.velocity),
            (
                "angular_velocity",
                &twist.angular_velocity,
                &state.angular_velocity,
            ),
            (
                "acceleration",
                &accel.acceleration,
                &expected.accel.acceleration,
            ),
            (
                "angular_acceleration",
                &accel.angular_acceleration,
                &expected.accel.angular_acceleration,
            ),
        ];
        for (what, actual, expected) in pairs {
            worst.compare(at(what), actual, expected);
        }
    }
    worst.assert_within(&format!("{name} fk vs golden"), tol);
    worst
}
