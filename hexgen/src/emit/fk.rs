//! The forward kinematics' search: `fk` (and `fk_f32`), one bounded `for`
//! over the emitted Newton step (the graph of [`FkStep`]), refusing in the
//! order of [`crate::model::fk::search`]; and its structs and constants.
//!
//! A loop and not the step unrolled: a tracking call takes 1 to 3 steps
//! and a call from home 3 to 5, against the 17 passes an unrolled search
//! would have to emit to reach the bound (`docs/performance.md`).

use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote};

use super::Math;
use super::expr::{self, Builder};
use super::float::Float;
use super::items;
use super::lower::lower;
use super::model::{ident, lints, measures, nested, refusals};
use super::name::variables;
use crate::expand::Expanded;
use crate::geometry::Geometry;
use crate::limits::{self, Check};
use crate::model::{FkStep, Model};
use crate::numbers::{Block, Numbers};

/// `FK_TOLERANCE`, `FK_TOLERANCE_F32`, `FK_MAX_ITERATIONS`, and the
/// search's two structs.
pub(super) fn items() -> TokenStream {
    let tolerance = Float::F64.literal(limits::FK_TOLERANCE, false).0;
    let tolerance_f32 = Float::F32.literal(limits::f32::FK_TOLERANCE, false).0;
    let iterations = proc_macro2::Literal::usize_unsuffixed(limits::FK_MAX_ITERATIONS);
    let input = items::plain(
        &format_ident!("{}Input", FkStep::TYPES),
        <FkStep as Model>::Input::<f64>::doc(),
        &<FkStep as Model>::Input::<f64>::block_list(),
    );
    let output = format_ident!("{}Output", FkStep::TYPES);
    quote! {
        /// `fk` stops when every leg's actuated coordinate is within this,
        /// times the largest magnitude of its stroke, of its measured
        /// position (`hexgen::limits::FK_TOLERANCE`).
        pub const FK_TOLERANCE: f64 = #tolerance;
        /// [`FK_TOLERANCE`] for `fk_f32` (`hexgen::limits::f32::FK_TOLERANCE`).
        pub const FK_TOLERANCE_F32: f32 = #tolerance_f32;
        /// The most Newton steps `fk` takes (`hexgen::limits::FK_MAX_ITERATIONS`).
        pub const FK_MAX_ITERATIONS: usize = #iterations;

        #input

        /// Where the forward kinematics' search ended: the platform's pose,
        /// and how the search went.
        #[derive(Clone, Copy, Debug, Default, PartialEq)]
        pub struct #output<T> {
            /// `p`: the origin of the platform frame in the base frame (m).
            pub position: [T; 3],
            /// `R`, row by row.
            pub rotation: [[T; 3]; 3],
            /// Newton steps taken from the guess (0 when it already fits).
            pub iterations: usize,
            /// `max_i |q_i(X) − q_i|` at the answer, in the actuated
            /// coordinates' units.
            pub residual: T,
        }
    }
}

