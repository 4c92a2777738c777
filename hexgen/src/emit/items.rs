//! The items around the model functions: the thresholds, each model's input
//! and output structs, the error, and the `sign` helper.

use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};

use super::float::Float;
use super::model::{field_type, nested};
use crate::limits::{self, RefusalFields};
use crate::model::Model;
use crate::numbers::{Block, Numbers};

/// The thresholds of [`crate::limits`], as public constants of the module:
/// the f64 ones, and (`*_F32`, as `f32`) those of the f32 functions. Those
/// of the leg kinds of `legs.md` only where the robot has such a leg
/// (`other_kinds`), so that a module of U-P-S legs declares what it did
/// before they existed.
pub(super) fn thresholds(other_kinds: bool) -> TokenStream {
    let count = if other_kinds {
        limits::THRESHOLDS.len()
    } else {
        limits::UPS_THRESHOLDS
    };
    let thresholds = &limits::THRESHOLDS[..count];
    let f64s = thresholds.iter().map(|t| {
        let name = format_ident!("{}", t.name);
        let value = Float::F64.literal(t.f64, false).0;
        let doc = format!(" {} (`hexgen::limits::{}`)", t.doc, t.name);
        quote! {
            #[doc = #doc]
            pub const #name: f64 = #value;
        }
    });
    let f32s = thresholds.iter().map(|t| {
        let name = format_ident!("{}_F32", t.name);
        let value = Float::F32.literal(t.f32, false).0;
        let doc = format!(
            " [`{}`] for the f32 functions, which cannot resolve the f64 threshold \
             (`hexgen::limits::f32::{}`).",
            t.name, t.name
        );
        quote! {
            #[doc = #doc]
            pub const #name: f32 = #value;
        }
    });
    let (rotation, rotation_f32) = (
        Float::F64.literal(limits::ROTATION_TOLERANCE, false).0,
        Float::F32.literal(limits::f32::ROTATION_TOLERANCE, false).0,
    );
    quote! {
        #(#f64s)*
        /// `check_rotation` refuses a rotation with an entry of `RᵀR − I`
        /// above this (`hexgen::limits::ROTATION_TOLERANCE`).
        pub const ROTATION_TOLERANCE: f64 = #rotation;
        #(#f32s)*
        /// [`ROTATION_TOLERANCE`] for `check_rotation_f32`
        /// (`hexgen::limits::f32::ROTATION_TOLERANCE`).
        pub const ROTATION_TOLERANCE_F32: f32 = #rotation_f32;
    }
}

