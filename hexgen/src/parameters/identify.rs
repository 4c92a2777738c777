//! Identification: the base parameters from measured forces, by weighted least squares (Gautier's method).
//!
//! Each sample gives six equations `τ_k = W_b(X_k, v_k, v̇_k) χ_b`. Stacked,
//! they are solved by ordinary least squares; each leg's residual gives
//! that leg's noise `σ_i` (`Σ_k ρ_ik² / (N − b/6)`, the degrees of freedom
//! shared evenly), and the rows of leg `i` are weighted by `1/σ_i` and
//! solved again. The estimate's covariance is `σ_w² (W_wᵀ W_w)⁻¹` with
//! `σ_w² = ‖ρ_w‖² / (6N − b)`. Before any of it, the stack must determine
//! the parameters: more equations than parameters, and the column-scaled
//! observation matrix conditioned under [`MAX_CONDITION`] (else the
//! least-excited parameters are named).

use nalgebra::{DMatrix, DVector};

use super::Base;
use crate::geometry::Geometry;
use crate::limits::{self, ModelError};
use crate::reference::Reference;
use crate::state::IdmInput;

/// The largest condition number of the column-scaled observation matrix
/// that identification accepts ([`limits::IDENTIFY_MAX_CONDITION`]).
pub const MAX_CONDITION: f64 = limits::IDENTIFY_MAX_CONDITION;

/// One measurement: the platform's motion and the forces measured with it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measurement {
    pub input: IdmInput,
    pub forces: [f64; 6],
}

/// The estimate.
#[derive(Clone, Debug, PartialEq)]
pub struct Estimate {
    pub values: Vec<f64>,
    pub sigma: Vec<f64>,
    /// `σ_w² (W_wᵀ W_w)⁻¹`: `sigma` is the root of its diagonal.
    pub covariance: DMatrix<f64>,
    pub condition_number: f64,
    pub residual_rms: f64,
    pub weights: [f64; 6],
    /// Per sample, the forces the estimate predicts.
    pub predicted: Vec<[f64; 6]>,
}

/// Why no estimate.
#[derive(Clone, Debug, PartialEq)]
pub enum IdentifyError {
    /// Fewer equations than parameters.
    TooFewSamples { given: usize, needed: usize },
    /// The model refuses the motion of sample `index` (0-based).
    Refused { index: usize, error: ModelError },
    /// The samples do not excite every base parameter: the condition
    /// number, and the base parameters (their names) most involved in the
    /// least-excited direction.
    PoorlyExcited { condition: f64, least: Vec<String> },
}

impl std::fmt::Display for IdentifyError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            IdentifyError::TooFewSamples { given, needed } => write!(
                f,
                "{given} samples give {} equations for the base parameters: at least {needed} \
                 samples are needed",
                6 * given
            ),
            IdentifyError::Refused { index, error } => {
                write!(
                    f,
                    "sample {}: the model refuses its motion: {error}",
                    index + 1
                )
            }
            IdentifyError::PoorlyExcited { condition, least } => write!(
                f,
                "the samples do not excite every base parameter (condition number {condition:.3e}, \
                 over {MAX_CONDITION:e}): the motion leaves {} undetermined; add samples that \
                 move them (velocities for friction, accelerations and turns for inertia)",
                least.join(", ")
            ),
        }
    }
}

impl std::error::Error for IdentifyError {}

