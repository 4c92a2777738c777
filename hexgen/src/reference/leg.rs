//! One leg: its inverse geometric and kinematic models and its Newton-Euler dynamics.
//!
//! All vectors are in the base frame F0. The leg frame has the columns
//! `Q = [w, y, u]`; the cylinder carries it with its origin at `A`, the rod
//! with its origin at `B` (`geometry.md`).

use nalgebra::{Matrix3, Matrix3x6, Vector3};

use super::{Real, lift, lift3};
use crate::geometry::{Body, Leg};

/// `sign(x)` with `sign(0) = 0`, as the Coulomb friction of `geometry.md`
/// wants (`f64::signum(0.0)` is 1).
fn sign<T: Real>(x: T) -> T {
    if x > T::zero() {
        T::one()
    } else if x < T::zero() {
        -T::one()
    } else {
        T::zero()
    }
}

/// `[v]×`, the matrix with `[v]× x = v × x`.
pub(super) fn skew<T: Real>(v: &Vector3<T>) -> Matrix3<T> {
    let zero = T::zero();
    Matrix3::new(zero, -v.z, v.y, v.z, zero, -v.x, -v.y, v.x, zero)
}

fn matrix<T: Real>(rows: [[f64; 3]; 3]) -> Matrix3<T> {
    Matrix3::from_fn(|i, j| lift(rows[i][j]))
}

/// The leg at one platform pose: the inverse geometric model.
#[derive(Clone, Debug)]
pub(super) struct LegPose<T = f64> {
    /// `s`, the first U-joint axis (fixed in the base).
    pub s: Vector3<T>,
    /// `r = R b`, the S-joint centre relative to the platform origin `p`.
    pub r: Vector3<T>,
    /// `ℓ = q3 = |B − A|`.
    pub length: T,
    /// `u`, the leg direction.
    pub u: Vector3<T>,
    /// `|n| = |s × u|`, the sine of the angle between `s` and the leg.
    pub sine: T,
    /// `w = (s × u) / |s × u|`, the second U-joint axis.
    pub w: Vector3<T>,
    /// `y = u × w`.
    pub y: Vector3<T>,
    /// `[q1, q2, q3]`.
    pub q: Vector3<T>,
}

impl<T: Real> LegPose<T> {
    /// The leg when the platform is at `(p, R)`. No check here: the caller
    /// checks the stroke and `sine` before using the frame (`w` is NaN when
    /// the U joint is exactly singular).
    pub fn new(leg: &Leg, position: &Vector3<T>, rotation: &Matrix3<T>) -> LegPose<T> {
        let base = lift3(leg.base);
        let s = lift3(leg.u_axis);
        let r = rotation * lift3(leg.platform);
        let l = position + r - base;
        let length = l.norm();
        let u = l / length;
        let n = s.cross(&u);
        let sine = n.norm();
        let w = n / sine;
        let y = u.cross(&w);
        let u0 = lift3(leg.zero_direction);
        let w0 = s.cross(&u0);
        let q1 = u.dot(&w0).atan2(u.dot(&u0));
        // Clamped so that a rounding error past ±1 cannot make a NaN.
        let q2 = -u.dot(&s).clamp(-T::one(), T::one()).asin();
        LegPose {
            s,
            r,
            length,
            u,
            sine,
            w,
            y,
            q: Vector3::new(q1, q2, length),
        }
    }

    /// `Q = [w, y, u]`: the leg frame's axes as columns.
    pub fn frame(&self) -> Matrix3<T> {
        Matrix3::from_columns(&[self.w, self.y, self.u])
    }

    /// `J_i`, with `v_B = J_i q̇`: columns `ℓ s × u`, `ℓ w × u`, `u`.
    #[cfg(test)]
    pub fn jacobian(&self) -> Matrix3<T> {
        let l = self.length;
        Matrix3::from_columns(&[self.s.cross(&self.u) * l, self.w.cross(&self.u) * l, self.u])
    }

    /// `J_i⁻¹`. The columns of `J_i` are `ℓ|n| w`, `−ℓ y` and `u`, mutually
    /// orthogonal, so the inverse's rows are `wᵀ/(ℓ|n|)`, `−yᵀ/ℓ`, `uᵀ`.
    pub fn inverse_jacobian(&self) -> Matrix3<T> {
        let l = self.length;
        Matrix3::from_rows(&[
            (self.w / (l * self.sine)).transpose(),
            (-self.y / l).transpose(),
            self.u.transpose(),
        ])
    }

