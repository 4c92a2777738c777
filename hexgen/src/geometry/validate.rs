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
//!   are refused everywhere, including where a key is optional. Every
//!   number but a direction's components must be 0 or of magnitude within
//!   [`MAGNITUDE`], so that no product of a few of them (the models
//!   multiply a mass by two lengths and by a state's velocities) overflows
//!   or underflows f64: `mass = 1.8e308` is refused at its key, where
//!   `hexgen check` once called it valid. The range bounds the number
//!   format, not the robot: the sample's nonzero numbers lie within
//!   [3e-4, 15], shrunk to 50 µm (`tests/geometries/sample-micro.toml`) its
//!   smallest is 3e-24 and grown a thousandfold its largest 6.5e14, decades
//!   inside either bound.
//! - `name` must not be empty (it names the generated code).
//! - Inertia: the tensor is symmetric by construction (the file gives `xy`,
//!   `xz`, `yz` once). Its principal moments λ1 ≤ λ2 ≤ λ3 (nalgebra
//!   `SymmetricEigen` of the tensor scaled to unit size) must satisfy the
//!   triangle inequality λ3 ≤ λ1 + λ2 (which implies λ1 ≥ 0: the three
//!   inequalities together make the second-moment tensor `tr(I)/2 − I`
//!   positive semi-definite), up to what rounding the file's numbers can
//!   explain and no more: each entry may be off by [`INERTIA_ROUNDING`] of
//!   itself (half a unit in its sixth significant digit, at most), which
//!   moves `λ3 − λ1 − λ2` by at most `ε = u (Σ|I_kk| + 2 max_i Σ_{j≠i}
//!   |I_ij|)` (Weyl's bound on the second-moment tensor; exactly `u Σ I_kk`
//!   for a diagonal tensor). A plane lamina printed to six digits passes;
//!   `{ xx = 0.35, yy = 0.35, zz = 0.70001 }` (over by 1.0e-5, ε = 7.0e-6)
//!   and `{ xx = -0.00001, yy = 0.65, zz = 0.65 }` (a negative moment, over
//!   by 1.0e-5, ε = 6.5e-6) do not, and the refusal says by how much. `ε`
//!   scales with the tensor: the rule is the same in any units.
//! - Zero mass is allowed (mass ≥ 0), with any possible inertia.
//! - Actuator `inertia`, `viscous`, `coulomb`, `[leg.u_joint] viscous` and
//!   the workspace half-widths (`translation`, `rotation_deg`) must be ≥ 0:
//!   negative friction or inertia would feed energy into the robot, and a
//!   negative half-width is no box. Gravity, centres of mass, anchors and the
//!   home pose may be any numbers of that range.
//! - Stroke: `0 < min < max`.
//! - Axes: a given `u_axis` is normalized whatever its length (divided by
//!   its largest component first: `[1e-200, 1e-200, 0]` is the direction
//!   `[1, 1, 0]`); only an exact zero is refused. The default
//!   `normalize(ez × A)` is refused (the leg must give `u_axis`) only when
//!   `A` lies exactly on the z axis.
//! - Anchors: two legs whose base anchors `A`, or whose platform anchors `b`,
//!   are within [`ANCHOR_TOLERANCE`] of the spread of those six anchors (the
//!   largest distance between two of them) are refused: the robot's own
//!   length, so that the rule is the same in any units.
//! - `u0` switches to `ex` where `|s × ez| < 1e-6` (geometry.md): a sine of
//!   unit vectors, the same in any units.
//! - At home, in the order the models check a state: each leg's length must
//!   lie in its closed stroke `[min, max]`, then its U joint must not be
//!   singular (`|s × u| ≥ U_JOINT_MIN_SINE`); then the platform must be
//!   regular (`platform_rcond ≥ PLATFORM_MIN_RCOND`), see [`crate::limits`]
//!   (both measures the same in any units).
//!   A home out of stroke is reported at the stroke's key (the one written,
//!   default or override), the others at the leg's `u_axis` and at `home`.

use nalgebra::{Matrix3, SymmetricEigen};

use super::kind::{in_turn, joint_and_rod, pus_roots, rus_roots};
use super::read::Places;
use super::spanned::Source;
use super::vector::{cross, dot, norm, normalize, rotate, sub};
use super::{Geometry, GeometryError, LegKind};
use crate::limits::{
    CRANK_MIN_COSINE, PLATFORM_MIN_RCOND, RAIL_MIN_COSINE, U_JOINT_MIN_SINE, platform_radius,
    platform_rcond,
};
use crate::state::rpy_to_rotation;

