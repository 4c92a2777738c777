//! The search for a physically possible witness: Douglas-Rachford splitting between the base values' affine set and the bodies' cones.
//!
//! The standard sets with the given base values are an affine set
//! (`C χ = values`); the physically possible ones a product of convex
//! cones (each body's pseudo-inertia positive semidefinite, each friction
//! and actuator inertia ≥ 0). Their intersection is searched for from the
//! simple witness by alternating the two projections, least squares onto
//! the affine set and, onto the cones, each pseudo-inertia's negative
//! eigenvalues and each negative friction clamped, with Douglas-Rachford's
//! (ADMM's) running correction: on the examples it needs 7 to 306
//! projections where Dykstra's needs 435 to over 10,000 (tests). It stops at
//! the first affine iterate that `impossible_part` and the base residual
//! accept, so a flaw of the iteration cannot make a false witness.
//! [`search_within`] is the same with each base value free in a box (its
//! estimate ± 3σ).
//!
//! Both projections are orthogonal in one metric, in which every body is
//! scaled by its file's mass `m0` and radius of gyration `l0`
//! (`S P S`, `S = diag(1/l0, 1/l0, 1/l0, 1)/√m0`, a congruence, which keeps
//! semidefiniteness) and every friction by its own size: the same robot in
//! other units is the same problem, number for number.

use nalgebra::{DMatrix, DVector, Matrix3, Matrix4};

use super::impossible_part;
use crate::geometry::Geometry;
use crate::parameters::{Base, COUNT, PER_LEG, Standard};

/// The most projections tried: the examples' searches that succeed take
/// at most 306 (tests); one that has not succeeded by this is reported
/// undecided.
pub const MAX_ITERATIONS: usize = 2_000;

/// A base residual, relative to the base parameter's size
/// ([`has_values`]), up to which a witness has the given base values.
const RESIDUAL: f64 = 1e-9;

/// How far inside the cones the projections aim, in the scaled
/// coordinates (a body the file's size has a pseudo-inertia of trace 2):
/// the affine iterates then enter the cones themselves, at the rate the
/// gap closes, instead of creeping up on their boundary.
const MARGIN: f64 = 1e-6;

/// A friction this far below zero, relative to its own size, after the
/// final affine projection is zero rounded.
const FRICTION_ROUNDING: f64 = 1e-12;

/// A witness found by the search, and after how many projections (0: the
/// simple witness served).
#[derive(Clone, Debug, PartialEq)]
pub struct Found {
    pub witness: Standard,
    pub iterations: usize,
}

/// Where each body's ten start in the standard order: the platform, then
/// each leg's first body and its rod.
fn body_offsets() -> impl Iterator<Item = usize> {
    std::iter::once(0).chain((0..6).flat_map(|i| [10 + i * PER_LEG, 20 + i * PER_LEG]))
}

/// The standard indices of the legs' friction and actuator inertias.
fn friction_indices() -> impl Iterator<Item = usize> {
    (0..6).flat_map(|i| (30 + i * PER_LEG)..(35 + i * PER_LEG))
}

/// The scaled coordinates: per body its offset and `(m0, l0)`, per
/// friction its index and size.
struct Coordinates {
    bodies: Vec<(usize, f64, f64)>,
    frictions: Vec<(usize, f64)>,
}

impl Coordinates {
    /// Scales from the file's bodies (a body with no mass or no inertia in
    /// the file takes the robot's: its total mass, its bodies' overall
    /// radius of gyration) and from each friction's file value or,
    /// for a zero in the file, from the base values it enters.
    fn new(geometry: &Geometry, base: &Base, values: &[f64]) -> Coordinates {
        let file = Standard::of(geometry).values();
        let sizes: Vec<(usize, f64, f64)> = body_offsets()
            .map(|at| {
                let ten: [f64; 10] = std::array::from_fn(|k| file[at + k]);
                let (sigma, _, m) = blocks(&ten);
                (at, m, sigma.trace())
            })
            .collect();
        let good = |x: f64| x.is_finite() && x > 0.0;
        let total_mass: f64 = sizes.iter().map(|s| s.1).filter(|&m| good(m)).sum();
        let total_trace: f64 = sizes.iter().map(|s| s.2).filter(|&t| good(t)).sum();
        let robot_mass = if good(total_mass) { total_mass } else { 1.0 };
        let robot_length = if good(total_trace / robot_mass) {
            (total_trace / robot_mass).sqrt()
        } else {
            1.0
        };
        let bodies = sizes
            .iter()
            .map(|&(at, m, trace)| {
                let m0 = if good(m) { m } else { robot_mass };
                let l0 = if good(m) && good(trace) {
                    (trace / m).sqrt()
                } else {
                    robot_length
                };
                (at, m0, l0)
            })
            .collect();
        let frictions = friction_indices()
            .map(|j| {
                let entered = base
                    .combinations
                    .iter()
                    .zip(values)
                    .flat_map(|(c, &v)| c.iter().filter(move |t| t.0 == j).map(move |t| v / t.1))
                    .map(f64::abs)
                    .filter(|&x| good(x))
                    .fold(0.0, f64::max);
                let size = if good(file[j].abs()) {
                    file[j].abs()
                } else if good(entered) {
                    entered
                } else {
                    1.0
                };
                (j, size)
            })
            .collect();
        Coordinates { bodies, frictions }
    }

