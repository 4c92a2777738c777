//! Fixed-size 3-vectors over a [`Scalar`], and their products with the geometry's numbers.
//!
//! A product with a constant skips the constant's zeros and never multiplies
//! by ±1, so a zero of this robot costs nothing, over `f64` as over graph nodes.

use super::Scalar;

pub type Vec3<S> = [S; 3];

pub fn zero<S: Scalar>() -> S {
    S::constant(0.0)
}

/// `Σ k x` over the terms whose constant `k` is not zero (`0` if none is).
pub fn combo<S: Scalar>(terms: impl IntoIterator<Item = (f64, S)>) -> S {
    let mut sum: Option<S> = None;
    for (k, x) in terms {
        if k == 0.0 {
            continue;
        }
        sum = Some(match sum {
            None => scaled(k, x),
            Some(s) if k == -1.0 => s - x,
            Some(s) => s + scaled(k, x),
        });
    }
    sum.unwrap_or_else(zero)
}

/// `k x`, without a product for `k = ±1`.
pub fn scaled<S: Scalar>(k: f64, x: S) -> S {
    if k == 1.0 {
        x
    } else if k == -1.0 {
        -x
    } else {
        S::constant(k) * x
    }
}

/// `c + k x`, without the terms that vanish.
pub fn affine<S: Scalar>(c: f64, k: f64, x: S) -> S {
    if c == 0.0 {
        scaled(k, x)
    } else if k == 0.0 {
        S::constant(c)
    } else {
        S::constant(c) + scaled(k, x)
    }
}

pub fn add<S: Scalar>(a: Vec3<S>, b: Vec3<S>) -> Vec3<S> {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

pub fn sub<S: Scalar>(a: Vec3<S>, b: Vec3<S>) -> Vec3<S> {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

pub fn scale<S: Scalar>(k: S, v: Vec3<S>) -> Vec3<S> {
    [k * v[0], k * v[1], k * v[2]]
}

pub fn dot<S: Scalar>(a: Vec3<S>, b: Vec3<S>) -> S {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub fn cross<S: Scalar>(a: Vec3<S>, b: Vec3<S>) -> Vec3<S> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// `k · v` for a constant `k`.
pub fn dot_k<S: Scalar>(k: [f64; 3], v: Vec3<S>) -> S {
    combo([(k[0], v[0]), (k[1], v[1]), (k[2], v[2])])
}

/// `k v` for a constant `k`.
pub fn scale_k<S: Scalar>(k: f64, v: Vec3<S>) -> Vec3<S> {
    v.map(|x| combo([(k, x)]))
}

/// `v × k` for a constant `k`.
pub fn cross_k<S: Scalar>(v: Vec3<S>, k: [f64; 3]) -> Vec3<S> {
    [
        combo([(k[2], v[1]), (-k[1], v[2])]),
        combo([(k[0], v[2]), (-k[2], v[0])]),
        combo([(k[1], v[0]), (-k[0], v[1])]),
    ]
}

/// `k × v` for a constant `k`.
pub fn k_cross<S: Scalar>(k: [f64; 3], v: Vec3<S>) -> Vec3<S> {
    [
        combo([(k[1], v[2]), (-k[2], v[1])]),
        combo([(k[2], v[0]), (-k[0], v[2])]),
        combo([(k[0], v[1]), (-k[1], v[0])]),
    ]
}

/// `m v` for a constant matrix `m`.
pub fn mat_k<S: Scalar>(m: &[[f64; 3]; 3], v: Vec3<S>) -> Vec3<S> {
    m.map(|row| dot_k(row, v))
}

/// `R v` (`R` row by row).
pub fn rotate<S: Scalar>(r: &[[S; 3]; 3], v: Vec3<S>) -> Vec3<S> {
    r.map(|row| dot(row, v))
}

/// `Rᵀ v` (`R` row by row).
pub fn rotate_back<S: Scalar>(r: &[[S; 3]; 3], v: Vec3<S>) -> Vec3<S> {
    std::array::from_fn(|i| r[0][i] * v[0] + r[1][i] * v[1] + r[2][i] * v[2])
}

/// `R k` for a constant `k` (a point of the platform into F0).
pub fn rotate_k<S: Scalar>(r: &[[S; 3]; 3], k: [f64; 3]) -> Vec3<S> {
    r.map(|row| combo([(k[0], row[0]), (k[1], row[1]), (k[2], row[2])]))
}
