//! Every measured function behind an `#[inline(never)]` wrapper, and the
//! dispatch from a [`Function`] name to its inputs and its wrapper.
//!
//! The generated functions are called as a firmware would: on their own
//! plain structs, converted from the workload's states before any timing.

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

/// The wrappers and input conversions of one generated module.
macro_rules! generated {
    ($module:ident) => {
        pub mod $module {
            //! The generated module's functions, each behind a wrapper.

            use hexgen::state::{DdmInput, IdmInput};
            use hexgen_generated::$module as m;

            #[inline(never)]
            pub fn idm(input: &m::IdmInput<f64>) -> Result<m::IdmOutput<f64>, m::Error> {
                m::idm(input)
            }

            #[inline(never)]
            pub fn idm_f32(input: &m::IdmInput<f32>) -> Result<m::IdmOutput<f32>, m::Error> {
                m::idm_f32(input)
            }

            #[inline(never)]
            pub fn ddm(input: &m::DdmInput<f64>) -> Result<m::DdmOutput<f64>, m::Error> {
                m::ddm(input)
            }

            #[inline(never)]
            pub fn ddm_f32(input: &m::DdmInput<f32>) -> Result<m::DdmOutput<f32>, m::Error> {
                m::ddm_f32(input)
            }

            /// The module's IDM input for `input`, each number `convert`ed.
            pub fn idm_input<T: Copy>(input: &IdmInput, convert: fn(f64) -> T) -> m::IdmInput<T> {
                let s = &input.state;
                m::IdmInput {
                    position: s.position.map(convert),
                    rotation: s.rotation.map(|row| row.map(convert)),
                    velocity: s.velocity.map(convert),
                    angular_velocity: s.angular_velocity.map(convert),
                    acceleration: input.accel.acceleration.map(convert),
                    angular_acceleration: input.accel.angular_acceleration.map(convert),
                }
            }

            /// The module's DDM input for `input`, each number `convert`ed.
            pub fn ddm_input<T: Copy>(input: &DdmInput, convert: fn(f64) -> T) -> m::DdmInput<T> {
                let s = &input.state;
                m::DdmInput {
                    position: s.position.map(convert),
                    rotation: s.rotation.map(|row| row.map(convert)),
                    velocity: s.velocity.map(convert),
                    angular_velocity: s.angular_velocity.map(convert),
                    forces: input.forces.map(convert),
                }
            }
        }
    };
}

generated!(sample);
generated!(asymmetric);

fn to_f64(x: f64) -> f64 {
    x
}

#[allow(clippy::cast_possible_truncation)] // f32 is the point
fn to_f32(x: f64) -> f32 {
    x as f32
}

/// Hands one generated module's function to the visitor.
macro_rules! visit_generated {
    ($module:ident, $model:expr, $engine:expr, $workload:expr, $visitor:expr) => {{
        let (w, v) = ($workload, $visitor);
        match ($model, $engine) {
            (Model::Idm, EngineKind::F64) => {
                let inputs: Vec<_> = w
                    .idm
                    .iter()
                    .map(|i| $module::idm_input(i, to_f64))
                    .collect();
                v.visit(&inputs, $module::idm);
            }
            (Model::Idm, EngineKind::F32) => {
                let inputs: Vec<_> = w
                    .idm
                    .iter()
                    .map(|i| $module::idm_input(i, to_f32))
                    .collect();
                v.visit(&inputs, $module::idm_f32);
            }
            (Model::Ddm, EngineKind::F64) => {
                let inputs: Vec<_> = w
                    .ddm
                    .iter()
                    .map(|i| $module::ddm_input(i, to_f64))
                    .collect();
                v.visit(&inputs, $module::ddm);
            }
            (Model::Ddm, EngineKind::F32) => {
                let inputs: Vec<_> = w
                    .ddm
                    .iter()
                    .map(|i| $module::ddm_input(i, to_f32))
                    .collect();
                v.visit(&inputs, $module::ddm_f32);
            }
            (_, EngineKind::Reference) => unreachable!("the reference is not generated"),
        }
    }};
}

/// Hands `function`'s inputs (from `workload`, of `geometry`, which must be
/// `function.geometry`'s) and the function to `visitor`.
pub fn visit(
    function: Function,
    geometry: &Geometry,
    workload: &Workload,
    visitor: &mut impl Visitor,
) -> Result<(), String> {
    match (function.geometry, function.model, function.engine) {
        (_, Model::Idm, EngineKind::Reference) => {
            let reference = Reference::new(geometry.clone());
            visitor.visit(&workload.idm, |input| reference_idm(&reference, input));
        }
        (_, Model::Ddm, EngineKind::Reference) => {
            let reference = Reference::new(geometry.clone());
            visitor.visit(&workload.ddm, |input| reference_ddm(&reference, input));
        }
        ("sample", model, engine) => visit_generated!(sample, model, engine, workload, visitor),
        ("asymmetric", model, engine) => {
            visit_generated!(asymmetric, model, engine, workload, visitor)
        }
        (other, ..) => return Err(format!("no generated module `{other}`")),
    }
    Ok(())
}
