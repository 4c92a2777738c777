//! The batch functions: one model on several states per call
//! ([`Options::batch`](super::Options::batch)), as many as one 16-byte
//! SIMD register holds ([`lanes`]).
//!
//! Every number of the graph is one `wide` SIMD vector (`f64x2`,
//! `f32x4`), one lane per state, and every operation a call of the
//! `lanes` module's function of its name (`add(a, b)`, `sqrt(a)`,
//! `splat(c)` for a constant): one packed instruction per arithmetic
//! operation and square root (SSE2 on x86-64, NEON on AArch64, simd128 on
//! wasm32; `wide` falls back to arrays elsewhere), with `atan2`, `asin`,
//! `sin`, `cos`, `min`, `max`, `copysign` and `sign` one scalar call per
//! lane. Plain arrays,
//! which the compiler may pack, were measured first: LLVM's SLP
//! vectoriser left most of the DDM's lanes unpaired, and the DDM batch
//! was slower than the scalar DDM (docs/performance.md). Each lane is the
//! scalar function's very operations in the same order, each correctly
//! rounded (`sqrt` too), so `idm_batch(&states)[k]` is `idm(&states[k])`,
//! bit for bit, its error included: the checks run per lane, after the
//! lanes are computed (a refused state computes NaNs or garbage in its
//! own lane only).

use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote};

use super::Math;
use super::expr::{Builder, Expression};
use super::float::Float;
use super::lower::{Lowered, lower};
use super::model::{finite, ident, lints, nested, verdict};
use super::name::variables;
use crate::expand::Expanded;
use crate::geometry::Geometry;
use crate::model::Model;
use crate::numbers::Numbers;
use crate::symbolic::Node;

/// States per batch call: as many as one 16-byte SIMD register holds
/// (SSE2 on every x86-64, NEON on AArch64), two `f64` or four `f32`.
/// With four `f64` lanes, two registers per number, the code spilled
/// more: two lanes took 11 % less time per state than four on the default
/// target, 18 % less on `x86-64-v3` (measured as arrays,
/// docs/performance.md).
pub(super) fn lanes(float: Float) -> usize {
    match float {
        Float::F64 => 2,
        Float::F32 => 4,
    }
}

/// `two` or `four`, for the docs.
fn in_words(lanes: usize) -> &'static str {
    match lanes {
        2 => "two",
        _ => "four",
    }
}