/// How far each entry of an inertia tensor may be off, relative to itself:
/// half a unit in the sixth significant digit is at most 5e-6 of the number.
pub(super) const INERTIA_ROUNDING: f64 = 5e-6;

/// Two anchors closer than this times the spread of their six anchors are
/// one point.
pub(super) const ANCHOR_TOLERANCE: f64 = 1e-9;

/// The smallest and the largest magnitude of a nonzero number of the file
/// (a direction's components aside): see the module doc.
pub(super) const MAGNITUDE: [f64; 2] = [1e-50, 1e50];

/// A number the models can compute with: 0, or of magnitude within
/// [`MAGNITUDE`].
pub(super) fn magnitude(value: f64) -> Result<(), String> {
    let [small, large] = MAGNITUDE;
    let size = value.abs();
    if size == 0.0 || (small..=large).contains(&size) {
        Ok(())
    } else {
        Err(format!(
            "{value:e} is out of the range the models compute in: a number must be 0 or of \
             magnitude between {small:e} and {large:e} (products of a few must stay finite and \
             normal in f64)"
        ))
    }
}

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
    let excess = large - small - middle;
    let slack = rounding_slack(tensor);
    if !below(slack, excess) {
        return Ok(());
    }
    // Enough digits to show the excess, four at least.
    let digits = (large.abs() / excess).log10().ceil().clamp(3.0, 15.0) as usize;
    let [small, middle, large] = [small, middle, large].map(|m| format!("{m:.digits$e}"));
    let why = if moments[0] < 0.0 {
        format!("not positive semi-definite (principal moments {small}, {middle}, {large} kg m^2)")
    } else {
        format!(
            "principal moment {large} exceeds the sum of the other two {small} + {middle} kg m^2 \
             (each principal moment must be at most the sum of the other two)"
        )
    };
    impossible(format!(
        "{why}: the largest exceeds the sum of the other two by {excess:.3e} kg m^2, more than \
         the {slack:.3e} kg m^2 that rounding the file's numbers to six significant digits can explain"
    ))
}

