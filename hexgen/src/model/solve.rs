//! Straight-line 6x6 solvers: modified Gram-Schmidt QR (IDM) and LDLᵀ (DDM).
//!
//! No pivoting and no branch on the data: the same operations run for every
//! state, so they unroll into the expression graph.

use super::Scalar;

type Vec6<S> = [S; 6];

fn dot6<S: Scalar>(a: &Vec6<S>, b: &Vec6<S>) -> S {
    (1..6).fold(a[0] * b[0], |s, k| s + a[k] * b[k])
}

/// `a −= t b`.
fn sub_scaled<S: Scalar>(a: &mut Vec6<S>, t: S, b: &Vec6<S>) {
    for k in 0..6 {
        a[k] = a[k] - t * b[k];
    }
}

/// Solves `M x = b` (`columns[i]` = column `i` of `M`) by modified
/// Gram-Schmidt on `[M | b]`, and returns `x` with `min_k R_kk / max_k R_kk`.
///
/// The columns are orthogonalised without normalising them: `M = Q' T` with
/// `Q'` orthogonal columns of norms `R_kk` and `T` unit upper triangular, so
/// no square root is needed but the one of the conditioning.
pub fn qr_solve<S: Scalar>(columns: [Vec6<S>; 6], rhs: Vec6<S>) -> (Vec6<S>, S) {
    let mut a = columns;
    let mut b = rhs;
    let zero = S::constant(0.0);
    let mut t = [[zero; 6]; 6];
    let mut beta = [zero; 6];
    let mut norms = [zero; 6];
    for k in 0..6 {
        let (done, rest) = a.split_at_mut(k + 1);
        let q = &done[k];
        norms[k] = dot6(q, q);
        let inv = S::constant(1.0) / norms[k];
        for (j, column) in rest.iter_mut().enumerate() {
            let tj = dot6(q, column) * inv;
            sub_scaled(column, tj, q);
            t[k][k + 1 + j] = tj;
        }
        beta[k] = dot6(q, &b) * inv;
        if k < 5 {
            sub_scaled(&mut b, beta[k], q);
        }
    }
    let mut x = beta;
    for k in (0..5).rev() {
        for j in k + 1..6 {
            x[k] = x[k] - t[k][j] * x[j];
        }
    }
    let min = norms[1..].iter().fold(norms[0], |m, &n| m.min(n));
    let max = norms[1..].iter().fold(norms[0], |m, &n| m.max(n));
    (x, (min / max).sqrt())
}

/// Solves `A x = b` for a symmetric `A` given by its upper triangle
/// (`upper[i][j]`, `i ≤ j`) by `A = L D Lᵀ`, and returns `x` with
/// `min_k d_k / max_k A_kk`.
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
    let min = d[1..].iter().fold(d[0], |m, &v| m.min(v));
    let max = (1..6).fold(upper[0][0], |m, k| m.max(upper[k][k]));
    (x, min / max)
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
        let reference = crate::limits::platform_rcond(&m);
        assert!((cond - reference).abs() < 1e-12, "{cond} vs {reference}");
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
