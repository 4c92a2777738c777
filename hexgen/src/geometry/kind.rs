//! The kinds of leg (`legs.md`): the U-P-S of `geometry.md`, the rotary
//! R-U-S and the base-slider P-U-S, with the keys only each kind has, and
//! the closure of a RUS or PUS leg that the reader needs to pick its branch.

use super::Body;
use super::vector::{cross, dot, norm, sub};

/// Which kind a leg is, with the keys of its kind.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LegKind {
    /// U joint at the base, prismatic actuator along the leg, S joint.
    Ups,
    /// A motor at the base turning a crank, a U joint, a rod of fixed length.
    Rus(Rus),
    /// A slider on a fixed rail, a U joint, a rod of fixed length.
    Pus(Pus),
}

impl LegKind {
    /// `"UPS"`, `"RUS"` or `"PUS"`, as the file's `kind` writes it.
    pub fn name(&self) -> &'static str {
        match self {
            LegKind::Ups => "UPS",
            LegKind::Rus(_) => "RUS",
            LegKind::Pus(_) => "PUS",
        }
    }

    /// Which of a leg's `joint_positions = [q1, q2, q3]` its actuator
    /// drives (`legs.md`): a U-P-S leg's length q3, the crank's angle or
    /// the slider's position q1 of an R-U-S or P-U-S leg. What the
    /// actuator's own sensor reads, the forward kinematics' input.
    pub const fn actuated(&self) -> usize {
        match self {
            LegKind::Ups => 2,
            LegKind::Rus(_) | LegKind::Pus(_) => 0,
        }
    }

    /// The name of the leg's body next to the base, as the file's table
    /// and every message name it: `"cylinder"` (UPS), `"crank"` (RUS),
    /// `"slider"` (PUS). Its other body is always the `"rod"`.
    pub const fn body(&self) -> &'static str {
        match self {
            LegKind::Ups => "cylinder",
            LegKind::Rus(_) => "crank",
            LegKind::Pus(_) => "slider",
        }
    }

    /// What its actuator sets, as reports name it: `"leg length"` (UPS),
    /// `"crank angle"` (RUS), `"slider position"` (PUS).
    pub const fn actuated_name(&self) -> &'static str {
        match self {
            LegKind::Ups => "leg length",
            LegKind::Rus(_) => "crank angle",
            LegKind::Pus(_) => "slider position",
        }
    }

    /// What bounds it: a `"stroke"`, or a crank's `"range"`.
    pub const fn travel_name(&self) -> &'static str {
        match self {
            LegKind::Ups | LegKind::Pus(_) => "stroke",
            LegKind::Rus(_) => "range",
        }
    }
}

/// The keys of a RUS leg (`legs.md`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rus {
    /// `s`: the motor's axis through `A`; unit, F0.
    pub crank_axis: [f64; 3],
    /// `e1`: the crank's direction at `q1 = 0`; unit, exactly orthogonal to `s`.
    pub crank_zero: [f64; 3],
    /// `r` (m): `C = A + r e_c`.
    pub crank_length: f64,
    /// `ℓ` (m): `|B − C|`.
    pub rod_length: f64,
    /// The crank: frame origin `A`, x = `e_c`, y = `s × e_c`, z = `s`.
    pub crank: Body,
    /// `σ` (±1): `q1 = atan2(b, a) − σ acos(k / √(a² + b²))`, the file's
    /// `branch` or the one root inside the range at home.
    pub branch: f64,
}

/// The keys of a PUS leg (`legs.md`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pus {
    /// `s`: the rail; unit, F0. `C = A + q1 s`.
    pub slide_axis: [f64; 3],
    /// `ℓ` (m): `|B − C|`.
    pub rod_length: f64,
    /// The slider: it only translates; `com` from `C`, `inertia` in F0's axes.
    pub slider: Body,
    /// `σ` (±1): `q1 = D·s − σ √((D·s)² − |D|² + ℓ²)`, the file's `branch`
    /// or the one root inside the stroke at home.
    pub branch: f64,
}

/// The two roots `[σ = +1, σ = −1]` of a PUS leg's closure `|B − A − q1 s|
/// = ℓ` for the S joint at `tip`, or `None` when the rod cannot reach.
pub(super) fn pus_roots(base: [f64; 3], pus: &Pus, tip: [f64; 3]) -> Option<[f64; 2]> {
    let d = sub(tip, base);
    let along = dot(d, pus.slide_axis);
    let radicand = along * along - dot(d, d) + pus.rod_length * pus.rod_length;
    (radicand >= 0.0).then(|| {
        let root = radicand.sqrt();
        [along - root, along + root]
    })
}

/// The two roots `[σ = +1, σ = −1]` of a RUS leg's closure `|B − A − r
/// e_c(q1)| = ℓ` (rad, not yet in the range's turn), or `None`.
pub(super) fn rus_roots(base: [f64; 3], rus: &Rus, tip: [f64; 3]) -> Option<[f64; 2]> {
    let d = sub(tip, base);
    let e2 = cross(rus.crank_axis, rus.crank_zero);
    let (a, b) = (dot(d, rus.crank_zero), dot(d, e2));
    let r = rus.crank_length;
    let k = (dot(d, d) + r * r - rus.rod_length * rus.rod_length) / (2.0 * r);
    let rho = a.hypot(b);
    let cosine = k / rho;
    (cosine.abs() <= 1.0).then(|| {
        let (phase, half) = (b.atan2(a), cosine.acos());
        [phase - half, phase + half]
    })
}

/// `q1` in the turn of a range: `[min, min + 2π)`.
pub(super) fn in_turn(q1: f64, min: f64) -> f64 {
    min + (q1 - min).rem_euclid(std::f64::consts::TAU)
}

/// The U joint's centre `C` of a RUS or PUS leg at actuated coordinate
/// `q1`, and the rod's unit direction `n` towards `tip`.
pub(super) fn joint_and_rod(
    base: [f64; 3],
    kind: &LegKind,
    q1: f64,
    tip: [f64; 3],
) -> ([f64; 3], [f64; 3]) {
    let offset = match kind {
        LegKind::Rus(rus) => {
            let e2 = cross(rus.crank_axis, rus.crank_zero);
            let (c, s) = (q1.cos(), q1.sin());
            std::array::from_fn(|k| rus.crank_length * (c * rus.crank_zero[k] + s * e2[k]))
        }
        LegKind::Pus(pus) => pus.slide_axis.map(|x| q1 * x),
        LegKind::Ups => [0.0; 3],
    };
    let joint = std::array::from_fn(|k| base[k] + offset[k]);
    let rod = sub(tip, joint);
    let length = norm(rod);
    (joint, rod.map(|x| x / length))
}
