//! The base parameters by Gautier's numerical method: which combinations of the standard parameters the forces determine.
//!
//! `W` of [`STATES`] random workspace states is stacked (`6 · STATES` rows,
//! one column per standard parameter). A column that is zero at every state
//! is a parameter with no effect on the forces. The others are scaled to
//! unit norm (the rank does not depend on the units), and the rank `b` of
//! the stack is read off QR with column pivoting: the number of `|R_kk|`
//! above [`RANK_TOLERANCE`] times `|R_00|`. Which `b` columns stand for the
//! rest is decided in the standard order (platform, then each leg's
//! cylinder, crank or slider, its rod, actuator, U joint), keeping a column when it is not a
//! combination of the ones kept before it: that is the same set from any
//! generic states, and it groups a leg's rod into its cylinder and the
//! legs into the platform, as Khalil's rules do. The dropped columns are
//! then `W_d = W_k β` (least squares, exact to rounding), so that
//! `W χ = W_k (χ_k + β χ_d)`: base parameter `k` is `χ_k + Σ_d β_kd χ_d`.

use nalgebra::DMatrix;

use super::standard::{COUNT, Standard, names};
use crate::geometry::Geometry;
use crate::limits::{self, ModelError};
use crate::reference::Reference;
use crate::state::WorkspaceSampler;

/// The states stacked: 600 rows for 160 columns.
pub const STATES: usize = 100;

/// `|R_kk| / |R_00|` under which the scaled stack's column `k` (pivoted)
/// is a combination of the columns before it
/// ([`limits::BASE_RANK_TOLERANCE`]).
pub const RANK_TOLERANCE: f64 = limits::BASE_RANK_TOLERANCE;

/// A coefficient `β_kd` whose share `|β_kd| ‖W_d‖ / ‖W_k‖` is under this is
/// rounding, not a combination.
const COEFFICIENT_TOLERANCE: f64 = 1e-9;

/// A column whose norm is under this times the largest column's is no
/// column: every entry of a column with no effect is an exact zero or a
/// rounding of one.
const ZERO_COLUMN: f64 = 1e-12;

/// The base parameters of one geometry's kinematics.
#[derive(Clone, Debug, PartialEq)]
pub struct Base {
    /// Per base parameter, the standard parameters it combines, its own
    /// (coefficient 1) first, as `(index in standard order, coefficient)`.
    pub combinations: Vec<Vec<(usize, f64)>>,
    /// The standard parameters that no force depends on.
    pub no_effect: Vec<usize>,
    /// The smallest `|R_kk| / |R_00|` counted in the rank and the largest
    /// one not counted: how clear the rank was.
    pub gap: (f64, f64),
}

/// Why the base parameters could not be found.
#[derive(Clone, Debug, PartialEq)]
pub enum BaseError {
    /// Too few states of the workspace box were computable.
    States {
        computable: usize,
        error: Option<ModelError>,
    },
    /// The rank that QR with pivoting gives and the columns that the
    /// standard order keeps disagree (the rank is not clear).
    Unclear { rank: usize, kept: usize },
}

impl std::fmt::Display for BaseError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            BaseError::States { computable, error } => {
                write!(
                    f,
                    "only {computable} of the workspace box's random states are computable"
                )?;
                match error {
                    Some(error) => write!(f, " (the others: {error})"),
                    None => Ok(()),
                }
            }
            BaseError::Unclear { rank, kept } => write!(
                f,
                "the regressor's rank is not clear: {rank} by QR with pivoting, {kept} columns \
                 kept in order"
            ),
        }
    }
}

impl std::error::Error for BaseError {}

