//! The platform's Newton-Euler equations, with moments about its origin `p`.

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

use super::leg::skew;
use crate::geometry::Body;

/// The platform at one pose: its centre of mass relative to `p` (`R c`)
/// and its inertia about the centre of mass in F0 (`R I Rᵀ`).
pub(super) struct PlacedPlatform {
    mass: f64,
    com: Vector3<f64>,
    inertia: Matrix3<f64>,
}

impl PlacedPlatform {
    pub fn new(body: &Body, rotation: &Matrix3<f64>) -> Self {
        let inertia = Matrix3::from_fn(|i, j| body.inertia[i][j]);
        PlacedPlatform {
            mass: body.mass,
            com: rotation * Vector3::from(body.com),
            inertia: rotation * inertia * rotation.transpose(),
        }
    }

    /// The inertial-minus-gravity wrench `[F; M_p]` that the legs must apply:
    /// `F = m (a_G − g)` with `a_G = a + α × c + ω × (ω × c)`, and
    /// `M_p = I α + ω × (I ω) + c × F` (moment about `p`).
    pub fn wrench(
        &self,
        angular_velocity: &Vector3<f64>,
        acceleration: &Vector3<f64>,
        angular_acceleration: &Vector3<f64>,
        gravity: &Vector3<f64>,
    ) -> Vector6<f64> {
        let (omega, alpha, c) = (angular_velocity, angular_acceleration, &self.com);
        let a_g = acceleration + alpha.cross(c) + omega.cross(&omega.cross(c));
        let force = self.mass * (a_g - gravity);
        let moment = self.inertia * alpha + omega.cross(&(self.inertia * omega)) + c.cross(&force);
        Vector6::new(force.x, force.y, force.z, moment.x, moment.y, moment.z)
    }

    /// `A_p`, with `wrench = A_p [a; α] + h_p`:
    /// `[[m I, −m [c]×], [m [c]×, I − m [c]× [c]×]]`.
    pub fn mass_matrix(&self) -> Matrix6<f64> {
        let m = self.mass;
        let c = skew(&self.com);
        let mut a = Matrix6::zeros();
        a.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(m * Matrix3::identity()));
        a.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-m * c));
        a.fixed_view_mut::<3, 3>(3, 0).copy_from(&(m * c));
        a.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(self.inertia - m * c * c));
        a
    }
}
