//! The few 3-vector operations the reader needs, on plain arrays.

pub(super) fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

pub(super) fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub(super) fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// `|a|`, without overflow for huge components.
pub(super) fn norm(a: [f64; 3]) -> f64 {
    let scale = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if scale == 0.0 || !scale.is_finite() {
        return scale;
    }
    let b = a.map(|x| x / scale);
    scale * dot(b, b).sqrt()
}

/// `a / |a|`, or `None` when `|a| < min_norm` (or `a` is zero or not
/// finite). Divided by its largest component first, so that the length
/// of `a` does not matter: `[1e-200, 1e-200, 0]` and a subnormal vector
/// normalise as well as `[1, 1, 0]`.
pub(super) fn normalize(a: [f64; 3], min_norm: f64) -> Option<[f64; 3]> {
    let scale = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if scale == 0.0 || !scale.is_finite() {
        return None;
    }
    let b = a.map(|x| x / scale);
    let n = dot(b, b).sqrt();
    (scale * n >= min_norm).then(|| b.map(|x| x / n))
}

/// `R b` for a rotation given row by row.
pub(super) fn rotate(r: &[[f64; 3]; 3], b: [f64; 3]) -> [f64; 3] {
    r.map(|row| dot(row, b))
}