/// The `lanes` module (`lanes_f32` for `f32`): each graph operation over
/// one `wide` vector of [`lanes`], with the scalar functions' math.
pub(super) fn helpers(float: Float, math: Math, uses_sign: bool) -> TokenStream {
    let ty = float.ty();
    let module = format_ident!("lanes{}", float.fn_suffix());
    let sign = format_ident!("sign{}", float.fn_suffix());
    let scalar = |function: &str| -> TokenStream {
        match math {
            Math::Std => {
                let function = Ident::new(function, proc_macro2::Span::call_site());
                quote!(#ty::#function)
            }
            Math::Libm => {
                let function = format_ident!("{}", float.libm(function));
                quote!(::libm::#function)
            }
        }
    };
    let (asin, sin, cos, atan2) = (
        scalar("asin"),
        scalar("sin"),
        scalar("cos"),
        scalar("atan2"),
    );
    // `sign` exists only in a module whose models use it.
    let sign_lanes = uses_sign.then(|| {
        quote! {
            #[inline(always)]
            pub(super) fn sign(a: Lanes) -> Lanes {
                map(a, super::#sign)
            }
        }
    });
    // `lane0(outputs)`: one state's numbers out of an array of lanes. A
    // path call, not `outputs.map(…)`: clippy's method lints follow a
    // method's receiver back through every `let` before it, exponentially
    // in the depth of straight-line code (see `emit::expr`).
    let count = lanes(float);
    let lane = (0..count).map(|k| {
        let name = format_ident!("lane{k}");
        let pattern = (0..count).map(|j| if j == k { quote!(x) } else { quote!(_) });
        quote! {
            #[inline(always)]
            pub(super) fn #name<const N: usize>(a: [Lanes; N]) -> [#ty; N] {
                <[Lanes; N]>::map(a, |lanes| {
                    let [#(#pattern),*] = lanes.to_array();
                    x
                })
            }
        }
    });
    let a: Vec<Ident> = (0..count).map(|k| format_ident!("a{k}")).collect();
    let b: Vec<Ident> = (0..count).map(|k| format_ident!("b{k}")).collect();
    let vector = format_ident!("{}x{}", ty.to_string(), count);
    let length = proc_macro2::Literal::usize_unsuffixed(count);
    let doc_module = format!(
        " Lane-wise operations over {} numbers, one per state of a\n \
         batch, in one SIMD register: `wide::{vector}` (SSE2 on x86-64, NEON on\n \
         AArch64, simd128 on wasm32, an array elsewhere).",
        in_words(count)
    );
    let doc_module = super::doc(&doc_module);
    let doc_lanes = super::doc(&format!(
        " One number of each of the {} states.",
        in_words(count)
    ));
    quote! {
        #doc_module
        #[allow(dead_code)]
        mod #module {
            #doc_lanes
            pub(super) type Lanes = ::wide::#vector;

            #[inline(always)]
            fn map(a: Lanes, f: impl Fn(#ty) -> #ty) -> Lanes {
                let [#(#a),*] = a.to_array();
                Lanes::new([#(f(#a)),*])
            }

            #[inline(always)]
            fn zip(a: Lanes, b: Lanes, f: impl Fn(#ty, #ty) -> #ty) -> Lanes {
                let ([#(#a),*], [#(#b),*]) = (a.to_array(), b.to_array());
                Lanes::new([#(f(#a, #b)),*])
            }

            /// The states' numbers into one register.
            #[inline(always)]
            pub(super) fn join(a: [#ty; #length]) -> Lanes {
                Lanes::new(a)
            }

            #(#lane)*

            #[inline(always)]
            pub(super) fn splat(x: #ty) -> Lanes {
                Lanes::splat(x)
            }

            #[inline(always)]
            pub(super) fn add(a: Lanes, b: Lanes) -> Lanes {
                a + b
            }

            #[inline(always)]
            pub(super) fn sub(a: Lanes, b: Lanes) -> Lanes {
                a - b
            }

            #[inline(always)]
            pub(super) fn mul(a: Lanes, b: Lanes) -> Lanes {
                a * b
            }

            #[inline(always)]
            pub(super) fn div(a: Lanes, b: Lanes) -> Lanes {
                a / b
            }

            /// The sign bit flipped, as `-x`.
            #[inline(always)]
            pub(super) fn neg(a: Lanes) -> Lanes {
                -a
            }

            /// The sign bit cleared, as `abs`.
            #[inline(always)]
            pub(super) fn abs(a: Lanes) -> Lanes {
                a.abs()
            }

            #[inline(always)]
            pub(super) fn min(a: Lanes, b: Lanes) -> Lanes {
                zip(a, b, #ty::min)
            }

            #[inline(always)]
            pub(super) fn max(a: Lanes, b: Lanes) -> Lanes {
                zip(a, b, #ty::max)
            }

            #[inline(always)]
            pub(super) fn copysign(a: Lanes, b: Lanes) -> Lanes {
                zip(a, b, #ty::copysign)
            }

            #sign_lanes

            /// Correctly rounded, as the scalar `sqrt`: the same bits.
            #[inline(always)]
            pub(super) fn sqrt(a: Lanes) -> Lanes {
                a.sqrt()
            }

            #[inline(always)]
            pub(super) fn asin(a: Lanes) -> Lanes {
                map(a, #asin)
            }

            #[inline(always)]
            pub(super) fn sin(a: Lanes) -> Lanes {
                map(a, #sin)
            }

            #[inline(always)]
            pub(super) fn cos(a: Lanes) -> Lanes {
                map(a, #cos)
            }

            #[inline(always)]
            pub(super) fn atan2(y: Lanes, x: Lanes) -> Lanes {
                zip(y, x, #atan2)
            }
        }
    }
}

/// The `lanes` functions a graph calls, in a fixed order.
fn used(expanded: &Expanded) -> Vec<&'static str> {
    let mut used: Vec<&'static str> = expanded
        .dag
        .nodes()
        .iter()
        .filter_map(|node| match node {
            Node::Input(_) => None,
            Node::Const(_) => Some("splat"),
            Node::Add(..) => Some("add"),
            Node::Sub(..) => Some("sub"),
            Node::Mul(..) => Some("mul"),
            Node::Div(..) => Some("div"),
            Node::Neg(_) => Some("neg"),
            Node::Sqrt(_) => Some("sqrt"),
            Node::Sign(_) => Some("sign"),
            Node::Abs(_) => Some("abs"),
            Node::Copysign(..) => Some("copysign"),
            Node::Min(..) => Some("min"),
            Node::Max(..) => Some("max"),
            Node::Atan2(..) => Some("atan2"),
            Node::Asin(_) => Some("asin"),
            Node::Sin(_) => Some("sin"),
            Node::Cos(_) => Some("cos"),
        })
        .collect();
    used.sort_unstable();
    used.dedup();
    used
}

/// `pub fn idm_batch(states: &[IdmInput<f64>; 2]) -> [Result<IdmOutput<f64>, Error>; 2]`
/// (or `idm_batch_f32` over four) for model `M`, and the per-lane verdict
/// it calls.
pub(super) fn function<M: Model>(
    geometry: &Geometry,
    expanded: &Expanded,
    float: Float,
    math: Math,
) -> TokenStream {
    let ty = float.ty();
    let count = lanes(float);
    let states: Vec<Ident> = (0..count).map(|k| format_ident!("s{k}")).collect();
    let module = format_ident!("lanes{}", float.fn_suffix());
    // Each input number: its lanes' scalars (`p0_0`, `p0_1`, …), gathered into `p0`.
    // Only the numbers the graph reads are gathered (`_` in the patterns
    // for the others); each lane's verdict checks all of them finite.
    let mut read = vec![false; expanded.dag.inputs().len()];
    for node in expanded.dag.nodes() {
        if let Node::Input(k) = *node {
            read[k] = true;
        }
    }
    let inputs = M::Input::<f64>::block_list();
    let mut destructure = Vec::new();
    let mut gathered: Vec<Ident> = Vec::new();
    let mut gather = Vec::new();
    for block in &inputs {
        let names = variables(block);
        let first = gathered.len();
        let key = ident(block.key);
        for (k, lane) in states.iter().enumerate() {
            let mut items = names.iter().enumerate().map(|(n, name)| {
                if read[first + n] {
                    let name = format_ident!("{name}_{k}");
                    quote!(#name)
                } else {
                    quote!(_)
                }
            });
            let pattern = nested(&block.shape, &mut items);
            destructure.push(quote!(let #pattern = #lane.#key;));
        }
        for (n, name) in names.iter().enumerate() {
            gathered.push(ident(name));
            if read[first + n] {
                let name = ident(name);
                let lanes = (0..count).map(|k| format_ident!("{name}_{k}"));
                gather.push(quote!(let #name = #module::join([#(#lanes),*]);));
            }
        }
    }

    let builder = Builder {
        float,
        math,
        lanes: true,
    };
    let lowered = lower(&expanded.dag, &gathered, &builder);
    let statements = &lowered.statements;
    let values = |range: &[Expression]| -> Vec<TokenStream> {
        range.iter().map(|e| e.clone().into_tokens()).collect()
    };
    let outputs = values(&lowered.outputs[..expanded.outputs]);
    let checks = values(&lowered.outputs[expanded.outputs..]);
    let used = used(expanded).into_iter().map(ident);
    let verdict_name = format_ident!("{}_verdict{}", M::NAME, float.fn_suffix());
    // Each state's verdict on its lane of the outputs and checks.
    let answers = states.iter().enumerate().map(|(k, state)| {
        let lane = format_ident!("lane{k}");
        quote!(#verdict_name(#state, #module::#lane(outputs), #module::#lane(checks)))
    });

    let name = format_ident!("{}_batch{}", M::NAME, float.fn_suffix());
    let scalar = format_ident!("{}{}", M::NAME, float.fn_suffix());
    let input_type = format_ident!("{}Input", M::TYPES);
    let output_type = format_ident!("{}Output", M::TYPES);
    let doc = super::doc(&format!(
        " [`{scalar}`] on {words} states at once (`{}`): answer `k` is\n \
         `{scalar}(&states[k])`, bit for bit. Every number is computed for the {words}\n \
         states side by side in the lanes of one SIMD register,\n \
         then each state's checks run on its own numbers.",
        geometry.name,
        words = in_words(count),
    ));
    let length = proc_macro2::Literal::usize_unsuffixed(count);
    let allow = lints(float);
    let verdict = verdict_function::<M>(expanded, float, &lowered);
    quote! {
        #doc
        #allow
        pub fn #name(states: &[#input_type<#ty>; #length]) -> [Result<#output_type<#ty>, Error>; #length] {
            use #module::{#(#used),*};
            let [#(#states),*] = states;
            #(#destructure)*
            #(#gather)*
            #(#statements)*
            let outputs = [#(#outputs),*];
            let checks = [#(#checks),*];
            [#(#answers),*]
        }

        #verdict
    }
}

/// `fn idm_verdict(state, outputs, checks)`: one lane's answer, its checks
/// in the scalar function's order, over the lane's numbers.
fn verdict_function<M: Model>(expanded: &Expanded, float: Float, lowered: &Lowered) -> TokenStream {
    let ty = float.ty();
    let output_names: Vec<Ident> = (0..expanded.outputs)
        .map(|k| format_ident!("o{k}"))
        .collect();
    let check_count = lowered.outputs.len() - expanded.outputs;
    let check_names: Vec<Ident> = (0..check_count).map(|k| format_ident!("c{k}")).collect();
    let named = Lowered {
        statements: Vec::new(),
        outputs: output_names
            .iter()
            .chain(&check_names)
            .map(Expression::name)
            .collect(),
    };
    let checks = verdict(expanded, float, &named);
    let finite_output = finite(named.outputs[..expanded.outputs].iter());
    let name = format_ident!("{}_verdict{}", M::NAME, float.fn_suffix());
    let input_type = format_ident!("{}Input", M::TYPES);
    let output_type = format_ident!("{}Output", M::TYPES);
    let (outputs, checks_len) = (
        proc_macro2::Literal::usize_unsuffixed(expanded.outputs),
        proc_macro2::Literal::usize_unsuffixed(check_count),
    );
    let allow = lints(float);
    quote! {
        /// One state's answer from its lane of a batch.
        #allow
        fn #name(
            state: &#input_type<#ty>,
            outputs: [#ty; #outputs],
            checks: [#ty; #checks_len],
        ) -> Result<#output_type<#ty>, Error> {
            if !state.to_array().iter().all(|x| x.is_finite()) {
                return Err(Error::NonFiniteInput);
            }
            let [#(#check_names),*] = checks;
            #checks
            let [#(#output_names),*] = outputs;
            #finite_output
            Ok(#output_type::from_array(outputs))
        }
    }
}