    /// `J_vi = [I, −[r]×]`: maps the platform twist `[v; ω]` to `v_B`.
    pub fn platform_jacobian(&self) -> Matrix3x6<T> {
        let mut jv = Matrix3x6::zeros();
        jv.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&Matrix3::identity());
        jv.fixed_view_mut::<3, 3>(0, 3).copy_from(&-skew(&self.r));
        jv
    }
}

/// The leg's joint rates: the inverse kinematic model.
#[derive(Clone, Debug)]
pub(super) struct LegRates<T = f64> {
    /// `[q̇1, q̇2, q̇3]`.
    pub qd: Vector3<T>,
    /// `u̇`.
    pub u_dot: Vector3<T>,
    /// `ω_c = q̇1 s + q̇2 w`, the angular velocity of cylinder and rod.
    pub omega: Vector3<T>,
}

impl<T: Real> LegRates<T> {
    /// The joint rates when the platform moves with `v`, `ω`.
    pub fn new(pose: &LegPose<T>, velocity: &Vector3<T>, angular_velocity: &Vector3<T>) -> Self {
        let v_b = velocity + angular_velocity.cross(&pose.r);
        let qd3 = pose.u.dot(&v_b);
        let u_dot = (v_b - pose.u * qd3) / pose.length;
        let qd1 = u_dot.dot(&pose.w) / pose.sine;
        let qd2 = -u_dot.dot(&pose.y);
        LegRates {
            qd: Vector3::new(qd1, qd2, qd3),
            u_dot,
            omega: pose.s * qd1 + pose.w * qd2,
        }
    }
}

/// `q̈`, the joint accelerations when the platform moves with `ω` and
/// accelerates with `a`, `α` (second-order inverse kinematics, `method.md`).
pub(super) fn joint_accelerations<T: Real>(
    pose: &LegPose<T>,
    rates: &LegRates<T>,
    angular_velocity: &Vector3<T>,
    acceleration: &Vector3<T>,
    angular_acceleration: &Vector3<T>,
) -> Vector3<T> {
    let (u, l) = (&pose.u, pose.length);
    let (omega, qd) = (&rates.omega, &rates.qd);
    let r = &pose.r;
    let a_b = acceleration
        + angular_acceleration.cross(r)
        + angular_velocity.cross(&angular_velocity.cross(r));
    let qdd3 = u.dot(&a_b) + l * rates.u_dot.norm_squared();
    let s_cross_w = pose.s.cross(&pose.w);
    let two: T = lift(2.0);
    // X = (q̈1 s + q̈2 w) × u: what of ü the joint accelerations still have to explain.
    let x = (a_b - u * qdd3 - rates.u_dot * (two * qd.z) - omega.cross(&omega.cross(u)) * l) / l
        - s_cross_w.cross(u) * (qd.x * qd.y);
    Vector3::new(x.dot(&pose.w) / pose.sine, -x.dot(&pose.y), qdd3)
}

/// Angular acceleration of cylinder and rod:
/// `ω̇_c = q̈1 s + q̈2 w + q̇1 q̇2 (s × w)` (`w` turns with `q̇1 s`).
fn angular_acceleration<T: Real>(
    pose: &LegPose<T>,
    rates: &LegRates<T>,
    qdd: &Vector3<T>,
) -> Vector3<T> {
    pose.s * qdd.x + pose.w * qdd.y + pose.s.cross(&pose.w) * (rates.qd.x * rates.qd.y)
}

/// `a_B` from the joint motion (the leg's forward second-order kinematics):
/// `B = A + q3 u`, so `a_B = q̈3 u + 2 q̇3 u̇ + ℓ (ω̇_c × u + ω_c × (ω_c × u))`.
pub(super) fn tip_acceleration<T: Real>(
    pose: &LegPose<T>,
    rates: &LegRates<T>,
    qdd: &Vector3<T>,
) -> Vector3<T> {
    let (u, omega) = (&pose.u, &rates.omega);
    let omega_dot = angular_acceleration(pose, rates, qdd);
    let two: T = lift(2.0);
    u * qdd.z
        + rates.u_dot * (two * rates.qd.z)
        + (omega_dot.cross(u) + omega.cross(&omega.cross(u))) * pose.length
}

/// A body of the leg, placed in F0: the centre of mass relative to the
/// body's origin (`Q c`) and the inertia about it (`Q I Qᵀ`).
struct PlacedBody<T> {
    mass: T,
    com: Vector3<T>,
    inertia: Matrix3<T>,
}

impl<T: Real> PlacedBody<T> {
    fn new(body: &Body, frame: &Matrix3<T>) -> Self {
        PlacedBody {
            mass: lift(body.mass),
            com: frame * lift3(body.com),
            inertia: frame * matrix(body.inertia) * frame.transpose(),
        }
    }

