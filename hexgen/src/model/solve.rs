//! Straight-line 6x6 solvers: Householder QR (IDM) and LDLᵀ (DDM).
//!
//! No pivoting and no branch on the data: the same operations run for every
//! state, so they unroll into the expression graph.

use super::Scalar;

type Vec6<S> = [S; 6];

/// The Householder QR factorisation of a 6x6 `M` (by its columns), as
/// the reflections left it: `H_4 ⋯ H_0 M = R`.
struct Householder<S> {
    /// Column `k` holds `R_jk` above the diagonal (`j < k`) and, for
    /// `k < 5`, the reflection's `v` from the diagonal down; `a[5][5] = R_55`.
    a: [Vec6<S>; 6],
    /// `s_k = −R_kk`.
    pivot: [S; 5],
    /// `1 / (s_k v_k)`: `H_k c = c − v (v · c) / (s_k v_k)`.
    inv: [S; 5],
    /// `|R_kk|`.
    size: [S; 6],
}

impl<S: Scalar> Householder<S> {
    /// Factors the matrix of `columns`, reflecting each of `along` as the
    /// columns right of the diagonal are (a right-hand side: `Qᵀ b`).
    ///
    /// Each reflection `H = I − v vᵀ / (s v_k)`, `v = x + s e_k`, `s = ±‖x‖`
    /// with the sign of `x_k` (no cancellation in `v_k`), maps the column's
    /// lower part `x` to `−s e_k`: `|R_kk| = ‖x‖`, the numbers `limits::
    /// platform_rcond` takes (nalgebra's QR is Householder too). It costs
    /// about two thirds of modified Gram-Schmidt's operations, as the
    /// columns shrink.
    fn new(columns: [Vec6<S>; 6], along: &mut [Vec6<S>]) -> Self {
        let mut a = columns;
        let zero = S::constant(0.0);
        let mut pivot = [zero; 5];
        let mut inv = [zero; 5];
        let mut size = [zero; 6];
        for k in 0..5 {
            let (done, rest) = a.split_at_mut(k + 1);
            let x = &mut done[k];
            let norm = (k + 1..6).fold(x[k] * x[k], |s, i| s + x[i] * x[i]).sqrt();
            let s = norm.copysign(x[k]);
            x[k] = x[k] + s; // x is now v
            inv[k] = S::constant(1.0) / (s * x[k]);
            let v = &*x;
            let reflect = |c: &mut Vec6<S>| {
                let w = (k + 1..6).fold(v[k] * c[k], |acc, i| acc + v[i] * c[i]) * inv[k];
                for i in k..6 {
                    c[i] = c[i] - w * v[i];
                }
            };
            rest.iter_mut().for_each(reflect);
            along.iter_mut().for_each(reflect);
            pivot[k] = s;
            size[k] = norm;
        }
        size[5] = a[5][5].abs();
        Householder {
            a,
            pivot,
            inv,
            size,
        }
    }

    /// `min_k |R_kk| / max_k |R_kk|`.
    fn conditioning(&self) -> S {
        let size = &self.size;
        let min = size[1..].iter().fold(size[0], |m, &n| m.min(n));
        let max = size[1..].iter().fold(size[0], |m, &n| m.max(n));
        min / max
    }

    /// `x` with `R x = c` (`c = Qᵀ b`).
    fn back_substitute(&self, c: Vec6<S>) -> Vec6<S> {
        let a = &self.a;
        // R_kk = −s_k and R_kj = a[j][k] above the diagonal.
        let mut x = [S::constant(0.0); 6];
        x[5] = c[5] / a[5][5];
        for k in (0..5).rev() {
            let above = (k + 2..6).fold(a[k + 1][k] * x[k + 1], |t, j| t + a[j][k] * x[j]);
            x[k] = (above - c[k]) / self.pivot[k];
        }
        x
    }

    /// `y` with `Mᵀ y = b`: `Rᵀ z = b` forward, then `y = Q z = H_0 ⋯ H_4 z`.
    fn solve_transposed(&self, b: Vec6<S>) -> Vec6<S> {
        let a = &self.a;
        let mut z = [S::constant(0.0); 6];
        for k in 0..6 {
            let above = (0..k).fold(b[k], |t, j| t - a[k][j] * z[j]);
            z[k] = if k < 5 {
                -(above / self.pivot[k])
            } else {
                above / a[5][5]
            };
        }
        for k in (0..5).rev() {
            let v = &a[k];
            let w = (k + 1..6).fold(v[k] * z[k], |acc, i| acc + v[i] * z[i]) * self.inv[k];
            for i in k..6 {
                z[i] = z[i] - w * v[i];
            }
        }
        z
    }
}

/// Solves `M x = b` (`columns[i]` = column `i` of `M`) by Householder QR
/// on `[M | b]`, and returns `x` with `min_k |R_kk| / max_k |R_kk|`.
pub fn qr_solve<S: Scalar>(columns: [Vec6<S>; 6], rhs: Vec6<S>) -> (Vec6<S>, S) {
    let mut b = [rhs];
    let qr = Householder::new(columns, &mut b);
    (qr.back_substitute(b[0]), qr.conditioning())
}

/// The QR factorisation of `M` (by its `columns`) for solves with `Mᵀ`,
/// and its `min_k |R_kk| / max_k |R_kk|`: the IDM's measure of the same
/// matrix, for the forward kinematics, whose Jacobian is `Mᵀ`.
pub struct TransposedQr<S>(Householder<S>);

impl<S: Scalar> TransposedQr<S> {
    pub fn new(columns: [Vec6<S>; 6]) -> Self {
        TransposedQr(Householder::new(columns, &mut []))
    }

