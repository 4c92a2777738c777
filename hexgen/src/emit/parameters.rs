//! The models with base parameters given at run time (`Parameters`, the file's values, `idm_with_parameters`, `ddm_with_parameters`) and the base regressor `regressor`.
//!
//! The graphs are [`expand::idm_with_parameters`] and
//! [`expand::ddm_with_parameters`]: the same kinematics, checks and solves
//! as `idm` and `ddm`, with each base parameter an input where the folded
//! models have the file's numbers; and [`expand::base_regressor`], the
//! IDM's forces per unit of each base parameter. Its order is `hexgen
//! parameters`' (the same seed, [`parameters::SEED`]), so a P.json that
//! `hexgen identify` wrote fills `Parameters` value by value.

use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};

use super::Math;
use super::expr::Builder;
use super::float::Float;
use super::lower::lower;
use super::model::{body, destructured, ident, lints, nested};
use super::name::variables as variables_of;
use crate::expand::{self, Expanded};
use crate::geometry::Geometry;
use crate::numbers::{Block, Numbers};
use crate::parameters::{self, Base, Standard};
use crate::state::{DdmInput, IdmInput, PlatformAcceleration};
use crate::symbolic::Rules;

/// The base parameters of one geometry and the graphs over them that the
/// module's opt-ins ask for.
pub(super) struct RunTime {
    graphs: Vec<(Function, Expanded)>,
    names: Vec<String>,
    values: Vec<f64>,
}

/// A function over the base parameters.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Function {
    /// `idm_with_parameters`: the IDM's forces.
    Idm,
    /// `ddm_with_parameters`: the DDM's platform acceleration.
    Ddm,
    /// `regressor`: the base regressor, which takes no parameters.
    Regressor,
}

impl RunTime {
    /// `geometry`'s base parameters (as `hexgen parameters` finds them)
    /// and, as asked, the models with parameters and the regressor; the
    /// error says why there are none.
    pub fn new(
        geometry: &Geometry,
        with_parameters: bool,
        regressor: bool,
    ) -> Result<RunTime, parameters::BaseError> {
        let base = Base::of(geometry, parameters::SEED)?;
        let mut graphs = Vec::new();
        if with_parameters {
            graphs.push((
                Function::Idm,
                expand::idm_with_parameters(geometry, &base, Rules::all()),
            ));
            graphs.push((
                Function::Ddm,
                expand::ddm_with_parameters(geometry, &base, Rules::all()),
            ));
        }
        if regressor {
            graphs.push((
                Function::Regressor,
                expand::base_regressor(geometry, &base, Rules::all()),
            ));
        }
        Ok(RunTime {
            graphs,
            names: base.names(geometry),
            values: base.values(&Standard::of(geometry)),
        })
    }

    /// Each emitted function's name (without `_f32`) and graph.
    pub fn graphs(&self) -> impl Iterator<Item = (&'static str, &Expanded)> {
        self.graphs.iter().map(|(f, e)| (f.name(), e))
    }

    /// The graph's parameter inputs as a block of `Parameters`.
    fn block(&self) -> Block {
        Block {
            key: "values",
            symbol: "chi",
            shape: vec![self.values.len()],
            doc: "",
        }
    }

