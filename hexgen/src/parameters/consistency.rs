//! Whether base parameters can be a physical robot's: masses and inertias a body can have, friction that dissipates.
//!
//! A body's ten are physically possible exactly when its pseudo-inertia
//! `P = [[½ tr(J) 1 − J, MS], [MSᵀ, M]]` is positive semidefinite (Wensing,
//! Kim and Slotine, 2017): mass ≥ 0, the inertia about the centre of mass
//! positive semidefinite and within the triangle inequalities. Friction
//! coefficients and the actuator's inertia are ≥ 0.
//!
//! Base parameters are combinations: one value has many standard sets. The
//! answer is one of four. *Inconsistent* when a base parameter that is one
//! standard parameter alone breaks its bound (no standard set can help).
//! *Consistent* when a witness is possible: the file's standard set with
//! each base parameter's own standard parameter moved so that the base
//! values are the given ones, or, when that one is not, a possible
//! standard set with those base values found by [`search`] (alternating
//! projections between the base values' affine set and the bodies' cones,
//! Douglas-Rachford's). *Within 3σ* when the search finds one only with
//! each base value free within 3σ of the given one ([`search_within`]).
//! *Undecided* when none is found (the searches are bounded; a witness may
//! still exist).

use nalgebra::{Matrix3, Matrix4};

use super::{BODY_PARAMETERS, Base, Inertial, Standard, names};
use crate::geometry::Geometry;

mod search;
pub use search::{Found, MAX_ITERATIONS, search, search_within};

/// Rounding allowance of the semidefiniteness test, relative to the
/// pseudo-inertia's own diagonal (so a body in mm is the same problem).
const TOLERANCE: f64 = 1e-9;

/// What can be said of a set of base parameters.
#[derive(Clone, Debug, PartialEq)]
pub enum Consistency {
    /// Some physically possible standard set has these base parameters.
    Consistent,
    /// None has: `parameter` (its name and value), a base parameter that is
    /// one standard parameter alone, is below zero, which it never is.
    Inconsistent { parameter: String },
    /// No possible standard set with exactly these base parameters was
    /// found (the simple witness fails at `part`), but one whose base
    /// parameters are each within [`SIGMAS`] σ of these was.
    WithinSigmas { part: String },
    /// The witness from the file's values is not possible at `part` (a
    /// body or a leg's friction), the searches found no other, and no base
    /// parameter alone is out of bounds.
    Undecided { part: String },
}

impl std::fmt::Display for Consistency {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Consistency::Consistent => f.write_str(
                "physically consistent: standard parameters with these base values (within 3σ \
                 of a bound taken as at it), the file's moved to them or searched for from \
                 there, are masses, inertias and friction a robot can have",
            ),
            Consistency::Inconsistent { parameter } => {
                write!(f, "physically inconsistent: {parameter} must be ≥ 0")
            }
            Consistency::WithinSigmas { part } => write!(
                f,
                "physically consistent within 3σ: the file's standard parameters, moved to \
                 these base values, give {part} values no robot has, and no robot with exactly \
                 these was found, but one whose base parameters are each within 3σ of these was"
            ),
            Consistency::Undecided { part } => write!(
                f,
                "physical consistency not shown: the file's standard parameters, moved to \
                 these base values, give {part} values no robot has, and the search for \
                 others found none"
            ),
        }
    }
}

/// The consistency of `values`, base parameters `base` of `geometry`,
/// known to `sigma` (their standard deviations; zeros for exact values): a
/// value less than [`SIGMAS`] σ below its bound is taken as at its bound.
pub fn consistency(geometry: &Geometry, base: &Base, values: &[f64], sigma: &[f64]) -> Consistency {
    let standard = names(geometry);
    let mut moved = values.to_vec();
    for (k, combination) in base.combinations.iter().enumerate() {
        let alone = match combination.as_slice() {
            [(own, _)] => Some(*own),
            _ => None,
        };
        let Some(own) = alone.filter(|&own| nonnegative(own)) else {
            continue;
        };
        let (value, sigma) = (values[k], sigma.get(k).copied().unwrap_or(0.0));
        if value >= 0.0 {
            continue;
        }
        if value >= -SIGMAS * sigma {
            moved[k] = 0.0;
            continue;
        }
        return Consistency::Inconsistent {
            parameter: format!("{} (= {value}, σ {sigma})", standard[own]),
        };
    }
    let witness = witness(geometry, base, &moved);
    match impossible_part(geometry, &witness) {
        None => Consistency::Consistent,
        Some(_) if search(geometry, base, &moved).is_some() => Consistency::Consistent,
        Some(part) => {
            let allowance: Vec<f64> = (0..values.len())
                .map(|k| SIGMAS * sigma.get(k).copied().filter(|s| *s > 0.0).unwrap_or(0.0))
                .collect();
            let some = allowance.iter().any(|&a| a > 0.0);
            if some && search_within(geometry, base, values, &allowance).is_some() {
                Consistency::WithinSigmas { part }
            } else {
                Consistency::Undecided { part }
            }
        }
    }
}

