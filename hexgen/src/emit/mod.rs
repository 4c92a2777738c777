//! Rust code for one geometry: a module of flat, straight-line functions.
//!
//! [`Module`] expands every model of a [`Geometry`] into graphs
//! ([`crate::expand`], every rule on) and emits, in one module named after
//! the geometry ([`module_name`]), from each model's description
//! ([`crate::model::Model`]):
//!
//! - `pub fn idm(&IdmInput<f64>) -> Result<IdmOutput<f64>, Error>`, and the
//!   same for every model, and `idm_f32`, … over `f32` (the same graph,
//!   its constants rounded to `f32`), as [`Options::precision`] asks;
//! - `pub fn fk(&FkInput<f64>) -> Result<FkOutput<f64>, Error>` (and
//!   `fk_f32`): the forward kinematics' search, the one loop of the module,
//!   a `for` over at most `FK_MAX_ITERATIONS + 1` passes of the
//!   straight-line Newton step ([`crate::model::FkStep`]'s graph); its rate
//!   maps are the model `fk_rates`;
//! - the plain structs they take and give, generic over the float type;
//! - `Error`, the thresholds of [`crate::limits`] as constants, the home
//!   pose, `rotation_from_rpy` and `check_rotation`.
//!
//! A function body destructures its input into one variable per number,
//! refuses a non-finite input, computes one `let` per graph node used more
//! than once (every other node inlined into its user, constants as
//! literals), runs the checks in the order of [`crate::limits::verdict`],
//! refuses a non-finite result and returns the output struct (`fk` runs
//! the step's in the order of [`crate::model::fk::search`]). Nothing in it
//! can panic or allocate, and it needs only `core`; square roots, `atan2`,
//! `asin`, `sin` and `cos` go through [`Math`]. The same geometry and
//! options always give the same tokens: names follow the graph's order
//! (`x0, x1, …`), no hash map is iterated.

mod expr;
mod fk;
mod float;
mod items;
mod lanes;
mod lower;
mod model;
mod name;
mod outputs;
mod parameters;
mod pose;

pub use name::module_name;
pub use outputs::{Outputs, OutputsError};

use std::path::PathBuf;

use proc_macro2::TokenStream;
use quote::{format_ident, quote};

use crate::expand::{self, Expanded};
use crate::geometry::Geometry;
use crate::model::{Ddm, FkRates, FkStep, Idm, JointIdm, Model};
use crate::numbers::{Block, Numbers};
use crate::symbolic::{Dag, Node, OpCounts, Rules};
use float::Float;

/// Where square roots, `atan2` and `asin` come from. `abs`, `min` and `max`
/// are methods of `core` either way.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Math {
    /// `::libm::sqrt`, `::libm::atan2`, `::libm::asin` (and `sqrtf`, …
    /// for `f32`): the crate using the code depends on `libm`, a `no_std`
    /// crate, so the code runs on firmware without `std`. Square roots go
    /// through the module's `sqrt`, which on x86-64 with AVX is the
    /// target's `vsqrtsd` instead (libm's legacy-SSE `sqrtsd` stalls there).
    #[default]
    Libm,
    /// The inherent methods `x.sqrt()`, `y.atan2(x)`, `x.asin()`: no
    /// dependency, but they need `std`.
    Std,
}

/// Which float types the functions are emitted for.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Precision {
    /// Every function over `f64` (`idm`, `ddm`, `fk`, …).
    F64,
    /// Every function over `f32` (`idm_f32`, `ddm_f32`, `fk_f32`, …).
    F32,
    /// Both: each function and its `_f32` twin.
    #[default]
    Both,
}

impl Precision {
    fn floats(self) -> &'static [Float] {
        match self {
            Precision::F64 => &[Float::F64],
            Precision::F32 => &[Float::F32],
            Precision::Both => &[Float::F64, Float::F32],
        }
    }
}

