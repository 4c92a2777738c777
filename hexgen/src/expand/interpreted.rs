//! The expanded graphs run by the interpreter: `eval --engine symbolic`.
//!
//! It evaluates the very [`Dag`](crate::symbolic::Dag) the emitter turns
//! into code, so the symbolic path is checked without compiling anything.

use std::cell::RefCell;

use super::{Expanded, expand};
use crate::engine::{Engine, check_input};
use crate::geometry::Geometry;
use crate::limits::{self, Check, ModelError};
use crate::model::{Ddm, Idm, Model};
use crate::numbers::Numbers;
use crate::state::{self, DdmInput, DdmOutput, IdmInput, IdmOutput};
use crate::symbolic::{Program, Rules};

/// One model's graph, ready to run, and what its trailing outputs check.
struct Compiled {
    program: RefCell<Program>,
    checks: Vec<Check>,
    outputs: usize,
}

impl Compiled {
    fn new(expanded: Expanded) -> Self {
        Compiled {
            program: RefCell::new(Program::new(&expanded.dag)),
            checks: expanded.checks,
            outputs: expanded.outputs,
        }
    }

    /// Model `M` at `input`, checked as every engine checks.
    fn answer<M: Model>(&self, input: &M::Input<f64>) -> Result<M::Output<f64>, ModelError> {
        check_input::<M>(input)?;
        let mut program = self.program.borrow_mut();
        let mut values = vec![0.0; program.output_count()];
        program.run(&input.to_numbers(), &mut values);
        let measures = &values[self.outputs..];
        let checks: Vec<(Check, f64)> = self
            .checks
            .iter()
            .copied()
            .zip(measures.iter().copied())
            .collect();
        limits::verdict(&checks)?;
        let output = M::Output::<f64>::from_numbers(values[..self.outputs].iter().copied())
            .unwrap_or_else(|| unreachable!("one graph output per number"));
        state::check_finite_output(&output)?;
        Ok(output)
    }
}

/// Both models of one geometry, expanded once and interpreted per call.
/// Not `Sync`: the interpreter's registers are reused between calls.
pub struct Interpreted {
    idm: Compiled,
    ddm: Compiled,
}

impl Interpreted {
    /// Expands both models of `geometry` with every simplification rule.
    pub fn new(geometry: Geometry) -> Self {
        Interpreted {
            idm: Compiled::new(expand::<Idm>(&geometry, Rules::all())),
            ddm: Compiled::new(expand::<Ddm>(&geometry, Rules::all())),
        }
    }
}

impl Engine for Interpreted {
    fn idm(&self, input: &IdmInput) -> Result<IdmOutput, ModelError> {
        self.idm.answer::<Idm>(input)
    }

    fn ddm(&self, input: &DdmInput) -> Result<DdmOutput, ModelError> {
        self.ddm.answer::<Ddm>(input)
    }
}