/// How many standard deviations below its bound an estimate may be and
/// still count as at it: the margin within which an estimate is said to
/// hold its true value.
pub const SIGMAS: f64 = 3.0;

/// The file's standard values with each base parameter's own one (its
/// coefficient 1, first in [`Base::combinations`]) moved so that the base
/// values are `values` (an own parameter appears in no other base
/// parameter's combination).
pub fn witness(geometry: &Geometry, base: &Base, values: &[f64]) -> Standard {
    let mut standard = Standard::of(geometry).values();
    for (combination, &value) in base.combinations.iter().zip(values) {
        let others: f64 = combination[1..]
            .iter()
            .map(|&(k, beta)| beta * standard[k])
            .sum();
        standard[combination[0].0] = value - others;
    }
    Standard::from_values(&standard)
}

/// Whether a standard parameter is one that is never negative: a body's
/// `XX`, `YY`, `ZZ` or `M` (about any origin), a leg's friction or its
/// actuator's inertia. Read from where [`Standard::unit`] puts it.
fn nonnegative(index: usize) -> bool {
    let unit = Standard::unit(index);
    let mut bodies = std::iter::once(&unit.platform)
        .chain(unit.legs.iter().flat_map(|leg| [&leg.first, &leg.rod]));
    match bodies.find_map(|body| body.0.iter().position(|&x| x != 0.0)) {
        Some(k) => matches!(BODY_PARAMETERS[k], "XX" | "YY" | "ZZ" | "M"),
        None => true,
    }
}

/// The first part of `standard`, parameters of `geometry`'s bodies, no
/// robot can have, by name. A slider's tensor is in F0's axes, a crank's
/// and a cylinder's in their own: positive semidefiniteness does not
/// depend on the axes, so one test serves every body.
fn impossible_part(geometry: &Geometry, standard: &Standard) -> Option<String> {
    if !possible(&standard.platform) {
        return Some("the platform".into());
    }
    for (i, (leg, spec)) in standard.legs.iter().zip(&geometry.legs).enumerate() {
        let n = i + 1;
        if !possible(&leg.first) {
            return Some(format!("leg {n}'s {}", spec.kind.body()));
        }
        if !possible(&leg.rod) {
            return Some(format!("leg {n}'s rod"));
        }
        if leg.friction.iter().any(|&x| x.is_nan() || x < 0.0) {
            return Some(format!("leg {n}'s friction or actuator inertia"));
        }
    }
    None
}

/// Whether a body's ten are physically possible: its pseudo-inertia is
/// positive semidefinite, with a rounding allowance of [`TOLERANCE`] of
/// each block's own size (`tr Σ` for the inertia, `M` for the mass), so
/// that the units do not matter, tested on the matrix scaled to a unit
/// diagonal.
pub fn possible(body: &Inertial) -> bool {
    let j = body.tensor();
    let sigma = Matrix3::identity() * (0.5 * j.trace()) - j;
    let (h, m) = (body.first_moment(), body.mass());
    if m.is_nan() || m < 0.0 || sigma.trace().is_nan() || sigma.trace() < 0.0 {
        return false;
    }
    let mut p = Matrix4::zeros();
    p.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(sigma + Matrix3::identity() * (TOLERANCE * sigma.trace())));
    p.fixed_view_mut::<3, 1>(0, 3).copy_from(&h);
    p.fixed_view_mut::<1, 3>(3, 0).copy_from(&h.transpose());
    p[(3, 3)] = m * (1.0 + TOLERANCE);
    if !p.iter().all(|x| x.is_finite()) {
        return false;
    }
    let diagonal = p.diagonal();
    for i in 0..4 {
        // A zero diagonal entry needs a zero row (a 2x2 minor is negative
        // otherwise).
        let row_is_zero = (0..4).all(|k| k == i || p[(i, k)] == 0.0);
        if diagonal[i] < 0.0 || (diagonal[i] == 0.0 && !row_is_zero) {
            return false;
        }
    }
    let scale = diagonal.map(|d| if d > 0.0 { 1.0 / d.sqrt() } else { 0.0 });
    let unit = Matrix4::from_fn(|i, k| p[(i, k)] * scale[i] * scale[k]);
    // Eigenvalues of a unit-diagonal matrix, to their own rounding.
    unit.symmetric_eigenvalues().min() >= -1e-12
}

#[cfg(test)]
mod tests;
