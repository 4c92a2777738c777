//! The few SO(3) maps the simulation needs: exp, log, the inverse of its differential.

use nalgebra::{Matrix3, Vector3};

/// `[[f64; 3]; 3]` (row by row, as the state types store `R`) as a matrix.
pub fn matrix(rows: &[[f64; 3]; 3]) -> Matrix3<f64> {
    Matrix3::from_fn(|i, j| rows[i][j])
}

/// A matrix back to rows.
pub fn rows(m: &Matrix3<f64>) -> [[f64; 3]; 3] {
    std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]))
}

/// `exp([θ]×)`, the rotation by `|θ|` about `θ` (Rodrigues).
pub fn exp(theta: &Vector3<f64>) -> Matrix3<f64> {
    *nalgebra::Rotation3::new(*theta).matrix()
}

/// The rotation vector `θ` with `exp([θ]×) = r`, `|θ| ≤ π`.
///
/// Written from the skew part (`sin|θ| · axis`) and the trace, so that a
/// tiny rotation keeps its full relative precision (an `acos` of the trace
/// alone would lose half the digits, and the simulation measures errors
/// down to 1e-12 rad).
pub fn log(r: &Matrix3<f64>) -> Vector3<f64> {
    let skew = Vector3::new(
        r[(2, 1)] - r[(1, 2)],
        r[(0, 2)] - r[(2, 0)],
        r[(1, 0)] - r[(0, 1)],
    ) / 2.0;
    let sine = skew.norm();
    let cosine = (r.trace() - 1.0) / 2.0;
    let angle = sine.atan2(cosine);
    if sine < 1e-6 && cosine > 0.0 {
        // θ / sin θ = 1 + θ²/6 + O(θ⁴): exact to f64 below 1e-6.
        skew * (1.0 + angle * angle / 6.0)
    } else if sine < 1e-6 {
        // Near a half turn the skew part vanishes: the axis is the column
        // of `r + I` with the largest norm.
        let sym = r + Matrix3::identity();
        let column = (0..3)
            .map(|j| sym.column(j).into_owned())
            .max_by(|a, b| a.norm().total_cmp(&b.norm()))
            .unwrap_or_else(Vector3::zeros);
        column.normalize() * angle
    } else {
        skew * (angle / sine)
    }
}

/// `dexp⁻¹_θ(ω)`: the rate `θ̇` of the rotation vector `θ` of
/// `R = exp([θ]×) R₀` when `R` turns at the angular velocity `ω` (in F0):
/// `θ̇ = ω − ½ θ×ω + c(|θ|) θ×(θ×ω)` with `c(x) = (1 − (x/2) cot(x/2)) / x²`.
pub fn dexp_inv(theta: &Vector3<f64>, omega: &Vector3<f64>) -> Vector3<f64> {
    let x2 = theta.norm_squared();
    let c = if x2 < 1e-6 {
        // Series: 1/12 + x²/720 + O(x⁴), exact to f64 here.
        1.0 / 12.0 + x2 / 720.0
    } else {
        let x = x2.sqrt();
        (1.0 - (x / 2.0) / (x / 2.0).tan()) / x2
    };
    let cross = theta.cross(omega);
    omega - cross / 2.0 + theta.cross(&cross) * c
}

/// One Newton step of the polar decomposition, `R (3I − RᵀR) / 2`: takes a
/// matrix within `ε` of a rotation to within `O(ε²)`, so the roundoff of a
/// long product of exponentials does not accumulate.
pub fn reorthonormalize(r: &Matrix3<f64>) -> Matrix3<f64> {
    r * (Matrix3::identity() * 3.0 - r.transpose() * r) / 2.0
}

/// Roll, pitch, yaw of `R = Rz(yaw) · Ry(pitch) · Rx(roll)` (radians),
/// for `|pitch| < 90°`.
pub fn rpy(r: &Matrix3<f64>) -> [f64; 3] {
    let pitch = (-r[(2, 0)]).clamp(-1.0, 1.0).asin();
    [
        r[(2, 1)].atan2(r[(2, 2)]),
        pitch,
        r[(1, 0)].atan2(r[(0, 0)]),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_inverts_exp_from_tiny_to_large_angles() {
        for scale in [1e-13, 1e-7, 1e-3, 0.5, 3.0] {
            let theta = Vector3::new(0.3, -0.5, 0.8).normalize() * scale;
            let back = log(&exp(&theta));
            assert!(
                (back - theta).norm() <= 1e-15 * scale.max(1.0) + 1e-15 * scale,
                "{scale}: {back:?} vs {theta:?}"
            );
        }
    }

    #[test]
    fn dexp_inv_is_the_rate_of_the_rotation_vector() {
        // R(t) = exp(θ(t)) R₀ with θ(t) = θ + t·θ̇: its ω is
        // vee(Ṙ Rᵀ); dexp⁻¹ must give θ̇ back.
        let theta = Vector3::new(0.4, -0.2, 0.7);
        let rate = Vector3::new(-0.3, 0.9, 0.2);
        let h = 1e-6;
        let ahead = exp(&(theta + rate * h));
        let behind = exp(&(theta - rate * h));
        let derivative = (ahead - behind) / (2.0 * h);
        let w = derivative * exp(&theta).transpose();
        let omega = Vector3::new(w[(2, 1)], w[(0, 2)], w[(1, 0)]);
        let back = dexp_inv(&theta, &omega);
        assert!((back - rate).norm() < 1e-8, "{back:?} vs {rate:?}");
    }

    #[test]
    fn rpy_inverts_the_state_convention() {
        let angles = [0.1, -0.2, 0.3];
        let r = matrix(&crate::state::rpy_to_rotation(angles));
        let back = rpy(&r);
        for k in 0..3 {
            assert!((back[k] - angles[k]).abs() < 1e-15);
        }
    }

    #[test]
    fn reorthonormalize_squares_the_deviation() {
        let r = exp(&Vector3::new(0.2, 0.1, -0.4)) * (1.0 + 1e-8);
        // Element by element: a NaN fails both (nalgebra's `max` drops it).
        let deviation = |m: &Matrix3<f64>| m.transpose() * m - Matrix3::identity();
        assert!(deviation(&r).iter().any(|x| x.abs() > 1e-8));
        let back = reorthonormalize(&r);
        assert!(deviation(&back).iter().all(|x| x.abs() < 1e-15));
    }
}
