//! Rust expressions for graph nodes, parenthesised by precedence.
//!
//! Each node becomes tokens plus the precedence of their outermost
//! operator; an operand is wrapped in parentheses only when its precedence
//! is too low for its place. Float arithmetic is not associative, so the
//! right operand of `-`, `+`, `*`, `/` is parenthesised at equal precedence
//! too: the emitted code computes exactly the graph's operations, in its
//! order.

use proc_macro2::{Delimiter, Group, Ident, Span, TokenStream};
use quote::{ToTokens, TokenStreamExt, quote};

use super::float::Float;
use crate::emit::Math;

/// How tightly an expression binds, loosest first.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub(super) enum Prec {
    /// `a + b`, `a - b`.
    Sum,
    /// `a * b`, `a / b`.
    Product,
    /// `-a`, and a negative literal.
    Unary,
    /// A name, a non-negative literal, a call or a method call.
    Atom,
}

/// An emitted expression.
#[derive(Clone, Debug)]
pub(super) struct Expression {
    tokens: TokenStream,
    prec: Prec,
    /// Whether its type is known without context: false only for
    /// expressions of literals alone, which Rust would type as `{float}`.
    typed: bool,
    /// The constant it is, if it is a literal (re-rendered with a type
    /// suffix where an untyped context needs one).
    constant: Option<f64>,
    /// The variable it is, if it is one.
    variable: Option<Ident>,
}

impl Expression {
    /// A variable of the function's float type.
    pub(super) fn name(ident: &Ident) -> Self {
        Expression {
            tokens: ident.to_token_stream(),
            prec: Prec::Atom,
            typed: true,
            constant: None,
            variable: Some(ident.clone()),
        }
    }

    /// A typed constant that is not a literal (`f64::INFINITY`).
    pub(super) fn special(tokens: TokenStream) -> Self {
        atom(tokens)
    }

    /// The constant `value` as a literal of `float`, unsuffixed.
    pub(super) fn constant(value: f64, float: Float) -> Self {
        let (tokens, negative) = float.literal(value, false);
        Expression {
            tokens,
            prec: if negative { Prec::Unary } else { Prec::Atom },
            typed: false,
            constant: Some(value),
            variable: None,
        }
    }

    /// The constant it is, if it is a literal.
    pub(super) fn constant_value(&self) -> Option<f64> {
        self.constant
    }

    pub(super) fn variable(&self) -> Option<&Ident> {
        self.variable.as_ref()
    }

    pub(super) fn into_tokens(self) -> TokenStream {
        self.tokens
    }

    /// These tokens, parenthesised unless they bind at least as tightly as
    /// `at_least`; a lone literal gets a type suffix when `suffix` is set.
    fn operand(&self, at_least: Prec, float: Float, suffix: bool) -> TokenStream {
        let (tokens, prec) = match self.constant {
            Some(value) if suffix => {
                let (tokens, negative) = float.literal(value, true);
                (tokens, if negative { Prec::Unary } else { Prec::Atom })
            }
            _ => (self.tokens.clone(), self.prec),
        };
        if prec >= at_least {
            tokens
        } else {
            Group::new(Delimiter::Parenthesis, tokens).into_token_stream()
        }
    }
}

/// The operations of a node, built from its operands' expressions.
pub(super) struct Builder {
    pub(super) float: Float,
    pub(super) math: Math,
    /// Whether every value is a `wide` vector of lanes (a batch function): each
    /// operation is then a call of the `lanes` module's function of its
    /// name (`add(a, b)`, `sqrt(a)`) and a constant is `splat(c)`.
    pub(super) lanes: bool,
}

/// A binary arithmetic operator.
#[derive(Clone, Copy)]
pub(super) enum Binary {
    Add,
    Sub,
    Mul,
    Div,
}