    /// The scaled coordinates of standard values `chi`: per body the
    /// scaled pseudo-inertia's upper triangle (off-diagonal entries by √2,
    /// so that the Euclidean norm is the Frobenius one), per friction its
    /// value over its size.
    fn scaled(&self, chi: &[f64]) -> DVector<f64> {
        let mut y = DVector::zeros(COUNT);
        for &(at, m0, l0) in &self.bodies {
            let ten: [f64; 10] = std::array::from_fn(|k| chi[at + k]);
            let p = pseudo_inertia(&ten, m0, l0);
            for (k, (i, l)) in UPPER.iter().enumerate() {
                let weight = if i == l {
                    1.0
                } else {
                    std::f64::consts::SQRT_2
                };
                y[at + k] = weight * p[(*i, *l)];
            }
        }
        for &(j, size) in &self.frictions {
            y[j] = chi[j] / size;
        }
        y
    }

    /// The standard values of scaled coordinates `y` (the inverse of
    /// [`Coordinates::scaled`]).
    fn standard(&self, y: &DVector<f64>) -> [f64; COUNT] {
        let mut chi = [0.0; COUNT];
        for &(at, m0, l0) in &self.bodies {
            let ten = ten_of(&matrix(y, at), m0, l0);
            chi[at..at + 10].copy_from_slice(&ten);
        }
        for &(j, size) in &self.frictions {
            chi[j] = y[j] * size;
        }
        chi
    }

    /// The nearest point of the cones, [`MARGIN`] inside: each body's
    /// scaled pseudo-inertia with its eigenvalues under the margin raised
    /// to it, each friction under it likewise.
    fn onto_cones(&self, y: &DVector<f64>) -> DVector<f64> {
        let mut x = y.clone();
        for &(at, _, _) in &self.bodies {
            let mut eigen = matrix(y, at).symmetric_eigen();
            eigen.eigenvalues.apply(|e| *e = e.max(MARGIN));
            let p = eigen.recompose();
            for (k, (i, l)) in UPPER.iter().enumerate() {
                let weight = if i == l {
                    1.0
                } else {
                    std::f64::consts::SQRT_2
                };
                x[at + k] = weight * 0.5 * (p[(*i, *l)] + p[(*l, *i)]);
            }
        }
        for &(j, _) in &self.frictions {
            x[j] = x[j].max(MARGIN);
        }
        x
    }
}

/// The scaled pseudo-inertia's entries in the coordinates' order:
/// the diagonal, then the upper triangle by rows.
const UPPER: [(usize, usize); 10] = [
    (0, 0),
    (1, 1),
    (2, 2),
    (3, 3),
    (0, 1),
    (0, 2),
    (1, 2),
    (0, 3),
    (1, 3),
    (2, 3),
];

/// `Σ = ½ tr(J) 1 − J`, `MS` and `M` of a body's ten.
fn blocks(ten: &[f64; 10]) -> (Matrix3<f64>, nalgebra::Vector3<f64>, f64) {
    let body = crate::parameters::Inertial(*ten);
    let j = body.tensor();
    (
        Matrix3::identity() * (0.5 * j.trace()) - j,
        body.first_moment(),
        body.mass(),
    )
}