/// How to emit a geometry's module.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Options {
    pub math: Math,
    pub precision: Precision,
    /// The module's name; by default [`module_name`] of the geometry's name.
    pub module_name: Option<String>,
    /// The geometry file as the module's doc names it (e.g. the path given
    /// to the builder); not named when `None`.
    pub source: Option<String>,
    /// A file whose every edit must rebuild the code that includes the
    /// module, emitted as `const _: &[u8] = include_bytes!("…");` (the
    /// macro passes the geometry file's absolute path).
    pub track: Option<PathBuf>,
    /// Which outputs each model computes ([`Outputs::all`] by default).
    pub outputs: Outputs,
    /// Also emit `idm_batch`, … (`idm_batch_f32`, …): each model on two
    /// states per call (four for `f32`: one 16-byte SIMD register's worth),
    /// the states side by side in the lanes of one `wide` SIMD vector (the
    /// crate using the code depends on `wide`, `no_std`). Off by default.
    pub batch: bool,
    /// Also emit `joint_idm` (and `joint_idm_f32`): the joint-space IDM at
    /// the pose `fk` found, the rate maps and the IDM in one graph. Off by
    /// default.
    pub joint_idm: bool,
    /// Also emit `idm_with_parameters` and `ddm_with_parameters` (and
    /// `_f32`): the IDM's forces and the DDM's platform acceleration with
    /// the base parameters given at run time, the `Parameters` struct, its
    /// names and the file's values. Off by default.
    pub parameters: bool,
    /// Also emit `regressor` (and `_f32`): the base regressor, the IDM's
    /// forces per unit of each base parameter, with the `Parameters`
    /// struct, its names and the file's values. Off by default.
    pub regressor: bool,
}

/// The module of `geometry`'s models, as tokens: `pub mod NAME { … }`.
pub fn models(geometry: &Geometry, options: &Options) -> TokenStream {
    Module::expand_for(geometry, options).tokens(options)
}

/// What writes one of a model's functions (scalar or batch) from its graph.
type EmitFunction = fn(&Geometry, &Expanded, Float, Math) -> TokenStream;

/// One model, expanded, with what the emitter needs of its description.
struct Emitted {
    name: &'static str,
    expanded: Expanded,
    /// Its input and output structs, the output's with the given blocks.
    structs: fn(&[Block]) -> TokenStream,
    function: EmitFunction,
    /// Its batch function over several states, if it has one.
    batch: Option<EmitFunction>,
}

impl Emitted {
    fn new<M: Model>(geometry: &Geometry) -> Self {
        Emitted {
            name: M::NAME,
            expanded: expand::expand::<M>(geometry, Rules::all()),
            structs: items::structs::<M>,
            function: model::function::<M>,
            batch: Some(lanes::function::<M>),
        }
    }

    /// Its graph with only the outputs `outputs` keeps.
    fn selected(&self, outputs: &Outputs) -> std::borrow::Cow<'_, Expanded> {
        match outputs.of(self.name) {
            Some(kept) => std::borrow::Cow::Owned(self.expanded.keep(kept)),
            None => std::borrow::Cow::Borrowed(&self.expanded),
        }
    }

    /// The forward kinematics' search around its Newton step ([`fk`]): all
    /// of the step's outputs, which the loop needs (not one of
    /// [`output_blocks`]), and no batch function (each state's search
    /// takes its own number of steps).
    fn fk(geometry: &Geometry) -> Self {
        Emitted {
            name: FkStep::NAME,
            expanded: expand::expand::<FkStep>(geometry, Rules::all()),
            structs: |_| fk::items(),
            function: fk::function,
            batch: None,
        }
    }
}

/// Each model's name and output blocks, in the module's order: what
/// [`Outputs`] checks names against. Every model but the forward
/// kinematics' step, whose search needs all of it.
fn output_blocks() -> Vec<(&'static str, Vec<Block>)> {
    fn of<M: Model>() -> (&'static str, Vec<Block>) {
        (M::NAME, M::Output::<f64>::block_list())
    }
    vec![of::<Idm>(), of::<Ddm>(), of::<FkRates>(), of::<JointIdm>()]
}

/// The pipeline behind every way in (the Builder, `hexapod!`, `hexgen
/// generate`): a geometry's models expanded once, then emitted as tokens
/// or as formatted source.
pub struct Module<'g> {
    geometry: &'g Geometry,
    models: Vec<Emitted>,
    /// With [`Options::parameters`] or [`Options::regressor`]: the base
    /// parameters and their graphs, or why the kinematics have none.
    run_time: Option<Result<parameters::RunTime, crate::parameters::BaseError>>,
}