    /// `Parameters`, its names and the file's values in each precision.
    pub fn items(&self, floats: &[Float]) -> TokenStream {
        let n = Literal::usize_unsuffixed(self.values.len());
        let names = &self.names;
        let constants = floats.iter().map(|&float| {
            let ty = float.ty();
            let name = format_ident!("PARAMETERS{}", float.fn_suffix().to_uppercase());
            let values = self.values.iter().map(|&x| float.literal(x, false).0);
            let doc = super::doc(&format!(
                " The geometry file's base parameters{}.",
                match float {
                    Float::F64 => "",
                    Float::F32 => ", rounded to `f32`",
                }
            ));
            quote! {
                #doc
                #[allow(clippy::approx_constant, clippy::excessive_precision, clippy::unreadable_literal)]
                pub const #name: Parameters<#ty> = Parameters { values: [#(#values),*] };
            }
        });
        let accel = self
            .graphs
            .iter()
            .find(|(f, _)| *f == Function::Ddm)
            .map(|(_, ddm)| {
                super::items::plain(
                    &format_ident!("PlatformAcceleration"),
                    PlatformAcceleration::<f64>::doc(),
                    &ddm.blocks,
                )
            });
        quote! {
            #accel

            /// The base parameters, in the order of [`PARAMETER_NAMES`]
            /// (`hexgen parameters`' and P.json's): each the combination of
            /// standard parameters its name says.
            #[derive(Clone, Copy, Debug, PartialEq)]
            pub struct Parameters<T = f64> {
                pub values: [T; #n],
            }

            /// What each of [`Parameters`]' values stands for.
            pub const PARAMETER_NAMES: [&str; #n] = [#(#names),*];

            #(#constants)*
        }
    }

    /// `pub fn idm_with_parameters(input: &IdmInput<f64>, parameters:
    /// &Parameters<f64>) -> Result<[f64; 6], Error>`, `pub fn
    /// ddm_with_parameters(input: &DdmInput<f64>, parameters:
    /// &Parameters<f64>) -> Result<PlatformAcceleration<f64>, Error>` and
    /// `pub fn regressor(input: &IdmInput<f64>) -> Result<[[f64; 6]; B],
    /// Error>`, as asked (or `_f32`).
    pub fn functions(&self, geometry: &Geometry, float: Float, math: Math) -> TokenStream {
        self.graphs
            .iter()
            .map(|(function, expanded)| self.function(*function, expanded, geometry, float, math))
            .collect()
    }

    fn function(
        &self,
        function: Function,
        expanded: &Expanded,
        geometry: &Geometry,
        float: Float,
        math: Math,
    ) -> TokenStream {
        let ty = float.ty();
        let (input_type, input_blocks) = function.input();
        let (mut pattern, mut variables) = destructured(&input_blocks);
        let input_type = format_ident!("{input_type}");
        let mut arguments = vec![quote!(input: &#input_type<#ty>)];
        if function != Function::Regressor {
            let chi: Vec<Ident> = variables_of(&self.block())
                .iter()
                .map(|v| ident(v))
                .collect();
            pattern.push(quote!(let [#(#chi),*] = parameters.values;));
            variables.extend(chi);
            arguments.push(quote!(parameters: &Parameters<#ty>));
        }
        let builder = Builder {
            float,
            math,
            lanes: false,
        };
        let lowered = lower(&expanded.dag, &variables, &builder);
        let mut values = lowered.outputs[..expanded.outputs]
            .iter()
            .map(|e| e.clone().into_tokens());
        let n = Literal::usize_unsuffixed(self.values.len());
        let (output_type, result) = match function {
            Function::Idm => (quote!([#ty; 6]), nested(&[6], &mut values)),
            Function::Regressor => (
                quote!([[#ty; 6]; #n]),
                nested(&expanded.blocks[0].shape, &mut values),
            ),
            Function::Ddm => {
                let fields: Vec<TokenStream> = expanded
                    .blocks
                    .iter()
                    .map(|block| {
                        let key = ident(block.key);
                        let value = nested(&block.shape, &mut values);
                        quote!(#key: #value)
                    })
                    .collect();
                (
                    quote!(PlatformAcceleration<#ty>),
                    quote!(PlatformAcceleration { #(#fields),* }),
                )
            }
        };
        let body = body(&pattern, &variables, &lowered, expanded, float, &result);
        let name = format_ident!("{}{}", function.name(), float.fn_suffix());
        let doc = super::doc(&format!(
            " {}\n\n # Errors\n\n The first failed check, in the order of [`Error`].",
            function.doc().replace("{}", &geometry.name),
        ));
        let allow = lints(float);
        quote! {
            #doc
            #allow
            pub fn #name(#(#arguments),*) -> Result<#output_type, Error> {
                #body
            }
        }
    }
}

impl Function {
    /// Its name, without `_f32`.
    pub fn name(self) -> &'static str {
        match self {
            Function::Idm => "idm_with_parameters",
            Function::Ddm => "ddm_with_parameters",
            Function::Regressor => "regressor",
        }
    }

    /// Its input struct: its name and its blocks.
    fn input(self) -> (&'static str, Vec<Block>) {
        match self {
            Function::Ddm => ("DdmInput", DdmInput::<f64>::block_list()),
            Function::Idm | Function::Regressor => ("IdmInput", IdmInput::<f64>::block_list()),
        }
    }

    /// Its doc, `{}` the geometry's name.
    fn doc(self) -> &'static str {
        match self {
            Function::Idm => {
                "The actuator forces of the inverse dynamic model (`{}`) with the base\n \
                 parameters `parameters` instead of the file's: `W_b χ_b`, after the\n \
                 same checks as `idm`. The joint motion is `idm`'s, and base parameters\n \
                 do not determine the S joints' forces."
            }
            Function::Ddm => {
                "The platform's acceleration of the direct dynamic model (`{}`) with the\n \
                 base parameters `parameters` instead of the file's: the acceleration\n \
                 whose `idm_with_parameters` forces are `input`'s, after the same checks\n \
                 as `ddm`. Its mass matrix is positive definite for the base parameters\n \
                 of a physical robot. The joint accelerations are `ddm`'s."
            }
            Function::Regressor => {
                "The base regressor `W_b` of the inverse dynamic model (`{}`): row `k` is\n \
                 the six actuator forces per unit of base parameter `k` (named by\n \
                 [`PARAMETER_NAMES`]), so that the forces of parameters `χ_b` are\n \
                 `Σ_k W_b[k] χ_b[k]`, after the same checks as `idm`."
            }
        }
    }
}
