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
/// call, already in the function's own types), how many states each call
/// answers (a batch function's lanes), and the function itself.
pub trait Visitor {
    fn visit<I, O, F: Fn(&I) -> O>(&mut self, inputs: &[I], states_per_call: usize, call: F);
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
    ($name:ident, $($module:ident)::+) => {
        pub mod $name {
            //! The generated module's functions, each behind a wrapper.

            use hexgen::state::{DdmInput, IdmInput};
            use $($module)::+ as m;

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

            /// The module's inputs for `inputs` in groups of `N` (the
            /// last ones dropped if their number is not a multiple of `N`).
            pub fn batches<I: Copy, const N: usize>(inputs: &[I]) -> Vec<[I; N]> {
                inputs
                    .chunks_exact(N)
                    .map(|group| std::array::from_fn(|k| group[k]))
                    .collect()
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

generated!(sample, hexgen_generated::sample);
generated!(asymmetric, hexgen_generated::asymmetric);
generated!(rotary, hexgen_generated::rotary);
generated!(hexaglide, hexgen_generated::hexaglide);
generated!(sample_std, crate::std_math::sample);
generated!(sample_controller, hexgen_generated::controller::sample);
generated!(sample_batch, hexgen_generated::batch::sample);

/// The batch functions of `hexgen_generated::batch::sample`, each behind a wrapper.
pub mod batch {
    use hexgen_generated::batch::sample as m;

    #[inline(never)]
    pub fn idm(states: &[m::IdmInput<f64>; 2]) -> [Result<m::IdmOutput<f64>, m::Error>; 2] {
        m::idm_batch(states)
    }

    #[inline(never)]
    pub fn idm_f32(states: &[m::IdmInput<f32>; 4]) -> [Result<m::IdmOutput<f32>, m::Error>; 4] {
        m::idm_batch_f32(states)
    }

    #[inline(never)]
    pub fn ddm(states: &[m::DdmInput<f64>; 2]) -> [Result<m::DdmOutput<f64>, m::Error>; 2] {
        m::ddm_batch(states)
    }

    #[inline(never)]
    pub fn ddm_f32(states: &[m::DdmInput<f32>; 4]) -> [Result<m::DdmOutput<f32>, m::Error>; 4] {
        m::ddm_batch_f32(states)
    }
}

/// Hands a batch function to the visitor: the inputs in groups of its
/// lanes (two f64 states, four f32).
fn visit_batch(model: Model, f32: bool, w: &Workload, v: &mut impl Visitor) {
    use sample_batch::{batches, ddm_input, idm_input};
    match (model, f32) {
        (Model::Idm, false) => {
            let inputs: Vec<_> = w.idm.iter().map(|i| idm_input(i, to_f64)).collect();
            v.visit(&batches::<_, 2>(&inputs), 2, batch::idm);
        }
        (Model::Idm, true) => {
            let inputs: Vec<_> = w.idm.iter().map(|i| idm_input(i, to_f32)).collect();
            v.visit(&batches::<_, 4>(&inputs), 4, batch::idm_f32);
        }
        (Model::Ddm, false) => {
            let inputs: Vec<_> = w.ddm.iter().map(|i| ddm_input(i, to_f64)).collect();
            v.visit(&batches::<_, 2>(&inputs), 2, batch::ddm);
        }
        (Model::Ddm, true) => {
            let inputs: Vec<_> = w.ddm.iter().map(|i| ddm_input(i, to_f32)).collect();
            v.visit(&batches::<_, 4>(&inputs), 4, batch::ddm_f32);
        }
    }
}

fn to_f64(x: f64) -> f64 {
    x
}

#[allow(clippy::cast_possible_truncation)] // f32 is the point
fn to_f32(x: f64) -> f32 {
    x as f32
}

/// Hands one generated module's function to the visitor, over f32 if
/// `$f32`.
macro_rules! visit_generated {
    ($module:ident, $model:expr, $f32:expr, $workload:expr, $visitor:expr) => {{
        let (w, v) = ($workload, $visitor);
        match ($model, $f32) {
            (Model::Idm, false) => {
                let inputs: Vec<_> = w
                    .idm
                    .iter()
                    .map(|i| $module::idm_input(i, to_f64))
                    .collect();
                v.visit(&inputs, 1, $module::idm);
            }
            (Model::Idm, true) => {
                let inputs: Vec<_> = w
                    .idm
                    .iter()
                    .map(|i| $module::idm_input(i, to_f32))
                    .collect();
                v.visit(&inputs, 1, $module::idm_f32);
            }
            (Model::Ddm, false) => {
                let inputs: Vec<_> = w
                    .ddm
                    .iter()
                    .map(|i| $module::ddm_input(i, to_f64))
                    .collect();
                v.visit(&inputs, 1, $module::ddm);
            }
            (Model::Ddm, true) => {
                let inputs: Vec<_> = w
                    .ddm
                    .iter()
                    .map(|i| $module::ddm_input(i, to_f32))
                    .collect();
                v.visit(&inputs, 1, $module::ddm_f32);
            }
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
            visitor.visit(&workload.idm, 1, |input| reference_idm(&reference, input));
        }
        (_, Model::Ddm, EngineKind::Reference) => {
            let reference = Reference::new(geometry.clone());
            visitor.visit(&workload.ddm, 1, |input| reference_ddm(&reference, input));
        }
        ("sample", model, EngineKind::F64 | EngineKind::F32) => {
            visit_generated!(sample, model, function.engine.is_f32(), workload, visitor)
        }
        ("sample", model, EngineKind::F64Std | EngineKind::F32Std) => {
            visit_generated!(
                sample_std,
                model,
                function.engine.is_f32(),
                workload,
                visitor
            )
        }
        ("sample", model, EngineKind::F64Controller | EngineKind::F32Controller) => {
            let f32 = function.engine.is_f32();
            visit_generated!(sample_controller, model, f32, workload, visitor)
        }
        ("sample", model, EngineKind::F64Batch | EngineKind::F32Batch) => {
            visit_batch(model, function.engine.is_f32(), workload, visitor);
        }
        ("asymmetric", model, EngineKind::F64 | EngineKind::F32) => {
            visit_generated!(
                asymmetric,
                model,
                function.engine.is_f32(),
                workload,
                visitor
            )
        }
        ("rotary", model, EngineKind::F64 | EngineKind::F32) => {
            visit_generated!(rotary, model, function.engine.is_f32(), workload, visitor)
        }
        ("hexaglide", model, EngineKind::F64 | EngineKind::F32) => {
            visit_generated!(
                hexaglide,
                model,
                function.engine.is_f32(),
                workload,
                visitor
            )
        }
        (other, _, engine) => return Err(format!("no generated module `{other}` for {engine}")),
    }
    Ok(())
}
