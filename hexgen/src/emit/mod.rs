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
mod lower;
mod model;
mod name;
mod pose;

pub use name::module_name;

use std::path::PathBuf;

use proc_macro2::TokenStream;
use quote::{format_ident, quote};

use crate::expand::{self, Expanded};
use crate::geometry::Geometry;
use crate::model::{Ddm, FkRates, FkStep, Idm, Model};
use crate::symbolic::{Dag, Node, OpCounts, Rules};
use float::Float;

/// Where square roots, `atan2` and `asin` come from. `abs`, `min` and `max`
/// are methods of `core` either way.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Math {
    /// `::libm::sqrt`, `::libm::atan2`, `::libm::asin` (and `sqrtf`, …
    /// for `f32`): the crate using the code depends on `libm`, a `no_std`
    /// crate, so the code runs on firmware without `std`.
    #[default]
    Libm,
    /// The inherent methods `x.sqrt()`, `y.atan2(x)`, `x.asin()`: no
    /// dependency, but they need `std`.
    Std,
}

/// Which float types the functions are emitted for.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Precision {
    /// `idm`, `ddm` over `f64`.
    F64,
    /// `idm_f32`, `ddm_f32` over `f32`.
    F32,
    /// All four.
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
}

/// The module of `geometry`'s models, as tokens: `pub mod NAME { … }`.
pub fn models(geometry: &Geometry, options: &Options) -> TokenStream {
    Module::expand(geometry).tokens(options)
}

/// One model, expanded, with what the emitter needs of its description.
struct Emitted {
    name: &'static str,
    expanded: Expanded,
    structs: TokenStream,
    function: fn(&Geometry, &Expanded, Float, Math) -> TokenStream,
}

impl Emitted {
    fn new<M: Model>(geometry: &Geometry) -> Self {
        Emitted {
            name: M::NAME,
            expanded: expand::expand::<M>(geometry, Rules::all()),
            structs: items::structs::<M>(),
            function: model::function::<M>,
        }
    }

    /// The forward kinematics' search around its Newton step ([`fk`]).
    fn fk(geometry: &Geometry) -> Self {
        Emitted {
            name: FkStep::NAME,
            expanded: expand::expand::<FkStep>(geometry, Rules::all()),
            structs: fk::items(),
            function: fk::function,
        }
    }
}

/// The pipeline behind every way in (the Builder, `hexapod!`, `hexgen
/// generate`): a geometry's models expanded once, then emitted as tokens
/// or as formatted source.
pub struct Module<'g> {
    geometry: &'g Geometry,
    models: Vec<Emitted>,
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
    /// Expands every model of `geometry` with every rule.
    pub fn expand(geometry: &'g Geometry) -> Self {
        Module {
            geometry,
            models: vec![
                Emitted::new::<Idm>(geometry),
                Emitted::new::<Ddm>(geometry),
                Emitted::fk(geometry),
                Emitted::new::<FkRates>(geometry),
            ],
        }
    }

    /// What each model costs per call.
    pub fn cost(&self) -> Cost {
        Cost {
            models: self
                .models
                .iter()
                .map(|m| (m.name, m.expanded.dag.op_counts()))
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
        let doc = self::doc(&module_doc(geometry, options, &self.cost()));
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
        let structs = self.models.iter().map(|m| &m.structs);
        let error = items::error(other_kinds);
        let uses_sign = self.models.iter().any(|m| uses_sign(&m.expanded.dag));
        let mut functions = TokenStream::new();
        for &float in options.precision.floats() {
            for m in &self.models {
                functions.extend((m.function)(geometry, &m.expanded, float, options.math));
            }
            functions.extend(pose::helpers(float, options.math));
            if uses_sign {
                functions.extend(items::sign(float));
            }
        }
        quote! {
            #doc
            pub mod #name {
                #track
                #thresholds
                #home
                #(#structs)*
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
    Module::expand(geometry).render(options)
}

/// [`render`], and the op counts of the models it emitted.
pub fn render_with_cost(geometry: &Geometry, options: &Options) -> (String, Cost) {
    let module = Module::expand(geometry);
    (module.render(options), module.cost())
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

/// One `#[doc]` attribute per line, so that the formatted code shows `///`
/// lines.
fn doc(text: &str) -> TokenStream {
    let lines = text.lines();
    quote!(#(#[doc = #lines])*)
}

fn uses_sign(dag: &Dag) -> bool {
    dag.nodes().iter().any(|n| matches!(n, Node::Sign(_)))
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
             needs only `core` and `libm`."
        }
        Math::Std => "Square roots, `atan2`, `asin`, `sin` and `cos` are `std`'s methods.",
    };
    let costs: String = cost
        .models
        .iter()
        .map(|(name, counts)| format!("\n - {}: {}.", name.to_uppercase(), self::cost(counts)))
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
