//! The direct dynamic model: the platform's acceleration from the actuator forces.

use nalgebra::{Cholesky, Matrix3, Matrix3x6, Matrix6, U6, Vector3, Vector6};

use super::platform::PlacedPlatform;
use super::{Pose, Real, lift, lift3, lower3};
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
pub(super) fn ddm<T: Real>(
    geometry: &Geometry,
    pose: &Pose<T>,
    input: &DdmInput,
) -> Result<DdmOutput, ModelError> {
    let velocity = lift3(input.state.velocity);
    let omega = lift3(input.state.angular_velocity);
    let gravity = lift3(geometry.gravity);
    let zero = Vector3::zeros();

    let platform = PlacedPlatform::new(&geometry.platform, &pose.rotation);
    let MassMatrix { mass, legs } = mass_matrix(geometry, &platform, pose);
    let mut rhs = -platform.wrench(&omega, &zero, &zero, &gravity);
    for (i, (leg, leg_pose)) in geometry.legs.iter().zip(&pose.legs).enumerate() {
        let tau = lift::<T>(input.forces[i]);
        rhs += leg_pose.drive(leg, &legs[i], &velocity, &omega, &gravity, tau);
    }

    let accel = solve(mass, &rhs)?;
    let acceleration = Vector3::new(accel[0], accel[1], accel[2]);
    let alpha = Vector3::new(accel[3], accel[4], accel[5]);
    let joint_accelerations = std::array::from_fn(|i| {
        lower3(&pose.legs[i].joint_accelerations(&velocity, &omega, &acceleration, &alpha))
    });
    Ok(DdmOutput {
        accel: PlatformAcceleration {
            acceleration: lower3(&acceleration),
            angular_acceleration: lower3(&alpha),
        },
        joint_accelerations,
    })
}

/// `A_R` at a pose, with each leg's inertia `A_i` and `K_i = J_i⁻¹ J_vi`.
pub(super) struct MassMatrix<T> {
    pub mass: Matrix6<T>,
    pub legs: [(Matrix3<T>, Matrix3x6<T>); 6],
}

/// `A_R = A_p + Σ_i K_iᵀ A_i K_i` at `pose` (`platform` placed at its
/// rotation), summed over the legs in order.
pub(super) fn mass_matrix<T: Real>(
    geometry: &Geometry,
    platform: &PlacedPlatform<T>,
    pose: &Pose<T>,
) -> MassMatrix<T> {
    let mut mass = platform.mass_matrix();
    let legs = std::array::from_fn(|i| {
        let (leg, leg_pose) = (&geometry.legs[i], &pose.legs[i]);
        let (a, k) = leg_pose.inertia(leg);
        mass += k.transpose() * a * k;
        (a, k)
    });
    MassMatrix { mass, legs }
}

/// The Cholesky factorization of `A_R` with what [`limits::DDM_MIN_PIVOT`]
/// bounds: the smallest ratio of a pivot `L_kk²` to its own diagonal entry
/// `A_kk`. `None` when the factorization fails (not positive definite).
pub(crate) fn pivots<T: Real>(mass: Matrix6<T>) -> Option<(Cholesky<T, U6>, T)> {
    let diagonal = mass.diagonal();
    let cholesky = Cholesky::new(mass)?;
    let pivots = cholesky.l_dirty().diagonal().map(|l| l * l);
    // Cholesky succeeded, so every pivot is positive (a NaN fails its
    // `L_kk > 0`), and every A_kk = Σ_j L_kj² ≥ L_kk² > 0.
    let ratio = pivots
        .iter()
        .zip(diagonal.iter())
        .map(|(&pivot, &a)| pivot / a)
        .fold(T::one(), |m, r| m.min(r));
    Some((cholesky, ratio))
}

/// Solves `A_R ẍ = rhs` by Cholesky, refusing an `A_R` with a pivot `L_kk²`
/// under [`limits::DDM_MIN_PIVOT`] times its own diagonal entry `A_kk`.
fn solve<T: Real>(mass: Matrix6<T>, rhs: &Vector6<T>) -> Result<Vector6<T>, ModelError> {
    let (cholesky, ratio) = pivots(mass).ok_or(ModelError::MassMatrixSingular)?;
    let positive_definite = ratio >= lift::<T>(limits::DDM_MIN_PIVOT);
    if !positive_definite {
        return Err(ModelError::MassMatrixSingular);
    }
    Ok(cholesky.solve(rhs))
}
