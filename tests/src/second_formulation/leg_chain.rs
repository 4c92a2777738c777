//! One leg as a serial U-P chain of its own joint coordinates: its forward
//! kinematics, and the partial velocities of its bodies by duals.

use hexgen::geometry::Leg;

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
    /// `Q = [w y u]`, row by row.
    pub frame: [[T; 3]; 3],
    pub cylinder_com: V3<T>,
    pub rod_com: V3<T>,
}

/// The U joint turns `u0` by `q1` about `s` (towards `w0 = s × u0`), then by
/// `q2` about the turned `w0` (towards `−s`): the inverse of geometry.md's
/// `q1 = atan2(u·w0, u·u0)`, `q2 = −asin(u·s)`. The leg frame is then built
/// from `u` exactly as geometry.md builds it.
pub fn placement<T: Real>(leg: &Leg, [q1, q2, q3]: [T; 3]) -> LegPlacement<T> {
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
        cylinder_com: add(base, mat_vec(&frame, lift(leg.cylinder.com))),
        rod_com: add(tip, mat_vec(&frame, lift(leg.rod.com))),
    }
}

/// The partial velocities of a leg with respect to its joint rates: for each
/// `j`, the velocities when `q̇_j = 1` and the other rates are zero.
#[derive(Clone, Copy, Debug)]
pub struct LegPartials {
    /// `∂B/∂q_j`: the columns of the leg Jacobian.
    pub tip: [V3<f64>; 3],
    pub cylinder: [BodyVelocity<f64>; 3],
    pub rod: [BodyVelocity<f64>; 3],
}

/// Differentiates [`placement`] along each joint coordinate; the angular
/// parts come from `Q̇ Qᵀ = ω̂` (the cylinder and the rod share `Q`).
pub fn partials(leg: &Leg, q: [f64; 3]) -> LegPartials {
    let columns: [LegPlacement<Dual<f64>>; 3] = std::array::from_fn(|j| {
        let seeded = std::array::from_fn(|k| Dual::new(q[k], if j == k { 1.0 } else { 0.0 }));
        placement(leg, seeded)
    });
    let eps = |a: V3<Dual<f64>>| a.map(|x| x.eps);
    let angular = |c: &LegPlacement<Dual<f64>>| {
        let frame = c.frame.map(|row| row.map(|x| x.re));
        let rate = c.frame.map(|row| row.map(|x| x.eps));
        let w = mat_mul(&rate, &transpose(&frame));
        [
            0.5 * (w[2][1] - w[1][2]),
            0.5 * (w[0][2] - w[2][0]),
            0.5 * (w[1][0] - w[0][1]),
        ]
    };
    LegPartials {
        tip: columns.each_ref().map(|c| eps(c.tip)),
        cylinder: columns.each_ref().map(|c| BodyVelocity {
            com: eps(c.cylinder_com),
            angular: angular(c),
        }),
        rod: columns.each_ref().map(|c| BodyVelocity {
            com: eps(c.rod_com),
            angular: angular(c),
        }),
    }
}
