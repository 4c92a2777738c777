//! The direct dynamic model: the platform's acceleration from the actuator forces.

use nalgebra::{Cholesky, Matrix6, Vector3, Vector6};

use super::Pose;
use super::leg::{self, LegRates};
use super::platform::PlacedPlatform;
use crate::geometry::Geometry;
use crate::limits::{self, ModelError};
use crate::state::{DdmInput, DdmOutput, PlatformAcceleration};

/// The DDM at a checked pose (`method.md`, "Direct model"):
///
/// ```text
/// A_R ẍ = Σ_i tau_i [u_i; r_i × u_i] − h_p − Σ_i K_iᵀ (A_i q̈0_i + h_i)
/// A_R   = A_p + Σ_i K_iᵀ A_i K_i
/// ```
///
/// with `K_i = J_i⁻¹ J_vi` (so `q̈_i = K_i ẍ + q̈0_i`), `q̈0_i = J_i⁻¹ γ_i`
/// the leg's joint accelerations when the platform does not accelerate, and
/// `h_i = H_i(q̈ = 0)`.
pub(super) fn ddm(
    geometry: &Geometry,
    pose: &Pose,
    input: &DdmInput,
) -> Result<DdmOutput, ModelError> {
    let velocity = Vector3::from(input.state.velocity);
    let omega = Vector3::from(input.state.angular_velocity);
    let gravity = Vector3::from(geometry.gravity);
    let zero = Vector3::zeros();

    let platform = PlacedPlatform::new(&geometry.platform, &pose.rotation);
    let mut mass = platform.mass_matrix();
    let mut rhs = -platform.wrench(&omega, &zero, &zero, &gravity);
    let rates: [LegRates; 6] =
        std::array::from_fn(|i| LegRates::new(&pose.legs[i], &velocity, &omega));
    for (i, (leg, leg_pose)) in geometry.legs.iter().zip(&pose.legs).enumerate() {
        let leg_rates = &rates[i];
        let qdd0 = leg::joint_accelerations(leg_pose, leg_rates, &omega, &zero, &zero);
        let h = leg::joint_forces(leg, leg_pose, leg_rates, &zero, &gravity);
        let a = leg::mass_matrix(leg, leg_pose);
        let k = leg_pose.inverse_jacobian() * leg_pose.platform_jacobian();
        mass += k.transpose() * a * k;
        let (u, r) = (&leg_pose.u, &leg_pose.r);
        let moment = r.cross(u);
        let axial = Vector6::new(u.x, u.y, u.z, moment.x, moment.y, moment.z);
        rhs += input.forces[i] * axial - k.transpose() * (a * qdd0 + h);
    }

    let accel = solve(mass, &rhs)?;
    let acceleration = Vector3::new(accel[0], accel[1], accel[2]);
    let alpha = Vector3::new(accel[3], accel[4], accel[5]);
    let joint_accelerations = std::array::from_fn(|i| {
        leg::joint_accelerations(&pose.legs[i], &rates[i], &omega, &acceleration, &alpha).into()
    });
    Ok(DdmOutput {
        accel: PlatformAcceleration {
            acceleration: acceleration.into(),
            angular_acceleration: alpha.into(),
        },
        joint_accelerations,
    })
}

/// Solves `A_R ẍ = rhs` by Cholesky, refusing an `A_R` whose smallest pivot
/// `L_kk²` is under [`limits::DDM_MIN_PIVOT`] times its largest diagonal entry.
fn solve(mass: Matrix6<f64>, rhs: &Vector6<f64>) -> Result<Vector6<f64>, ModelError> {
    let largest = mass.diagonal().max();
    let cholesky = Cholesky::new(mass).ok_or(ModelError::MassMatrixSingular)?;
    let smallest = cholesky.l_dirty().diagonal().map(|l| l * l).min();
    // Written so that a NaN pivot is refused too.
    let positive_definite = largest > 0.0 && smallest >= limits::DDM_MIN_PIVOT * largest;
    if !positive_definite {
        return Err(ModelError::MassMatrixSingular);
    }
    Ok(cholesky.solve(rhs))
}
