//! The IDM's forces with base parameters given at run time: `Parameters`, the file's values, and `idm_with_parameters`.
//!
//! The graph is [`expand::idm_with_parameters`]: the same kinematics,
//! checks and platform solve as `idm`, with each base parameter an input
//! where the folded model has the file's numbers. Its order is `hexgen
//! parameters`' (the same seed, [`parameters::SEED`]), so a P.json that
//! `hexgen identify` wrote fills `Parameters` value by value.

use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};

use super::Math;
use super::expr::{self, Builder};
use super::float::Float;
use super::lower::lower;
use super::model::{destructured, finite, ident, lints, verdict};
use super::name::variables as variables_of;
use crate::expand::{self, Expanded};
use crate::geometry::Geometry;
use crate::numbers::{Block, Numbers};
use crate::parameters::{self, Base, Standard};
use crate::state::IdmInput;
use crate::symbolic::Rules;

/// The base parameters of one geometry and the forces' graph over them.
pub(super) struct RunTime {
    pub expanded: Expanded,
    names: Vec<String>,
    values: Vec<f64>,
}

impl RunTime {
    /// `geometry`'s base parameters (as `hexgen parameters` finds them)
    /// and their graph; the error says why there are none.
    pub fn new(geometry: &Geometry) -> Result<RunTime, parameters::BaseError> {
        let base = Base::of(geometry, parameters::SEED)?;
        Ok(RunTime {
            expanded: expand::idm_with_parameters(geometry, &base, Rules::all()),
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
        quote! {
            /// The base parameters `idm_with_parameters` takes, in the order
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

    /// `pub fn idm_with_parameters(input: &IdmInput<f64>, parameters:
    /// &Parameters<f64>) -> Result<[f64; 6], Error>` (or `_f32`).
    pub fn function(&self, geometry: &Geometry, float: Float, math: Math) -> TokenStream {
        let ty = float.ty();
        let (mut pattern, mut variables) = destructured(&IdmInput::<f64>::block_list());
        let chi: Vec<Ident> = variables_of(&self.block())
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
        let expanded = &self.expanded;
        let lowered = lower(&expanded.dag, &variables, &builder);
        let forces = lowered.outputs[..expanded.outputs]
            .iter()
            .map(|e| e.clone().into_tokens());
        let finite_input = expr::all(variables.iter().map(|v| quote!(#v.is_finite())));
        let statements = &lowered.statements;
        let checks = verdict(expanded, float, &lowered);
        let finite_output = finite(lowered.outputs[..expanded.outputs].iter());
        let name = format_ident!("idm_with_parameters{}", float.fn_suffix());
        let doc = super::doc(&format!(
            " The actuator forces of the inverse dynamic model (`{}`) with the \
             base parameters `parameters`\n instead of the file's: `W_b χ_b`, after \
             the same checks as `idm`. The joint motion is `idm`'s,\n and base \
             parameters do not determine the S joints' forces.\n\n # Errors\n\n The \
             first failed check, in the order of [`Error`].",
            geometry.name,
        ));
        let allow = lints(float);
        quote! {
            #doc
            #allow
            pub fn #name(input: &IdmInput<#ty>, parameters: &Parameters<#ty>) -> Result<[#ty; 6], Error> {
                #(#pattern)*
                if !(#finite_input) {
                    return Err(Error::NonFiniteInput);
                }
                #(#statements)*
                #checks
                #finite_output
                Ok([#(#forces),*])
            }
        }
    }
}