    /// The inertial-minus-gravity wrench `(F, N)` at the centre of mass:
    /// `F = m (a_G − g)`, `N = I ω̇ + ω × (I ω)`, given the acceleration of
    /// the body's origin.
    fn wrench(
        &self,
        origin_acceleration: &Vector3<T>,
        omega: &Vector3<T>,
        omega_dot: &Vector3<T>,
        gravity: &Vector3<T>,
    ) -> (Vector3<T>, Vector3<T>) {
        let a_g =
            origin_acceleration + omega_dot.cross(&self.com) + omega.cross(&omega.cross(&self.com));
        let force = (a_g - gravity) * self.mass;
        let moment = self.inertia * omega_dot + omega.cross(&(self.inertia * omega));
        (force, moment)
    }
}

/// `H_i`: the joint forces `[Γ1, Γ2, Γ3]` that the leg's own motion needs
/// when its tip is free, friction and actuator inertia included, by the
/// leg's Newton-Euler equations: the rod's force along the prismatic axis
/// gives `H3`; the moment of both bodies about `A`, projected on the U-joint
/// axes `s` and `w`, gives `H1` and `H2`.
pub(super) fn joint_forces<T: Real>(
    leg: &Leg,
    pose: &LegPose<T>,
    rates: &LegRates<T>,
    qdd: &Vector3<T>,
    gravity: &Vector3<T>,
) -> Vector3<T> {
    let frame = pose.frame();
    let omega = &rates.omega;
    let omega_dot = angular_acceleration(pose, rates, qdd);
    let cylinder = PlacedBody::new(&leg.cylinder, &frame);
    let rod = PlacedBody::new(&leg.rod, &frame);
    let (f_c, n_c) = cylinder.wrench(&Vector3::zeros(), omega, &omega_dot, gravity);
    let a_b = tip_acceleration(pose, rates, qdd);
    let (f_r, n_r) = rod.wrench(&a_b, omega, &omega_dot, gravity);

    let rod_com_from_base = pose.u * pose.length + rod.com;
    let moment_about_base = n_c + cylinder.com.cross(&f_c) + n_r + rod_com_from_base.cross(&f_r);

    let actuator = &leg.actuator;
    let [f1, f2] = leg.u_joint_viscous.map(lift::<T>);
    let qd = &rates.qd;
    Vector3::new(
        pose.s.dot(&moment_about_base) + f1 * qd.x,
        pose.w.dot(&moment_about_base) + f2 * qd.y,
        pose.u.dot(&f_r)
            + lift::<T>(actuator.inertia) * qdd.z
            + lift::<T>(actuator.viscous) * qd.z
            + lift::<T>(actuator.coulomb) * sign(qd.z),
    )
}

/// `A_i`, the leg's 3x3 inertia matrix, with `H_i = A_i q̈ + h_i`:
/// `Σ_b m_b J_Gbᵀ J_Gb + J_ωᵀ I_b J_ω`, plus the actuator inertia on `q3`.
/// The partial velocities are `∂ω/∂q̇ = (s, w, 0)` for both bodies and
/// `∂v_G/∂q̇ = (s × c, w × c, 0)` (cylinder), `(ℓ s × u + s × c,
/// ℓ w × u + w × c, u)` (rod), `c` each body's `Q c`.
pub(super) fn mass_matrix<T: Real>(leg: &Leg, pose: &LegPose<T>) -> Matrix3<T> {
    let frame = pose.frame();
    let cylinder = PlacedBody::new(&leg.cylinder, &frame);
    let rod = PlacedBody::new(&leg.rod, &frame);
    let (s, w, u, l) = (&pose.s, &pose.w, &pose.u, pose.length);
    let j_omega = Matrix3::from_columns(&[*s, *w, Vector3::zeros()]);
    let j_cylinder = Matrix3::from_columns(&[
        s.cross(&cylinder.com),
        w.cross(&cylinder.com),
        Vector3::zeros(),
    ]);
    let j_rod = Matrix3::from_columns(&[
        s.cross(u) * l + s.cross(&rod.com),
        w.cross(u) * l + w.cross(&rod.com),
        *u,
    ]);
    let mut a = j_cylinder.transpose() * cylinder.mass * j_cylinder
        + j_omega.transpose() * cylinder.inertia * j_omega
        + j_rod.transpose() * rod.mass * j_rod
        + j_omega.transpose() * rod.inertia * j_omega;
    a[(2, 2)] += lift::<T>(leg.actuator.inertia);
    a
}
