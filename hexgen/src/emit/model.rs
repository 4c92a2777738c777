//! One model function: destructure the input, refuse a non-finite one,
//! compute the graph, run the checks in [`limits::in_order`]'s order, refuse
//! a non-finite result, return the output struct. Everything about the
//! model comes from its [`Model`] description and its expanded graph.

use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::{format_ident, quote};

use super::Math;
use super::expr::{self, Builder, Expression};
use super::float::Float;
use super::lower::{Lowered, lower};
use super::name::variables;
use crate::expand::Expanded;
use crate::geometry::Geometry;
use crate::limits::{self, Check, RefusalFields};
use crate::model::Model;
use crate::numbers::{Block, Numbers};

/// `pub fn idm(input: &IdmInput<f64>) -> Result<IdmOutput<f64>, Error>`
/// (or `idm_f32` over `f32`) for model `M`.
pub(super) fn function<M: Model>(
    geometry: &Geometry,
    expanded: &Expanded,
    float: Float,
    math: Math,
) -> TokenStream {
    let ty = float.ty();
    let (pattern, variables) = destructured(&M::Input::<f64>::block_list());
    let builder = Builder {
        float,
        math,
        lanes: false,
    };
    let lowered = lower(&expanded.dag, &variables, &builder);

    let mut values = lowered.outputs[..expanded.outputs]
        .iter()
        .map(|e| e.clone().into_tokens());
    let fields = expanded.blocks.iter().map(|block| {
        let key = ident(block.key);
        let value = nested(&block.shape, &mut values);
        quote!(#key: #value)
    });
    let output_type = format_ident!("{}Output", M::TYPES);
    let result = quote!(#output_type { #(#fields),* });

    let name = format_ident!("{}{}", M::NAME, float.fn_suffix());
    let input_type = format_ident!("{}Input", M::TYPES);
    let body = body(&pattern, &variables, &lowered, expanded, float, &result);
    let precision = match float {
        Float::F64 => "",
        Float::F32 => {
            "\n\n In `f32`: the same operations, with the constants (the stroke\n \
             bounds and thresholds too) rounded to `f32`."
        }
    };
    let chosen = if expanded.blocks == M::Output::<f64>::block_list() {
        String::new()
    } else {
        format!("\n\n{}", super::chosen(&expanded.blocks).trim_end())
    };
    let doc = super::doc(&format!(
        " {} (`{}`).{chosen}{precision}\n\n # Errors\n\n The first failed check, in the order of [`Error`].",
        M::SUMMARY,
        geometry.name,
    ));
    let allow = lints(float);
    quote! {
        #doc
        #allow
        pub fn #name(input: &#input_type<#ty>) -> Result<#output_type<#ty>, Error> {
            #body
        }
    }
}

/// What a model function does between its signature and its end: bind the
/// input's numbers (`pattern`, to `variables`), refuse a non-finite one,
/// compute `lowered`, run the checks, refuse a non-finite output, return
/// `Ok(result)`.
pub(super) fn body(
    pattern: &[TokenStream],
    variables: &[Ident],
    lowered: &Lowered,
    expanded: &Expanded,
    float: Float,
    result: &TokenStream,
) -> TokenStream {
    let finite_input = expr::all(variables.iter().map(|v| quote!(#v.is_finite())));
    let statements = &lowered.statements;
    let checks = verdict(expanded, float, lowered);
    let finite_output = finite(lowered.outputs[..expanded.outputs].iter());
    quote! {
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

/// `let [[r00, r01, r02], …] = input.rotation;` for each of `blocks`, and
/// the variables it binds, in field order: one per graph input.
pub(super) fn destructured(blocks: &[Block]) -> (Vec<TokenStream>, Vec<Ident>) {
    let names: Vec<Vec<Ident>> = blocks
        .iter()
        .map(|block| variables(block).iter().map(|v| ident(v)).collect())
        .collect();
    let pattern = blocks
        .iter()
        .zip(&names)
        .map(|(block, names)| {
            let key = ident(block.key);
            let pattern = nested(&block.shape, &mut names.iter().map(|v| quote!(#v)));
            quote!(let #pattern = input.#key;)
        })
        .collect();
    (pattern, names.into_iter().flatten().collect())
}

/// `Ident` of a Rust name we made.
pub(super) fn ident(name: &str) -> Ident {
    Ident::new(name, Span::call_site())
}

/// The array of `shape` (nested, outermost first) filled from `items`.
pub(super) fn nested(shape: &[usize], items: &mut dyn Iterator<Item = TokenStream>) -> TokenStream {
    match shape.split_first() {
        None => items
            .next()
            .unwrap_or_else(|| unreachable!("one item per number of the block")),
        Some((&n, inner)) => {
            let rows: Vec<TokenStream> = (0..n).map(|_| nested(inner, items)).collect();
            quote!([#(#rows),*])
        }
    }
}

/// The field type of a block over `T`: `[[T; 3]; 6]` for shape `[6, 3]`.
pub(super) fn field_type(block: &Block) -> TokenStream {
    block.shape.iter().rev().fold(quote!(T), |inner, &n| {
        let n = Literal::usize_unsuffixed(n);
        quote!([#inner; #n])
    })
}

/// The lints that straight-line code over constants trips by nature.
pub(super) fn lints(float: Float) -> TokenStream {
    let cast = match float {
        Float::F64 => quote!(),
        // The f64 thresholds are compared in f32.
        Float::F32 => quote!(clippy::cast_possible_truncation,),
    };
    quote! {
        #[allow(
            #cast
            clippy::approx_constant,
            clippy::excessive_precision,
            clippy::unreadable_literal,
            clippy::similar_names,
            clippy::too_many_lines
        )]
    }
}

/// The model's checks in [`limits::verdict`]'s order: each leg's reach
/// (RUS, PUS), every leg's stroke at once (the error names each leg out),
/// then the others in the model's order. Written so that a NaN fails.
pub(super) fn verdict(expanded: &Expanded, float: Float, lowered: &Lowered) -> TokenStream {
    refusals(&measures(expanded, lowered), float)
}

/// Each check of `expanded` with the expression of its measure.
pub(super) fn measures<'a>(
    expanded: &Expanded,
    lowered: &'a Lowered,
) -> Vec<(Check, &'a Expression)> {
    expanded
        .checks
        .iter()
        .copied()
        .zip(&lowered.outputs[expanded.outputs..])
        .collect()
}

/// The refusals of `measures`, in [`limits::verdict`]'s order: each leg's
/// reach (RUS, PUS), every leg's stroke at once, then the others.
pub(super) fn refusals(measures: &[(Check, &Expression)], float: Float) -> TokenStream {
    let builder = Builder {
        float,
        math: Math::Std,
        lanes: false,
    };
    let (strokes, others) = limits::in_order(measures);
    let (reaches, others): (Vec<_>, Vec<_>) = others
        .into_iter()
        .partition(|(check, _)| matches!(check, Check::Reach { .. }));
    let mut out = TokenStream::new();
    for (check, value) in reaches {
        let leg = Literal::usize_unsuffixed(check.leg().unwrap_or_default());
        let nan = builder.method("is_nan", value, &[]).into_tokens();
        let value = (*value).clone().into_tokens();
        let zero = float.literal(0.0, false).0;
        out.extend(quote! {
            if #nan || #value < #zero {
                return Err(Error::Unreachable { leg: #leg });
            }
        });
    }
    if !strokes.is_empty() {
        let mut outside = vec![quote!(false); 6];
        for (check, value) in strokes {
            let Check::Stroke { leg, stroke, .. } = check else {
                unreachable!("in_order puts the strokes first")
            };
            let [min, max] = stroke.map(|x| float.literal(x, false).0);
            let value = (*value).clone().into_tokens();
            outside[*leg] = quote!(!(#min..=#max).contains(&#value));
        }
        out.extend(quote! {
            let outside = [#(#outside),*];
            if outside.contains(&true) {
                return Err(Error::OutOfStroke { legs: outside });
            }
        });
    }
    for (check, value) in others {
        let threshold = check
            .threshold()
            .unwrap_or_else(|| unreachable!("every check but a stroke has a threshold"));
        let limit = match float {
            Float::F64 => format_ident!("{}", threshold.name),
            Float::F32 => format_ident!("{}_F32", threshold.name),
        };
        let refusal = check.refusal();
        let variant = format_ident!("{}", refusal.variant);
        let error = match (refusal.fields, check.leg()) {
            (RefusalFields::Leg, Some(leg)) => {
                let leg = Literal::usize_unsuffixed(leg);
                quote!(Error::#variant { leg: #leg })
            }
            _ => quote!(Error::#variant),
        };
        let nan = builder.method("is_nan", value, &[]).into_tokens();
        let value = (*value).clone().into_tokens();
        out.extend(quote! {
            if #nan || #value < #limit {
                return Err(#error);
            }
        });
    }
    out
}

/// `NonFiniteResult` unless every output is finite. Literals are finite,
/// so only variables are tested, each once.
pub(super) fn finite<'a>(outputs: impl Iterator<Item = &'a Expression>) -> TokenStream {
    let mut seen: Vec<String> = Vec::new();
    let mut terms = Vec::new();
    for output in outputs {
        let Some(name) = output.variable() else {
            continue;
        };
        let text = name.to_string();
        if !seen.contains(&text) {
            seen.push(text);
            terms.push(quote!(#name.is_finite()));
        }
    }
    if terms.is_empty() {
        return TokenStream::new();
    }
    let all = expr::all(terms);
    quote! {
        if !(#all) {
            return Err(Error::NonFiniteResult);
        }
    }
}