/// `pub fn fk(input: &FkInput<f64>) -> Result<FkOutput<f64>, Error>` (or
/// `fk_f32`) over the expanded step.
pub(super) fn function(
    geometry: &Geometry,
    expanded: &Expanded,
    float: Float,
    math: Math,
) -> TokenStream {
    let ty = float.ty();
    let builder = Builder {
        float,
        math,
        lanes: false,
    };
    let inputs = <FkStep as Model>::Input::<f64>::block_list();
    let names: Vec<Vec<Ident>> = inputs
        .iter()
        .map(|block| variables(block).iter().map(|v| ident(v)).collect())
        .collect();
    // The measured positions first; the pose after them, which the loop
    // moves (the step's outputs after its errors, in the same order).
    let pattern = inputs
        .iter()
        .zip(&names)
        .enumerate()
        .map(|(k, (block, names))| {
            let key = ident(block.key);
            let pattern = if k == 0 {
                nested(&block.shape, &mut names.iter().map(|v| quote!(#v)))
            } else {
                nested(&block.shape, &mut names.iter().map(|v| quote!(mut #v)))
            };
            quote!(let #pattern = input.#key;)
        });
    let pose: Vec<&Ident> = names[1..].iter().flatten().collect();
    let variables: Vec<Ident> = names.iter().flatten().cloned().collect();
    let lowered = lower(&expanded.dag, &variables, &builder);
    let outputs = <FkStep as Model>::Output::<f64>::block_list();
    let errors = &lowered.outputs[..outputs[0].len()];
    let next = &lowered.outputs[outputs[0].len()..expanded.outputs];
    if next.len() != pose.len() || outputs[1..].iter().map(Block::len).sum::<usize>() != pose.len()
    {
        unreachable!("the step's outputs after its errors are the pose");
    }

    let measures = measures(expanded, &lowered);
    let (strokes, others): (Vec<_>, Vec<_>) = measures
        .iter()
        .copied()
        .partition(|(check, _)| matches!(check, Check::Stroke { .. }));
    let mut tolerances = vec![None; errors.len()];
    for (check, measure) in &strokes {
        let Check::Stroke { leg, stroke, .. } = *check else {
            unreachable!("partitioned")
        };
        if !measure.variable().is_some_and(|v| names[0].contains(v)) {
            unreachable!("a stroke of the search measures a measured position");
        }
        let tolerance = match float {
            Float::F64 => limits::fk_tolerance(stroke),
            Float::F32 => limits::f32::fk_tolerance(stroke),
        };
        tolerances[leg] = Some(float.literal(tolerance, false).0);
    }
    let converged = expr::all(errors.iter().zip(&tolerances).map(|(e, tolerance)| {
        let tolerance = tolerance
            .clone()
            .unwrap_or_else(|| unreachable!("every leg has a stroke"));
        let abs = builder.method("abs", e, &[]).into_tokens();
        quote!(#abs <= #tolerance)
    }));
    let finite = expr::all(
        errors
            .iter()
            .map(|e| builder.method("is_finite", e, &[]).into_tokens()),
    );
    let residual = errors[1..]
        .iter()
        .fold(builder.method("abs", &errors[0], &[]), |m, e| {
            builder.associated("max", &[&m, &builder.method("abs", e, &[])])
        })
        .into_tokens();
    let stroke_check = refusals(&strokes, float);
    let singular_check = refusals(&others, float);
    let statements = &lowered.statements;
    let next: Vec<TokenStream> = next.iter().map(|e| e.clone().into_tokens()).collect();

    let pose_blocks = &inputs[1..];
    let mut moved = pose.iter().map(|v| quote!(#v));
    let pose_fields: Vec<TokenStream> = pose_blocks
        .iter()
        .map(|block| nested(&block.shape, &mut moved))
        .collect();
    let mut updated = next.iter().cloned();
    let update = pose_blocks.iter().zip(&pose_fields).map(|(block, field)| {
        let value = nested(&block.shape, &mut updated);
        quote!(#field = #value;)
    });
    let (position, rotation) = (&pose_fields[0], &pose_fields[1]);

    let name = format_ident!("fk{}", float.fn_suffix());
    let input_type = format_ident!("{}Input", FkStep::TYPES);
    let output_type = format_ident!("{}Output", FkStep::TYPES);
    let finite_input = expr::all(variables.iter().map(|v| quote!(#v.is_finite())));
    let (tolerance, limit) = match float {
        Float::F64 => ("FK_TOLERANCE", "PLATFORM_MIN_RCOND"),
        Float::F32 => ("FK_TOLERANCE_F32", "PLATFORM_MIN_RCOND_F32"),
    };
    let chain_legs = geometry
        .legs
        .iter()
        .any(|leg| !matches!(leg.kind, crate::geometry::LegKind::Ups));
    let leg_singular = if chain_legs {
        ", [`Error::RailSingular`] or\n [`Error::CrankSingular`] when a RUS or PUS leg is at its own\n singularity, and"
    } else {
        " and"
    };
    let precision = match float {
        Float::F64 => "",
        Float::F32 => {
            "\n\n In `f32`: the same operations, with the constants (the strokes,\n \
             tolerances and thresholds too) rounded to `f32`."
        }
    };
    let doc = super::doc(&format!(
        " The forward kinematics (`{geometry}`): the platform's pose for the six\n \
         actuators' positions, by Newton's method from the guess (the previous\n \
         answer when tracking, [`HOME_POSITION`] and [`HOME_ROTATION`] otherwise):\n \
         at most [`FK_MAX_ITERATIONS`] steps, stopping when every leg is within\n \
         [`{tolerance}`] of its stroke's magnitude of its measured position. The\n \
         twist and acceleration follow from `fk_rates{suffix}` at the answer.\n\n \
         It trusts its guess's rotation as the models trust theirs\n \
         ([`check_rotation`]); each step leaves the rotation orthonormal.{precision}\n\n \
         # Errors\n\n \
         In this order: [`Error::NonFiniteInput`]; [`Error::OutOfStroke`] for\n \
         measured positions outside their strokes; then at each pose of the\n \
         search, the guess first, [`Error::FkNotConverged`] after the last step\n \
         (or on a non-finite error){leg_singular} [`Error::PlatformSingular`] when the\n \
         Jacobian's conditioning, the IDM's own measure, is below\n \
         [`{limit}`] (the IDM would refuse that pose too).",
        geometry = geometry.name,
        suffix = float.fn_suffix(),
    ));
    let allow = lints(float);
    quote! {
        #doc
        #allow
        pub fn #name(input: &#input_type<#ty>) -> Result<#output_type<#ty>, Error> {
            #(#pattern)*
            if !(#finite_input) {
                return Err(Error::NonFiniteInput);
            }
            #stroke_check
            for iterations in 0..=FK_MAX_ITERATIONS {
                #(#statements)*
                let converged = #converged;
                if !converged && (iterations == FK_MAX_ITERATIONS || !(#finite)) {
                    return Err(Error::FkNotConverged);
                }
                #singular_check
                if converged {
                    return Ok(#output_type {
                        position: #position,
                        rotation: #rotation,
                        iterations,
                        residual: #residual,
                    });
                }
                #(#update)*
            }
            Err(Error::FkNotConverged)
        }
    }
}
