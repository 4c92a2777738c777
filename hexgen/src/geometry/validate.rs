//! The physics a geometry file must respect, value by value and at home.
//!
//! Value rules (`mass`, `inertia`, ...) are applied by the reader where each
//! value is written, so a bad `[leg.rod]` default is refused at its own line
//! even when every leg overrides it: a bad number is a bad file. The rules
//! that need the whole robot ([`at_home`]) run once the legs are merged.
//!
//! Where `geometry.md` is silent, these are the decisions (tolerances named
//! below are constants of this module):
//!
//! - Numbers: a TOML integer is accepted where a number is expected
//!   (`mass = 2` is 2 kg); `inf`, `nan` and floats that overflow (`1e999`)
//!   are refused everywhere, including where a key is optional.
//! - `name` must not be empty (it names the generated code).
//! - Inertia: the tensor is symmetric by construction (the file gives `xy`,
//!   `xz`, `yz` once). Its principal moments λ1 ≤ λ2 ≤ λ3 (nalgebra
//!   `SymmetricEigen` of the tensor scaled to unit size) must satisfy
//!   λ1 ≥ −ε and λ3 ≤ λ1 + λ2 + ε, with ε = [`INERTIA_TOLERANCE`] · λ3: a
//!   plane lamina sits exactly on the bound, and a file that prints its
//!   moments with six significant digits (each off by up to 5e-6 of itself)
//!   may miss it by up to 1.5e-5 λ3. Inertias are never known that well.
//! - Zero mass is allowed (mass ≥ 0), with any possible inertia.
//! - Actuator `inertia`, `viscous`, `coulomb`, `[leg.u_joint] viscous` and
//!   the workspace half-widths (`translation`, `rotation_deg`) must be ≥ 0:
//!   negative friction or inertia would feed energy into the robot, and a
//!   negative half-width is no box. Gravity, centres of mass, anchors and the
//!   home pose may be any finite numbers.
//! - Stroke: `0 < min < max`.
//! - Axes: a given `u_axis` is normalized; one shorter than
//!   [`AXIS_MIN_NORM`] is refused. The default `normalize(ez × A)` is refused
//!   (the leg must give `u_axis`) when `A` is within [`AXIS_MIN_NORM`] m of
//!   the z axis.
//! - Anchors: two legs whose base anchors `A`, or whose platform anchors `b`,
//!   are within [`ANCHOR_TOLERANCE`] m of each other are refused.
//! - At home, in the order the models check a state: each leg's length must
//!   lie in its closed stroke `[min, max]`, then its U joint must not be
//!   singular (`|s × u| ≥ U_JOINT_MIN_SINE`); then the platform must be
//!   regular (`platform_rcond ≥ PLATFORM_MIN_RCOND`), see [`crate::limits`].
//!   A home out of stroke is reported at the stroke's key (the one written,
//!   default or override), the others at the leg's `u_axis` and at `home`.

use nalgebra::{Matrix3, SymmetricEigen};

use super::read::Places;
use super::spanned::Source;
use super::vector::{cross, norm, normalize, rotate, sub};
use super::{Geometry, GeometryError};
use crate::limits::{PLATFORM_MIN_RCOND, U_JOINT_MIN_SINE, platform_rcond};
use crate::state::rpy_to_rotation;

/// Relative slack on the inertia's positivity and triangle inequality.
pub(super) const INERTIA_TOLERANCE: f64 = 2e-5;

/// Two anchors closer than this (m) are one point.
pub(super) const ANCHOR_TOLERANCE: f64 = 1e-9;

/// An axis shorter than this has no direction (for the default axis, the
/// distance of `A` from the z axis, m).
pub(super) const AXIS_MIN_NORM: f64 = 1e-9;

pub(super) fn name(name: &str) -> Result<(), String> {
    if name.trim().is_empty() {
        Err("the name must not be empty".into())
    } else {
        Ok(())
    }
}

pub(super) fn mass(mass: &f64) -> Result<(), String> {
    if *mass < 0.0 {
        Err(format!(
            "negative mass {mass} kg: a body's mass must be >= 0"
        ))
    } else {
        Ok(())
    }
}

/// A physically possible inertia tensor (see the module doc).
pub(super) fn inertia(tensor: &[[f64; 3]; 3]) -> Result<(), String> {
    let impossible = |why: String| Err(format!("not a physically possible inertia: {why}"));
    let scale = tensor.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
    if scale == 0.0 {
        return Ok(());
    }
    // Scaled to unit size, so the eigen-solver never overflows.
    let unit = Matrix3::from_fn(|r, c| tensor[r][c] / scale);
    let Some(eigen) = SymmetricEigen::try_new(unit, f64::EPSILON, 1000) else {
        return impossible("its principal moments cannot be computed".into());
    };
    let mut moments: Vec<f64> = eigen.eigenvalues.iter().map(|m| m * scale).collect();
    moments.sort_by(f64::total_cmp);
    let &[small, middle, large] = moments.as_slice() else {
        return impossible("its principal moments cannot be computed".into());
    };
    let slack = INERTIA_TOLERANCE * large.abs();
    if below(small, -slack) {
        return impossible(format!(
            "not positive semi-definite (principal moments {small:.3e}, {middle:.3e}, {large:.3e} kg m^2)"
        ));
    }
    if below(small + middle + slack, large) {
        return impossible(format!(
            "principal moment {large:.3e} exceeds the sum of the other two {small:.3e} + {middle:.3e} kg m^2 \
             (each principal moment must be at most the sum of the other two)"
        ));
    }
    Ok(())
}

