//! The fixed workloads of hexgen's measurements: the example geometries,
//! a set of valid workspace states, and every measured function under one
//! name, so that the criterion benchmarks and `hexgen-measure` time the
//! same calls.
//!
//! A measured function is `GEOMETRY/MODEL/ENGINE` ([`Function`]), e.g.
//! `sample/idm/f64`: the generated `hexgen_generated::sample::idm` over
//! f64, `…/f32` its f32 twin, `…/reference` the generic reference
//! ([`hexgen::reference::Reference`]) on the same state. Each is called
//! through an `#[inline(never)]` wrapper of [`measured`], so it has a
//! symbol of its own in a release binary (for its size and its stack).

pub mod measured;

use std::fmt;
use std::path::PathBuf;
use std::str::FromStr;

use hexgen::reference::Reference;
use hexgen::state::{DdmInput, IdmInput, WorkspaceSampler};
use hexgen::{Engine, Geometry};

/// The example geometries, as `geometries/NAME.toml`: the two U-P-S
/// hexapods, the rotary one (R-U-S legs) and the hexaglide (P-U-S legs).
pub const GEOMETRIES: [&str; 4] = ["sample", "asymmetric", "rotary", "hexaglide"];

/// How many states each benchmark cycles through.
pub const STATES: usize = 256;

/// The seed of the states (any fixed number: the same states every run).
const SEED: u64 = 4;

/// `geometries/NAME.toml` of the workspace.
pub fn geometry_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../geometries")
        .join(format!("{name}.toml"))
}

/// The example geometry `name`.
pub fn example(name: &str) -> Result<Geometry, String> {
    Geometry::from_path(geometry_path(name)).map_err(|e| e.to_string())
}

/// `count` states of `geometry` that both models answer, drawn by
/// [`WorkspaceSampler`] (one the reference refuses is skipped); each DDM
/// input has the forces the IDM answers at its state, so both models work
/// on the same motions.
pub struct Workload {
    pub idm: Vec<IdmInput>,
    pub ddm: Vec<DdmInput>,
}

impl Workload {
    pub fn new(geometry: &Geometry, count: usize) -> Workload {
        let reference = Reference::new(geometry.clone());
        let mut sampler = WorkspaceSampler::new(geometry, SEED);
        let (mut idm, mut ddm) = (Vec::with_capacity(count), Vec::with_capacity(count));
        while idm.len() < count {
            let input = sampler.idm_input();
            let Ok(output) = reference.idm(&input) else {
                continue;
            };
            let ddm_input = DdmInput {
                state: input.state,
                forces: output.forces,
            };
            if reference.ddm(&ddm_input).is_ok() {
                idm.push(input);
                ddm.push(ddm_input);
            }
        }
        Workload { idm, ddm }
    }
}

impl Workload {
    /// Its states as the generated functions' numbers (`from_array`'s
    /// order): the IDM's, then the DDM's.
    pub fn numbers(&self) -> (Vec<[f64; 24]>, Vec<[f64; 24]>) {
        use hexgen::numbers::Numbers;
        let numbers = |n: Vec<f64>| -> [f64; 24] { n.try_into().expect("24 numbers") };
        (
            self.idm.iter().map(|i| numbers(i.to_numbers())).collect(),
            self.ddm.iter().map(|i| numbers(i.to_numbers())).collect(),
        )
    }
}

/// Cycles through `inputs`, one call of `call` per call of the closure: a
/// criterion iteration's body.
pub fn cycle<I, O>(inputs: &[I], call: impl Fn(&I) -> O) -> impl FnMut() -> O {
    let mut next = 0;
    move || {
        let output = call(std::hint::black_box(&inputs[next]));
        next = (next + 1) % inputs.len();
        output
    }
}

/// Rounds to the nearest `f32`: the input of an f32 function.
#[allow(clippy::cast_possible_truncation)] // f32 is the point
pub fn narrow(x: f64) -> f32 {
    x as f32
}

/// The dynamic models.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Model {
    Idm,
    Ddm,
}

/// What computes a model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EngineKind {
    /// The generated function over f64 (`hexgen_generated`: libm, every output).
    F64,
    /// The generated function over f32.
    F32,
    /// Over f64, with std's math (`--math std`; [`std_math`]).
    F64Std,
    /// Over f32, with std's math.
    F32Std,
    /// Over f64, only a controller's outputs (`hexgen_generated::controller`).
    F64Controller,
    /// Over f32, only a controller's outputs.
    F32Controller,
    /// `idm_batch` over f64 (`hexgen_generated::batch`): two states per
    /// call, its numbers per state.
    F64Batch,
    /// `idm_batch_f32`: four states per call.
    F32Batch,
    /// The generic reference (nalgebra, f64).
    Reference,
}

