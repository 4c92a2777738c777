//! What every engine answers: the IDM and the DDM of one geometry.

use crate::limits::ModelError;
use crate::state::{DdmInput, DdmOutput, IdmInput, IdmOutput};

/// The two dynamic models of one robot, however they are computed
/// (the numeric reference, the symbolic graph's interpreter, generated code).
pub trait Engine {
    /// Inverse dynamic model: actuator forces from the platform's motion.
    fn idm(&self, input: &IdmInput) -> Result<IdmOutput, ModelError>;
    /// Direct dynamic model: the platform's acceleration from the actuator forces.
    fn ddm(&self, input: &DdmInput) -> Result<DdmOutput, ModelError>;
}