/// A rule refusing a negative number, naming what it is.
pub(super) fn non_negative(what: &'static str) -> impl Fn(&f64) -> Result<(), String> {
    move |value| {
        if *value < 0.0 {
            Err(format!("negative {what} {value}: must be >= 0"))
        } else {
            Ok(())
        }
    }
}

/// [`non_negative`] for each element of an array.
pub(super) fn each_non_negative<const N: usize>(
    what: &'static str,
) -> impl Fn(&[f64; N]) -> Result<(), String> {
    move |values| match values.iter().position(|v| *v < 0.0) {
        Some(n) => Err(format!(
            "negative {what} {} (element {}): must be >= 0",
            values.get(n).copied().unwrap_or(f64::NAN),
            n + 1
        )),
        None => Ok(()),
    }
}

pub(super) fn stroke(&[min, max]: &[f64; 2]) -> Result<(), String> {
    if min > 0.0 && min < max {
        Ok(())
    } else {
        Err(format!(
            "impossible stroke [{min}, {max}] m: it must satisfy 0 < min < max"
        ))
    }
}

/// A given `u_axis`, normalized.
pub(super) fn unit_axis(axis: [f64; 3]) -> Result<[f64; 3], String> {
    normalize(axis, AXIS_MIN_NORM).ok_or_else(|| {
        format!(
            "zero-length axis {axis:?}: cannot be normalized (|u_axis| = {:.3e} < {AXIS_MIN_NORM:e})",
            norm(axis)
        )
    })
}

/// The default first U-joint axis `normalize(ez × A)`.
pub(super) fn default_u_axis(base: [f64; 3]) -> Result<[f64; 3], String> {
    normalize(cross([0.0, 0.0, 1.0], base), AXIS_MIN_NORM).ok_or_else(|| {
        format!(
            "missing key `u_axis`: the base anchor {base:?} lies on the z axis, \
             where the default normalize(ez x A) has no direction"
        )
    })
}

/// The whole-robot rules: distinct anchors, and at home every leg in stroke
/// with a regular U joint, and a regular platform.
pub(super) fn at_home(
    geometry: &Geometry,
    places: &Places,
    source: &Source,
) -> Result<(), GeometryError> {
    let legs = geometry.legs.iter().zip(places.legs.iter()).enumerate();
    for (i, (leg, place)) in legs.clone() {
        for (j, other) in geometry.legs.iter().enumerate().take(i) {
            for (what, mine, theirs, at) in [
                ("base", leg.base, other.base, &place.base),
                ("platform", leg.platform, other.platform, &place.platform),
            ] {
                let distance = norm(sub(mine, theirs));
                if distance <= ANCHOR_TOLERANCE {
                    return Err(source.refuse(
                        at,
                        format!(
                            "coincident anchors: `legs[{}].{what}` is {distance:.3e} m from `legs[{}].{what}` \
                             (within {ANCHOR_TOLERANCE:e} m); two legs cannot share a joint",
                            i + 1,
                            j + 1
                        ),
                    ));
                }
            }
        }
    }

    let home = &geometry.home;
    let rotation = rpy_to_rotation(home.rpy_deg.map(f64::to_radians));
    let mut columns = [[0.0; 6]; 6];
    for ((i, (leg, place)), column) in legs.zip(columns.iter_mut()) {
        let r = rotate(&rotation, leg.platform);
        let l = sub(
            [
                home.position[0] + r[0],
                home.position[1] + r[1],
                home.position[2] + r[2],
            ],
            leg.base,
        );
        let length = norm(l);
        let [min, max] = leg.actuator.stroke;
        if below(length, min) || below(max, length) {
            return Err(source.refuse(
                &place.stroke,
                format!(
                    "home pose outside the stroke: leg {} is {length:.6} m long at home, \
                     outside its stroke [{min}, {max}] m",
                    i + 1
                ),
            ));
        }
        let u = l.map(|x| x / length);
        let sine = norm(cross(leg.u_axis, u));
        if below(sine, U_JOINT_MIN_SINE) {
            let default = if place.u_axis_given {
                ""
            } else {
                " (the default normalize(ez x A))"
            };
            return Err(source.refuse(
                &place.u_axis,
                format!(
                    "u_axis{default} is parallel to leg {} at home: |s x u| = {sine:.3e} < {U_JOINT_MIN_SINE:e}, \
                     the U joint is singular",
                    i + 1
                ),
            ));
        }
        let moment = cross(r, u);
        *column = [u[0], u[1], u[2], moment[0], moment[1], moment[2]];
    }
    let rcond = platform_rcond(&columns);
    if below(rcond, PLATFORM_MIN_RCOND) {
        return Err(source.refuse(
            &places.home,
            format!(
                "the platform is singular at home: rcond = {rcond:e} < {PLATFORM_MIN_RCOND:e} \
                 (the 6x6 leg Jacobian is not invertible)"
            ),
        ));
    }
    Ok(())
}

/// `x < limit`, and true for NaN: a number that cannot be compared fails.
fn below(x: f64, limit: f64) -> bool {
    x.is_nan() || limit.is_nan() || x < limit
}
