//! Where a configuration stops being computable: the thresholds, and the
//! typed errors that every engine (reference, symbolic, generated) reports.
//!
//! One source of truth: the reference reads these constants, the symbolic
//! model emits them into the generated code, and the geometry validator uses
//! them to refuse a singular home pose.

use std::fmt;

/// A U joint is singular when `|s × u|` (the sine of the angle between the
/// first U-joint axis and the leg) falls below this. The passive joint rates
/// scale as `1/|s × u|`.
pub const U_JOINT_MIN_SINE: f64 = 1e-6;

/// The platform is singular when the 6x6 matrix whose column i is
/// `[u_i; r_i × u_i]` (leg directions and their moments about the platform
/// origin `p`, `r_i = R b_i`) has `min_k |R_kk| / max_k |R_kk| <` this, where
/// `R_kk` are the diagonal entries of its QR factorization (unique up to sign,
/// so every engine measures the same number).
pub const PLATFORM_MIN_RCOND: f64 = 1e-9;

/// The direct model's 6x6 platform inertia matrix `A_R` is treated as not
/// positive definite when a pivot `d_k` of its `LDLᵀ` factorization (`L_kk²`
/// of its Cholesky factor) falls below this times its largest diagonal entry (massless platform and legs, or a degenerate mass model).
///
/// The DDM's error grows as about `ε / pivot` (measured along a walk to a
/// degenerate mass matrix, `tests/tests/singularities.rs`): 1e-9 keeps it
/// under 1e-6.
pub const DDM_MIN_PIVOT: f64 = 1e-9;

/// The same three thresholds for the generated `f32` functions: f32 cannot
/// resolve the f64 ones (its measures round to noise long before them), and
/// its answers stay within 1e-3 relative only above these (measured along
/// the same walks; `docs/guarantees.md`).
pub mod f32 {
    /// [`super::U_JOINT_MIN_SINE`] for f32.
    pub const U_JOINT_MIN_SINE: f64 = 1e-3;
    /// [`super::PLATFORM_MIN_RCOND`] for f32.
    pub const PLATFORM_MIN_RCOND: f64 = 1e-4;
    /// [`super::DDM_MIN_PIVOT`] for f32.
    pub const DDM_MIN_PIVOT: f64 = 1e-3;
}

/// A rotation is refused when `max |RᵀR − I| >` this, or when `det R < 0`
/// (`eval.md`). The generated functions trust their caller on this.
pub const ROTATION_TOLERANCE: f64 = 1e-9;

/// The forward kinematics has converged when every leg's actuated
/// coordinate at the answer is within this, relative to the coordinate's
/// magnitude, of the measured one: `|q_i(X) − q_i| ≤ FK_TOLERANCE ·
/// max(|stroke_min|, |stroke_max|)` ([`fk_tolerance`]). For a U-P-S leg that
/// magnitude is its longest length, the robot's size, so the test does not
/// depend on the unit or the scale; and it stays 10⁴ roundings above the
/// floor that `q_i`'s own rounding sets (`docs/fk.md`).
pub const FK_TOLERANCE: f64 = 1e-12;

/// The most Newton steps the forward kinematics takes before it gives up.
/// From home, a state of the workspace box takes 3 or 4, one of the box
/// three times as large at most 13; a search still going after 16 is
/// wandering far from its guess (`docs/fk.md`, the basin).
pub const FK_MAX_ITERATIONS: usize = 16;

/// [`FK_TOLERANCE`] for a leg whose actuated coordinate has this stroke (or
/// range), in the coordinate's unit.
pub fn fk_tolerance(stroke: [f64; 2]) -> f64 {
    FK_TOLERANCE * stroke[0].abs().max(stroke[1].abs())
}

