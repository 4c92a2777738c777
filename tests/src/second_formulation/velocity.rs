//! The velocity of every body and the leg joint rates, as maps of the
//! platform's pose and twist, over any [`Real`] (so duals differentiate
//! them); a U-P-S leg here, a RUS or PUS leg in [`chain_leg`].

use hexgen::Geometry;
use hexgen::geometry::LegKind;

use super::chain_leg;
use crate::dual::{Dual, Real};
use crate::vector::{V3, add, cross, dot, from_columns, lift, mat_vec, norm, scale, sub};

/// The platform's pose: `p` and `R` (row by row).
#[derive(Clone, Copy, Debug)]
pub struct Pose<T> {
    pub position: V3<T>,
    pub rotation: [[T; 3]; 3],
}

/// The platform's twist `(v, ω)`, in F0.
#[derive(Clone, Copy, Debug)]
pub struct Twist<T> {
    pub linear: V3<T>,
    pub angular: V3<T>,
}

/// A rigid body's velocity: its centre of mass's, and its angular velocity.
#[derive(Clone, Copy, Debug)]
pub struct BodyVelocity<T> {
    pub com: V3<T>,
    pub angular: V3<T>,
}

/// One leg at one pose and twist.
#[derive(Clone, Copy, Debug)]
pub struct LegVelocity<T> {
    /// The rod's axes, row by row: the leg frame `Q = [w y u]` (UPS), or
    /// `[w, n × w, n]` (RUS, PUS).
    pub frame: [[T; 3]; 3],
    /// The axes of the body the base carries, row by row: the cylinder's
    /// `Q` (UPS), the crank's `[e_c, s × e_c, s]` (RUS), F0's (the slider).
    pub base_frame: [[T; 3]; 3],
    /// `|s × u|` or `|a × n|`, the U joint's distance from its singularity.
    pub u_joint_sine: T,
    /// The line of the actuator's force on the platform in the 6x6
    /// platform check: `u` (UPS) or `n` (RUS, PUS).
    pub line: V3<T>,
    /// The closure's radicand over `ℓ²`, negative where the rod cannot
    /// reach `B` (RUS, PUS; 1 for a U-P-S leg, which always reaches).
    pub reach: T,
    /// `n·(s × e_c)` (RUS) or `n·s` (PUS), signed: the leg's transmission,
    /// zero at its singularity (1 for a U-P-S leg).
    pub transmission: T,
    /// `[q1, q2, q3]` by the definitions of geometry.md and legs.md.
    pub positions: V3<T>,
    /// `[q̇1, q̇2, q̇3]`.
    pub rates: V3<T>,
    /// The cylinder (UPS), the crank (RUS) or the slider (PUS).
    pub base_body: BodyVelocity<T>,
    pub rod: BodyVelocity<T>,
}

/// Everything that moves, at one pose and twist.
#[derive(Clone, Copy, Debug)]
pub struct Velocities<T> {
    pub platform: BodyVelocity<T>,
    pub legs: [LegVelocity<T>; 6],
}

/// The pose and twist along the motion's curve at its current instant: `p`
/// and `R` flow with the twist (`ṗ = v`, `Ṙ = ω̂ R`), the twist changes with
/// the acceleration. Any map of them evaluated on these duals carries its
/// exact time derivative in the `eps` parts.
pub fn along_curve(
    pose: &Pose<f64>,
    twist: &Twist<f64>,
    accel: &Twist<f64>,
) -> (Pose<Dual<f64>>, Twist<Dual<f64>>) {
    let r = &pose.rotation;
    let w = twist.angular;
    // (ω̂ R)_ij = Σ_k ω̂_ik R_kj, with ω̂ a = ω × a applied to R's columns.
    let columns: [V3<f64>; 3] = std::array::from_fn(|j| cross(w, [r[0][j], r[1][j], r[2][j]]));
    let pair = |a: V3<f64>, b: V3<f64>| std::array::from_fn(|k| Dual::new(a[k], b[k]));
    let rotation =
        std::array::from_fn(|i| std::array::from_fn(|j| Dual::new(r[i][j], columns[j][i])));
    (
        Pose {
            position: pair(pose.position, twist.linear),
            rotation,
        },
        Twist {
            linear: pair(twist.linear, accel.linear),
            angular: pair(twist.angular, accel.angular),
        },
    )
}

