//! One model function: destructure the input, refuse a non-finite one,
//! compute the graph, run the checks in the order of `Checks::verdict`,
//! refuse a non-finite result, return the output struct.

use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote};

use super::Math;
use super::expr::{self, Builder, Expression};
use super::float::Float;
use super::lower::{Lowered, input_variables, lower};
use crate::expand::{DdmGraph, IdmGraph};
use crate::geometry::Geometry;
use crate::model::{Checks, Kind, Motion};

/// `pub fn idm(input: &IdmInput<f64>) -> Result<IdmOutput<f64>, Error>` (or
/// `idm_f32` over `f32`).
pub(super) fn idm(geometry: &Geometry, graph: &IdmGraph, float: Float, math: Math) -> TokenStream {
    let variables = input_variables(&graph.dag);
    let v = |k: usize| &variables[k];
    let input = &graph.inputs;
    let motion = motion_lets(&input.motion, &v);
    let [acceleration, angular_acceleration] =
        [&input.acceleration, &input.angular_acceleration].map(|a| array(a, &v));
    let pattern = quote! {
        #motion
        let #acceleration = input.acceleration;
        let #angular_acceleration = input.angular_acceleration;
    };
    let lowered = lower(&graph.dag, &Builder { float, math });
    let out = &graph.outputs;
    let o = |k: usize| lowered.outputs[k].clone().into_tokens();
    let public: Vec<usize> = [
        &out.forces[..],
        out.joint_positions.as_flattened(),
        out.joint_velocities.as_flattened(),
        out.joint_accelerations.as_flattened(),
        out.spherical_forces.as_flattened(),
    ]
    .concat();
    let (forces, positions, velocities, accelerations, spherical) = (
        array(&out.forces, &o),
        rows(&out.joint_positions, &o),
        rows(&out.joint_velocities, &o),
        rows(&out.joint_accelerations, &o),
        rows(&out.spherical_forces, &o),
    );
    let result = quote! {
        IdmOutput {
            forces: #forces,
            joint_positions: #positions,
            joint_velocities: #velocities,
            joint_accelerations: #accelerations,
            spherical_forces: #spherical,
        }
    };
    let doc = format!(
        " The inverse dynamic model of `{}`: the actuator forces, joint motion and\n \
         S-joint forces for a platform motion.",
        geometry.name
    );
    function(Parts {
        kind: Kind::Idm,
        geometry,
        float,
        doc,
        pattern,
        variables: &variables,
        lowered: &lowered,
        checks: &out.checks,
        public: &public,
        result,
    })
}

/// `pub fn ddm(input: &DdmInput<f64>) -> Result<DdmOutput<f64>, Error>` (or
/// `ddm_f32` over `f32`).
pub(super) fn ddm(geometry: &Geometry, graph: &DdmGraph, float: Float, math: Math) -> TokenStream {
    let variables = input_variables(&graph.dag);
    let v = |k: usize| &variables[k];
    let input = &graph.inputs;
    let motion = motion_lets(&input.motion, &v);
    let forces = array(&input.forces, &v);
    let pattern = quote! {
        #motion
        let #forces = input.forces;
    };
    let lowered = lower(&graph.dag, &Builder { float, math });
    let out = &graph.outputs;
    let o = |k: usize| lowered.outputs[k].clone().into_tokens();
    let public: Vec<usize> = [
        &out.acceleration[..],
        &out.angular_acceleration,
        out.joint_accelerations.as_flattened(),
    ]
    .concat();
    let (acceleration, angular, joints) = (
        array(&out.acceleration, &o),
        array(&out.angular_acceleration, &o),
        rows(&out.joint_accelerations, &o),
    );
    let result = quote! {
        DdmOutput {
            acceleration: #acceleration,
            angular_acceleration: #angular,
            joint_accelerations: #joints,
        }
    };
    let doc = format!(
        " The direct dynamic model of `{}`: the platform's and the joints'\n \
         accelerations for given actuator forces.",
        geometry.name
    );
    function(Parts {
        kind: Kind::Ddm,
        geometry,
        float,
        doc,
        pattern,
        variables: &variables,
        lowered: &lowered,
        checks: &out.checks,
        public: &public,
        result,
    })
}

/// Everything a model function is made of.
struct Parts<'a> {
    kind: Kind,
    geometry: &'a Geometry,
    float: Float,
    doc: String,
    /// One `let` per input field, binding every number to its variable.
    pattern: TokenStream,
    variables: &'a [Ident],
    lowered: &'a Lowered,
    checks: &'a Checks<usize>,
    /// The graph outputs that the output struct holds.
    public: &'a [usize],
    /// The output struct, built from the lowered outputs.
    result: TokenStream,
}

