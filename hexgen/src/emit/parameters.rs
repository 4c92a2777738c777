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
use super::expr::{self, Builder};
use super::float::Float;
use super::lower::lower;
use super::model::{destructured, finite, ident, lints, nested, verdict};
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
    /// `idm_with_parameters` and `ddm_with_parameters`.
    with_parameters: Option<[Expanded; 2]>,
    regressor: Option<Expanded>,
    names: Vec<String>,
    values: Vec<f64>,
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
        Ok(RunTime {
            with_parameters: with_parameters.then(|| {
                [
                    expand::idm_with_parameters(geometry, &base, Rules::all()),
                    expand::ddm_with_parameters(geometry, &base, Rules::all()),
                ]
            }),
            regressor: regressor.then(|| expand::base_regressor(geometry, &base, Rules::all())),
            names: base.names(geometry),
            values: base.values(&Standard::of(geometry)),
        })
    }

    /// Each emitted function's name (without `_f32`) and graph.
    pub fn graphs(&self) -> impl Iterator<Item = (&'static str, &Expanded)> {
        let with = self
            .with_parameters
            .iter()
            .flat_map(|[idm, ddm]| [("idm_with_parameters", idm), ("ddm_with_parameters", ddm)]);
        with.chain(self.regressor.iter().map(|r| ("regressor", r)))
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
        let accel = self.with_parameters.as_ref().map(|[_, ddm]| {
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
        let ty = float.ty();
        let n = Literal::usize_unsuffixed(self.values.len());
        self.graphs()
            .map(|(name, expanded)| {
                let function = match name {
                    "idm_with_parameters" => Function {
                        expanded,
                        input: IdmInput::<f64>::block_list(),
                        types: ("IdmInput", quote!([#ty; 6])),
                        parameters: true,
                        doc: "The actuator forces of the inverse dynamic model (`{}`) with the base\n \
                              parameters `parameters` instead of the file's: `W_b χ_b`, after the\n \
                              same checks as `idm`. The joint motion is `idm`'s, and base parameters\n \
                              do not determine the S joints' forces.",
                    },
                    "ddm_with_parameters" => Function {
                        expanded,
                        input: DdmInput::<f64>::block_list(),
                        types: ("DdmInput", quote!(PlatformAcceleration<#ty>)),
                        parameters: true,
                        doc: "The platform's acceleration of the direct dynamic model (`{}`) with the\n \
                              base parameters `parameters` instead of the file's: the acceleration\n \
                              whose `idm_with_parameters` forces are `input`'s, after the same checks\n \
                              as `ddm`. Its mass matrix is positive definite for the base parameters\n \
                              of a physical robot. The joint accelerations are `ddm`'s.",
                    },
                    _ => Function {
                        expanded,
                        input: IdmInput::<f64>::block_list(),
                        types: ("IdmInput", quote!([[#ty; 6]; #n])),
                        parameters: false,
                        doc: "The base regressor `W_b` of the inverse dynamic model (`{}`): row `k` is\n \
                              the six actuator forces per unit of base parameter `k` (named by\n \
                              [`PARAMETER_NAMES`]), so that the forces of parameters `χ_b` are\n \
                              `Σ_k W_b[k] χ_b[k]`, after the same checks as `idm`.",
                    },
                };
                function.tokens(self, geometry, name, float, math)
            })
            .collect()
    }
}

/// One function over the base parameters.
struct Function<'a> {
    expanded: &'a Expanded,
    input: Vec<Block>,
    /// Its input struct and what it returns, over `T`.
    types: (&'static str, TokenStream),
    /// Whether it takes `parameters: &Parameters<T>`.
    parameters: bool,
    /// Its doc, `{}` the geometry's name.
    doc: &'static str,
}

impl Function<'_> {
    fn tokens(
        &self,
        run_time: &RunTime,
        geometry: &Geometry,
        name: &str,
        float: Float,
        math: Math,
    ) -> TokenStream {
        let ty = float.ty();
        let (mut pattern, mut variables) = destructured(&self.input);
        let input_type = format_ident!("{}", self.types.0);
        let mut arguments = vec![quote!(input: &#input_type<#ty>)];
        if self.parameters {
            let chi: Vec<Ident> = variables_of(&run_time.block())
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
        let expanded = self.expanded;
        let lowered = lower(&expanded.dag, &variables, &builder);
        let outputs = &lowered.outputs[..expanded.outputs];
        let mut values = outputs.iter().map(|e| e.clone().into_tokens());
        let result = match expanded.model {
            "idm" => nested(&[6], &mut values),
            "regressor" => nested(&expanded.blocks[0].shape, &mut values),
            _ => {
                let fields = expanded.blocks.iter().map(|block| {
                    let key = ident(block.key);
                    let value = nested(&block.shape, &mut values);
                    quote!(#key: #value)
                });
                quote!(PlatformAcceleration { #(#fields),* })
            }
        };
        let finite_input = expr::all(variables.iter().map(|v| quote!(#v.is_finite())));
        let statements = &lowered.statements;
        let checks = verdict(expanded, float, &lowered);
        let finite_output = finite(outputs.iter());
        let name = format_ident!("{name}{}", float.fn_suffix());
        let doc = super::doc(&format!(
            " {}\n\n # Errors\n\n The first failed check, in the order of [`Error`].",
            self.doc.replace("{}", &geometry.name),
        ));
        let allow = lints(float);
        let output_type = &self.types.1;
        quote! {
            #doc
            #allow
            pub fn #name(#(#arguments),*) -> Result<#output_type, Error> {
                #(#pattern)*
                if !(#finite_input) {
                    return Err(Error::NonFiniteInput);
                }
                #(#statements)*
                #checks
                #finite_output
                Ok(#result)
            }
        }
    }
}