impl EngineKind {
    /// Every engine, the sample's order: the generated variants, then the reference.
    pub const ALL: [EngineKind; 9] = [
        EngineKind::F64,
        EngineKind::F32,
        EngineKind::F64Std,
        EngineKind::F32Std,
        EngineKind::F64Controller,
        EngineKind::F32Controller,
        EngineKind::F64Batch,
        EngineKind::F32Batch,
        EngineKind::Reference,
    ];

    /// Whether it is generated code over f32.
    pub fn is_f32(self) -> bool {
        matches!(
            self,
            EngineKind::F32 | EngineKind::F32Std | EngineKind::F32Controller | EngineKind::F32Batch
        )
    }

    /// States per call: a batch function's lanes (2 over f64, 4 over
    /// f32), 1 otherwise.
    pub fn states_per_call(self) -> usize {
        match self {
            EngineKind::F64Batch => 2,
            EngineKind::F32Batch => 4,
            _ => 1,
        }
    }
}

/// The sample's models generated with `math = std` (by this crate's build
/// script: `hexgen-generated` is `no_std`).
pub mod std_math {
    include!(concat!(env!("OUT_DIR"), "/std/sample.rs"));
}

/// One measured function: `GEOMETRY/MODEL/ENGINE`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Function {
    pub geometry: &'static str,
    pub model: Model,
    pub engine: EngineKind,
}

impl Function {
    /// Every measured function, geometry by geometry, IDM before DDM: every
    /// engine on the sample, the default builds and the reference on the
    /// others.
    pub fn all() -> Vec<Function> {
        let mut all = Vec::new();
        for geometry in GEOMETRIES {
            let engines: &[EngineKind] = if geometry == "sample" {
                &EngineKind::ALL
            } else {
                &[EngineKind::F64, EngineKind::F32, EngineKind::Reference]
            };
            for model in [Model::Idm, Model::Ddm] {
                for &engine in engines {
                    all.push(Function {
                        geometry,
                        model,
                        engine,
                    });
                }
            }
        }
        all
    }
}

impl fmt::Display for Model {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Model::Idm => "idm",
            Model::Ddm => "ddm",
        })
    }
}

impl fmt::Display for EngineKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            EngineKind::F64 => "f64",
            EngineKind::F32 => "f32",
            EngineKind::F64Std => "f64-std",
            EngineKind::F32Std => "f32-std",
            EngineKind::F64Controller => "f64-controller",
            EngineKind::F32Controller => "f32-controller",
            EngineKind::F64Batch => "f64-batch",
            EngineKind::F32Batch => "f32-batch",
            EngineKind::Reference => "reference",
        })
    }
}

impl fmt::Display for Function {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}/{}", self.geometry, self.model, self.engine)
    }
}

impl FromStr for Function {
    type Err = String;

    fn from_str(s: &str) -> Result<Function, String> {
        Function::all()
            .into_iter()
            .find(|f| f.to_string() == s)
            .ok_or_else(|| {
                let names: Vec<String> = Function::all().iter().map(Function::to_string).collect();
                format!("unknown function `{s}`: one of {}", names.join(", "))
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use hexgen::Engine;

    #[test]
    fn every_function_name_reads_back() {
        let all = Function::all();
        // Every engine of the sample's two models, and the default builds
        // and the reference of the other three geometries'.
        assert_eq!(all.len(), 2 * EngineKind::ALL.len() + 3 * 2 * 3);
        for function in all {
            assert_eq!(function.to_string().parse::<Function>(), Ok(function));
        }
        assert!("sample/idm/f16".parse::<Function>().is_err());
    }

    #[test]
    fn the_workload_is_states_both_models_answer_with_the_idms_forces() {
        let geometry = example("asymmetric").expect("bundled");
        let workload = Workload::new(&geometry, 16);
        assert_eq!((workload.idm.len(), workload.ddm.len()), (16, 16));
        let reference = Reference::new(geometry);
        for (idm, ddm) in workload.idm.iter().zip(&workload.ddm) {
            let forces = reference.idm(idm).expect("accepted").forces;
            assert_eq!((ddm.state, ddm.forces), (idm.state, forces));
            assert!(reference.ddm(ddm).is_ok());
        }
        let again = Workload::new(&example("asymmetric").expect("bundled"), 16);
        assert_eq!(again.idm, workload.idm, "the same states every run");
    }
}