/// What a rendered module costs, per call of each model.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Cost {
    /// `(model name, its op counts)`, in the module's order.
    pub models: Vec<(&'static str, OpCounts)>,
}

impl Cost {
    /// The op counts of model `name`, if the module holds it.
    pub fn of(&self, name: &str) -> Option<OpCounts> {
        self.models
            .iter()
            .find(|(model, _)| *model == name)
            .map(|&(_, counts)| counts)
    }
}

impl<'g> Module<'g> {
    /// Expands every model a module holds by default with every rule.
    pub fn expand(geometry: &'g Geometry) -> Self {
        Module {
            geometry,
            models: vec![
                Emitted::new::<Idm>(geometry),
                Emitted::new::<Ddm>(geometry),
                Emitted::fk(geometry),
                Emitted::new::<FkRates>(geometry),
            ],
            run_time: None,
        }
    }

    /// [`Module::expand`], with the models `options` opts into.
    pub fn expand_for(geometry: &'g Geometry, options: &Options) -> Self {
        let mut module = Module::expand(geometry);
        if options.joint_idm {
            module.models.push(Emitted::new::<JointIdm>(geometry));
        }
        if options.parameters || options.regressor {
            module.run_time = Some(parameters::RunTime::new(
                geometry,
                options.parameters,
                options.regressor,
            ));
        }
        module
    }

    /// What each model costs per call.
    pub fn cost(&self) -> Cost {
        self.cost_of(&Outputs::all())
    }

    /// What each model costs per call with only `outputs` computed.
    pub fn cost_of(&self, outputs: &Outputs) -> Cost {
        Cost {
            models: self
                .models
                .iter()
                .map(|m| (m.name, m.selected(outputs).dag.op_counts()))
                .chain(
                    self.run_time
                        .iter()
                        .flatten()
                        .flat_map(parameters::RunTime::graphs)
                        .map(|(name, expanded)| (name, expanded.dag.op_counts())),
                )
                .collect(),
        }
    }