/// `W` stacked over `count` computable states from the workspace sampler of
/// `seed` (6 rows a state).
pub fn stacked_regressor(
    geometry: &Geometry,
    seed: u64,
    count: usize,
) -> Result<DMatrix<f64>, BaseError> {
    let reference = Reference::new(geometry.clone());
    let mut sampler = WorkspaceSampler::new(geometry, seed);
    let mut w = DMatrix::zeros(6 * count, COUNT);
    let (mut filled, mut last_error) = (0, None);
    for _ in 0..4 * count {
        if filled == count {
            break;
        }
        match reference.regressor(&sampler.idm_input()) {
            Ok(rows) => {
                w.rows_mut(6 * filled, 6).copy_from(&rows);
                filled += 1;
            }
            Err(error) => last_error = Some(error),
        }
    }
    if filled < count {
        return Err(BaseError::States {
            computable: filled,
            error: last_error,
        });
    }
    Ok(w)
}

/// The seed of the workspace states that decide the base parameters: the
/// same for every command and for generated code, so that `identify`,
/// `eval --parameters` and a generated `Parameters` find the same set, in
/// the same order, as `parameters`.
pub const SEED: u64 = 0x6261_7365;

impl Base {
    /// The base parameters of `geometry`'s kinematics, from [`STATES`]
    /// states of the workspace sampler of `seed`.
    pub fn of(geometry: &Geometry, seed: u64) -> Result<Base, BaseError> {
        Base::from_stack(&stacked_regressor(geometry, seed, STATES)?)
    }

    /// The base parameters of the stacked regressor `w`.
    pub fn from_stack(w: &DMatrix<f64>) -> Result<Base, BaseError> {
        let norms: Vec<f64> = w.column_iter().map(|c| c.norm()).collect();
        let largest = norms.iter().copied().fold(0.0, f64::max);
        let (effective, no_effect): (Vec<usize>, Vec<usize>) =
            (0..COUNT).partition(|&j| norms[j] > ZERO_COLUMN * largest);
        let scaled = DMatrix::from_fn(w.nrows(), effective.len(), |i, k| {
            w[(i, effective[k])] / norms[effective[k]]
        });

        // The rank, by QR with column pivoting.
        let diagonal = scaled.clone().col_piv_qr().r().diagonal().map(f64::abs);
        let top = diagonal.iter().copied().fold(0.0, f64::max);
        let rank = diagonal
            .iter()
            .filter(|&&d| d > RANK_TOLERANCE * top)
            .count();
        let counted = diagonal
            .iter()
            .copied()
            .filter(|&d| d > RANK_TOLERANCE * top);
        let rest = diagonal
            .iter()
            .copied()
            .filter(|&d| d <= RANK_TOLERANCE * top);
        let gap = (
            counted.fold(f64::INFINITY, f64::min) / top,
            rest.fold(0.0, f64::max) / top,
        );

        // Which columns, in the standard order: modified Gram-Schmidt, twice.
        let mut basis: Vec<nalgebra::DVector<f64>> = Vec::new();
        let mut kept = Vec::new();
        let mut dropped = Vec::new();
        for k in 0..effective.len() {
            let mut v = scaled.column(k).into_owned();
            for _ in 0..2 {
                for q in &basis {
                    let along = q.dot(&v);
                    v -= q * along;
                }
            }
            let left = v.norm();
            if left > RANK_TOLERANCE * top {
                basis.push(v / left);
                kept.push(k);
            } else {
                dropped.push(k);
            }
        }
        if kept.len() != rank {
            return Err(BaseError::Unclear {
                rank,
                kept: kept.len(),
            });
        }

        // W_d = W_k β, in the scaled columns.
        let w_kept = DMatrix::from_fn(scaled.nrows(), kept.len(), |i, k| scaled[(i, kept[k])]);
        let w_dropped = DMatrix::from_fn(scaled.nrows(), dropped.len(), |i, d| {
            scaled[(i, dropped[d])]
        });
        let beta = w_kept
            .svd(true, true)
            .solve(&w_dropped, 1e-14)
            .expect("both factors were computed");
        let combinations = kept
            .iter()
            .enumerate()
            .map(|(k, &column)| {
                let own = effective[column];
                let mut combination = vec![(own, 1.0)];
                for (d, &other) in dropped.iter().enumerate() {
                    let share = beta[(k, d)];
                    if share.abs() > COEFFICIENT_TOLERANCE {
                        let standard = effective[other];
                        combination.push((standard, share * norms[standard] / norms[own]));
                    }
                }
                combination
            })
            .collect();
        Ok(Base {
            combinations,
            no_effect,
            gap,
        })
    }

