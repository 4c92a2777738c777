//! P.json: a set of base parameters, the robot they belong to, and how they were estimated.
//!
//! ```json
//! {
//!   "geometry": "sample",
//!   "kinematics": "9f1c…",
//!   "parameters": [
//!     { "name": "platform.M + leg1.rod.M + …", "value": 21.0,
//!       "combination": [["platform.M", 1.0], ["leg1.rod.M", 1.0], …] },
//!     …
//!   ],
//!   "no_effect": ["leg1.cylinder.M", …]
//! }
//! ```
//!
//! `kinematics` is [`fingerprint`]: a file is applied only to a geometry
//! with the same one. `combination` lists the standard parameters the base
//! parameter stands for (its own first, coefficient 1), `name` the same for
//! a person. `hexgen identify` adds per parameter `sigma` (its standard
//! deviation) and `relative_sigma_percent`, and an `identification` object
//! (`samples`, `condition_number`, `residual_rms`, `weights`).

use serde::{Deserialize, Serialize};

use super::{Base, Standard, fingerprint, names};
use crate::geometry::Geometry;

/// One base parameter in the file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Entry {
    pub name: String,
    pub value: f64,
    pub combination: Vec<(String, f64)>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sigma: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub relative_sigma_percent: Option<f64>,
}

/// How an identification went.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Identification {
    pub samples: usize,
    /// Of the observation matrix, its columns scaled to unit norm.
    pub condition_number: f64,
    /// `√(Σ (τ − τ̂)² / 6N)` over every force (N, or N·m for a motor; for a
    /// robot with both, over both: `hexgen identify`'s report gives one per
    /// unit).
    pub residual_rms: f64,
    /// Per leg, the weight its rows had (1 / its residual's σ).
    pub weights: [f64; 6],
}

/// The whole file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParametersFile {
    pub geometry: String,
    pub kinematics: String,
    pub parameters: Vec<Entry>,
    pub no_effect: Vec<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub identification: Option<Identification>,
}

impl ParametersFile {
    /// `base` of `geometry` with the values `values`.
    pub fn new(geometry: &Geometry, base: &Base, values: &[f64]) -> ParametersFile {
        let standard = names(geometry);
        ParametersFile {
            geometry: geometry.name.clone(),
            kinematics: fingerprint(geometry),
            parameters: base
                .combinations
                .iter()
                .zip(base.names(geometry))
                .zip(values)
                .map(|((combination, name), &value)| Entry {
                    name,
                    value,
                    combination: combination
                        .iter()
                        .map(|&(j, beta)| (standard[j].clone(), beta))
                        .collect(),
                    sigma: None,
                    relative_sigma_percent: None,
                })
                .collect(),
            no_effect: base
                .no_effect
                .iter()
                .map(|&j| standard[j].clone())
                .collect(),
            identification: None,
        }
    }

    /// The file's base parameters with the geometry's own values.
    pub fn nominal(geometry: &Geometry, base: &Base) -> ParametersFile {
        ParametersFile::new(geometry, base, &base.values(&Standard::of(geometry)))
    }

    /// The values, after checking that they belong to `geometry`'s
    /// kinematics and to its base parameters `base`, one for one.
    pub fn values_for(&self, geometry: &Geometry, base: &Base) -> Result<Vec<f64>, String> {
        let theirs = fingerprint(geometry);
        if self.kinematics != theirs {
            return Err(format!(
                "these parameters are of the kinematics of `{}` (fingerprint {}), not of `{}`'s \
                 (fingerprint {theirs}): base parameters hold only for the robot they were found for",
                self.geometry, self.kinematics, geometry.name
            ));
        }
        let standard = names(geometry);
        if self.parameters.len() != base.len() {
            return Err(format!(
                "{} base parameters in the file, {} for `{}`",
                self.parameters.len(),
                base.len(),
                geometry.name
            ));
        }
        for (k, (entry, combination)) in self.parameters.iter().zip(&base.combinations).enumerate()
        {
            let own = &standard[combination[0].0];
            if entry.combination.first().map(|c| &c.0) != Some(own) {
                return Err(format!(
                    "base parameter {} of the file is `{}`; `{}` has `{}` there",
                    k + 1,
                    entry.name,
                    geometry.name,
                    own
                ));
            }
            if !entry.value.is_finite() {
                return Err(format!(
                    "base parameter {} (`{}`) is not a finite number",
                    k + 1,
                    entry.name
                ));
            }
        }
        Ok(self.parameters.iter().map(|e| e.value).collect())
    }
}
