//! One leg as a serial chain of its own joint coordinates (U-P, R-U or
//! P-U up to the S joint): its forward kinematics, and the partial
//! velocities of its bodies by duals.

use hexgen::geometry::{Leg, LegKind};

use crate::dual::{Dual, Real};
use crate::vector::{
    V3, add, cross, from_columns, lift, mat_mul, mat_vec, normalize, scale, sub, transpose,
};

use super::velocity::BodyVelocity;

/// Where a leg's bodies are, given its joint coordinates `[q1, q2, q3]`.
#[derive(Clone, Copy, Debug)]
pub struct LegPlacement<T> {
    /// `B`, the S joint centre.
    pub tip: V3<T>,
    /// The rod's axes, row by row (`Q = [w y u]` for a U-P-S leg).
    pub frame: [[T; 3]; 3],
    /// The base body's axes (the cylinder's `Q`, the crank's, F0's).
    pub base_frame: [[T; 3]; 3],
    pub base_com: V3<T>,
    pub rod_com: V3<T>,
}

/// The leg of any kind at joint coordinates `q`.
pub fn placement<T: Real>(leg: &Leg, q: [T; 3]) -> LegPlacement<T> {
    match &leg.kind {
        LegKind::Ups => ups_placement(leg, q),
        LegKind::Rus(_) | LegKind::Pus(_) => chain_placement(leg, q),
    }
}

/// A RUS or PUS leg: the actuated joint puts the U joint's centre at `C`
/// (`A + r e_c(q1)` or `A + q1 s`); the U joint turns the rod from its zero
/// direction (the crank's `e_c`, the slider's `n0`) by `q2` about its first
/// axis `a` (towards `a × zero`), then by `q3` about the turned `w` (towards
/// `−a`): the inverse of legs.md's `q2 = atan2(..)`, `q3 = −asin(n·a)`.
fn chain_placement<T: Real>(leg: &Leg, [q1, q2, q3]: [T; 3]) -> LegPlacement<T> {
    let base = lift::<T>(leg.base);
    let a = lift::<T>(leg.u_axis);
    let (joint, zero, base_frame, rod_length) = match &leg.kind {
        LegKind::Rus(rus) => {
            let e1 = lift::<T>(rus.crank_zero);
            let e2 = cross(a, e1);
            let e_c = add(scale(q1.cos(), e1), scale(q1.sin(), e2));
            let crank = from_columns(e_c, cross(a, e_c), a);
            let joint = add(base, scale(T::constant(rus.crank_length), e_c));
            (joint, e_c, crank, rus.rod_length)
        }
        LegKind::Pus(pus) => {
            let joint = add(base, scale(q1, lift(pus.slide_axis)));
            let f0 = std::array::from_fn(|i| {
                std::array::from_fn(|j| T::constant(if i == j { 1.0 } else { 0.0 }))
            });
            (joint, lift(leg.zero_direction), f0, pus.rod_length)
        }
        LegKind::Ups => unreachable!("a U-P-S leg is ups_placement's"),
    };
    let turned = add(scale(q2.cos(), zero), scale(q2.sin(), cross(a, zero)));
    let n = sub(scale(q3.cos(), turned), scale(q3.sin(), a));
    let w = normalize(cross(a, n));
    let frame = from_columns(w, cross(n, w), n);
    let body = super::chain_leg::base_body(leg);
    LegPlacement {
        tip: add(joint, scale(T::constant(rod_length), n)),
        frame,
        base_frame,
        base_com: match &leg.kind {
            LegKind::Rus(_) => add(base, mat_vec(&base_frame, lift(body.com))),
            _ => add(joint, lift(body.com)),
        },
        rod_com: add(joint, mat_vec(&frame, lift(leg.rod.com))),
    }
}

/// The U joint turns `u0` by `q1` about `s` (towards `w0 = s × u0`), then by
/// `q2` about the turned `w0` (towards `−s`): the inverse of geometry.md's
/// `q1 = atan2(u·w0, u·u0)`, `q2 = −asin(u·s)`. The leg frame is then built
/// from `u` exactly as geometry.md builds it.
fn ups_placement<T: Real>(leg: &Leg, [q1, q2, q3]: [T; 3]) -> LegPlacement<T> {
    let s = lift::<T>(leg.u_axis);
    let u0 = lift::<T>(leg.zero_direction);
    let w0 = cross(s, u0);
    let turned = add(scale(q1.cos(), u0), scale(q1.sin(), w0));
    let u = sub(scale(q2.cos(), turned), scale(q2.sin(), s));
    let w = normalize(cross(s, u));
    let frame = from_columns(w, cross(u, w), u);
    let base = lift::<T>(leg.base);
    let tip = add(base, scale(q3, u));
    LegPlacement {
        tip,
        frame,
        base_frame: frame,
        base_com: add(base, mat_vec(&frame, lift(leg.cylinder.com))),
        rod_com: add(tip, mat_vec(&frame, lift(leg.rod.com))),
    }
}

/// The partial velocities of a leg with respect to its joint rates: for each
/// `j`, the velocities when `q̇_j = 1` and the other rates are zero.
#[derive(Clone, Copy, Debug)]
pub struct LegPartials {
    /// `∂B/∂q_j`: the columns of the leg Jacobian.
    pub tip: [V3<f64>; 3],
    pub base_body: [BodyVelocity<f64>; 3],
    pub rod: [BodyVelocity<f64>; 3],
}

/// Differentiates [`placement`] along each joint coordinate; the angular
/// parts come from each body's axes, `Q̇ Qᵀ = ω̂`.
pub fn partials(leg: &Leg, q: [f64; 3]) -> LegPartials {
    let columns: [LegPlacement<Dual<f64>>; 3] = std::array::from_fn(|j| {
        let seeded = std::array::from_fn(|k| Dual::new(q[k], if j == k { 1.0 } else { 0.0 }));
        placement(leg, seeded)
    });
    let eps = |a: V3<Dual<f64>>| a.map(|x| x.eps);
    let angular = |axes: &[[Dual<f64>; 3]; 3]| {
        let frame = axes.map(|row| row.map(|x| x.re));
        let rate = axes.map(|row| row.map(|x| x.eps));
        let w = mat_mul(&rate, &transpose(&frame));
        [
            0.5 * (w[2][1] - w[1][2]),
            0.5 * (w[0][2] - w[2][0]),
            0.5 * (w[1][0] - w[0][1]),
        ]
    };
    LegPartials {
        tip: columns.each_ref().map(|c| eps(c.tip)),
        base_body: columns.each_ref().map(|c| BodyVelocity {
            com: eps(c.base_com),
            angular: angular(&c.base_frame),
        }),
        rod: columns.each_ref().map(|c| BodyVelocity {
            com: eps(c.rod_com),
            angular: angular(&c.frame),
        }),
    }
}
