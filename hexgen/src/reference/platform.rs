//! The platform's Newton-Euler equations, with moments about its origin `p`.

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

use super::leg::skew;
use super::{Real, lift, lift3};
use crate::geometry::Body;

/// The platform at one pose: its centre of mass relative to `p` (`R c`)
/// and its inertia about the centre of mass in F0 (`R I Rᵀ`).
pub(super) struct PlacedPlatform<T> {
    mass: T,
    com: Vector3<T>,
    inertia: Matrix3<T>,
}

impl<T: Real> PlacedPlatform<T> {
    pub fn new(body: &Body, rotation: &Matrix3<T>) -> Self {
        let inertia = Matrix3::from_fn(|i, j| lift(body.inertia[i][j]));
        PlacedPlatform {
            mass: lift(body.mass),
            com: rotation * lift3(body.com),
            inertia: rotation * inertia * rotation.transpose(),
        }
    }

    /// The inertial-minus-gravity wrench `[F; M_p]` that the legs must apply:
    /// `F = m (a_G − g)` with `a_G = a + α × c + ω × (ω × c)`, and
    /// `M_p = I α + ω × (I ω) + c × F` (moment about `p`).
    pub fn wrench(
        &self,
        angular_velocity: &Vector3<T>,
        acceleration: &Vector3<T>,
        angular_acceleration: &Vector3<T>,
        gravity: &Vector3<T>,
    ) -> Vector6<T> {
        let (omega, alpha, c) = (angular_velocity, angular_acceleration, &self.com);
        let a_g = acceleration + alpha.cross(c) + omega.cross(&omega.cross(c));
        let force = (a_g - gravity) * self.mass;
        let moment = self.inertia * alpha + omega.cross(&(self.inertia * omega)) + c.cross(&force);
        Vector6::new(force.x, force.y, force.z, moment.x, moment.y, moment.z)
    }

    /// `A_p`, with `wrench = A_p [a; α] + h_p`:
    /// `[[m I, −m [c]×], [m [c]×, I − m [c]× [c]×]]`.
    pub fn mass_matrix(&self) -> Matrix6<T> {
        let m = self.mass;
        let c = skew(&self.com);
        let mut a = Matrix6::zeros();
        a.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Matrix3::identity() * m));
        a.fixed_view_mut::<3, 3>(0, 3).copy_from(&(c * -m));
        a.fixed_view_mut::<3, 3>(3, 0).copy_from(&(c * m));
        a.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(self.inertia - c * m * c));
        a
    }
}