/// Why a model refused to answer for a state.
///
/// Every engine checks in the same order and reports the first failure:
/// non-finite input, then (reference and eval only) the rotation, then for
/// each leg in order its stroke and then its U joint, then the platform
/// (IDM) or the mass matrix (DDM), then a non-finite result.
#[derive(Clone, Debug, PartialEq)]
pub enum ModelError {
    /// An input number is NaN or infinite (`what` names it, e.g. `"velocity"`).
    NonFinite { what: &'static str },
    /// `rotation` is not a rotation: `max |RᵀR − I|` is `deviation`, or `det R < 0`.
    NotARotation { deviation: f64, determinant: f64 },
    /// Leg `leg` (0-based) has length `length` outside its stroke.
    OutOfStroke {
        leg: usize,
        length: f64,
        stroke: [f64; 2],
    },
    /// Leg `leg`'s U joint is at (or within [`U_JOINT_MIN_SINE`] of) its singularity.
    UJointSingular { leg: usize, sine: f64 },
    /// The platform is at (or near, per [`PLATFORM_MIN_RCOND`]) a singularity.
    PlatformSingular { rcond: f64 },
    /// The direct model's mass matrix is not positive definite.
    MassMatrixSingular,
    /// The result overflowed to a non-finite number.
    NonFiniteResult,
    /// `actuator_accelerations` were given without `actuator_rates`.
    AccelerationsWithoutRates,
    /// The forward kinematics met a singular configuration (per
    /// [`PLATFORM_MIN_RCOND`], the IDM's measure) at this step of its search
    /// (0: the guess; the last: the answer).
    FkSingular { iteration: usize, rcond: f64 },
    /// The forward kinematics did not reach [`FK_TOLERANCE`] within
    /// [`FK_MAX_ITERATIONS`] steps (or its residual overflowed).
    FkNotConverged { iterations: usize, residual: f64 },
    /// This engine does not compute that model yet.
    NotSupported { model: &'static str },
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModelError::NonFinite { what } => write!(f, "non-finite number in {what}"),
            ModelError::NotARotation {
                deviation,
                determinant,
            } => write!(
                f,
                "rotation is not a rotation: max |R^T R - I| = {deviation:e} (limit {ROTATION_TOLERANCE:e}), det R = {determinant}"
            ),
            ModelError::OutOfStroke {
                leg,
                length,
                stroke,
            } => write!(
                f,
                "leg {} outside its stroke: length {length} m not in [{}, {}]",
                leg + 1,
                stroke[0],
                stroke[1]
            ),
            ModelError::UJointSingular { leg, sine } => write!(
                f,
                "leg {} U joint singular: |s x u| = {sine:e} < {U_JOINT_MIN_SINE:e}",
                leg + 1
            ),
            ModelError::PlatformSingular { rcond } => write!(
                f,
                "singular platform configuration: rcond = {rcond:e} < {PLATFORM_MIN_RCOND:e}"
            ),
            ModelError::MassMatrixSingular => {
                write!(
                    f,
                    "singular configuration: the platform mass matrix is not positive definite"
                )
            }
            ModelError::NonFiniteResult => write!(f, "the result is not finite (overflow)"),
            ModelError::AccelerationsWithoutRates => {
                write!(f, "\"actuator_accelerations\" need \"actuator_rates\"")
            }
            ModelError::FkSingular { iteration, rcond } => write!(
                f,
                "singular platform configuration at step {iteration} of the forward kinematics: rcond = {rcond:e} < {PLATFORM_MIN_RCOND:e}"
            ),
            ModelError::FkNotConverged {
                iterations,
                residual,
            } => write!(
                f,
                "the forward kinematics did not converge: residual {residual:e} after {iterations} steps (tolerance {FK_TOLERANCE:e} of each stroke's magnitude)"
            ),
            ModelError::NotSupported { model } => {
                write!(f, "this engine does not compute {model} yet")
            }
        }
    }
}

impl std::error::Error for ModelError {}

/// Checks that `rotation` (row by row) is a proper rotation, per
/// [`ROTATION_TOLERANCE`].
pub fn check_rotation(rotation: &[[f64; 3]; 3]) -> Result<(), ModelError> {
    let r = rotation;
    let mut deviation: f64 = 0.0;
    for i in 0..3 {
        for j in 0..3 {
            let rtr: f64 = (0..3).map(|k| r[k][i] * r[k][j]).sum();
            let identity = if i == j { 1.0 } else { 0.0 };
            deviation = deviation.max((rtr - identity).abs());
        }
    }
    let determinant = r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1])
        - r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0])
        + r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]);
    if deviation > ROTATION_TOLERANCE || determinant < 0.0 || deviation.is_nan() {
        return Err(ModelError::NotARotation {
            deviation,
            determinant,
        });
    }
    Ok(())
}

/// The platform's conditioning as [`PLATFORM_MIN_RCOND`] defines it:
/// `min_k |R_kk| / max_k |R_kk|` of the QR factorization of the 6x6 matrix
/// whose column i is `columns[i] = [u_i; r_i × u_i]`. Zero for a singular
/// matrix, NaN for a non-finite one.
pub fn platform_rcond(columns: &[[f64; 6]; 6]) -> f64 {
    let m = nalgebra::Matrix6::from_fn(|row, col| columns[col][row]);
    let r = m.qr().r();
    let diagonal = r.diagonal().map(f64::abs);
    let (min, max) = (diagonal.min(), diagonal.max());
    if max > 0.0 { min / max } else { 0.0 }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rcond_is_one_for_orthonormal_columns_and_zero_for_repeated_ones() {
        let mut columns = [[0.0; 6]; 6];
        for (i, column) in columns.iter_mut().enumerate() {
            column[i] = 2.0;
        }
        assert!((platform_rcond(&columns) - 1.0).abs() < 1e-15);
        columns[5] = columns[4];
        assert!(platform_rcond(&columns) < 1e-15);
    }

    #[test]
    fn rotation_check_refuses_a_reflection_and_a_stretch() {
        let identity = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        assert!(check_rotation(&identity).is_ok());
        let reflection = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]];
        assert!(matches!(
            check_rotation(&reflection),
            Err(ModelError::NotARotation { .. })
        ));
        let stretch = [[1.0 + 1e-8, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        assert!(matches!(
            check_rotation(&stretch),
            Err(ModelError::NotARotation { .. })
        ));
    }
}