/// `S P S` of a body's ten, `S = diag(1/l0, 1/l0, 1/l0, 1)/√m0`.
fn pseudo_inertia(ten: &[f64; 10], m0: f64, l0: f64) -> Matrix4<f64> {
    let (sigma, h, m) = blocks(ten);
    let mut p = Matrix4::zeros();
    p.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(sigma / (m0 * l0 * l0)));
    p.fixed_view_mut::<3, 1>(0, 3).copy_from(&(h / (m0 * l0)));
    p.fixed_view_mut::<1, 3>(3, 0)
        .copy_from(&(h / (m0 * l0)).transpose());
    p[(3, 3)] = m / m0;
    p
}

/// A body's ten from its scaled pseudo-inertia (`J = tr(Σ) 1 − Σ`, as
/// `tr Σ = ½ tr J`).
fn ten_of(p: &Matrix4<f64>, m0: f64, l0: f64) -> [f64; 10] {
    let sigma = p.fixed_view::<3, 3>(0, 0) * (m0 * l0 * l0);
    let j = Matrix3::identity() * sigma.trace() - sigma;
    let h = p.fixed_view::<3, 1>(0, 3) * (m0 * l0);
    [
        j[(0, 0)],
        j[(0, 1)],
        j[(0, 2)],
        j[(1, 1)],
        j[(1, 2)],
        j[(2, 2)],
        h[0],
        h[1],
        h[2],
        p[(3, 3)] * m0,
    ]
}

/// The scaled pseudo-inertia of the body whose coordinates start at `at`.
fn matrix(y: &DVector<f64>, at: usize) -> Matrix4<f64> {
    let mut p = Matrix4::zeros();
    for (k, &(i, l)) in UPPER.iter().enumerate() {
        let weight = if i == l {
            1.0
        } else {
            std::f64::consts::SQRT_2
        };
        p[(i, l)] = y[at + k] / weight;
        p[(l, i)] = p[(i, l)];
    }
    p
}

/// The affine set `D y = v` in the scaled coordinates, as `Qᵀ y = w` with
/// `Dᵀ = Q R` (Q's columns orthonormal): the nearest point of it is
/// `y − Q (Qᵀ y − w)`.
struct Affine {
    q: DMatrix<f64>,
    r: DMatrix<f64>,
    w: DVector<f64>,
}

/// `D`, the base combinations in the scaled coordinates, each row scaled
/// to unit norm, and the rows' norms.
fn scaled_combinations(base: &Base, coordinates: &Coordinates) -> Option<(DMatrix<f64>, Vec<f64>)> {
    // Column i of D is C applied to the standard values of the i-th unit
    // coordinate (the map is linear).
    let mut d = DMatrix::<f64>::zeros(base.len(), COUNT);
    for i in 0..COUNT {
        let mut unit = DVector::zeros(COUNT);
        unit[i] = 1.0;
        let chi = coordinates.standard(&unit);
        for (k, combination) in base.combinations.iter().enumerate() {
            d[(k, i)] = combination.iter().map(|&(j, beta)| beta * chi[j]).sum();
        }
    }
    let mut sizes = Vec::with_capacity(base.len());
    for k in 0..base.len() {
        let norm: f64 = d.row(k).norm();
        if !(norm.is_finite() && norm > 0.0) {
            return None;
        }
        sizes.push(norm);
        d.row_mut(k).scale_mut(1.0 / norm);
    }
    Some((d, sizes))
}

impl Affine {
    /// `D y = v` for the values `values` of base parameters whose rows of
    /// `D` were scaled by `1 / sizes`.
    fn new(d: &DMatrix<f64>, sizes: &[f64], values: &[f64]) -> Option<Affine> {
        let qr = d.transpose().qr();
        let (q, r) = (qr.q(), qr.r());
        let w = Affine::solve(&r, sizes, values)?;
        Some(Affine { q, r, w })
    }

    /// `w = R⁻ᵀ v`, `v` the values over their sizes.
    fn solve(r: &DMatrix<f64>, sizes: &[f64], values: &[f64]) -> Option<DVector<f64>> {
        let v = DVector::from_iterator(values.len(), values.iter().zip(sizes).map(|(v, n)| v / n));
        r.transpose().solve_lower_triangular(&v)
    }

    /// The nearest point to `y` of the parallel affine set of other
    /// `values`.
    fn project_to(&self, y: &DVector<f64>, sizes: &[f64], values: &[f64]) -> Option<DVector<f64>> {
        let w = Affine::solve(&self.r, sizes, values)?;
        Some(y - &self.q * (self.q.tr_mul(y) - w))
    }

    fn project(&self, y: &DVector<f64>) -> DVector<f64> {
        y - &self.q * (self.q.tr_mul(y) - &self.w)
    }
}

