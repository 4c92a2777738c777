//! The inverse dynamic model: the six actuator forces from the platform's motion.

use nalgebra::{Matrix6, Vector3, Vector6};

use super::placed::Placed;
use super::platform::PlacedPlatform;
use super::{Pose, Real, lift, lift3, lower, lower3};
use crate::geometry::Geometry;
use crate::limits::{self, Check, ModelError};
use crate::state::{IdmInput, IdmOutput};

/// `[f; r × f]`: the wrench about `p` of a force `f` applied at `p + r`.
fn wrench_about_p<T: Real>(r: &Vector3<T>, force: &Vector3<T>) -> Vector6<T> {
    let moment = r.cross(force);
    Vector6::new(force.x, force.y, force.z, moment.x, moment.y, moment.z)
}

/// [`limits::platform_rcond`] over `T`: `min_k |R_kk| / max_k |R_kk|` of
/// the QR factorization of `matrix` (its moment rows already divided by
/// the platform radius), the same operations in the same order.
pub(super) fn platform_rcond<T: Real>(matrix: &Matrix6<T>) -> T {
    let r = matrix.qr().r();
    let diagonal = r.diagonal().map(|x| x.abs());
    let (min, max) = (diagonal.min(), diagonal.max());
    if max > T::zero() {
        min / max
    } else {
        T::zero()
    }
}

/// The 6x6 matrix whose column i is `[u_i; (r_i × u_i) / ρ]` (`n_i` for
/// `u_i` for a RUS or PUS leg, `legs.md`): the wrench about `p` of a unit
/// force along leg i's line, its moment rows over the platform radius `ρ`
/// (`radius`), whose conditioning [`platform_rcond`] measures (scale-free,
/// like the answer of the system solved with it).
pub(super) fn axial_wrenches<T: Real>(legs: &[Placed<T>; 6], radius: T) -> Matrix6<T> {
    let columns: [Vector6<T>; 6] =
        std::array::from_fn(|i| wrench_about_p(legs[i].r(), legs[i].line()));
    Matrix6::from_fn(|row, col| {
        let x = columns[col][row];
        if row < 3 { x } else { x / radius }
    })
}

/// The IDM at a checked pose (`method.md`, "Platform equilibrium").
pub(super) fn idm<T: Real>(
    geometry: &Geometry,
    pose: &Pose<T>,
    input: &IdmInput,
) -> Result<IdmOutput, ModelError> {
    let velocity = lift3(input.state.velocity);
    let omega = lift3(input.state.angular_velocity);
    let acceleration = lift3(input.accel.acceleration);
    let alpha = lift3(input.accel.angular_acceleration);
    let gravity = lift3(geometry.gravity);

    let radius: T = lift(limits::platform_radius(geometry));
    let per_radius = |row: usize, x: T| if row < 3 { x } else { x / radius };
    let matrix = axial_wrenches(&pose.legs, radius);
    let rcond = lower(platform_rcond(&matrix));
    limits::verdict(&[(Check::Platform, rcond)])?;

    let mut output = IdmOutput {
        forces: [0.0; 6],
        joint_positions: [[0.0; 3]; 6],
        joint_velocities: [[0.0; 3]; 6],
        joint_accelerations: [[0.0; 3]; 6],
        spherical_forces: [[0.0; 3]; 6],
    };
    let mut actuation = [(T::zero(), None); 6];
    let mut normal_forces = [Vector3::zeros(); 6];
    let mut normal_wrench = Vector6::zeros();
    for (i, (leg, leg_pose)) in geometry.legs.iter().zip(&pose.legs).enumerate() {
        let terms = leg_pose.idm(leg, &velocity, &omega, &acceleration, &alpha, &gravity);
        normal_forces[i] = terms.normal;
        normal_wrench += wrench_about_p(leg_pose.r(), &normal_forces[i]);
        actuation[i] = (terms.offset, terms.gain);
        output.joint_positions[i] = lower3(&terms.q);
        output.joint_velocities[i] = lower3(&terms.qd);
        output.joint_accelerations[i] = lower3(&terms.qdd);
    }

    // Σ_i f_i balances the platform's wrench: solve for the axial parts f_u,i.
    let platform = PlacedPlatform::new(&geometry.platform, &pose.rotation);
    let wrench = platform.wrench(&omega, &acceleration, &alpha, &gravity) - normal_wrench;
    let rhs = Vector6::from_fn(|row, _| per_radius(row, wrench[row]));
    let axial = matrix
        .lu()
        .solve(&rhs)
        .ok_or(ModelError::PlatformSingular { rcond })?;

    for (i, leg_pose) in pose.legs.iter().enumerate() {
        let force = match actuation[i] {
            (offset, None) => offset + axial[i],
            (offset, Some(gain)) => offset + gain * axial[i],
        };
        output.forces[i] = lower(force);
        output.spherical_forces[i] = lower3(&(normal_forces[i] + leg_pose.line() * axial[i]));
    }
    Ok(output)
}
