//! A leg of any kind placed at one platform pose: the one seam between the
//! reference's models and the kinds of leg ([`LegPose`] for a U-P-S leg,
//! [`ChainPose`] for a RUS or PUS leg).
//!
//! What the models need of a leg: its checks, the line along which its
//! actuator's force reaches the platform (`u` or the rod's `n`), its joint
//! motion from the platform's, the force it puts on the platform normal to
//! that line and how the actuator's force follows from the force along it
//! (IDM), and its inertia `A_i` with `K_i = J_i⁻¹ J_vi` (DDM).

use nalgebra::{Matrix3, Matrix3x6, Vector3, Vector6};

use super::Real;
use super::chain::ChainPose;
use super::leg::{self, LegPose, LegRates};
use crate::geometry::{Leg, LegKind};
use crate::limits::{Check, Coordinate};

/// One leg at one pose.
#[derive(Clone, Debug)]
pub(super) enum Placed<T> {
    Ups(LegPose<T>),
    Chain(ChainPose<T>),
}

/// What the IDM takes of one leg.
pub(super) struct LegIdm<T> {
    pub q: Vector3<T>,
    pub qd: Vector3<T>,
    pub qdd: Vector3<T>,
    /// The leg's force on the platform normal to its line.
    pub normal: Vector3<T>,
    /// `τ = offset + gain · λ` for the force `λ` along the line (no gain: 1).
    pub offset: T,
    pub gain: Option<T>,
}

/// `[f; r × f]`.
fn wrench<T: Real>(r: &Vector3<T>, f: &Vector3<T>) -> Vector6<T> {
    let m = r.cross(f);
    Vector6::new(f.x, f.y, f.z, m.x, m.y, m.z)
}

impl<T: Real> Placed<T> {
    pub fn new(leg: &Leg, position: &Vector3<T>, rotation: &Matrix3<T>) -> Self {
        match leg.kind {
            LegKind::Ups => Placed::Ups(LegPose::new(leg, position, rotation)),
            LegKind::Rus(_) | LegKind::Pus(_) => {
                Placed::Chain(ChainPose::new(leg, position, rotation))
            }
        }
    }

    /// `r = R b`.
    pub fn r(&self) -> &Vector3<T> {
        match self {
            Placed::Ups(pose) => &pose.r,
            Placed::Chain(pose) => &pose.r,
        }
    }

    /// The unit line of the actuator's force on the platform.
    pub fn line(&self) -> &Vector3<T> {
        match self {
            Placed::Ups(pose) => &pose.u,
            Placed::Chain(pose) => &pose.n,
        }
    }

    /// The actuated coordinate: the length (UPS), `q1` (RUS, PUS).
    pub fn coordinate(&self) -> T {
        match self {
            Placed::Ups(pose) => pose.length,
            Placed::Chain(pose) => pose.q.x,
        }
    }

    /// The U joint's sine, `|s × u|` or `|a × n|`.
    pub fn sine(&self) -> T {
        match self {
            Placed::Ups(pose) => pose.sine,
            Placed::Chain(pose) => pose.sine,
        }
    }

    /// Leg `index`'s checks with their measures, in [`limits::verdict`]'s
    /// order within a leg.
    ///
    /// [`limits::verdict`]: crate::limits::verdict
    pub fn checks(&self, index: usize, leg: &Leg) -> Vec<(Check, T)> {
        match self {
            Placed::Ups(pose) => {
                let stroke = Check::Stroke {
                    leg: index,
                    stroke: leg.actuator.stroke,
                    coordinate: Coordinate::Length,
                };
                vec![
                    (stroke, pose.length),
                    (Check::UJoint { leg: index }, pose.sine),
                ]
            }
            Placed::Chain(pose) => pose.checks(index, leg).to_vec(),
        }
    }

