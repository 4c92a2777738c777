//! Every measured function behind an `#[inline(never)]` wrapper, and the
//! dispatch from a [`Function`] name to its inputs and its wrapper.

use hexgen::limits::ModelError;
use hexgen::reference::Reference;
use hexgen::state::{DdmInput, DdmOutput, IdmInput, IdmOutput};
use hexgen::{Engine, Geometry};

use super::{EngineKind, Function, Model, Workload};

/// What a measurement does with one function: gets its inputs (one per
/// state, already in the function's own types) and the function itself.
pub trait Visitor {
    fn visit<I, O, F: Fn(&I) -> O>(&mut self, inputs: &[I], call: F);
}

#[inline(never)]
pub fn reference_idm(engine: &Reference, input: &IdmInput) -> Result<IdmOutput, ModelError> {
    engine.idm(input)
}

#[inline(never)]
pub fn reference_ddm(engine: &Reference, input: &DdmInput) -> Result<DdmOutput, ModelError> {
    engine.ddm(input)
}

/// Hands `function`'s inputs (from `workload`, of `geometry`) and the
/// function to `visitor`. Fails for a function that is not built here.
pub fn visit(
    function: Function,
    geometry: &Geometry,
    workload: &Workload,
    visitor: &mut impl Visitor,
) -> Result<(), String> {
    let reference = Reference::new(geometry.clone());
    match (function.model, function.engine) {
        (Model::Idm, EngineKind::Reference) => {
            visitor.visit(&workload.idm, |input| reference_idm(&reference, input));
        }
        (Model::Ddm, EngineKind::Reference) => {
            visitor.visit(&workload.ddm, |input| reference_ddm(&reference, input));
        }
        _ => {
            return Err(format!(
                "{function}: the generated models are not built yet"
            ));
        }
    }
    Ok(())
}
