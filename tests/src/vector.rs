//! Three-vectors and 3x3 matrices as plain arrays over any [`Real`].

use crate::dual::Real;

pub type V3<T> = [T; 3];
/// Row by row.
pub type M3<T> = [[T; 3]; 3];

pub fn lift<T: Real>(a: [f64; 3]) -> V3<T> {
    a.map(T::constant)
}

pub fn lift_matrix<T: Real>(m: [[f64; 3]; 3]) -> M3<T> {
    m.map(lift)
}

pub fn value<T: Real>(a: V3<T>) -> [f64; 3] {
    a.map(T::value)
}

pub fn add<T: Real>(a: V3<T>, b: V3<T>) -> V3<T> {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

pub fn sub<T: Real>(a: V3<T>, b: V3<T>) -> V3<T> {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

pub fn scale<T: Real>(k: T, a: V3<T>) -> V3<T> {
    [k * a[0], k * a[1], k * a[2]]
}

pub fn dot<T: Real>(a: V3<T>, b: V3<T>) -> T {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub fn cross<T: Real>(a: V3<T>, b: V3<T>) -> V3<T> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

pub fn norm<T: Real>(a: V3<T>) -> T {
    dot(a, a).sqrt()
}

pub fn normalize<T: Real>(a: V3<T>) -> V3<T> {
    let n = norm(a);
    [a[0] / n, a[1] / n, a[2] / n]
}

pub fn mat_vec<T: Real>(m: &M3<T>, a: V3<T>) -> V3<T> {
    [dot(m[0], a), dot(m[1], a), dot(m[2], a)]
}

/// The matrix whose columns are `c0, c1, c2`.
pub fn from_columns<T: Real>(c0: V3<T>, c1: V3<T>, c2: V3<T>) -> M3<T> {
    [
        [c0[0], c1[0], c2[0]],
        [c0[1], c1[1], c2[1]],
        [c0[2], c1[2], c2[2]],
    ]
}

pub fn transpose<T: Real>(m: &M3<T>) -> M3<T> {
    std::array::from_fn(|i| std::array::from_fn(|j| m[j][i]))
}

pub fn mat_mul<T: Real>(a: &M3<T>, b: &M3<T>) -> M3<T> {
    let bt = transpose(b);
    std::array::from_fn(|i| std::array::from_fn(|j| dot(a[i], bt[j])))
}

/// `Q I Qᵀ`: a body's inertia tensor, given in its own axes `Q`, in F0.
pub fn rotate_inertia<T: Real>(q: &M3<T>, inertia: &M3<T>) -> M3<T> {
    mat_mul(&mat_mul(q, inertia), &transpose(q))
}