/// Whether `chi`'s base values are within `allowance` of `values`: each
/// base parameter to its allowance and [`RESIDUAL`] of its size, the larger
/// of its value and `sizes`' (the file's size of it: a value of zero has
/// one too).
fn has_values(
    base: &Base,
    values: &[f64],
    allowance: &[f64],
    sizes: &[f64],
    chi: &[f64; COUNT],
) -> bool {
    (0..base.len()).all(|k| {
        let sum: f64 = base.combinations[k]
            .iter()
            .map(|&(j, beta)| beta * chi[j])
            .sum();
        let value = values[k];
        (sum - value).abs() <= allowance[k] + RESIDUAL * value.abs().max(sizes[k])
    })
}

/// A physically possible standard set of `geometry` whose base parameters
/// `base` are `values`: the simple [`witness`](super::witness) if it is
/// possible, else the first affine iterate of the projections that is,
/// within [`MAX_ITERATIONS`]. `None` when none was found (one may still
/// exist).
pub fn search(geometry: &Geometry, base: &Base, values: &[f64]) -> Option<Found> {
    let start = super::witness(geometry, base, values);
    if impossible_part(geometry, &start).is_none() {
        return Some(Found {
            witness: start,
            iterations: 0,
        });
    }
    let coordinates = Coordinates::new(geometry, base, values);
    let (d, sizes) = scaled_combinations(base, &coordinates)?;
    let affine = Affine::new(&d, &sizes, values)?;
    let exact = vec![0.0; values.len()];
    douglas_rachford(
        geometry,
        &coordinates,
        coordinates.scaled(&start.values()),
        |y| affine.project(y),
        |y| coordinates.onto_cones(y),
        |y| y.clone(),
        |chi| has_values(base, values, &exact, &sizes, chi),
    )
}

/// A physically possible standard set of `geometry` whose base parameters
/// `base` are each within `allowance` (≥ 0) of `values`, searched for as
/// [`search`] does with the base values free in their boxes: coordinates
/// `t` (the base values over their sizes) appended to the standard ones,
/// the affine set `D y = t`, the boxes joined to the cones.
pub fn search_within(
    geometry: &Geometry,
    base: &Base,
    values: &[f64],
    allowance: &[f64],
) -> Option<Found> {
    let b = base.len();
    let start = super::witness(geometry, base, values);
    let coordinates = Coordinates::new(geometry, base, values);
    let (d, sizes) = scaled_combinations(base, &coordinates)?;
    let exact = Affine::new(&d, &sizes, values)?;
    let mut lifted = DMatrix::<f64>::zeros(b, COUNT + b);
    lifted.view_mut((0, 0), (b, COUNT)).copy_from(&d);
    lifted
        .view_mut((0, COUNT), (b, b))
        .copy_from(&(-DMatrix::<f64>::identity(b, b)));
    let q = lifted.transpose().qr().q();
    let bounds: Vec<(f64, f64)> = (0..b)
        .map(|k| {
            let allowed = allowance[k].max(0.0);
            (
                (values[k] - allowed) / sizes[k],
                (values[k] + allowed) / sizes[k],
            )
        })
        .collect();
    let mut z = DVector::zeros(COUNT + b);
    z.rows_mut(0, COUNT)
        .copy_from(&coordinates.scaled(&start.values()));
    for k in 0..b {
        z[COUNT + k] = values[k] / sizes[k];
    }
    douglas_rachford(
        geometry,
        &coordinates,
        z,
        |y| y - &q * q.tr_mul(y),
        |y| {
            let mut x = y.clone();
            x.rows_mut(0, COUNT)
                .copy_from(&coordinates.onto_cones(&y.rows(0, COUNT).into_owned()));
            for (k, &(low, high)) in bounds.iter().enumerate() {
                x[COUNT + k] = y[COUNT + k].clamp(low, high);
            }
            x
        },
        // `D y = t` with `t` a little outside its box (the cones' margin
        // against a box of no width): the nearest `y` with `t` clamped.
        |y| {
            let t: Vec<f64> = (0..b)
                .map(|k| y[COUNT + k].clamp(bounds[k].0, bounds[k].1) * sizes[k])
                .collect();
            let standard = y.rows(0, COUNT).into_owned();
            exact.project_to(&standard, &sizes, &t).unwrap_or(standard)
        },
        |chi| has_values(base, values, allowance, &sizes, chi),
    )
}