/// How much rounding each entry by [`INERTIA_ROUNDING`] of itself can
/// move `λ3 − λ1 − λ2`: twice the ∞-norm of the entrywise bound on the
/// change of the second-moment tensor `tr(I)/2 − I`.
fn rounding_slack(tensor: &[[f64; 3]; 3]) -> f64 {
    let trace: f64 = (0..3).map(|k| tensor[k][k].abs()).sum();
    let products = (0..3)
        .map(|i| (0..3).filter(|&j| j != i).map(|j| tensor[i][j].abs()).sum())
        .fold(0.0f64, f64::max);
    INERTIA_ROUNDING * (trace + 2.0 * products)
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

/// A rod's or a crank's length: `> 0` (m).
pub(super) fn positive_length(length: &f64) -> Result<(), String> {
    if *length > 0.0 {
        Ok(())
    } else {
        Err(format!("impossible length {length} m: it must be > 0"))
    }
}

/// A RUS leg's `range_deg`: `min < max`, at most one turn wide.
pub(super) fn range_deg(&[min, max]: &[f64; 2]) -> Result<(), String> {
    if min < max && max - min <= 360.0 {
        Ok(())
    } else {
        Err(format!(
            "impossible range [{min}, {max}] deg: it must satisfy min < max <= min + 360"
        ))
    }
}

/// How far from orthogonal to `crank_axis` a unit `crank_zero` may be
/// (`|e1·s|`) and still be made exactly orthogonal (`legs.md`).
pub(super) const CRANK_ZERO_TOLERANCE: f64 = 1e-6;

/// `e1` made exactly orthogonal to the unit `s` (its component along `s`
/// removed, then normalised), refused beyond [`CRANK_ZERO_TOLERANCE`].
pub(super) fn crank_zero(s: [f64; 3], e1: [f64; 3]) -> Result<[f64; 3], String> {
    let along = dot(s, e1);
    if along.abs() > CRANK_ZERO_TOLERANCE {
        return Err(format!(
            "crank_zero is not orthogonal to crank_axis: |e1 . s| = {:.3e} > {CRANK_ZERO_TOLERANCE:e}",
            along.abs()
        ));
    }
    let orthogonal = [0, 1, 2].map(|k| e1[k] - along * s[k]);
    normalize(orthogonal, 0.0).ok_or_else(|| "crank_zero has no direction".to_string())
}

/// A PUS leg's default first U-joint axis `normalize(s × ez)`, refused for a
/// rail within 1e-6 of ±ez (`legs.md`).
pub(super) fn default_slider_u_axis(slide_axis: [f64; 3]) -> Result<[f64; 3], String> {
    normalize(cross(slide_axis, [0.0, 0.0, 1.0]), 1e-6).ok_or_else(|| {
        format!(
            "missing key `u_axis`: the rail {slide_axis:?} is within 1e-6 of the z axis, \
             where the default normalize(s x ez) has no direction"
        )
    })
}

/// A given `u_axis`, normalized: any length but zero.
pub(super) fn unit_axis(axis: [f64; 3]) -> Result<[f64; 3], String> {
    normalize(axis, 0.0).ok_or_else(|| {
        format!(
            "zero-length axis {axis:?}: a zero vector has no direction and cannot be normalized"
        )
    })
}

/// The default first U-joint axis `normalize(ez × A)`.
pub(super) fn default_u_axis(base: [f64; 3]) -> Result<[f64; 3], String> {
    normalize(cross([0.0, 0.0, 1.0], base), 0.0).ok_or_else(|| {
        format!(
            "missing key `u_axis`: the base anchor {base:?} lies on the z axis, \
             where the default normalize(ez x A) has no direction"
        )
    })
}

/// The home pose's S joint of leg `leg`.
fn home_tip(geometry: &Geometry, leg: usize) -> ([f64; 3], [f64; 3]) {
    let home = &geometry.home;
    let rotation = rpy_to_rotation(home.rpy_deg.map(f64::to_radians));
    let r = rotate(&rotation, geometry.legs[leg].platform);
    (r, [0, 1, 2].map(|k| home.position[k] + r[k]))
}

/// Each RUS and PUS leg's branch `σ` (`legs.md`): the file's, whose root
/// must lie in the stroke (range) at home, or the one root that does. A
/// home pose the rod cannot reach, or where both roots or neither lie
/// inside (no `branch` given), is refused.
pub(super) fn branches(
    geometry: &mut Geometry,
    places: &Places,
    source: &Source,
) -> Result<(), GeometryError> {
    for i in 0..6 {
        let (_, tip) = home_tip(geometry, i);
        let leg = &mut geometry.legs[i];
        let place = &places.legs[i];
        let [min, max] = leg.actuator.stroke;
        let (roots, branch, unit) = match &mut leg.kind {
            LegKind::Ups => continue,
            LegKind::Rus(rus) => (
                rus_roots(leg.base, rus, tip).map(|q| q.map(|q| in_turn(q, min))),
                &mut rus.branch,
                "deg",
            ),
            LegKind::Pus(pus) => (pus_roots(leg.base, pus, tip), &mut pus.branch, "m"),
        };
        let Some(roots) = roots else {
            return Err(source.refuse(
                &place.rod_length,
                format!(
                    "home pose out of reach: no position of leg {}'s actuator puts its rod's end \
                     at the S joint (the leg's closure has no root)",
                    i + 1
                ),
            ));
        };
        let shown = |q: f64| {
            if unit == "deg" {
                format!("{:.6} deg", q.to_degrees())
            } else {
                format!("{q:.6} m")
            }
        };
        let bounds = if unit == "deg" {
            format!("[{}, {}] deg", min.to_degrees(), max.to_degrees())
        } else {
            format!("[{min}, {max}] m")
        };
        let inside = roots.map(|q| !below(q, min) && !below(max, q));
        let outside = |which: &str| {
            source.refuse(
                &place.stroke,
                format!(
                    "home pose outside the stroke: leg {}'s {which} q1 = {} at home, outside {bounds}",
                    i + 1,
                    roots
                        .iter()
                        .map(|&q| shown(q))
                        .collect::<Vec<_>>()
                        .join(" or ")
                ),
            )
        };
        *branch = match (*branch, inside) {
            (b, _) if b != 0.0 => {
                if !inside[usize::from(b < 0.0)] {
                    let root = roots[usize::from(b < 0.0)];
                    return Err(source.refuse(
                        &place.stroke,
                        format!(
                            "home pose outside the stroke: leg {}'s branch {b} puts q1 at {} at home, outside {bounds}",
                            i + 1,
                            shown(root)
                        ),
                    ));
                }
                b
            }
            (_, [true, false]) => 1.0,
            (_, [false, true]) => -1.0,
            (_, [true, true]) => {
                return Err(source.refuse(
                    &place.entry,
                    format!(
                        "ambiguous branch: both roots of leg {}'s closure, q1 = {} (branch 1) and {} \
                         (branch -1), lie inside {bounds} at home; give `branch = 1` or `branch = -1`",
                        i + 1,
                        shown(roots[0]),
                        shown(roots[1])
                    ),
                ));
            }
            (_, [false, false]) => return Err(outside("roots")),
        };
    }
    Ok(())
}

/// The whole-robot rules: distinct anchors, and at home every leg in stroke
/// with a regular U joint, and a regular platform.
pub(super) fn at_home(
    geometry: &Geometry,
    places: &Places,
    source: &Source,
) -> Result<(), GeometryError> {
    let legs = geometry.legs.iter().zip(places.legs.iter()).enumerate();
    let spread = |anchors: [[f64; 3]; 6]| {
        let pairs = anchors
            .iter()
            .enumerate()
            .flat_map(|(i, a)| anchors[..i].iter().map(move |b| norm(sub(*a, *b))));
        pairs.fold(0.0f64, f64::max)
    };
    let spreads = [
        spread(geometry.legs.each_ref().map(|leg| leg.base)),
        spread(geometry.legs.each_ref().map(|leg| leg.platform)),
    ];
    for (i, (leg, place)) in legs.clone() {
        for (j, other) in geometry.legs.iter().enumerate().take(i) {
            for (what, mine, theirs, at, spread) in [
                ("base", leg.base, other.base, &place.base, spreads[0]),
                (
                    "platform",
                    leg.platform,
                    other.platform,
                    &place.platform,
                    spreads[1],
                ),
            ] {
                let distance = norm(sub(mine, theirs));
                let slider = |kind: &LegKind| matches!(kind, LegKind::Pus(_));
                let shared_rail = what == "base" && (slider(&leg.kind) || slider(&other.kind));
                if distance <= ANCHOR_TOLERANCE * spread && !shared_rail {
                    return Err(source.refuse(
                        at,
                        format!(
                            "coincident anchors: `legs[{}].{what}` is {distance:.3e} m from `legs[{}].{what}` \
                             (within {ANCHOR_TOLERANCE:e} of the {spread:.3e} m between the farthest two \
                             {what} anchors); two legs cannot share a joint",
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
        if !matches!(leg.kind, LegKind::Ups) {
            let (r, tip) = home_tip(geometry, i);
            let (q1, transmission) = match &leg.kind {
                LegKind::Rus(rus) => {
                    let roots = rus_roots(leg.base, rus, tip).unwrap_or([f64::NAN; 2]);
                    (roots[usize::from(rus.branch < 0.0)], rus.crank_axis)
                }
                LegKind::Pus(pus) => {
                    let roots = pus_roots(leg.base, pus, tip).unwrap_or([f64::NAN; 2]);
                    (roots[usize::from(pus.branch < 0.0)], pus.slide_axis)
                }
                LegKind::Ups => unreachable!("a U-P-S leg takes the other path"),
            };
            let (_, n) = joint_and_rod(leg.base, &leg.kind, q1, tip);
            let sine = norm(cross(leg.u_axis, n));
            if below(sine, U_JOINT_MIN_SINE) {
                return Err(source.refuse(
                    &place.u_axis,
                    format!(
                        "the rod of leg {} is parallel to its U joint's first axis at home: \
                         |s x n| = {sine:.3e} < {U_JOINT_MIN_SINE:e}, the U joint is singular",
                        i + 1
                    ),
                ));
            }
            let (cosine, limit, what) = match &leg.kind {
                LegKind::Rus(rus) => {
                    let e2 = cross(rus.crank_axis, rus.crank_zero);
                    let (c, s) = (q1.cos(), q1.sin());
                    let t = [0, 1, 2].map(|k| c * e2[k] - s * rus.crank_zero[k]);
                    (
                        dot(n, t).abs(),
                        CRANK_MIN_COSINE,
                        "lies in the plane of its crank and motor axis (|n . (s x e_c)|",
                    )
                }
                _ => (
                    dot(n, transmission).abs(),
                    RAIL_MIN_COSINE,
                    "is orthogonal to its rail (|n . s|",
                ),
            };
            if below(cosine, limit) {
                return Err(source.refuse(
                    &place.entry,
                    format!(
                        "leg {} is singular at home: its rod {what} = {cosine:.3e} < {limit:e}): \
                         the actuator cannot push the rod",
                        i + 1
                    ),
                ));
            }
            let moment = cross(r, n);
            *column = [n[0], n[1], n[2], moment[0], moment[1], moment[2]];
            continue;
        }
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
    let rcond = platform_rcond(&columns, platform_radius(geometry));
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