fn function(parts: Parts<'_>) -> TokenStream {
    let Parts {
        kind,
        geometry,
        float,
        doc,
        pattern,
        variables,
        lowered,
        checks,
        public,
        result,
    } = parts;
    let ty = float.ty();
    let (name, input, output) = match kind {
        Kind::Idm => ("idm", quote!(IdmInput), quote!(IdmOutput)),
        Kind::Ddm => ("ddm", quote!(DdmInput), quote!(DdmOutput)),
    };
    let name = format_ident!("{name}{}", float.fn_suffix());
    let finite_input = expr::all(variables.iter().map(|v| quote!(#v.is_finite())));
    let statements = &lowered.statements;
    let checks = verdict(kind, geometry, float, lowered, checks);
    let finite_output = finite(public.iter().map(|&k| &lowered.outputs[k]));
    let precision = match float {
        Float::F64 => "",
        Float::F32 => {
            "\n\n In `f32`: the same operations, with the constants (the stroke\n \
             bounds and thresholds too) rounded to `f32`."
        }
    };
    let doc = super::doc(&format!(
        "{doc}{precision}\n\n # Errors\n\n The first failed check, in the order of [`Error`]."
    ));
    let allow = lints(float);
    quote! {
        #doc
        #allow
        pub fn #name(input: &#input<#ty>) -> Result<#output<#ty>, Error> {
            #pattern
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

/// The lints that straight-line code over constants trips by nature.
fn lints(float: Float) -> TokenStream {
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

/// The checks of [`Checks::verdict`], in its order: per leg its stroke
/// then its U joint, then the conditioning. Written so that a NaN fails.
fn verdict(
    kind: Kind,
    geometry: &Geometry,
    float: Float,
    lowered: &Lowered,
    checks: &Checks<usize>,
) -> TokenStream {
    let builder = Builder {
        float,
        math: Math::Std,
    };
    let is_nan = |e: &Expression| builder.method("is_nan", e, &[]).into_tokens();
    // Each precision compares with its own thresholds (`limits::f32`).
    let limit = |name: &str| match float {
        Float::F64 => format_ident!("{name}"),
        Float::F32 => format_ident!("{name}_F32"),
    };
    let mut out = TokenStream::new();
    for (index, spec) in geometry.legs.iter().enumerate() {
        let leg = proc_macro2::Literal::usize_unsuffixed(index);
        let length = &lowered.outputs[checks.leg_lengths[index]];
        let [min, max] = spec.actuator.stroke.map(|x| float.literal(x, false).0);
        let range = quote!((#min..=#max));
        let length_ref = length.clone().into_tokens();
        out.extend(quote! {
            if !#range.contains(&#length_ref) {
                return Err(Error::OutOfStroke { leg: #leg });
            }
        });
        let sine = &lowered.outputs[checks.u_joint_sines[index]];
        let (nan, value, u_joint) = (
            is_nan(sine),
            sine.clone().into_tokens(),
            limit("U_JOINT_MIN_SINE"),
        );
        out.extend(quote! {
            if #nan || #value < #u_joint {
                return Err(Error::UJointSingular { leg: #leg });
            }
        });
    }
    let conditioning = &lowered.outputs[checks.conditioning];
    let (nan, value) = (is_nan(conditioning), conditioning.clone().into_tokens());
    let (threshold, error) = match kind {
        Kind::Idm => (limit("PLATFORM_MIN_RCOND"), quote!(Error::PlatformSingular)),
        Kind::Ddm => (limit("DDM_MIN_PIVOT"), quote!(Error::MassMatrixSingular)),
    };
    out.extend(quote! {
        if #nan || #value < #threshold {
            return Err(#error);
        }
    });
    out
}

/// `NonFiniteResult` unless every output is finite. Literals are finite,
/// so only variables are tested, each once.
fn finite<'a>(outputs: impl Iterator<Item = &'a Expression>) -> TokenStream {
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

/// `[a, b, c]` of one array field.
fn array<'v, T: quote::ToTokens + 'v, const N: usize>(
    indices: &[usize; N],
    item: &impl Fn(usize) -> T,
) -> TokenStream {
    let items = indices.iter().map(|&k| item(k));
    quote!([#(#items),*])
}

/// `[[…], …]` of one array-of-arrays field.
fn rows<'v, T: quote::ToTokens + 'v, const N: usize, const M: usize>(
    indices: &[[usize; M]; N],
    item: &impl Fn(usize) -> T,
) -> TokenStream {
    let rows = indices.iter().map(|row| array(row, item));
    quote!([#(#rows),*])
}

/// `let [p0, p1, p2] = input.position;` and so on for the motion's fields.
fn motion_lets<'v>(motion: &Motion<usize>, v: &impl Fn(usize) -> &'v Ident) -> TokenStream {
    let position = array(&motion.position, v);
    let rotation = rows(&motion.rotation, v);
    let velocity = array(&motion.velocity, v);
    let angular = array(&motion.angular_velocity, v);
    quote! {
        let #position = input.position;
        let #rotation = input.rotation;
        let #velocity = input.velocity;
        let #angular = input.angular_velocity;
    }
}