    pub fn conditioning(&self) -> S {
        self.0.conditioning()
    }

    /// `y` with `Mᵀ y = b`.
    pub fn solve(&self, b: Vec6<S>) -> Vec6<S> {
        self.0.solve_transposed(b)
    }
}

/// Solves `A x = b` for a symmetric `A` given by its upper triangle
/// (`upper[i][j]`, `i ≤ j`) by `A = L D Lᵀ`, and returns `x` with
/// `min_k d_k / |A_kk|` (each pivot over its own diagonal entry, the
/// measure `limits::DDM_MIN_PIVOT` defines).
pub fn ldlt_solve<S: Scalar>(upper: &[Vec6<S>; 6], rhs: Vec6<S>) -> (Vec6<S>, S) {
    let zero = S::constant(0.0);
    let mut l = [[zero; 6]; 6];
    let mut d = [zero; 6];
    let mut inv_d = [zero; 6];
    for j in 0..6 {
        // ld[k] = L_jk d_k, shared by the pivot and the column below it.
        let ld: [S; 6] = std::array::from_fn(|k| if k < j { l[j][k] * d[k] } else { zero });
        let mut pivot = upper[j][j];
        for k in 0..j {
            pivot = pivot - l[j][k] * ld[k];
        }
        d[j] = pivot;
        inv_d[j] = S::constant(1.0) / pivot;
        for i in j + 1..6 {
            let mut s = upper[j][i];
            for k in 0..j {
                s = s - l[i][k] * ld[k];
            }
            l[i][j] = s * inv_d[j];
        }
    }
    let mut x = rhs;
    for i in 1..6 {
        for k in 0..i {
            x[i] = x[i] - l[i][k] * x[k];
        }
    }
    for i in 0..6 {
        x[i] = x[i] * inv_d[i];
    }
    for i in (0..5).rev() {
        for k in i + 1..6 {
            x[i] = x[i] - l[k][i] * x[k];
        }
    }
    let ratio = |k: usize| d[k] / upper[k][k].abs();
    (x, (1..6).fold(ratio(0), |m, k| m.min(ratio(k))))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn matrix() -> [[f64; 6]; 6] {
        std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                ((i * 7 + j * 3) % 11) as f64 - 4.0 + if i == j { 9.0 } else { 0.0 }
            })
        })
    }

    #[test]
    fn qr_solves_and_measures_a_general_system() {
        let m = matrix(); // m[i] is column i
        let x_true = [1.0, -2.0, 0.5, 3.0, -1.5, 0.25];
        let b = std::array::from_fn(|r| (0..6).map(|c| m[c][r] * x_true[c]).sum());
        let (x, cond) = qr_solve(m, b);
        for k in 0..6 {
            assert!((x[k] - x_true[k]).abs() < 1e-12, "{x:?}");
        }
        let reference = crate::limits::platform_rcond(&m, 1.0);
        assert!((cond - reference).abs() < 1e-12, "{cond} vs {reference}");
    }

    #[test]
    fn qr_solves_a_permutation_with_zero_and_negative_leading_entries() {
        // Every reflection meets x_k = 0 or x_k < 0: the sign choice must hold.
        let mut m = [[0.0; 6]; 6];
        for (i, column) in m.iter_mut().enumerate() {
            column[(i + 2) % 6] = if i % 2 == 0 { -3.0 } else { 3.0 };
        }
        let x_true = [1.0, -2.0, 0.5, 3.0, -1.5, 0.25];
        let b = std::array::from_fn(|r| (0..6).map(|c| m[c][r] * x_true[c]).sum());
        let (x, cond) = qr_solve(m, b);
        for k in 0..6 {
            assert!((x[k] - x_true[k]).abs() < 1e-14, "{x:?}");
        }
        assert_eq!(cond, 1.0);
        assert!((crate::limits::platform_rcond(&m, 1.0) - 1.0).abs() < 1e-15);
    }

    #[test]
    fn transposed_qr_solves_the_transposed_system_with_the_same_measure() {
        let m = matrix(); // m[i] is column i: Mᵀ has m[i] as row i
        let y_true = [0.5, -1.0, 2.0, -0.25, 1.5, 3.0];
        let b = std::array::from_fn(|r| (0..6).map(|c| m[r][c] * y_true[c]).sum());
        let qr = TransposedQr::new(m);
        let y = qr.solve(b);
        for k in 0..6 {
            assert!((y[k] - y_true[k]).abs() < 1e-12, "{y:?}");
        }
        let (_, cond) = qr_solve(m, [1.0; 6]);
        assert_eq!(qr.conditioning(), cond);
    }

    #[test]
    fn qr_gives_zero_conditioning_for_a_singular_system() {
        let mut m = matrix();
        m[4] = m[1];
        let (_, cond) = qr_solve(m, [1.0; 6]);
        assert!(cond < 1e-14, "{cond}");
    }

    #[test]
    fn ldlt_solves_a_symmetric_positive_definite_system() {
        let m = matrix();
        // A = MᵀM + 1 is SPD.
        let a: [[f64; 6]; 6] = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                (0..6).map(|k| m[i][k] * m[j][k]).sum::<f64>() + if i == j { 1.0 } else { 0.0 }
            })
        });
        let x_true = [0.5, 1.0, -1.0, 2.0, 0.0, -3.0];
        let b = std::array::from_fn(|r| (0..6).map(|c| a[r][c] * x_true[c]).sum());
        let (x, cond) = ldlt_solve(&a, b);
        for k in 0..6 {
            assert!((x[k] - x_true[k]).abs() < 1e-10, "{x:?}");
        }
        assert!(cond > 0.0 && cond <= 1.0);
    }
}
