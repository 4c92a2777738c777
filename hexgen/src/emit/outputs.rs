//! Outputs on demand: which output blocks each model's function computes.
//!
//! A force controller reads the IDM's `forces`, not the joint angles (six
//! `atan2` and six `asin`) nor the spherical forces: keeping only `forces`
//! drops everything else from the graph before it is emitted. Names are
//! checked against the models' own descriptions (their output structs'
//! [`Block`](crate::numbers::Block) keys, `eval.md`'s), so a misspelt one
//! is an error naming what exists, never a silently full function.

use std::fmt;

use crate::model::{JointIdm, Model};

/// The output blocks each model keeps; by default ([`Outputs::all`]) every
/// model computes all of them.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Outputs {
    /// `(model, its kept blocks in field order)`, one entry per model chosen.
    kept: Vec<(&'static str, Vec<&'static str>)>,
}

/// Why an output selection was refused.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum OutputsError {
    /// No model of that name.
    UnknownModel {
        model: String,
        models: Vec<&'static str>,
    },
    /// The model has no output block of that name.
    UnknownOutput {
        model: &'static str,
        output: String,
        outputs: Vec<&'static str>,
    },
    /// The model would compute nothing.
    NoOutput { model: &'static str },
    /// The model's outputs were chosen twice.
    Twice { model: &'static str },
    /// Not `MODEL=OUTPUT[,OUTPUT…]`.
    Syntax { text: String },
    /// Outputs of an opt-in model that is not emitted.
    NotEmitted { model: &'static str },
}

impl fmt::Display for OutputsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            OutputsError::UnknownModel { model, models } => {
                write!(
                    f,
                    "no model `{model}`: the models are {}",
                    models.join(", ")
                )
            }
            OutputsError::UnknownOutput {
                model,
                output,
                outputs,
            } => write!(
                f,
                "model `{model}` has no output `{output}`: its outputs are {}",
                outputs.join(", ")
            ),
            OutputsError::NoOutput { model } => write!(f, "model `{model}` would keep no output"),
            OutputsError::Twice { model } => write!(f, "model `{model}`: outputs chosen twice"),
            OutputsError::Syntax { text } => write!(
                f,
                "`{text}` is not MODEL=OUTPUT[,OUTPUT…] (e.g. `idm=forces`)"
            ),
            OutputsError::NotEmitted { model } => write!(
                f,
                "model `{model}` is opt-in and not asked for (`--joint-idm`, \
                 `Builder::joint_idm(true)`, `joint_idm = true`): its outputs would choose nothing"
            ),
        }
    }
}

impl std::error::Error for OutputsError {}

impl Outputs {
    /// Every output of every model.
    pub fn all() -> Self {
        Outputs::default()
    }

    /// Whether every model computes all its outputs.
    pub fn is_all(&self) -> bool {
        self.kept.is_empty()
    }

    /// `model` (its `Model::NAME`, `idm`) computes only `outputs` (its
    /// output struct's keys, `forces`), in its struct's field order.
    ///
    /// # Errors
    ///
    /// An unknown model or output, an empty list, or a model chosen twice.
    pub fn keep(mut self, model: &str, outputs: &[&str]) -> Result<Self, OutputsError> {
        let models = super::output_blocks();
        let Some((name, blocks)) = models.iter().find(|(name, _)| *name == model) else {
            return Err(OutputsError::UnknownModel {
                model: model.to_string(),
                models: models.iter().map(|&(name, _)| name).collect(),
            });
        };
        let name = *name;
        let keys: Vec<&'static str> = blocks.iter().map(|block| block.key).collect();
        if let Some(unknown) = outputs.iter().find(|output| !keys.contains(output)) {
            return Err(OutputsError::UnknownOutput {
                model: name,
                output: (*unknown).to_string(),
                outputs: keys,
            });
        }
        if outputs.is_empty() {
            return Err(OutputsError::NoOutput { model: name });
        }
        if self.of(name).is_some() {
            return Err(OutputsError::Twice { model: name });
        }
        let kept = keys
            .into_iter()
            .filter(|key| outputs.contains(key))
            .collect();
        self.kept.push((name, kept));
        Ok(self)
    }

    /// [`Outputs::keep`] from `MODEL=OUTPUT[,OUTPUT…]`, as `hexgen generate
    /// --outputs idm=forces` takes it.
    ///
    /// # Errors
    ///
    /// Text of another shape, or what [`Outputs::keep`] refuses.
    pub fn keep_text(self, text: &str) -> Result<Self, OutputsError> {
        let syntax = || OutputsError::Syntax {
            text: text.to_string(),
        };
        let (model, list) = text.split_once('=').ok_or_else(syntax)?;
        let outputs: Vec<&str> = list.split(',').map(str::trim).collect();
        if outputs.iter().any(|output| output.is_empty()) {
            return Err(syntax());
        }
        self.keep(model.trim(), &outputs)
    }

    /// Whether every model whose outputs were chosen is emitted: the
    /// opt-in `joint_idm` only when `joint_idm` says so.
    ///
    /// # Errors
    ///
    /// [`OutputsError::NotEmitted`] naming the model.
    pub fn emitted(&self, joint_idm: bool) -> Result<(), OutputsError> {
        match self.kept.iter().find(|(model, _)| *model == JointIdm::NAME) {
            Some(&(model, _)) if !joint_idm => Err(OutputsError::NotEmitted { model }),
            _ => Ok(()),
        }
    }

    /// The outputs `model` keeps, if they were chosen (all of them if not).
    pub fn of(&self, model: &str) -> Option<&[&'static str]> {
        self.kept
            .iter()
            .find(|(name, _)| *name == model)
            .map(|(_, kept)| kept.as_slice())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chosen_outputs_follow_the_field_order_and_names_are_checked() {
        let outputs = Outputs::all()
            .keep("idm", &["spherical_forces", "forces"])
            .and_then(|o| o.keep_text("ddm = acceleration"))
            .expect("known names");
        assert_eq!(outputs.of("idm"), Some(&["forces", "spherical_forces"][..]));
        assert_eq!(outputs.of("ddm"), Some(&["acceleration"][..]));
        assert!(Outputs::all().is_all() && !outputs.is_all());
        let error = |result: Result<Outputs, OutputsError>| result.unwrap_err().to_string();
        // Every model is named (more may follow these two).
        let unknown = error(Outputs::all().keep("idn", &["forces"]));
        assert!(
            unknown.starts_with("no model `idn`: the models are idm, ddm"),
            "{unknown}"
        );
        assert_eq!(
            error(Outputs::all().keep("idm", &["force"])),
            "model `idm` has no output `force`: its outputs are forces, joint_positions, \
             joint_velocities, joint_accelerations, spherical_forces"
        );
        assert_eq!(
            error(Outputs::all().keep("ddm", &[])),
            "model `ddm` would keep no output"
        );
        assert_eq!(
            error(outputs.keep("idm", &["forces"])),
            "model `idm`: outputs chosen twice"
        );
        for text in ["idm", "idm=", "idm=forces,", "=forces"] {
            assert!(Outputs::all().keep_text(text).is_err(), "{text}");
        }
    }
}
