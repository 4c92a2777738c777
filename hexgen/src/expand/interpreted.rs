//! The expanded graphs run by the interpreter: `eval --engine symbolic`.
//!
//! It evaluates the very [`Dag`](crate::symbolic::Dag) the emitter turns
//! into code, so the symbolic path is checked without compiling anything.

use std::cell::RefCell;

use crate::engine::Engine;
use crate::geometry::Geometry;
use crate::limits::{self, ModelError};
use crate::model::{DdmIn, DdmOut, IdmIn, IdmOut, Kind, Motion, Numbers};
use crate::state::{DdmInput, DdmOutput, IdmInput, IdmOutput, PlatformAcceleration, PlatformState};
use crate::symbolic::{Program, Rules};

/// Both models of one geometry, expanded once and interpreted per call.
/// Not `Sync`: the interpreter's registers are reused between calls.
pub struct Interpreted {
    geometry: Geometry,
    idm: RefCell<Program>,
    ddm: RefCell<Program>,
}

impl Interpreted {
    /// Expands both models of `geometry` with every simplification rule.
    pub fn new(geometry: Geometry) -> Self {
        let idm = Program::new(&super::idm(&geometry, Rules::all()).dag);
        let ddm = Program::new(&super::ddm(&geometry, Rules::all()).dag);
        Interpreted {
            geometry,
            idm: RefCell::new(idm),
            ddm: RefCell::new(ddm),
        }
    }
}

/// Runs `program` on the numbers of `input` (declared in field order, so the
/// layout is the identity) and rebuilds the output struct.
fn run<Out: Numbers<f64>>(program: &RefCell<Program>, input: &impl Numbers<f64>) -> Out {
    let inputs: Vec<f64> = input.numbers().into_iter().map(|(_, x)| x).collect();
    let mut program = program.borrow_mut();
    let mut outputs = vec![0.0; program.output_count()];
    program.run(&inputs, &mut outputs);
    Out::from_numbers(&mut outputs.into_iter()).expect("one graph output per number")
}

fn motion(state: &PlatformState) -> Motion<f64> {
    Motion {
        position: state.position,
        rotation: state.rotation,
        velocity: state.velocity,
        angular_velocity: state.angular_velocity,
    }
}

impl Engine for Interpreted {
    fn idm(&self, input: &IdmInput) -> Result<IdmOutput, ModelError> {
        input.check_finite()?;
        limits::check_rotation(&input.state.rotation)?;
        let model_input = IdmIn {
            motion: motion(&input.state),
            acceleration: input.accel.acceleration,
            angular_acceleration: input.accel.angular_acceleration,
        };
        let out: IdmOut<f64> = run(&self.idm, &model_input);
        out.checks.verdict(&self.geometry, Kind::Idm)?;
        let output = IdmOutput {
            forces: out.forces,
            joint_positions: out.joint_positions,
            joint_velocities: out.joint_velocities,
            joint_accelerations: out.joint_accelerations,
            spherical_forces: out.spherical_forces,
        };
        output.check_finite()?;
        Ok(output)
    }

    fn ddm(&self, input: &DdmInput) -> Result<DdmOutput, ModelError> {
        input.check_finite()?;
        limits::check_rotation(&input.state.rotation)?;
        let model_input = DdmIn {
            motion: motion(&input.state),
            forces: input.forces,
        };
        let out: DdmOut<f64> = run(&self.ddm, &model_input);
        out.checks.verdict(&self.geometry, Kind::Ddm)?;
        let output = DdmOutput {
            accel: PlatformAcceleration {
                acceleration: out.acceleration,
                angular_acceleration: out.angular_acceleration,
            },
            joint_accelerations: out.joint_accelerations,
        };
        output.check_finite()?;
        Ok(output)
    }
}
