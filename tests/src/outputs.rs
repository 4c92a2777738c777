//! How far a model's outputs are from the exact ones, and whether they are finite.

use hexgen::state::{DdmOutput, IdmOutput};

use crate::{flat, maximum, relative_deviation};

/// Every IDM output, each array relative to its own scale
/// ([`relative_deviation`]): the worst.
pub fn idm_error(actual: &IdmOutput, exact: &IdmOutput) -> f64 {
    [
        relative_deviation(&actual.forces, &exact.forces),
        relative_deviation(
            &flat(&actual.spherical_forces),
            &flat(&exact.spherical_forces),
        ),
        relative_deviation(
            &flat(&actual.joint_positions),
            &flat(&exact.joint_positions),
        ),
        relative_deviation(
            &flat(&actual.joint_velocities),
            &flat(&exact.joint_velocities),
        ),
        relative_deviation(
            &flat(&actual.joint_accelerations),
            &flat(&exact.joint_accelerations),
        ),
    ]
    .into_iter()
    .fold(0.0, maximum)
}

/// Every DDM output, each array relative to its own scale: the worst.
pub fn ddm_error(actual: &DdmOutput, exact: &DdmOutput) -> f64 {
    [
        relative_deviation(&actual.accel.acceleration, &exact.accel.acceleration),
        relative_deviation(
            &actual.accel.angular_acceleration,
            &exact.accel.angular_acceleration,
        ),
        relative_deviation(
            &flat(&actual.joint_accelerations),
            &flat(&exact.joint_accelerations),
        ),
    ]
    .into_iter()
    .fold(0.0, maximum)
}

/// Whether every IDM output is finite.
pub fn idm_finite(out: &IdmOutput) -> bool {
    out.forces
        .iter()
        .chain(out.joint_positions.as_flattened())
        .chain(out.joint_velocities.as_flattened())
        .chain(out.joint_accelerations.as_flattened())
        .chain(out.spherical_forces.as_flattened())
        .all(|x| x.is_finite())
}

/// Whether every DDM output is finite.
pub fn ddm_finite(out: &DdmOutput) -> bool {
    let a = &out.accel;
    a.acceleration
        .iter()
        .chain(&a.angular_acceleration)
        .chain(out.joint_accelerations.as_flattened())
        .all(|x| x.is_finite())
}