/// Estimates `base`'s parameters of `geometry`'s kinematics from `samples`.
pub fn identify(
    geometry: &Geometry,
    base: &Base,
    samples: &[Measurement],
) -> Result<Estimate, IdentifyError> {
    let b = base.len();
    let needed = b / 6 + 1;
    if samples.len() < needed {
        return Err(IdentifyError::TooFewSamples {
            given: samples.len(),
            needed,
        });
    }
    let reference = Reference::new(geometry.clone());
    let rows = 6 * samples.len();
    let mut w = DMatrix::zeros(rows, b);
    let mut y = DVector::zeros(rows);
    for (index, sample) in samples.iter().enumerate() {
        let full = reference
            .regressor(&sample.input)
            .map_err(|error| IdentifyError::Refused { index, error })?;
        w.rows_mut(6 * index, 6).copy_from(&base.reduce(&full));
        for i in 0..6 {
            y[6 * index + i] = sample.forces[i];
        }
    }
    let names = base.names(geometry);
    let solve = |weights: &[f64; 6]| -> Result<(DVector<f64>, DMatrix<f64>, f64), IdentifyError> {
        let ww = DMatrix::from_fn(rows, b, |r, k| w[(r, k)] * weights[r % 6]);
        let yw = DVector::from_fn(rows, |r, _| y[r] * weights[r % 6]);
        // Column scaling: the condition number in any units.
        let norms: Vec<f64> = ww.column_iter().map(|c| c.norm()).collect();
        let scaled = DMatrix::from_fn(rows, b, |r, k| {
            if norms[k] > 0.0 {
                ww[(r, k)] / norms[k]
            } else {
                0.0
            }
        });
        let svd = scaled.svd(true, true);
        let singular = &svd.singular_values;
        let (largest, smallest) = (singular.max(), singular.min());
        let condition = if smallest > 0.0 {
            largest / smallest
        } else {
            f64::INFINITY
        };
        // A NaN condition is refused too.
        let conditioned = condition <= MAX_CONDITION;
        if !conditioned {
            let at = singular.imin();
            let v_t = svd.v_t.as_ref().expect("computed");
            let direction = v_t.row(at);
            let top = direction.iter().map(|x| x.abs()).fold(0.0, f64::max);
            let least = (0..b)
                .filter(|&k| direction[k].abs() >= 0.3 * top)
                .map(|k| names[k].clone())
                .collect();
            return Err(IdentifyError::PoorlyExcited { condition, least });
        }
        let scaled_estimate = svd.solve(&yw, 0.0).expect("computed");
        let estimate = DVector::from_fn(b, |k, _| scaled_estimate[k] / norms[k]);
        // (W_wᵀ W_w)⁻¹ = D⁻¹ V Σ⁻² Vᵀ D⁻¹.
        let v_t = svd.v_t.as_ref().expect("computed");
        let inverse = DMatrix::from_fn(b, b, |i, j| {
            let s: f64 = (0..b)
                .map(|k| v_t[(k, i)] * v_t[(k, j)] / (singular[k] * singular[k]))
                .sum();
            s / (norms[i] * norms[j])
        });
        Ok((estimate, inverse, condition))
    };

    // Ordinary least squares, then each leg weighted by its residual.
    let (first, _, _) = solve(&[1.0; 6])?;
    let residual = &y - &w * &first;
    let dof = (samples.len() as f64 - b as f64 / 6.0).max(1.0);
    let scale = (y.norm_squared() / rows as f64).sqrt();
    let weights: [f64; 6] = std::array::from_fn(|i| {
        let sum: f64 = (0..samples.len())
            .map(|k| residual[6 * k + i].powi(2))
            .sum();
        // Noise-free forces leave rounding: any weights are then exact.
        1.0 / (sum / dof).sqrt().max(1e-12 * scale).max(f64::MIN_POSITIVE)
    });
    let (estimate, inverse, condition) = solve(&weights)?;
    let residual = &y - &w * &estimate;
    let weighted = DVector::from_fn(rows, |r, _| residual[r] * weights[r % 6]);
    let variance = weighted.norm_squared() / (rows - b).max(1) as f64;
    let covariance = inverse * variance;
    let sigma = (0..b).map(|k| covariance[(k, k)].sqrt()).collect();
    let predicted_all = &w * &estimate;
    Ok(Estimate {
        values: estimate.iter().copied().collect(),
        sigma,
        covariance,
        condition_number: condition,
        residual_rms: (residual.norm_squared() / rows as f64).sqrt(),
        weights,
        predicted: (0..samples.len())
            .map(|k| std::array::from_fn(|i| predicted_all[6 * k + i]))
            .collect(),
    })
}
