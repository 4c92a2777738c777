//! The expanded graphs run by the interpreter: `eval --engine symbolic`.
//!
//! It evaluates the very [`Dag`](crate::symbolic::Dag) the emitter turns
//! into code, so the symbolic path is checked without compiling anything.

use std::cell::{OnceCell, RefCell};

use nalgebra::DMatrix;

use super::{Expanded, expand};
use crate::engine::{Engine, check_input};
use crate::geometry::Geometry;
use crate::limits::{self, Check, ModelError};
use crate::model::fk::{self, FkRates, FkStep};
use crate::model::{Answer, Ddm, Idm, Model};
use crate::numbers::Numbers;
use crate::parameters::COUNT;
use crate::state::{self, DdmInput, DdmOutput, FkInput, FkOutput, IdmInput, IdmOutput};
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
        let Answer { output, checks } = self.run::<M>(input);
        limits::verdict(&checks)?;
        state::check_finite_output(&output)?;
        Ok(output)
    }

    /// The graph at `inputs`, unchecked: its outputs and the measures of
    /// its checks.
    fn run_numbers(&self, inputs: &[f64]) -> (Vec<f64>, Vec<(Check, f64)>) {
        let mut program = self.program.borrow_mut();
        let mut values = vec![0.0; program.output_count()];
        program.run(inputs, &mut values);
        let checks = self
            .checks
            .iter()
            .copied()
            .zip(values[self.outputs..].iter().copied())
            .collect();
        values.truncate(self.outputs);
        (values, checks)
    }

    /// The graph of model `M` at `input`, unchecked: its output and the
    /// measures of its checks.
    fn run<M: Model>(&self, input: &M::Input<f64>) -> Answer<M::Output<f64>, f64> {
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
        let output = M::Output::<f64>::from_numbers(values[..self.outputs].iter().copied())
            .unwrap_or_else(|| unreachable!("one graph output per number"));
        Answer { output, checks }
    }
}

/// The models of one geometry, expanded once and interpreted per call.
/// Not `Sync`: the interpreter's registers are reused between calls.
pub struct Interpreted {
    idm: Compiled,
    ddm: Compiled,
    fk_step: Compiled,
    fk_rates: Compiled,
    /// Built on first use: 160 columns cost the expansion of as many IDMs.
    regressor: OnceCell<Compiled>,
    geometry: Geometry,
}

impl Interpreted {
    /// Expands the models of `geometry` with every simplification rule.
    pub fn new(geometry: Geometry) -> Self {
        Interpreted {
            idm: Compiled::new(expand::<Idm>(&geometry, Rules::all())),
            ddm: Compiled::new(expand::<Ddm>(&geometry, Rules::all())),
            fk_step: Compiled::new(expand::<FkStep>(&geometry, Rules::all())),
            fk_rates: Compiled::new(expand::<FkRates>(&geometry, Rules::all())),
            regressor: OnceCell::new(),
            geometry,
        }
    }

    /// The regressor `W` at `input` (6 x [`COUNT`]), from the graph of
    /// [`regressor`](super::regressor), after the IDM's checks.
    pub fn regressor(&self, input: &IdmInput) -> Result<DMatrix<f64>, ModelError> {
        check_input::<Idm>(input)?;
        let compiled = self
            .regressor
            .get_or_init(|| Compiled::new(super::regressor(&self.geometry, Rules::all())));
        let (columns, checks) = compiled.run_numbers(&input.to_numbers());
        limits::verdict(&checks)?;
        if !columns.iter().all(|x| x.is_finite()) {
            return Err(ModelError::NonFiniteResult);
        }
        // `columns[j][i]` is W's entry (i, j): column-major already.
        Ok(DMatrix::from_column_slice(6, COUNT, &columns))
    }
}

impl Engine for Interpreted {
    fn idm(&self, input: &IdmInput) -> Result<IdmOutput, ModelError> {
        self.idm.answer::<Idm>(input)
    }

    fn ddm(&self, input: &DdmInput) -> Result<DdmOutput, ModelError> {
        self.ddm.answer::<Ddm>(input)
    }

    /// The step's graph repeated by [`fk::search`], then the rate maps'
    /// graph at the answer when rates are given.
    fn fk(&self, input: &FkInput) -> Result<FkOutput, ModelError> {
        let start = fk::search_input(&self.geometry, input)?;
        let found = fk::search(&start, |at| self.fk_step.run::<FkStep>(at))?;
        let output = found.answer(input, |at| {
            let Answer { output, checks } = self.fk_rates.run::<FkRates>(at);
            limits::verdict(&checks).map_err(|error| match error {
                ModelError::PlatformSingular { rcond } => ModelError::FkSingular {
                    iteration: found.iterations,
                    rcond,
                },
                error => error,
            })?;
            Ok(output)
        })?;
        output.check_finite()?;
        Ok(output)
    }
}
