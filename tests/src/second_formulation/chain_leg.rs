//! A RUS or PUS leg (legs.md) at one pose and twist: its actuated joint
//! from the closure's root, its rates from the closure differentiated.

use hexgen::geometry::{Leg, LegKind};

use crate::dual::Real;
use crate::vector::{V3, add, cross, dot, from_columns, lift, mat_vec, norm, scale, sub};

use super::velocity::{BodyVelocity, LegVelocity};

/// Where the actuated joint puts the U joint's centre `C`, and how the
/// base body moves per unit `q̇1`.
struct Actuated<T> {
    q1: T,
    /// `C − A`.
    offset: V3<T>,
    /// The unit direction `C` moves in (`s × e_c`, or the rail `s`), and
    /// its speed per unit `q̇1` (`r`, or 1).
    direction: V3<T>,
    speed: T,
    /// The base body's axes: the crank's `[e_c, s × e_c, s]`, F0's.
    frame: [[T; 3]; 3],
    /// The base body's angular velocity (`s`) and its frame origin's
    /// velocity (A: none; the slider's C: `s`) per unit `q̇1`.
    spin: V3<T>,
    origin_rate: V3<T>,
    /// The closure's radicand over `ℓ²`.
    reach: T,
    rod_length: T,
}

/// legs.md's root of branch `σ` for `D = B − A`.
fn actuated<T: Real>(leg: &Leg, d: V3<T>) -> Actuated<T> {
    let zero = [T::constant(0.0); 3];
    match &leg.kind {
        LegKind::Rus(rus) => {
            let s = lift::<T>(rus.crank_axis);
            let e1 = lift::<T>(rus.crank_zero);
            let e2 = cross(s, e1);
            let (r, l) = (T::constant(rus.crank_length), T::constant(rus.rod_length));
            let (a, b) = (dot(d, e1), dot(d, e2));
            let k = (dot(d, d) + r * r - l * l) / (T::constant(2.0) * r);
            let room = a * a + b * b - k * k;
            // acos(k / ρ) = atan2(√(ρ² − k²), k): the angle from the
            // direction of D in the crank's plane to the crank.
            let half = room.sqrt().atan2(k);
            let raw = b.atan2(a) - T::constant(rus.branch) * half;
            // In the turn of the range, [min, min + 2π): a whole number of
            // turns, so no derivative changes.
            let min = leg.actuator.stroke[0];
            let turns = ((raw.value() - min) / std::f64::consts::TAU).floor();
            let q1 = raw - T::constant(turns * std::f64::consts::TAU);
            let e_c = add(scale(q1.cos(), e1), scale(q1.sin(), e2));
            let t = cross(s, e_c);
            Actuated {
                q1,
                offset: scale(r, e_c),
                direction: t,
                speed: r,
                frame: from_columns(e_c, t, s),
                spin: s,
                origin_rate: zero,
                reach: room / (l * l),
                rod_length: l,
            }
        }
        LegKind::Pus(pus) => {
            let s = lift::<T>(pus.slide_axis);
            let l = T::constant(pus.rod_length);
            let along = dot(d, s);
            let radicand = along * along - dot(d, d) + l * l;
            let q1 = along - T::constant(pus.branch) * radicand.sqrt();
            let one =
                |i: usize| std::array::from_fn(|j| T::constant(if i == j { 1.0 } else { 0.0 }));
            Actuated {
                q1,
                offset: scale(q1, s),
                direction: s,
                speed: T::constant(1.0),
                frame: [one(0), one(1), one(2)],
                spin: zero,
                origin_rate: s,
                reach: radicand / (l * l),
                rod_length: l,
            }
        }
        LegKind::Ups => unreachable!("a U-P-S leg is not a closed chain"),
    }
}

/// One RUS or PUS leg, from `D = B − A` and the velocity of `B`.
///
/// The closure `|B − C(q1)| = ℓ` differentiated in time is
/// `n·(v_B − q̇1 ∂C/∂q1) = 0`, so `q̇1 = n·v_B / n·∂C/∂q1`, and the rod's
/// direction moves as `ṅ = (v_B − q̇1 ∂C/∂q1) / ℓ`. The rod's angular
/// velocity `ω_r` satisfies `ω_r × n = ṅ`: `n × ṅ + λ n`; relative to the
/// base body (`q̇1 s` for the crank, none for the slider) it lies in the
/// plane of the U joint's axes `a` and `w`, which fixes `λ`, and as
/// `a ⊥ w` its components along them are `q̇2`, `q̇3`.
pub(super) fn velocity<T: Real>(leg: &Leg, d: V3<T>, tip_velocity: V3<T>) -> LegVelocity<T> {
    let act = actuated(leg, d);
    let rod = sub(d, act.offset);
    let n = scale(T::constant(1.0) / norm(rod), rod);
    let a = lift::<T>(leg.u_axis);
    let across = cross(a, n);
    let sine = norm(across);
    let w = scale(T::constant(1.0) / sine, across);
    let frame = from_columns(w, cross(n, w), n);

    let transmission = dot(n, act.direction);
    let q1_rate = dot(n, tip_velocity) / (act.speed * transmission);
    let joint_velocity = scale(q1_rate * act.speed, act.direction);
    let n_dot = scale(
        T::constant(1.0) / act.rod_length,
        sub(tip_velocity, joint_velocity),
    );
    let base_spin = scale(q1_rate, act.spin);
    let normal = cross(a, w);
    let swing = cross(n, n_dot);
    let lambda = dot(sub(base_spin, swing), normal) / dot(n, normal);
    let omega = add(swing, scale(lambda, n));
    let relative = sub(omega, base_spin);

    // legs.md's passive angles: from the crank's `e_c` towards `s × e_c`
    // (RUS), from the slider's `n0` towards `s_u × n0` (PUS).
    let (zero, towards) = match &leg.kind {
        LegKind::Rus(_) => (column(&act.frame, 0), column(&act.frame, 1)),
        _ => {
            let n0 = lift::<T>(leg.zero_direction);
            (n0, cross(a, n0))
        }
    };
    let positions = [
        act.q1,
        dot(n, towards).atan2(dot(n, zero)),
        -(dot(n, a).asin()),
    ];

    let base_com = mat_vec(&act.frame, lift(base_body(leg).com));
    let rod_com = mat_vec(&frame, lift(leg.rod.com));
    LegVelocity {
        frame,
        base_frame: act.frame,
        u_joint_sine: sine,
        line: n,
        reach: act.reach,
        transmission,
        positions,
        rates: [q1_rate, dot(relative, a), dot(relative, w)],
        base_body: BodyVelocity {
            com: add(scale(q1_rate, act.origin_rate), cross(base_spin, base_com)),
            angular: base_spin,
        },
        rod: BodyVelocity {
            com: add(joint_velocity, cross(omega, rod_com)),
            angular: omega,
        },
    }
}

/// The body the base carries: the cylinder (UPS), the crank (RUS), the
/// slider (PUS).
pub fn base_body(leg: &Leg) -> &hexgen::geometry::Body {
    match &leg.kind {
        LegKind::Ups => &leg.cylinder,
        LegKind::Rus(rus) => &rus.crank,
        LegKind::Pus(pus) => &pus.slider,
    }
}

fn column<T: Real>(m: &[[T; 3]; 3], j: usize) -> V3<T> {
    [m[0][j], m[1][j], m[2][j]]
}
