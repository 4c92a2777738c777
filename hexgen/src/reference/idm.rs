//! The inverse dynamic model: the six actuator forces from the platform's motion.

use nalgebra::{Matrix6, Vector3, Vector6};

use super::Pose;
use super::leg::{self, LegRates};
use super::platform::PlacedPlatform;
use crate::geometry::Geometry;
use crate::limits::{self, ModelError};
use crate::state::{IdmInput, IdmOutput};

/// `[f; r × f]`: the wrench about `p` of a force `f` applied at `p + r`.
fn wrench_about_p(r: &Vector3<f64>, force: &Vector3<f64>) -> Vector6<f64> {
    let moment = r.cross(force);
    Vector6::new(force.x, force.y, force.z, moment.x, moment.y, moment.z)
}

fn array(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// The IDM at a checked pose (`method.md`, "Platform equilibrium").
pub(super) fn idm(
    geometry: &Geometry,
    pose: &Pose,
    input: &IdmInput,
) -> Result<IdmOutput, ModelError> {
    let velocity = Vector3::from(input.state.velocity);
    let omega = Vector3::from(input.state.angular_velocity);
    let acceleration = Vector3::from(input.accel.acceleration);
    let alpha = Vector3::from(input.accel.angular_acceleration);
    let gravity = Vector3::from(geometry.gravity);

    // Column i is [u_i; r_i × u_i]: the wrench about p of a unit axial force.
    let columns: [[f64; 6]; 6] =
        std::array::from_fn(|i| wrench_about_p(&pose.legs[i].r, &pose.legs[i].u).into());
    let rcond = limits::platform_rcond(&columns);
    let regular = rcond >= limits::PLATFORM_MIN_RCOND; // false for a NaN too
    if !regular {
        return Err(ModelError::PlatformSingular { rcond });
    }

    let mut output = IdmOutput {
        forces: [0.0; 6],
        joint_positions: [[0.0; 3]; 6],
        joint_velocities: [[0.0; 3]; 6],
        joint_accelerations: [[0.0; 3]; 6],
        spherical_forces: [[0.0; 3]; 6],
    };
    let mut joint_forces = [Vector3::zeros(); 6];
    let mut normal_forces = [Vector3::zeros(); 6];
    let mut normal_wrench = Vector6::zeros();
    for (i, (leg, leg_pose)) in geometry.legs.iter().zip(&pose.legs).enumerate() {
        let rates = LegRates::new(leg_pose, &velocity, &omega);
        let qdd = leg::joint_accelerations(leg_pose, &rates, &omega, &acceleration, &alpha);
        let h = leg::joint_forces(leg, leg_pose, &rates, &qdd, &gravity);
        // Γ1 = Γ2 = 0 (passive U joint) with Γ = H + J_iᵀ f_i fixes the
        // components of f_i along w and y.
        let f_w = -h.x / (leg_pose.length * leg_pose.sine);
        let f_y = h.y / leg_pose.length;
        normal_forces[i] = f_w * leg_pose.w + f_y * leg_pose.y;
        normal_wrench += wrench_about_p(&leg_pose.r, &normal_forces[i]);
        joint_forces[i] = h;
        output.joint_positions[i] = array(&leg_pose.q);
        output.joint_velocities[i] = array(&rates.qd);
        output.joint_accelerations[i] = array(&qdd);
    }

    // Σ_i f_i balances the platform's wrench: solve for the axial parts f_u,i.
    let platform = PlacedPlatform::new(&geometry.platform, &pose.rotation);
    let rhs = platform.wrench(&omega, &acceleration, &alpha, &gravity) - normal_wrench;
    let matrix = Matrix6::from_fn(|row, col| columns[col][row]);
    let axial = matrix
        .lu()
        .solve(&rhs)
        .ok_or(ModelError::PlatformSingular { rcond })?;

    for (i, leg_pose) in pose.legs.iter().enumerate() {
        output.forces[i] = joint_forces[i].z + axial[i];
        output.spherical_forces[i] = array(&(normal_forces[i] + axial[i] * leg_pose.u));
    }
    Ok(output)
}
