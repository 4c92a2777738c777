//! Each leg's actuated coordinate as a function of the platform's pose: what the forward kinematics needs of a leg.
//!
//! The one seam between the forward kinematics and the kinds of leg: for a
//! pose `X = (p, R)`, a leg gives its actuated coordinate `q_i(X)`, its row
//! of the actuator Jacobian (`q̇_i = row · [v; ω]`, the twist in F0, with
//! `R` perturbed as `exp([δθ]×) R`), and the row's drift (`q̈_i = row ·
//! [a; α] + drift(v, ω)`). Nothing else of the leg (its passive joints, its
//! bodies) is needed, and nothing here assumes that `q_i` is a length.

use nalgebra::{Matrix3, Vector3, Vector6};

use super::chain::ChainPose;
use crate::geometry::{Leg, LegKind};
use crate::limits::Check;

/// One leg at one pose, as the forward kinematics sees it.
pub(super) enum Actuation {
    /// A U-P-S leg: `q = |p + R b − A|`, the length.
    Ups(Ups),
    /// A RUS or PUS leg: `q = q1`, the crank angle or the slider position
    /// that closes the leg on its branch (`legs.md`).
    Chain(Box<ChainPose<f64>>),
}

impl Actuation {
    /// `leg` when the platform is at `(position, rotation)`.
    pub fn new(leg: &Leg, position: &Vector3<f64>, rotation: &Matrix3<f64>) -> Self {
        match leg.kind {
            LegKind::Ups => Actuation::Ups(Ups::new(leg, position, rotation)),
            LegKind::Rus(_) | LegKind::Pus(_) => {
                Actuation::Chain(Box::new(ChainPose::new(leg, position, rotation)))
            }
        }
    }

    /// `q_i(X)`.
    pub fn coordinate(&self) -> f64 {
        match self {
            Actuation::Ups(ups) => ups.length,
            Actuation::Chain(chain) => chain.q.x,
        }
    }

    /// `∂q_i/∂[v; ω]`: the leg's row of the actuator Jacobian.
    pub fn row(&self) -> Vector6<f64> {
        match self {
            Actuation::Ups(ups) => ups.row(),
            // q̇1 = (J⁻¹ v_B)_1 with v_B = v + ω × r.
            Actuation::Chain(chain) => {
                let row = chain.inverse_jacobian().row(0).transpose();
                let moment = chain.r.cross(&row);
                Vector6::new(row.x, row.y, row.z, moment.x, moment.y, moment.z)
            }
        }
    }

    /// `[line; r × line]`: the leg's column of the platform's 6x6 whose
    /// conditioning the IDM measures (`u`, or the rod's `n`, `legs.md`).
    pub fn line(&self) -> Vector6<f64> {
        match self {
            Actuation::Ups(ups) => ups.row(),
            Actuation::Chain(chain) => {
                let (n, moment) = (chain.n, chain.r.cross(&chain.n));
                Vector6::new(n.x, n.y, n.z, moment.x, moment.y, moment.z)
            }
        }
    }

    /// The leg's own singularity check (rail or crank) and its measure, if
    /// it has one.
    pub fn singularity(&self, leg: usize) -> Option<(Check, f64)> {
        match self {
            Actuation::Ups(_) => None,
            Actuation::Chain(chain) => Some(chain.singularity(leg)),
        }
    }

    /// `q̈_i − row · [a; α]` when the platform moves with `v`, `ω`.
    pub fn drift(&self, velocity: &Vector3<f64>, angular_velocity: &Vector3<f64>) -> f64 {
        match self {
            Actuation::Ups(ups) => ups.drift(velocity, angular_velocity),
            Actuation::Chain(chain) => {
                let omega = angular_velocity;
                let qd = chain.rates(&(velocity + omega.cross(&chain.r)));
                chain
                    .accelerations(&qd, &omega.cross(&omega.cross(&chain.r)))
                    .x
            }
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
