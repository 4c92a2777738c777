//! A graph as straight-line statements: one `let` per node used more than
//! once (or read as an output), every other node inlined into its one user.

use proc_macro2::{Ident, Span, TokenStream};
use quote::{format_ident, quote};

use super::expr::{Binary, Builder, Expression};
use super::name::input_variable;
use crate::symbolic::{Dag, Node};

/// The statements computing a graph, and an expression for each output.
pub(super) struct Lowered {
    /// `let x0 = …;` in graph order.
    pub(super) statements: Vec<TokenStream>,
    /// Per output of the graph, in order: a variable, an input or a literal.
    pub(super) outputs: Vec<Expression>,
}

/// The variable of each declared input of `dag`, in order.
pub(super) fn input_variables(dag: &Dag) -> Vec<Ident> {
    dag.inputs()
        .iter()
        .map(|path| Ident::new(&input_variable(path), Span::call_site()))
        .collect()
}

/// Lowers `dag` with `builder`'s float type and math. Variables are named
/// `x0, x1, …` in the order they are computed.
pub(super) fn lower(dag: &Dag, builder: &Builder) -> Lowered {
    let inputs = input_variables(dag);
    let uses = dag.uses();
    let mut is_output = vec![false; dag.nodes().len()];
    for &(_, id) in dag.outputs() {
        is_output[id.index()] = true;
    }
    // The expression of each node, until its user takes it (named nodes
    // and literals are copied, inlined ones moved).
    let mut exprs: Vec<Option<Expression>> = vec![None; dag.nodes().len()];
    let mut statements = Vec::new();
    for (index, node) in dag.nodes().iter().enumerate() {
        let mut operand = |id: crate::symbolic::NodeId| -> Expression {
            let slot = &mut exprs[id.index()];
            let inlined = uses[id.index()] == 1 && !is_output[id.index()];
            let expr = if inlined { slot.take() } else { slot.clone() };
            expr.unwrap_or_else(|| {
                unreachable!("operands come first and are read once when inlined")
            })
        };
        let expr = match *node {
            Node::Const(c) => Expression::constant(c.value(), builder.float),
            Node::Input(k) => Expression::name(&inputs[k]),
            Node::Add(a, b) => builder.binary(Binary::Add, &operand(a), &operand(b)),
            Node::Sub(a, b) => builder.binary(Binary::Sub, &operand(a), &operand(b)),
            Node::Mul(a, b) => builder.binary(Binary::Mul, &operand(a), &operand(b)),
            Node::Div(a, b) => builder.binary(Binary::Div, &operand(a), &operand(b)),
            Node::Neg(a) => builder.neg(&operand(a)),
            Node::Sqrt(a) => builder.math("sqrt", &[&operand(a)]),
            Node::Sign(a) => {
                let sign = format_ident!("sign{}", builder.float.fn_suffix());
                builder.call(quote!(#sign), &[&operand(a)])
            }
            Node::Abs(a) => builder.method("abs", &operand(a), &[]),
            Node::Min(a, b) => {
                let (a, b) = (operand(a), operand(b));
                builder.method("min", &a, &[&b])
            }
            Node::Max(a, b) => {
                let (a, b) = (operand(a), operand(b));
                builder.method("max", &a, &[&b])
            }
            Node::Atan2(y, x) => {
                let (y, x) = (operand(y), operand(x));
                builder.math("atan2", &[&y, &x])
            }
            Node::Asin(a) => builder.math("asin", &[&operand(a)]),
        };
        let computed = !matches!(node, Node::Const(_) | Node::Input(_));
        exprs[index] = Some(if computed && (uses[index] > 1 || is_output[index]) {
            let name = format_ident!("x{}", statements.len());
            let value = expr.into_tokens();
            statements.push(quote!(let #name = #value;));
            Expression::name(&name)
        } else {
            expr
        });
    }
    let outputs = dag
        .outputs()
        .iter()
        .map(|&(_, id)| {
            exprs[id.index()]
                .clone()
                .unwrap_or_else(|| unreachable!("an output is named, an input or a literal"))
        })
        .collect();
    Lowered {
        statements,
        outputs,
    }
}
