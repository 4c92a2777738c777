//! Each leg's actuated coordinate as a function of the platform's pose: what the forward kinematics needs of a leg.
//!
//! The one seam between the forward kinematics and the kinds of leg: for a
//! pose `X = (p, R)`, a leg gives its actuated coordinate `q_i(X)`, its row
//! of the actuator Jacobian (`q̇_i = row · [v; ω]`, the twist in F0, with
//! `R` perturbed as `exp([δθ]×) R`), and the row's drift (`q̈_i = row ·
//! [a; α] + drift(v, ω)`). Nothing else of the leg (its passive joints, its
//! bodies) is needed, and nothing here assumes that `q_i` is a length.

use nalgebra::{Matrix3, Vector3, Vector6};

use crate::geometry::Leg;

/// One leg at one pose, as the forward kinematics sees it.
pub(super) enum Actuation {
    /// A U-P-S leg: `q = |p + R b − A|`, the length.
    Ups(Ups),
}

impl Actuation {
    /// `leg` when the platform is at `(position, rotation)`.
    pub fn new(leg: &Leg, position: &Vector3<f64>, rotation: &Matrix3<f64>) -> Self {
        Actuation::Ups(Ups::new(leg, position, rotation))
    }

    /// `q_i(X)`.
    pub fn coordinate(&self) -> f64 {
        match self {
            Actuation::Ups(ups) => ups.length,
        }
    }

    /// `∂q_i/∂[v; ω]`: the leg's row of the actuator Jacobian.
    pub fn row(&self) -> Vector6<f64> {
        match self {
            Actuation::Ups(ups) => ups.row(),
        }
    }

    /// `q̈_i − row · [a; α]` when the platform moves with `v`, `ω`.
    pub fn drift(&self, velocity: &Vector3<f64>, angular_velocity: &Vector3<f64>) -> f64 {
        match self {
            Actuation::Ups(ups) => ups.drift(velocity, angular_velocity),
        }
    }
}

/// A U-P-S leg: `B = p + R b`, the leg vector `B − A = ℓ u`.
pub(super) struct Ups {
    /// `r = R b`, the S joint relative to `p`.
    r: Vector3<f64>,
    /// `ℓ`.
    length: f64,
    /// `u`.
    u: Vector3<f64>,
}

impl Ups {
    fn new(leg: &Leg, position: &Vector3<f64>, rotation: &Matrix3<f64>) -> Self {
        let r = rotation * Vector3::from(leg.platform);
        let leg_vector = position + r - Vector3::from(leg.base);
        let length = leg_vector.norm();
        Ups {
            r,
            length,
            u: leg_vector / length,
        }
    }

    /// `q̇ = u · v_B` with `v_B = v + ω × r`: the row `[uᵀ, (r × u)ᵀ]`.
    fn row(&self) -> Vector6<f64> {
        let moment = self.r.cross(&self.u);
        Vector6::new(self.u.x, self.u.y, self.u.z, moment.x, moment.y, moment.z)
    }

    /// `q̈ = u · a_B + u̇ · v_B` with `a_B = a + α × r + ω × (ω × r)` and
    /// `u̇ = (v_B − q̇ u) / ℓ`: the drift is `u · (ω × (ω × r)) + |v_B − q̇
    /// u|² / ℓ`.
    fn drift(&self, velocity: &Vector3<f64>, angular_velocity: &Vector3<f64>) -> f64 {
        let omega = angular_velocity;
        let v_b = velocity + omega.cross(&self.r);
        let qd = self.u.dot(&v_b);
        self.u.dot(&omega.cross(&omega.cross(&self.r)))
            + (v_b - self.u * qd).norm_squared() / self.length
    }
}