    /// The module as tokens: `pub mod NAME { … }`.
    pub fn tokens(&self, options: &Options) -> TokenStream {
        let geometry = self.geometry;
        let name = options
            .module_name
            .clone()
            .unwrap_or_else(|| module_name(&geometry.name));
        let name = format_ident!("{name}");
        let doc = self::doc(&module_doc(
            geometry,
            options,
            &self.cost_of(&options.outputs),
        ));
        let track = options.track.as_ref().map(|path| {
            let path = path.display().to_string();
            quote!(
                const _: &[u8] = include_bytes!(#path);
            )
        });
        let other_kinds = geometry
            .legs
            .iter()
            .any(|leg| !matches!(leg.kind, crate::geometry::LegKind::Ups));
        let thresholds = items::thresholds(other_kinds);
        let home = pose::home(geometry);
        let selected: Vec<_> = self
            .models
            .iter()
            .map(|m| (m, m.selected(&options.outputs)))
            .collect();
        let structs = selected.iter().map(|(m, e)| (m.structs)(&e.blocks));
        let error = items::error(other_kinds);
        let run_time = match &self.run_time {
            Some(Ok(run_time)) => Some(run_time),
            _ => None,
        };
        let run_time_items = match &self.run_time {
            None => TokenStream::new(),
            Some(Ok(run_time)) => run_time.items(options.precision.floats()),
            // The callers refuse such a geometry first; this names it in
            // the build if one does not.
            Some(Err(error)) => {
                let message = format!("{}: no base parameters: {error}", geometry.name);
                quote!(compile_error!(#message);)
            }
        };
        let dags = || {
            selected.iter().map(|(_, e)| &e.dag).chain(
                run_time
                    .into_iter()
                    .flat_map(|r| r.graphs().map(|(_, e)| &e.dag)),
            )
        };
        let uses_sign = dags().any(uses_sign);
        let mut functions = TokenStream::new();
        for &float in options.precision.floats() {
            for (m, expanded) in &selected {
                functions.extend((m.function)(geometry, expanded, float, options.math));
            }
            if let Some(run_time) = run_time {
                functions.extend(run_time.functions(geometry, float, options.math));
            }
            if options.batch {
                for (m, expanded) in &selected {
                    if let Some(batch) = m.batch {
                        functions.extend(batch(geometry, expanded, float, options.math));
                    }
                }
                functions.extend(lanes::helpers(float, options.math, uses_sign));
            }
            functions.extend(pose::helpers(float, options.math));
            if uses_sign {
                functions.extend(items::sign(float));
            }
            if options.math == Math::Libm && dags().any(uses_sqrt) {
                functions.extend(items::sqrt(float));
            }
        }
        quote! {
            #doc
            pub mod #name {
                #track
                #thresholds
                #home
                #(#structs)*
                #run_time_items
                #error
                #functions
            }
        }
    }

    /// The module as formatted source: a `// @generated` line, then the
    /// module laid out by prettyplease.
    pub fn render(&self, options: &Options) -> String {
        let file: syn::File = syn::parse2(self.tokens(options))
            .unwrap_or_else(|e| unreachable!("the emitted tokens are a Rust file: {e}"));
        let from = match &options.source {
            Some(source) => format!(" from {source}"),
            None => String::new(),
        };
        format!(
            "// @generated by hexgen {}{from}. Do not edit.\n\n{}",
            env!("CARGO_PKG_VERSION"),
            space_items(&prettyplease::unparse(&file))
        )
    }
}

/// [`models`] as formatted source ([`Module::render`]).
pub fn render(geometry: &Geometry, options: &Options) -> String {
    Module::expand_for(geometry, options).render(options)
}

/// [`render`], and the op counts of the models it emitted.
pub fn render_with_cost(geometry: &Geometry, options: &Options) -> (String, Cost) {
    let module = Module::expand_for(geometry, options);
    (module.render(options), module.cost_of(&options.outputs))
}

/// A blank line between the module's items, which prettyplease packs
/// together: before each line at item depth (four spaces) that follows the
/// end of an item at that depth. Only whitespace between lines changes.
fn space_items(code: &str) -> String {
    let mut out = String::with_capacity(code.len() + code.len() / 50);
    let mut previous_ends_item = false;
    for line in code.lines() {
        let at_item_depth = line.starts_with("    ") && !line.starts_with("     ");
        if previous_ends_item && at_item_depth && line != "    }" {
            out.push('\n');
        }
        previous_ends_item =
            at_item_depth && (line == "    }" || line.ends_with(';') || line.ends_with("{}"));
        out.push_str(line);
        out.push('\n');
    }
    out
}

/// The doc line of a function or struct whose outputs were chosen: ` Only
/// the outputs chosen at generation: `forces`.`
fn chosen(blocks: &[Block]) -> String {
    let keys: Vec<String> = blocks.iter().map(|b| format!("`{}`", b.key)).collect();
    format!(
        " Only the outputs chosen at generation: {}.\n",
        keys.join(", ")
    )
}

/// One `#[doc]` attribute per line, so that the formatted code shows `///`
/// lines.
fn doc(text: &str) -> TokenStream {
    let lines = text.lines();
    quote!(#(#[doc = #lines])*)
}

fn uses_sign(dag: &Dag) -> bool {
    dag.nodes().iter().any(|n| matches!(n, Node::Sign(_)))
}

fn uses_sqrt(dag: &Dag) -> bool {
    dag.nodes().iter().any(|n| matches!(n, Node::Sqrt(_)))
}

/// What the module is, where it came from, what it costs.
fn module_doc(geometry: &Geometry, options: &Options, cost: &Cost) -> String {
    let source = match &options.source {
        Some(source) => format!(" (geometry file `{source}`)"),
        None => String::new(),
    };
    let math = match options.math {
        Math::Libm => {
            "Square roots, `atan2`, `asin`, `sin` and `cos` come from the `libm` crate: the code\n \
             needs only `core` and `libm` (on x86-64 with AVX, square roots are the\n \
             target's `vsqrtsd` instead, through `core::arch`)."
        }
        Math::Std => "Square roots, `atan2`, `asin`, `sin` and `cos` are `std`'s methods.",
    };
    let math = if options.batch {
        format!(
            "{math}\n The batch functions' lanes are the `wide` crate's SIMD vectors (`no_std`)."
        )
    } else {
        math.to_string()
    };
    let costs: String = cost
        .models
        .iter()
        .map(|(name, counts)| {
            let only = match options.outputs.of(name) {
                Some(kept) => {
                    let kept: Vec<String> = kept.iter().map(|key| format!("`{key}`")).collect();
                    format!(" Only {}.", kept.join(", "))
                }
                None => String::new(),
            };
            format!(
                "\n - {}: {}.{only}",
                name.to_uppercase(),
                self::cost(counts)
            )
        })
        .collect();
    format!(
        " The dynamic models of the hexapod `{name}`{source},\n \
         generated by hexgen {version}. Do not edit: change the geometry file and\n \
         generate again.\n\n \
         Straight-line code with the geometry's numbers folded in (customized\n \
         symbolic Khalil-Guegan models): no allocation, no panic, and no loop\n \
         but `fk`'s, at most [`FK_MAX_ITERATIONS`] + 1 passes of its Newton\n \
         step.\n \
         {math}\n\n \
         Each model checks, in the order of [`Error`]: every input finite, every\n \
         leg within its stroke, each leg away from its singularities, the\n \
         platform (IDM) or the mass matrix (DDM) well conditioned, and a finite\n \
         result. It does not check that `rotation` is a rotation: run\n \
         [`check_rotation`] on one that comes from outside ([`rotation_from_rpy`]\n \
         builds one; [`HOME_POSITION`] and [`HOME_ROTATION`] are the home pose).\n{costs}",
        name = geometry.name,
        version = env!("CARGO_PKG_VERSION"),
    )
}

fn cost(c: &OpCounts) -> String {
    format!(
        "{} operations: {} multiplications, {} additions, {} divisions,\n   \
         {} negations, {} square roots, {} other calls",
        c.operations(),
        c.multiplications,
        c.additions,
        c.divisions,
        c.negations,
        c.square_roots,
        c.calls
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outputs_are_checked_against_every_model_of_a_module() {
        let geometry = crate::geometry::Geometry::from_toml_str(
            include_str!("../../../geometries/sample.toml"),
            "sample.toml",
        )
        .expect("the sample");
        let options = Options {
            joint_idm: true,
            ..Options::default()
        };
        let module = Module::expand_for(&geometry, &options);
        // Every model but the forward kinematics' step, whose search reads
        // all of it.
        let emitted: Vec<(&str, Vec<Block>)> = module
            .models
            .iter()
            .filter(|m| m.name != FkStep::NAME)
            .map(|m| (m.name, m.expanded.blocks.clone()))
            .collect();
        assert_eq!(output_blocks(), emitted);
        assert!(Outputs::all().keep(FkStep::NAME, &["position"]).is_err());
    }

    #[test]
    fn kept_outputs_leave_the_rest_out_of_the_code_and_the_cost() {
        let geometry = crate::geometry::Geometry::from_toml_str(
            include_str!("../../../geometries/sample.toml"),
            "sample.toml",
        )
        .expect("the sample");
        let outputs = Outputs::all().keep("idm", &["forces"]).expect("known");
        let options = Options {
            outputs: outputs.clone(),
            ..Options::default()
        };
        let module = Module::expand(&geometry);
        let (all, kept) = (module.cost(), module.cost_of(&outputs));
        let (all_idm, kept_idm) = (all.of("idm").unwrap(), kept.of("idm").unwrap());
        assert!(kept_idm.operations() < all_idm.operations());
        assert_eq!(kept.of("ddm"), all.of("ddm"), "the DDM keeps everything");
        let code = module.render(&options);
        let idm = code
            .split("pub fn idm(")
            .nth(1)
            .and_then(|rest| rest.split("\n    }\n").next())
            .expect("the f64 IDM");
        assert!(!idm.contains("atan2") && !idm.contains("asin"), "{idm}");
        assert!(idm.contains("forces: ["), "{idm}");
        assert!(!idm.contains("joint_positions"), "{idm}");
        assert_eq!(
            module.render(&Options::default()),
            render(&geometry, &Options::default())
        );
    }
}
