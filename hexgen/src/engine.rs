//! What every engine answers: the models of one geometry (the IDM, the DDM
//! and the forward kinematics), and the checks of their inputs that every
//! engine makes first.

use crate::limits::{self, ModelError};
use crate::model::Model;
use crate::numbers::{Block, Numbers};
use crate::state::{self, DdmInput, DdmOutput, FkInput, FkOutput, IdmInput, IdmOutput};

/// The models of one robot, however they are computed (the numeric
/// reference, the symbolic graph's interpreter, generated code).
pub trait Engine {
    /// Inverse dynamic model: actuator forces from the platform's motion.
    fn idm(&self, input: &IdmInput) -> Result<IdmOutput, ModelError>;
    /// Direct dynamic model: the platform's acceleration from the actuator forces.
    fn ddm(&self, input: &DdmInput) -> Result<DdmOutput, ModelError>;
    /// Forward kinematics: the platform's motion from the actuators' positions,
    /// rates and accelerations. The reference, the symbolic interpreter and
    /// generated code compute it; by default an engine refuses every input.
    fn fk(&self, _input: &FkInput) -> Result<FkOutput, ModelError> {
        Err(ModelError::NotSupported {
            model: "the forward kinematics",
        })
    }
}

/// The checks of an input that come before a model's own, in order: every
/// number finite (naming the first key that is not), then every 3x3 block
/// (a rotation, row by row) a proper rotation.
pub fn check_input<M: Model>(input: &M::Input<f64>) -> Result<(), ModelError> {
    state::check_finite_input(input)?;
    let numbers = input.to_numbers();
    let mut rest = numbers.as_slice();
    for block in M::Input::<f64>::block_list() {
        let (these, after) = rest.split_at(block.len());
        if is_rotation(&block) {
            let rows = [0, 1, 2].map(|i| [0, 1, 2].map(|j| these[3 * i + j]));
            limits::check_rotation(&rows)?;
        }
        rest = after;
    }
    Ok(())
}

/// Whether a block is a rotation matrix: every 3x3 block of a model is.
pub fn is_rotation(block: &Block) -> bool {
    block.shape == [3, 3]
}