/// The velocity map of the whole robot.
pub fn velocities<T: Real>(geometry: &Geometry, pose: &Pose<T>, twist: &Twist<T>) -> Velocities<T> {
    let r = &pose.rotation;
    let (v, w) = (twist.linear, twist.angular);
    let platform = BodyVelocity {
        com: add(v, cross(w, mat_vec(r, lift(geometry.platform.com)))),
        angular: w,
    };
    let legs = std::array::from_fn(|i| {
        let leg = &geometry.legs[i];
        let arm = mat_vec(r, lift(leg.platform));
        let tip_velocity = add(v, cross(w, arm));
        let l = sub(add(pose.position, arm), lift(leg.base));
        match &leg.kind {
            LegKind::Ups => leg_velocity(leg, l, tip_velocity),
            LegKind::Rus(_) | LegKind::Pus(_) => chain_leg::velocity(leg, l, tip_velocity),
        }
    });
    Velocities { platform, legs }
}

/// One U-P-S leg, from `L = B − A` and the velocity of `B`.
///
/// The leg direction moves as `u̇ = (v_B − q̇3 u) / ℓ`, and the cylinder's
/// angular velocity must satisfy `ω_c × u = u̇` (the rod slides but does not
/// turn relative to the cylinder). All solutions are `u × u̇ + λ u`; the U
/// joint picks the one in the plane of its two axes `s` and `w`, i.e.
/// orthogonal to `s × w`. As `s ⊥ w`, the rates are then the components
/// `q̇1 = ω_c · s`, `q̇2 = ω_c · w`.
fn leg_velocity<T: Real>(
    leg: &hexgen::geometry::Leg,
    l: V3<T>,
    tip_velocity: V3<T>,
) -> LegVelocity<T> {
    let s = lift::<T>(leg.u_axis);
    let length = norm(l);
    let u = scale(T::constant(1.0) / length, l);
    let n = cross(s, u);
    let sine = norm(n);
    let wa = scale(T::constant(1.0) / sine, n);
    let y = cross(u, wa);
    let frame = from_columns(wa, y, u);

    let extension = dot(u, tip_velocity);
    let u_dot = scale(
        T::constant(1.0) / length,
        sub(tip_velocity, scale(extension, u)),
    );
    let normal = cross(s, wa);
    let swing = cross(u, u_dot);
    let lambda = -(dot(swing, normal) / dot(u, normal));
    let omega = add(swing, scale(lambda, u));

    let u0 = lift::<T>(leg.zero_direction);
    let w0 = cross(s, u0);
    let positions = [dot(u, w0).atan2(dot(u, u0)), -(dot(u, s).asin()), length];

    let cylinder_com = mat_vec(&frame, lift(leg.cylinder.com));
    let rod_com = mat_vec(&frame, lift(leg.rod.com));
    LegVelocity {
        frame,
        base_frame: frame,
        u_joint_sine: sine,
        line: u,
        reach: T::constant(1.0),
        transmission: T::constant(1.0),
        positions,
        rates: [dot(omega, s), dot(omega, wa), extension],
        base_body: BodyVelocity {
            com: cross(omega, cylinder_com),
            angular: omega,
        },
        rod: BodyVelocity {
            com: add(tip_velocity, cross(omega, rod_com)),
            angular: omega,
        },
    }
}

impl<T: Real> Velocities<T> {
    /// Applies `f` to every number (e.g. to split duals into value and derivative).
    pub fn map<U: Real>(&self, f: impl Fn(T) -> U + Copy) -> Velocities<U> {
        let body = |b: &BodyVelocity<T>| BodyVelocity {
            com: b.com.map(f),
            angular: b.angular.map(f),
        };
        Velocities {
            platform: body(&self.platform),
            legs: self.legs.each_ref().map(|leg| LegVelocity {
                frame: leg.frame.map(|row| row.map(f)),
                base_frame: leg.base_frame.map(|row| row.map(f)),
                u_joint_sine: f(leg.u_joint_sine),
                line: leg.line.map(f),
                reach: f(leg.reach),
                transmission: f(leg.transmission),
                positions: leg.positions.map(f),
                rates: leg.rates.map(f),
                base_body: body(&leg.base_body),
                rod: body(&leg.rod),
            }),
        }
    }
}