/// Douglas-Rachford splitting (ADMM's form) from `z`: `y` on the affine
/// set, `z` on the other, `u` their running disagreement. With a witness,
/// `y` enters the cones; without one, `u` grows by the sets' distance each
/// step. The first `candidate` of a `y` (its standard coordinates) that is
/// possible and `accept`ed is the witness.
fn douglas_rachford(
    geometry: &Geometry,
    coordinates: &Coordinates,
    mut z: DVector<f64>,
    onto_affine: impl Fn(&DVector<f64>) -> DVector<f64>,
    onto_sets: impl Fn(&DVector<f64>) -> DVector<f64>,
    candidate: impl Fn(&DVector<f64>) -> DVector<f64>,
    accept: impl Fn(&[f64; COUNT]) -> bool,
) -> Option<Found> {
    let mut u = DVector::zeros(z.len());
    for iteration in 1..=MAX_ITERATIONS {
        let y = onto_affine(&(&z - &u));
        z = onto_sets(&(&y + &u));
        u += &y - &z;
        if !u.iter().all(|x| x.is_finite()) {
            return None;
        }
        let mut chi = coordinates.standard(&candidate(&y));
        for &(j, size) in &coordinates.frictions {
            if chi[j] < 0.0 && chi[j] >= -FRICTION_ROUNDING * size {
                chi[j] = 0.0;
            }
        }
        if impossible_part(geometry, &Standard::from_values(&chi)).is_none() && accept(&chi) {
            return Some(Found {
                witness: Standard::from_values(&chi),
                iterations: iteration,
            });
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parameters::{Inertial, possible};

    fn sample() -> (Geometry, Base) {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../geometries/sample.toml");
        let geometry = Geometry::from_path(path).expect("the sample");
        let base = Base::of(&geometry, 1).expect("base parameters");
        (geometry, base)
    }

    /// The scaled coordinates are the standard values, exactly invertibly;
    /// their norm of a body is its scaled pseudo-inertia's Frobenius norm.
    #[test]
    fn the_coordinates_invert_and_measure_frobenius() {
        let (geometry, base) = sample();
        let chi = Standard::of(&geometry).values();
        let coordinates =
            Coordinates::new(&geometry, &base, &base.values(&Standard::of(&geometry)));
        let y = coordinates.scaled(&chi);
        // Compared in the scaled coordinates, which have no units.
        let again = coordinates.scaled(&coordinates.standard(&y));
        assert!((&again - &y).amax() <= 1e-14 * y.amax(), "{again} {y}");
        let (at, m0, l0) = coordinates.bodies[0];
        let ten: [f64; 10] = std::array::from_fn(|k| chi[at + k]);
        let frobenius = pseudo_inertia(&ten, m0, l0).norm();
        assert!((y.rows(at, 10).norm() - frobenius).abs() <= 1e-14 * frobenius);
        // The file's platform, scaled by its own mass and radius of
        // gyration: a mass of 1 and a Σ of trace 1.
        let p = pseudo_inertia(&ten, m0, l0);
        assert!((p[(3, 3)] - 1.0).abs() < 1e-15);
        assert!((p.fixed_view::<3, 3>(0, 0).trace() - 1.0).abs() < 1e-15);
    }

    /// The cones' projection makes an impossible body possible and leaves
    /// one well inside alone.
    #[test]
    fn the_cone_projection_clamps_only_what_is_impossible() {
        let (geometry, base) = sample();
        let file = Standard::of(&geometry);
        let coordinates = Coordinates::new(&geometry, &base, &base.values(&file));
        let mut chi = file.values();
        chi[9] = -3.0; // the platform's mass
        chi[30] = -1.0; // leg 1's actuator inertia
        let projected = coordinates.standard(&coordinates.onto_cones(&coordinates.scaled(&chi)));
        let standard = Standard::from_values(&projected);
        assert!(!possible(&Inertial(std::array::from_fn(|k| chi[k]))));
        assert!(possible(&standard.platform));
        assert!(standard.legs[0].friction[0] > 0.0);
        // Leg 1's bodies (10..30) untouched, in the scaled coordinates.
        let (before, after) = (coordinates.scaled(&chi), coordinates.scaled(&projected));
        let (a, b) = (after.rows(10, 20), before.rows(10, 20));
        assert!((a - b).amax() <= 1e-12 * b.amax(), "{a} {b}");
    }
}