    /// How many base parameters there are: the regressor's rank.
    pub fn len(&self) -> usize {
        self.combinations.len()
    }

    /// Whether there are none (never, for a computable robot).
    pub fn is_empty(&self) -> bool {
        self.combinations.is_empty()
    }

    /// The standard parameter each base parameter is named after: the
    /// column of `W` that multiplies it.
    pub fn columns(&self) -> Vec<usize> {
        self.combinations.iter().map(|c| c[0].0).collect()
    }

    /// The base parameters' values for the standard ones `standard`.
    pub fn values(&self, standard: &Standard) -> Vec<f64> {
        let values = standard.values();
        self.combinations
            .iter()
            .map(|c| c.iter().map(|&(j, beta)| beta * values[j]).sum())
            .collect()
    }

    /// `W_b`, the base columns of `w` (6 x [`Base::len`] per state).
    pub fn reduce(&self, w: &DMatrix<f64>) -> DMatrix<f64> {
        let columns = self.columns();
        DMatrix::from_fn(w.nrows(), columns.len(), |i, k| w[(i, columns[k])])
    }

    /// The base parameters as a person reads them: `platform.MZ +
    /// 0.6·leg1.rod.M`, …, in the terms of `geometry`, whose base
    /// parameters these are (its legs' kinds name their bodies).
    pub fn names(&self, geometry: &Geometry) -> Vec<String> {
        let standard = names(geometry);
        self.combinations
            .iter()
            .map(|c| combination_name(c, &standard))
            .collect()
    }
}

/// `a + 0.6·b − 2·c`: coefficients to six significant digits, a
/// coefficient of 1 left out.
pub fn combination_name(combination: &[(usize, f64)], standard: &[String]) -> String {
    let mut text = String::new();
    for (n, &(j, beta)) in combination.iter().enumerate() {
        let magnitude = number(beta.abs());
        let sign = if beta < 0.0 { "−" } else { "+" };
        match (n, magnitude.as_str()) {
            (0, "1") if beta > 0.0 => {}
            (0, _) => text.push_str(&format!(
                "{}{magnitude}·",
                if beta < 0.0 { "−" } else { "" }
            )),
            (_, "1") => text.push_str(&format!(" {sign} ")),
            _ => text.push_str(&format!(" {sign} {magnitude}·")),
        }
        text.push_str(&standard[j]);
    }
    text
}

/// `x` to six significant digits, without trailing zeros (`0.6`, `1`,
/// `0.0372`, `1.2e-7`).
fn number(x: f64) -> String {
    if x != 0.0 && !(1e-4..1e6).contains(&x) {
        return format!("{x:.5e}")
            .replace("0e", "e")
            .trim_end_matches('.')
            .to_string();
    }
    let digits = (5 - x.log10().floor() as i32).max(0) as usize;
    let text = format!("{x:.digits$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn combinations_read_plainly() {
        let names: Vec<String> = ["a", "b", "c"].iter().map(|s| s.to_string()).collect();
        assert_eq!(
            combination_name(&[(0, 1.0), (1, 0.6), (2, -2.0)], &names),
            "a + 0.6·b − 2·c"
        );
        assert_eq!(combination_name(&[(2, 1.0), (0, -1.0)], &names), "c − a");
        assert_eq!(number(0.192836), "0.192836");
        assert_eq!(number(0.0371999999999), "0.0372");
        assert_eq!(number(1.0000000001), "1");
        assert_eq!(number(12.5), "12.5");
    }
}