/// A model's two plain structs, generic over the float type, from its
/// description, the output with the blocks `outputs` (all of them, or
/// those chosen); each with its numbers as one flat array in field order
/// (`eval.md`'s order), for logging, a foreign caller or a test harness.
pub(super) fn structs<M: Model>(outputs: &[Block]) -> TokenStream {
    let input = plain(
        &format_ident!("{}Input", M::TYPES),
        M::Input::<f64>::doc(),
        &M::Input::<f64>::block_list(),
    );
    let all = M::Output::<f64>::block_list();
    let doc = if outputs == all.as_slice() {
        M::Output::<f64>::doc().to_string()
    } else {
        format!("{}{}", M::Output::<f64>::doc(), super::chosen(outputs))
    };
    let output = plain(&format_ident!("{}Output", M::TYPES), &doc, outputs);
    quote!(#input #output)
}

/// One plain struct of `blocks`, generic over the float type, with its
/// numbers as one flat array in field order.
pub(super) fn plain(name: &Ident, doc: &str, blocks: &[Block]) -> TokenStream {
    let doc = super::doc(doc.trim_end());
    let fields = blocks.iter().map(|block| {
        let key = format_ident!("{}", block.key);
        let ty = field_type(block);
        let doc = super::doc(block.doc.trim_end());
        quote! {
            #doc
            pub #key: #ty,
        }
    });
    let len: usize = blocks.iter().map(Block::len).sum();
    let len = Literal::usize_unsuffixed(len);
    // One name per number, in order, and the fields filled from them.
    let mut k = 0;
    let mut names = Vec::new();
    let filled: Vec<TokenStream> = blocks
        .iter()
        .map(|block| {
            let key = format_ident!("{}", block.key);
            let mut items = (0..block.len()).map(|_| {
                let name = format_ident!("n{k}");
                k += 1;
                names.push(name.clone());
                quote!(#name)
            });
            let value = nested(&block.shape, &mut items);
            quote!(#key: #value)
        })
        .collect();
    quote! {
        #doc
        #[derive(Clone, Copy, Debug, Default, PartialEq)]
        pub struct #name<T> {
            #(#fields)*
        }

        impl<T: Copy> #name<T> {
            /// How many numbers it holds.
            pub const LEN: usize = #len;

            /// It from its numbers in field order.
            pub fn from_array(numbers: [T; #len]) -> Self {
                let [#(#names),*] = numbers;
                #name { #(#filled),* }
            }

            /// Its numbers in field order.
            pub fn to_array(&self) -> [T; #len] {
                let #name { #(#filled),* } = *self;
                [#(#names),*]
            }
        }
    }
}

/// The error enum, the [`limits::REFUSALS`] in their order (the same enum
/// in every generated module of U-P-S legs whatever its models; every one
/// where the robot has a leg of another kind, `other_kinds`), and its
/// `Display` (legs counted from 1 there, as in the geometry file; `leg`
/// itself is 0-based).
pub(super) fn error(other_kinds: bool) -> TokenStream {
    let refusals: Vec<_> = limits::REFUSALS
        .iter()
        .filter(|r| other_kinds || limits::ups_refusal(r))
        .collect();
    let variants = refusals.iter().map(|r| {
        let variant = format_ident!("{}", r.variant);
        let doc = format!(" {}", r.doc);
        let fields = match r.fields {
            RefusalFields::None => quote!(),
            RefusalFields::Leg => quote!({ leg: usize }),
            RefusalFields::Legs => quote!({ legs: [bool; 6] }),
        };
        quote! {
            #[doc = #doc]
            #variant #fields,
        }
    });
    let arms = refusals.iter().map(|r| {
        let variant = format_ident!("{}", r.variant);
        let message = r.message;
        match r.fields {
            RefusalFields::None => quote!(Error::#variant => f.write_str(#message),),
            RefusalFields::Leg => {
                let format = format!("leg {{}} {message}");
                quote!(Error::#variant { leg } => write!(f, #format, leg + 1),)
            }
            RefusalFields::Legs => {
                let (one, many) = (format!(" {message}"), format!(" {}", r.plural));
                quote! {
                    Error::#variant { legs } => {
                        let count = legs.iter().filter(|&&out| out).count();
                        f.write_str(if count == 1 { "leg" } else { "legs" })?;
                        let mut separator = " ";
                        legs.iter()
                            .enumerate()
                            .filter(|&(_, &out)| out)
                            .try_for_each(|(leg, _)| {
                                write!(f, "{separator}{}", leg + 1)?;
                                separator = ", ";
                                Ok(())
                            })?;
                        f.write_str(if count == 1 { #one } else { #many })
                    }
                }
            }
        }
    });
    quote! {
        /// Why a model refused to answer. The checks run in this order and
        /// the first failure is reported: the input, then every leg's stroke
        /// (naming every leg out of it), then each leg's other checks in
        /// turn, then the platform (IDM) or the mass matrix (DDM), then the
        /// result.
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub enum Error {
            #(#variants)*
        }

        /// Legs are counted from 1 here, as a person counts them in the
        /// geometry file.
        impl core::fmt::Display for Error {
            fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                match self {
                    #(#arms)*
                }
            }
        }

        impl core::error::Error for Error {}
    }
}

/// `sign` over `float`: −1, 0 or +1, with `sign(0) = 0` and `sign(NaN) = 0`
/// (as `hexgen`'s model over `f64`; `signum` differs on both).
pub(super) fn sign(float: Float) -> TokenStream {
    let name = format_ident!("sign{}", float.fn_suffix());
    let ty = float.ty();
    quote! {
        /// −1, 0 or +1, with `sign(0) = 0` and `sign(NaN) = 0` (Coulomb friction).
        fn #name(x: #ty) -> #ty {
            if x > 0.0 {
                1.0
            } else if x < 0.0 {
                -1.0
            } else {
                0.0
            }
        }
    }
}

/// `sqrt` over `float` for [`Math::Libm`](super::Math::Libm): libm's, but
/// on x86-64 with AVX the target's own `vsqrtsd` (`vsqrtss`). libm's is an
/// inline legacy-SSE `sqrtsd`, and legacy SSE inside AVX code costs a
/// transition between the two register states at every call: the IDM
/// twice as slow under `-C target-cpu=x86-64-v3` (docs/performance.md).
pub(super) fn sqrt(float: Float) -> TokenStream {
    let name = format_ident!("sqrt{}", float.fn_suffix());
    let ty = float.ty();
    let libm = format_ident!("{}", float.libm("sqrt"));
    let (cvt, set, sqrt) = match float {
        Float::F64 => (
            quote!(_mm_cvtsd_f64),
            quote!(_mm_set_sd),
            quote!(_mm_sqrt_pd),
        ),
        Float::F32 => (
            quote!(_mm_cvtss_f32),
            quote!(_mm_set_ss),
            quote!(_mm_sqrt_ps),
        ),
    };
    quote! {
        /// `√x`: libm's, but on x86-64 with AVX one `vsqrtsd` of the AVX
        /// encoding (libm's inline `sqrtsd` is legacy SSE, whose mixing
        /// with AVX code stalls). The `unsafe` only calls SSE intrinsics
        /// in code compiled for AVX, which implies SSE2: nothing to uphold.
        #[inline(always)]
        fn #name(x: #ty) -> #ty {
            #[cfg(all(target_arch = "x86_64", target_feature = "avx"))]
            {
                use core::arch::x86_64::{#cvt, #set, #sqrt};
                unsafe { #cvt(#sqrt(#set(x))) }
            }
            #[cfg(not(all(target_arch = "x86_64", target_feature = "avx")))]
            {
                ::libm::#libm(x)
            }
        }
    }
}