impl Builder {
    /// The constant `value`: a literal, or in lanes `splat(value)`.
    pub(super) fn constant(&self, value: f64) -> Expression {
        let literal = Expression::constant(value, self.float);
        if !self.lanes {
            return literal;
        }
        let tokens = literal.tokens;
        Expression {
            tokens: quote!(splat(#tokens)),
            prec: Prec::Atom,
            typed: true,
            constant: Some(value),
            variable: None,
        }
    }

    /// A typed constant that is not a literal (`f64::INFINITY`), in lanes
    /// `splat(f64::INFINITY)`.
    pub(super) fn special(&self, tokens: TokenStream) -> Expression {
        if self.lanes {
            atom(quote!(splat(#tokens)))
        } else {
            Expression::special(tokens)
        }
    }

    /// `name(args…)` of the `lanes` module.
    fn lane_call(&self, name: &str, args: &[&Expression]) -> Expression {
        let name = Ident::new(name, Span::call_site());
        self.call(quote!(#name), args)
    }

    /// `a op b`.
    pub(super) fn binary(&self, op: Binary, a: &Expression, b: &Expression) -> Expression {
        if self.lanes {
            let name = match op {
                Binary::Add => "add",
                Binary::Sub => "sub",
                Binary::Mul => "mul",
                Binary::Div => "div",
            };
            return self.lane_call(name, &[a, b]);
        }
        let suffix = !(a.typed || b.typed);
        let (prec, right) = match op {
            Binary::Add | Binary::Sub => (Prec::Sum, Prec::Product),
            Binary::Mul | Binary::Div => (Prec::Product, Prec::Unary),
        };
        let left = a.operand(prec, self.float, suffix);
        let right = b.operand(right, self.float, suffix);
        let tokens = match op {
            Binary::Add => quote!(#left + #right),
            Binary::Sub => quote!(#left - #right),
            Binary::Mul => quote!(#left * #right),
            Binary::Div => quote!(#left / #right),
        };
        Expression {
            tokens,
            prec,
            typed: true,
            constant: None,
            variable: None,
        }
    }

    /// `-a`. A unary operand is parenthesised too, so `-(-a)` never reads
    /// as `--a`.
    pub(super) fn neg(&self, a: &Expression) -> Expression {
        if self.lanes {
            return self.lane_call("neg", &[a]);
        }
        let operand = a.operand(Prec::Atom, self.float, !a.typed);
        Expression {
            tokens: quote!(-#operand),
            prec: Prec::Unary,
            typed: true,
            constant: None,
            variable: None,
        }
    }

    /// `receiver.method(args…)`: a core method of the float type.
    pub(super) fn method(
        &self,
        method: &str,
        receiver: &Expression,
        args: &[&Expression],
    ) -> Expression {
        if self.lanes {
            let all: Vec<&Expression> = std::iter::once(receiver)
                .chain(args.iter().copied())
                .collect();
            return self.lane_call(method, &all);
        }
        // A method of a bare literal needs its type; the receiver's type
        // then types the arguments.
        let receiver = receiver.operand(Prec::Atom, self.float, !receiver.typed);
        let method = Ident::new(method, Span::call_site());
        let args = args.iter().map(|a| a.operand(Prec::Sum, self.float, false));
        atom(quote!(#receiver.#method(#(#args),*)))
    }

    /// `f64::function(args…)`: a core method of two or more operands,
    /// called as a function. Clippy's `unwrap_or_default` asks of every
    /// one-argument method call whether its receiver's type is certain,
    /// and answers for a `let` by asking of its initializer, unmemoised:
    /// exponential in the depth of straight-line code (the rotary module's
    /// `a.max(b)` calls kept `cargo clippy` busy for more than half an
    /// hour). A function call has no receiver. In lanes, the `lanes`
    /// module's function of that name (`max(a, b)`), a call too.
    pub(super) fn associated(&self, function: &str, args: &[&Expression]) -> Expression {
        if self.lanes {
            return self.lane_call(function, args);
        }
        let ty = self.float.ty();
        let function = Ident::new(function, Span::call_site());
        self.call(quote!(#ty::#function), args)
    }

    /// `path(args…)`: a free function of the float type.
    pub(super) fn call(&self, function: TokenStream, args: &[&Expression]) -> Expression {
        // The parameters' types type the arguments: no literal needs a suffix.
        let args = args.iter().map(|a| a.operand(Prec::Sum, self.float, false));
        atom(quote!(#function(#(#args),*)))
    }

    /// `√a`, `atan2(y, x)` or `asin(a)` through the chosen [`Math`].
    pub(super) fn math(&self, function: &str, args: &[&Expression]) -> Expression {
        if self.lanes {
            return self.lane_call(function, args);
        }
        match (self.math, args) {
            (Math::Std, [receiver]) => self.method(function, receiver, &[]),
            (Math::Std, _) => self.associated(function, args),
            _ => {
                let name = Ident::new(&self.float.libm(function), Span::call_site());
                self.call(quote!(::libm::#name), args)
            }
        }
    }
}

fn atom(tokens: TokenStream) -> Expression {
    Expression {
        tokens,
        prec: Prec::Atom,
        typed: true,
        constant: None,
        variable: None,
    }
}

/// `a && b && …`, or `true` for none (not reached: every list is non-empty).
pub(super) fn all(terms: impl IntoIterator<Item = TokenStream>) -> TokenStream {
    let mut out = TokenStream::new();
    for (k, term) in terms.into_iter().enumerate() {
        if k > 0 {
            out.append_all(quote!(&&));
        }
        out.append_all(term);
    }
    if out.is_empty() { quote!(true) } else { out }
}
