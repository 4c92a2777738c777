//! A RUS or PUS leg's bodies in motion, from the platform's pose and twist
//! only (`legs.md`), for the energy and the virtual-work checks.
//!
//! Written afresh (not with the reference's code): the closure solved for
//! `q1`, the actuated rate from `n · (v_B − v_C) = 0`, and the rod's
//! angular velocity from `ṅ = (v_B − v_C) / ℓ` split over the U joint's
//! axes.

use hexgen::geometry::{Body, Leg, LegKind};
use nalgebra::{Matrix3, Vector3};

/// One body in motion: its spec, its frame's origin and the origin's
/// velocity, its axes (columns in F0) and its angular velocity.
pub struct Moving {
    pub body: Body,
    pub origin: Vector3<f64>,
    pub origin_velocity: Vector3<f64>,
    pub frame: Matrix3<f64>,
    pub omega: Vector3<f64>,
}

/// A RUS or PUS leg in motion: `[q̇1, q̇2, q̇3]`, `q1`, and its two bodies
/// (crank or slider, then rod).
pub struct ChainMotion {
    pub q1: f64,
    pub rates: [f64; 3],
    pub bodies: [Moving; 2],
}

/// `q1` of a RUS or PUS leg whose S joint is at `tip`, on its branch, and
/// `C` (NaN where the rod cannot reach).
pub fn actuated(leg: &Leg, tip: &Vector3<f64>) -> (f64, Vector3<f64>) {
    let a = Vector3::from(leg.base);
    let d = tip - a;
    match leg.kind {
        LegKind::Pus(pus) => {
            let s = Vector3::from(pus.slide_axis);
            let (along, l) = (d.dot(&s), pus.rod_length);
            let q1 = along - pus.branch * (along * along - d.norm_squared() + l * l).sqrt();
            (q1, a + s * q1)
        }
        LegKind::Rus(rus) => {
            let (s, e1) = (Vector3::from(rus.crank_axis), Vector3::from(rus.crank_zero));
            let e2 = s.cross(&e1);
            let (r, l) = (rus.crank_length, rus.rod_length);
            // |D − r e_c|² = ℓ²: D·e_c = k, with D·e_c = ρ cos(q1 − φ).
            let k = (d.norm_squared() + r * r - l * l) / (2.0 * r);
            let (x, y) = (d.dot(&e1), d.dot(&e2));
            let phi = y.atan2(x);
            let raw = phi - rus.branch * (k / x.hypot(y)).acos();
            let min = leg.actuator.stroke[0];
            let q1 = min + (raw - min).rem_euclid(std::f64::consts::TAU);
            (q1, a + (e1 * q1.cos() + e2 * q1.sin()) * r)
        }
        LegKind::Ups => panic!("a U-P-S leg has no chain"),
    }
}

/// The leg when its S joint is at `tip` moving at `tip_velocity`.
pub fn motion(leg: &Leg, tip: &Vector3<f64>, tip_velocity: &Vector3<f64>) -> ChainMotion {
    let (q1, c) = actuated(leg, tip);
    let base = Vector3::from(leg.base);
    let rod = tip - c;
    let length = rod.norm();
    let n = rod / length;
    let first_axis = Vector3::from(leg.u_axis);
    // The actuated joint moves C at `dc` per unit rate and turns the first
    // body at `turn` per unit rate.
    let (dc, turn, first_body, first_frame, first_origin) = match leg.kind {
        LegKind::Pus(pus) => {
            let s = Vector3::from(pus.slide_axis);
            (s, Vector3::zeros(), pus.slider, Matrix3::identity(), c)
        }
        LegKind::Rus(rus) => {
            let s = Vector3::from(rus.crank_axis);
            let e_c = (c - base) / rus.crank_length;
            let frame = Matrix3::from_columns(&[e_c, s.cross(&e_c), s]);
            (s.cross(&(c - base)), s, rus.crank, frame, base)
        }
        LegKind::Ups => panic!("a U-P-S leg has no chain"),
    };
    let qd1 = n.dot(tip_velocity) / n.dot(&dc);
    let c_velocity = dc * qd1;
    let omega_first = turn * qd1;
    let n_dot = (tip_velocity - c_velocity) / length;
    let across = n.cross(&n_dot);
    let w = first_axis.cross(&n).normalize();
    let y = n.cross(&w);
    // ω_rod = ω_first + q̇2 a + q̇3 w, of which `across` is the part normal to n.
    let qd2 = (across.dot(&y) - omega_first.dot(&y)) / first_axis.dot(&y);
    let qd3 = across.dot(&w) - omega_first.dot(&w);
    let omega_rod = omega_first + first_axis * qd2 + w * qd3;
    let first_velocity = if turn == Vector3::zeros() {
        c_velocity
    } else {
        Vector3::zeros()
    };
    ChainMotion {
        q1,
        rates: [qd1, qd2, qd3],
        bodies: [
            Moving {
                body: first_body,
                origin: first_origin,
                origin_velocity: first_velocity,
                frame: first_frame,
                omega: omega_first,
            },
            Moving {
                body: leg.rod,
                origin: c,
                origin_velocity: c_velocity,
                frame: Matrix3::from_columns(&[w, y, n]),
                omega: omega_rod,
            },
        ],
    }
}
