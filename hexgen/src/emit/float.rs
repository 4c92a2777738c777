//! What differs between the `f64` and the `f32` functions: the type, the
//! literals (constants rounded to `f32`), libm's names, the functions' names.

use proc_macro2::{Literal, TokenStream};
use quote::{ToTokens, quote};

/// The float type of one emitted function.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Float {
    F64,
    F32,
}

impl Float {
    pub(super) fn ty(self) -> TokenStream {
        match self {
            Float::F64 => quote!(f64),
            Float::F32 => quote!(f32),
        }
    }

    /// What the function names get appended: `idm`, `idm_f32`.
    pub(super) fn fn_suffix(self) -> &'static str {
        match self {
            Float::F64 => "",
            Float::F32 => "_f32",
        }
    }

    /// libm's name of `function` for this type: `sqrt`, `sqrtf`.
    pub(super) fn libm(self, function: &str) -> String {
        match self {
            Float::F64 => function.to_string(),
            Float::F32 => format!("{function}f"),
        }
    }

    /// `f64::INFINITY`, `f64::NEG_INFINITY` or `f64::NAN` (or `f32::…`)
    /// for a value that is not finite.
    pub(super) fn non_finite(self, value: f64) -> Option<TokenStream> {
        let ty = self.ty();
        if value.is_nan() {
            Some(quote!(#ty::NAN))
        } else if value == f64::INFINITY {
            Some(quote!(#ty::INFINITY))
        } else if value == f64::NEG_INFINITY {
            Some(quote!(#ty::NEG_INFINITY))
        } else {
            None
        }
    }

    /// `value` (rounded to this type) as a literal in its shortest form that
    /// reads back to the same number, with a type suffix if `suffix`; and
    /// whether it is negative (then the tokens are `-` and the literal).
    /// An `f64` constant beyond `f32`'s range is `f32::INFINITY`, as the
    /// conversion gives.
    pub(super) fn literal(self, value: f64, suffix: bool) -> (TokenStream, bool) {
        let negative = value < 0.0;
        let magnitude = value.abs();
        let text = match self {
            // `{:?}` is the shortest round-trip form, with an exponent for
            // very large or small numbers (`1e-6`): always a float literal.
            Float::F64 => format!("{magnitude:?}"),
            Float::F32 => {
                // Round once, from the exact f64, as `as f32` does.
                #[allow(clippy::cast_possible_truncation)]
                let single = magnitude as f32;
                if single.is_infinite() {
                    let tokens = quote!(f32::INFINITY);
                    return (with_sign(negative, tokens), negative);
                }
                format!("{single:?}")
            }
        };
        let text = if suffix {
            format!("{text}_{}", self.ty())
        } else {
            text
        };
        let literal: Literal = text
            .parse()
            .unwrap_or_else(|_| unreachable!("`{text}` is a float literal"));
        (with_sign(negative, literal.into_token_stream()), negative)
    }
}

fn with_sign(negative: bool, tokens: TokenStream) -> TokenStream {
    if negative { quote!(-#tokens) } else { tokens }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn text(float: Float, value: f64, suffix: bool) -> String {
        float.literal(value, suffix).0.to_string()
    }

    #[test]
    fn literals_are_shortest_and_read_back() {
        assert_eq!(text(Float::F64, 0.1, false), "0.1");
        assert_eq!(text(Float::F64, 2.0, false), "2.0");
        assert_eq!(text(Float::F64, 1e-6, false), "1e-6");
        assert_eq!(text(Float::F64, -9.81, false), "- 9.81");
        assert_eq!(text(Float::F64, 0.5, true), "0.5_f64");
        for value in [0.1, 1.0 / 3.0, 5e-324, f64::MAX, 123456.789e10] {
            let shown = text(Float::F64, value, false);
            assert_eq!(shown.parse::<f64>(), Ok(value), "{shown}");
        }
    }

    #[test]
    fn f32_literals_round_the_constant() {
        assert_eq!(text(Float::F32, 0.1, false), "0.1");
        assert_eq!(text(Float::F32, 1.0 / 3.0, false), "0.33333334");
        assert_eq!(text(Float::F32, -1e300, false), "- f32 :: INFINITY");
        assert_eq!(text(Float::F32, 1e-50, false), "0.0");
    }
}
