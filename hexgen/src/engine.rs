//! What every engine answers: the IDM, the DDM and the forward kinematics of one geometry.

use crate::limits::ModelError;
use crate::state::{DdmInput, DdmOutput, FkInput, FkOutput, IdmInput, IdmOutput};

/// The models of one robot, however they are computed
/// (the numeric reference, the symbolic graph's interpreter, generated code).
pub trait Engine {
    /// Inverse dynamic model: actuator forces from the platform's motion.
    fn idm(&self, input: &IdmInput) -> Result<IdmOutput, ModelError>;
    /// Direct dynamic model: the platform's acceleration from the actuator forces.
    fn ddm(&self, input: &DdmInput) -> Result<DdmOutput, ModelError>;
    /// Forward kinematics: the platform's motion from the actuators' positions,
    /// rates and accelerations. Only the reference computes it so far; the
    /// others refuse every input.
    fn fk(&self, _input: &FkInput) -> Result<FkOutput, ModelError> {
        Err(ModelError::NotSupported {
            model: "the forward kinematics",
        })
    }
}
