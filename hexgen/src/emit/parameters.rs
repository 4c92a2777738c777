//! The models with base parameters given at run time: `Parameters`, the file's values, `idm_with_parameters` and `ddm_with_parameters`.
//!
//! The graphs are [`expand::idm_with_parameters`] and
//! [`expand::ddm_with_parameters`]: the same kinematics, checks and solves
//! as `idm` and `ddm`, with each base parameter an input where the folded
//! models have the file's numbers. Its order is `hexgen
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

/// The base parameters of one geometry and the models' graphs over them.
pub(super) struct RunTime {
    pub idm: Expanded,
    pub ddm: Expanded,
    names: Vec<String>,
    values: Vec<f64>,
}

impl RunTime {
    /// `geometry`'s base parameters (as `hexgen parameters` finds them)
    /// and their graph; the error says why there are none.
    pub fn new(geometry: &Geometry) -> Result<RunTime, parameters::BaseError> {
        let base = Base::of(geometry, parameters::SEED)?;
        Ok(RunTime {
            idm: expand::idm_with_parameters(geometry, &base, Rules::all()),
            ddm: expand::ddm_with_parameters(geometry, &base, Rules::all()),
            names: base.names(geometry),
            values: base.values(&Standard::of(geometry)),
        })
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
        let accel = super::items::plain(
            &format_ident!("PlatformAcceleration"),
            PlatformAcceleration::<f64>::doc(),
            &self.ddm.blocks,
        );
        quote! {
            #accel

            /// The base parameters `idm_with_parameters` and
            /// `ddm_with_parameters` take, in the order
            /// of [`PARAMETER_NAMES`] (`hexgen parameters`' and P.json's):
            /// each the combination of standard parameters its name says.
            #[derive(Clone, Copy, Debug, PartialEq)]
            pub struct Parameters<T = f64> {
                pub values: [T; #n],
            }

            /// What each of [`Parameters`]' values stands for.
            pub const PARAMETER_NAMES: [&str; #n] = [#(#names),*];

            #(#constants)*
        }
    }

    /// The graphs' ops per call, by function name.
    pub fn costs(&self) -> [(&'static str, &Expanded); 2] {
        [
            ("idm_with_parameters", &self.idm),
            ("ddm_with_parameters", &self.ddm),
        ]
    }

    /// `pub fn idm_with_parameters(input: &IdmInput<f64>, parameters:
    /// &Parameters<f64>) -> Result<[f64; 6], Error>` and `pub fn
    /// ddm_with_parameters(input: &DdmInput<f64>, parameters:
    /// &Parameters<f64>) -> Result<PlatformAcceleration<f64>, Error>` (or
    /// `_f32`).
    pub fn functions(&self, geometry: &Geometry, float: Float, math: Math) -> TokenStream {
        let ty = float.ty();
        let idm = Function {
            expanded: &self.idm,
            input: IdmInput::<f64>::block_list(),
            types: ("IdmInput", quote!([#ty; 6])),
            summary: "The actuator forces of the inverse dynamic model",
            detail: "`W_b χ_b`, after the same checks as `idm`. The joint motion is `idm`'s,\n \
                     and base parameters do not determine the S joints' forces.",
        };
        let ddm = Function {
            expanded: &self.ddm,
            input: DdmInput::<f64>::block_list(),
            types: ("DdmInput", quote!(PlatformAcceleration<#ty>)),
            summary: "The platform's acceleration of the direct dynamic model",
            detail: "the acceleration whose `idm_with_parameters` forces are `input`'s, after\n \
                     the same checks as `ddm`: its mass matrix is positive definite for the\n \
                     base parameters of a physical robot. The joint accelerations are `ddm`'s.",
        };
        let (idm, ddm) = (
            idm.tokens(self, geometry, float, math),
            ddm.tokens(self, geometry, float, math),
        );
        quote!(#idm #ddm)
    }
}

/// One model's function with run-time parameters.
struct Function<'a> {
    expanded: &'a Expanded,
    input: Vec<Block>,
    /// Its input struct and what it returns, over `T`.
    types: (&'static str, TokenStream),
    summary: &'static str,
    detail: &'static str,
}

impl Function<'_> {
    fn tokens(
        &self,
        run_time: &RunTime,
        geometry: &Geometry,
        float: Float,
        math: Math,
    ) -> TokenStream {
        let ty = float.ty();
        let (mut pattern, mut variables) = destructured(&self.input);
        let chi: Vec<Ident> = variables_of(&run_time.block())
            .iter()
            .map(|v| ident(v))
            .collect();
        pattern.push(quote!(let [#(#chi),*] = parameters.values;));
        variables.extend(chi);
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
        let name = format_ident!("{}_with_parameters{}", expanded.model, float.fn_suffix());
        let doc = super::doc(&format!(
            " {} (`{}`) with the base parameters `parameters`\n instead of the file's: {}\n\n \
             # Errors\n\n The first failed check, in the order of [`Error`].",
            self.summary, geometry.name, self.detail,
        ));
        let allow = lints(float);
        let (input_type, output_type) = (format_ident!("{}", self.types.0), &self.types.1);
        quote! {
            #doc
            #allow
            pub fn #name(input: &#input_type<#ty>, parameters: &Parameters<#ty>) -> Result<#output_type, Error> {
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