    /// The IDM's terms of the leg when the platform moves with `v`, `ω`
    /// and accelerates with `a`, `α`.
    pub fn idm(
        &self,
        leg: &Leg,
        velocity: &Vector3<T>,
        omega: &Vector3<T>,
        acceleration: &Vector3<T>,
        alpha: &Vector3<T>,
        gravity: &Vector3<T>,
    ) -> LegIdm<T> {
        match self {
            Placed::Ups(pose) => {
                let rates = LegRates::new(pose, velocity, omega);
                let qdd = leg::joint_accelerations(pose, &rates, omega, acceleration, alpha);
                let h = leg::joint_forces(leg, pose, &rates, &qdd, gravity);
                // Γ1 = Γ2 = 0 (passive U joint) with Γ = H + J_iᵀ f_i fixes the
                // components of f_i along w and y.
                let f_w = -h.x / (pose.length * pose.sine);
                let f_y = h.y / pose.length;
                LegIdm {
                    q: pose.q,
                    qd: rates.qd,
                    qdd,
                    normal: pose.w * f_w + pose.y * f_y,
                    offset: h.z,
                    gain: None,
                }
            }
            Placed::Chain(pose) => {
                let r = &pose.r;
                let v_b = velocity + omega.cross(r);
                let a_b = acceleration + alpha.cross(r) + omega.cross(&omega.cross(r));
                let qd = pose.rates(&v_b);
                let qdd = pose.accelerations(&qd, &a_b);
                let h = pose.joint_forces(leg, &qd, &qdd, gravity);
                let (normal, offset, gain) = pose.normal_force(&h);
                LegIdm {
                    q: pose.q,
                    qd,
                    qdd,
                    normal,
                    offset,
                    gain: Some(gain),
                }
            }
        }
    }

    /// `(A_i, K_i)`: the leg's joint-space inertia and `K_i = J_i⁻¹ J_vi`.
    pub fn inertia(&self, leg: &Leg) -> (Matrix3<T>, Matrix3x6<T>) {
        match self {
            Placed::Ups(pose) => (
                leg::mass_matrix(leg, pose),
                pose.inverse_jacobian() * pose.platform_jacobian(),
            ),
            Placed::Chain(pose) => (
                pose.mass_matrix(leg),
                pose.inverse_jacobian() * pose.platform_jacobian(),
            ),
        }
    }

    /// The leg's part of the DDM's right-hand side for actuator force
    /// `tau`: `K_iᵀ e_a τ − K_iᵀ (A_i q̈0_i + h_i)`, `q̈0` and `h` at zero
    /// platform acceleration (`e_a` the actuated joint).
    #[allow(clippy::too_many_arguments)]
    pub fn drive(
        &self,
        leg: &Leg,
        (a, k): &(Matrix3<T>, Matrix3x6<T>),
        velocity: &Vector3<T>,
        omega: &Vector3<T>,
        gravity: &Vector3<T>,
        tau: T,
    ) -> Vector6<T> {
        let zero = Vector3::zeros();
        match self {
            Placed::Ups(pose) => {
                let rates = LegRates::new(pose, velocity, omega);
                let qdd0 = leg::joint_accelerations(pose, &rates, omega, &zero, &zero);
                let h = leg::joint_forces(leg, pose, &rates, &zero, gravity);
                let axial = wrench(&pose.r, &pose.u);
                axial * tau - k.transpose() * (a * qdd0 + h)
            }
            Placed::Chain(pose) => {
                let r = &pose.r;
                let v_b = velocity + omega.cross(r);
                let qd = pose.rates(&v_b);
                let qdd0 = pose.accelerations(&qd, &omega.cross(&omega.cross(r)));
                let h = pose.joint_forces(leg, &qd, &zero, gravity);
                // K_iᵀ e_1 = J_viᵀ (J_i⁻ᵀ e_1) = [n; r × n] / g.
                let actuation = k.transpose() * Vector3::new(T::one(), T::zero(), T::zero());
                actuation * tau - k.transpose() * (a * qdd0 + h)
            }
        }
    }

    /// `q̈` once the platform's acceleration is known.
    pub fn joint_accelerations(
        &self,
        velocity: &Vector3<T>,
        omega: &Vector3<T>,
        acceleration: &Vector3<T>,
        alpha: &Vector3<T>,
    ) -> Vector3<T> {
        match self {
            Placed::Ups(pose) => {
                let rates = LegRates::new(pose, velocity, omega);
                leg::joint_accelerations(pose, &rates, omega, acceleration, alpha)
            }
            Placed::Chain(pose) => {
                let r = &pose.r;
                let qd = pose.rates(&(velocity + omega.cross(r)));
                let a_b = acceleration + alpha.cross(r) + omega.cross(&omega.cross(r));
                pose.accelerations(&qd, &a_b)
            }
        }
    }
}
