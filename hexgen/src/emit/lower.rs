//! A graph as straight-line statements: one `let` per node used more than
//! once (or read as an output), every other node inlined into its one user.
//!
//! Rust nests a scope per `let`, and rustc's debug information recurses
//! through them: with full debug information rustc 1.95 overflowed its
//! stack on the 3,956 statements of the sample's base regressor (a
//! segmentation fault in LLVM's `DwarfCompileUnit`). So past [`CHUNKED`]
//! statements, each [`CHUNK`] of them goes into a block that hands on,
//! as an array, the values read after it: the nesting stays shallow and
//! the code the same.

use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote};

use super::Math;
use super::expr::{Binary, Builder, Expression};
use crate::symbolic::{Dag, Node, NodeId};

/// The statements computing a graph, and an expression for each output.
pub(super) struct Lowered {
    /// `let x0 = …;` in graph order.
    pub(super) statements: Vec<TokenStream>,
    /// Per output of the graph, in order: a variable, an input or a literal.
    pub(super) outputs: Vec<Expression>,
}

/// How many statements a function may hold as one flat run.
const CHUNKED: usize = 1500;
/// How many statements go into each block past that.
const CHUNK: usize = 1000;

/// A node of constants alone: a value the graph could not fold because it
/// is not finite (`1/0`), emitted as `f64::INFINITY` and the like.
fn non_finite_constant(
    node: Node,
    exprs: &[Option<Expression>],
    builder: &Builder,
) -> Option<Expression> {
    let constant = |id: NodeId| exprs[id.index()].as_ref()?.constant_value();
    let value = match node {
        Node::Div(a, b) => constant(a)? / constant(b)?,
        Node::Mul(a, b) => constant(a)? * constant(b)?,
        Node::Add(a, b) => constant(a)? + constant(b)?,
        Node::Sub(a, b) => constant(a)? - constant(b)?,
        _ => return None,
    };
    builder
        .float
        .non_finite(value)
        .map(|tokens| builder.special(tokens))
}

/// The order the nodes are computed in: depth first from the outputs, in
/// their order, each node just before its first user needs it (operands in
/// order). The graph's creation order computes all six legs' kinematics
/// before any of their dynamics; this one keeps each piece of work next to
/// where its result is read, so fewer values are live at once (fewer spills).
/// Deterministic: it depends on the dag alone.
fn schedule(dag: &Dag) -> Vec<usize> {
    let nodes = dag.nodes();
    let mut done = vec![false; nodes.len()];
    let mut order = Vec::with_capacity(nodes.len());
    // (node, its operands have been pushed)
    let mut stack = Vec::new();
    for &(_, root) in dag.outputs().iter().rev() {
        stack.push((root.index(), false));
    }
    // Outputs are visited first to last: push them reversed, pop in order.
    while let Some((index, expanded)) = stack.pop() {
        if done[index] {
            continue;
        }
        if expanded {
            done[index] = true;
            order.push(index);
            continue;
        }
        stack.push((index, true));
        let operands: Vec<NodeId> = nodes[index].operands().collect();
        for id in operands.into_iter().rev() {
            if !done[id.index()] {
                stack.push((id.index(), false));
            }
        }
    }
    order
}

/// Lowers `dag` with `builder`'s float type and math; `inputs` are the
/// variables holding its inputs. Variables are named `x0, x1, …` in the
/// order they are computed.
pub(super) fn lower(dag: &Dag, inputs: &[Ident], builder: &Builder) -> Lowered {
    let uses = dag.uses();
    let mut is_output = vec![false; dag.nodes().len()];
    for &(_, id) in dag.outputs() {
        is_output[id.index()] = true;
    }
    // The expression of each node, until its user takes it (named nodes
    // and literals are copied, inlined ones moved).
    let mut exprs: Vec<Option<Expression>> = vec![None; dag.nodes().len()];
    // The statements each node's expression reads (its own, once named).
    let mut reads: Vec<Vec<usize>> = vec![Vec::new(); dag.nodes().len()];
    let mut statements = Vec::new();
    // Per statement, the statements it reads.
    let mut statement_reads: Vec<Vec<usize>> = Vec::new();
    for index in schedule(dag) {
        let node = &dag.nodes()[index];
        if let Some(special) = non_finite_constant(*node, &exprs, builder) {
            exprs[index] = Some(special);
            continue;
        }
        let mut read = Vec::new();
        let mut operand = |id: NodeId| -> Expression {
            let slot = &mut exprs[id.index()];
            let inlined = uses[id.index()] == 1 && !is_output[id.index()];
            let expr = if inlined { slot.take() } else { slot.clone() };
            read.extend_from_slice(&reads[id.index()]);
            expr.unwrap_or_else(|| {
                unreachable!("operands come first and are read once when inlined")
            })
        };
        let expr = match *node {
            Node::Const(c) => builder.constant(c.value()),
            Node::Input(k) => Expression::name(&inputs[k]),
            Node::Add(a, b) => builder.binary(Binary::Add, &operand(a), &operand(b)),
            Node::Sub(a, b) => builder.binary(Binary::Sub, &operand(a), &operand(b)),
            Node::Mul(a, b) => builder.binary(Binary::Mul, &operand(a), &operand(b)),
            Node::Div(a, b) => builder.binary(Binary::Div, &operand(a), &operand(b)),
            Node::Neg(a) => builder.neg(&operand(a)),
            // libm's square root through the module's `sqrt` (`items::sqrt`).
            Node::Sqrt(a) if builder.math == Math::Libm && !builder.lanes => {
                let sqrt = format_ident!("sqrt{}", builder.float.fn_suffix());
                builder.call(quote!(#sqrt), &[&operand(a)])
            }
            Node::Sqrt(a) => builder.math("sqrt", &[&operand(a)]),
            Node::Sign(a) => {
                let suffix = if builder.lanes {
                    ""
                } else {
                    builder.float.fn_suffix()
                };
                let sign = format_ident!("sign{suffix}");
                builder.call(quote!(#sign), &[&operand(a)])
            }
            Node::Abs(a) => builder.method("abs", &operand(a), &[]),
            Node::Copysign(a, b) => {
                let (a, b) = (operand(a), operand(b));
                builder.associated("copysign", &[&a, &b])
            }
            Node::Min(a, b) => {
                let (a, b) = (operand(a), operand(b));
                builder.associated("min", &[&a, &b])
            }
            Node::Max(a, b) => {
                let (a, b) = (operand(a), operand(b));
                builder.associated("max", &[&a, &b])
            }
            Node::Atan2(y, x) => {
                let (y, x) = (operand(y), operand(x));
                builder.math("atan2", &[&y, &x])
            }
            Node::Asin(a) => builder.math("asin", &[&operand(a)]),
            Node::Sin(a) => builder.math("sin", &[&operand(a)]),
            Node::Cos(a) => builder.math("cos", &[&operand(a)]),
        };
        let computed = !matches!(node, Node::Const(_) | Node::Input(_));
        exprs[index] = Some(if computed && (uses[index] > 1 || is_output[index]) {
            let name = format_ident!("x{}", statements.len());
            let value = expr.into_tokens();
            reads[index] = vec![statements.len()];
            statements.push(quote!(let #name = #value;));
            statement_reads.push(read);
            Expression::name(&name)
        } else {
            reads[index] = read;
            expr
        });
    }
    let mut last_read: Vec<usize> = (0..statements.len()).collect();
    for (k, read) in statement_reads.iter().enumerate() {
        for &i in read {
            last_read[i] = last_read[i].max(k);
        }
    }
    for &(_, id) in dag.outputs() {
        for &i in &reads[id.index()] {
            last_read[i] = usize::MAX;
        }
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
        statements: chunked(statements, &last_read),
        outputs,
    }
}

/// `statements` as they are, or past [`CHUNKED`] of them in blocks of
/// [`CHUNK`], each `let [x…] = { …; [x…] };` with the values that a later
/// statement or an output reads (`last_read[i]`: the last statement that
/// reads statement `i`'s value, `usize::MAX` for an output).
fn chunked(statements: Vec<TokenStream>, last_read: &[usize]) -> Vec<TokenStream> {
    if statements.len() <= CHUNKED {
        return statements;
    }
    let mut blocks = Vec::new();
    let mut statements = statements.into_iter().enumerate().peekable();
    while statements.peek().is_some() {
        let chunk: Vec<(usize, TokenStream)> = statements.by_ref().take(CHUNK).collect();
        let end = chunk.last().map_or(0, |&(i, _)| i + 1);
        let handed_on: Vec<Ident> = chunk
            .iter()
            .filter(|&&(i, _)| last_read[i] >= end)
            .map(|&(i, _)| format_ident!("x{i}"))
            .collect();
        let body = chunk.into_iter().map(|(_, statement)| statement);
        blocks.push(quote! {
            let [#(#handed_on),*] = {
                #(#body)*
                [#(#handed_on),*]
            };
        });
    }
    blocks
}

#[cfg(test)]
mod tests {
    use proc_macro2::Span;

    use super::*;
    use crate::emit::float::Float;
    use crate::scalar::Scalar;
    use crate::symbolic::{Expr, Graph, Rules};

    /// `dag` lowered with `float` and `math`, its inputs named `p0, p1, p2`.
    fn lower_with(dag: &Dag, float: Float, math: Math) -> Lowered {
        let variables = ["p0", "p1", "p2"].map(|name| Ident::new(name, Span::call_site()));
        let builder = Builder {
            float,
            math,
            lanes: false,
        };
        lower(dag, &variables, &builder)
    }

    /// The statements lowering `model` of inputs `a, b, c` (no rule, so the
    /// graph keeps the operations as written), tokens without spaces.
    fn lowered(
        float: Float,
        math: Math,
        model: impl for<'g> Fn([Expr<'g>; 3]) -> Expr<'g>,
    ) -> String {
        let graph = Graph::with_rules(Rules::none());
        let inputs = ["position[0]", "position[1]", "position[2]"].map(|name| graph.input(name));
        graph.output("y", model(inputs));
        let lowered = lower_with(&graph.dag(), float, math);
        let text: String = lowered.statements.iter().map(ToString::to_string).collect();
        text.replace(' ', "")
    }

    fn f64_std(model: impl for<'g> Fn([Expr<'g>; 3]) -> Expr<'g>) -> String {
        lowered(Float::F64, Math::Std, model)
    }

    #[test]
    fn parentheses_follow_precedence_and_keep_the_order_of_operations() {
        assert_eq!(f64_std(|[a, b, c]| a - (b - c)), "letx0=p0-(p1-p2);");
        assert_eq!(f64_std(|[a, b, c]| (a - b) - c), "letx0=p0-p1-p2;");
        assert_eq!(f64_std(|[a, b, c]| a + (b + c)), "letx0=p0+(p1+p2);");
        assert_eq!(f64_std(|[a, b, c]| a * (b * c)), "letx0=p0*(p1*p2);");
        assert_eq!(f64_std(|[a, b, c]| a / (b * c)), "letx0=p0/(p1*p2);");
        assert_eq!(f64_std(|[a, b, c]| a * b / c), "letx0=p0*p1/p2;");
        assert_eq!(f64_std(|[a, b, c]| (a + b) / c), "letx0=(p0+p1)/p2;");
        assert_eq!(f64_std(|[a, b, c]| a * b - c), "letx0=p0*p1-p2;");
        assert_eq!(f64_std(|[a, b, c]| a + b * c), "letx0=p0+p1*p2;");
        assert_eq!(f64_std(|[a, b, _]| -(a + b)), "letx0=-(p0+p1);");
        assert_eq!(f64_std(|[a, b, _]| -a / b), "letx0=-p0/p1;");
        assert_eq!(f64_std(|[a, b, _]| -a * b), "letx0=p1*-p0;");
        assert_eq!(f64_std(|[a, _, _]| -(-a)), "letx0=-(-p0);");
        assert_eq!(f64_std(|[a, b, _]| a - (-b)), "letx0=p0--p1;");
    }

    #[test]
    fn negative_constants_bind_as_unary_minus() {
        let k = Expr::constant;
        assert_eq!(f64_std(|[a, _, _]| k(-2.0) * a), "letx0=-2.0*p0;");
        assert_eq!(f64_std(|[a, _, _]| a - k(-2.5)), "letx0=p0--2.5;");
        assert_eq!(f64_std(|[a, _, _]| a / k(-0.5)), "letx0=p0/-0.5;");
        assert_eq!(
            f64_std(|[a, _, _]| (a + k(-1e-7)).abs()),
            "letx0=(-1e-7+p0).abs();"
        );
    }

    #[test]
    fn calls_take_their_receiver_tightly_and_follow_the_math() {
        assert_eq!(f64_std(|[a, _, _]| (-a).abs()), "letx0=(-p0).abs();");
        assert_eq!(f64_std(|[a, b, _]| (a + b).sqrt()), "letx0=(p0+p1).sqrt();");
        assert_eq!(
            f64_std(|[a, b, c]| a.atan2(b * c)),
            "letx0=f64::atan2(p0,p1*p2);"
        );
        assert_eq!(
            f64_std(|[a, b, _]| a.min(b).sqrt()),
            "letx0=f64::min(p0,p1).sqrt();"
        );
        // Commutative operands are ordered oldest first: max(min(a, b), a) is max(a, …).
        assert_eq!(
            f64_std(|[a, b, _]| a.min(b).max(a)),
            "letx0=f64::max(p0,f64::min(p0,p1));"
        );
        let libm = |float| {
            lowered(float, Math::Libm, |[a, b, c]| {
                (a + b).sqrt() + c.asin() + a.atan2(b)
            })
        };
        assert_eq!(
            libm(Float::F64),
            "letx0=sqrt(p0+p1)+::libm::asin(p2)+::libm::atan2(p0,p1);"
        );
        assert_eq!(
            libm(Float::F32),
            "letx0=sqrt_f32(p0+p1)+::libm::asinf(p2)+::libm::atan2f(p0,p1);"
        );
        assert_eq!(f64_std(|[a, _, _]| a.sign()), "letx0=sign(p0);");
        assert_eq!(
            lowered(Float::F32, Math::Std, |[a, _, _]| a.sign()),
            "letx0=sign_f32(p0);"
        );
    }

    #[test]
    fn shared_nodes_get_a_let_and_single_use_nodes_are_inlined() {
        // s = a·b is used twice: named; t = s − c once: inlined into the output.
        let text = f64_std(|[a, b, c]| {
            let s = a * b;
            (s - c) / s
        });
        assert_eq!(text, "letx0=p0*p1;letx1=(x0-p2)/x0;");
    }

    #[test]
    fn each_output_is_computed_just_after_what_it_needs() {
        // Built: t, then s; needed: s by the first output, t by the second.
        let graph = Graph::with_rules(Rules::none());
        let [a, b, c] = ["position[0]", "position[1]", "position[2]"].map(|n| graph.input(n));
        let t = b * b;
        let s = a * a;
        graph.output("y", (s - c) / s);
        graph.output("z", (t - c) / t);
        let lowered = lower_with(&graph.dag(), Float::F64, Math::Std);
        let text: String = lowered.statements.iter().map(ToString::to_string).collect();
        assert_eq!(
            text.replace(' ', ""),
            "letx0=p0*p0;letx1=(x0-p2)/x0;letx2=p1*p1;letx3=(x2-p2)/x2;"
        );
    }

    #[test]
    fn constants_that_are_not_finite_are_named_constants() {
        let k = Expr::constant;
        assert_eq!(
            f64_std(|[a, _, _]| a * (k(1.0) / k(0.0))),
            "letx0=p0*f64::INFINITY;"
        );
        assert_eq!(
            lowered(Float::F32, Math::Std, |[a, _, _]| a + k(-1.0) / k(0.0)),
            "letx0=p0+f32::NEG_INFINITY;"
        );
    }

    /// Past `CHUNKED` statements they come in blocks of `CHUNK`, each
    /// handing on exactly the values read after it: here a chain where each
    /// value is read by the next only, and the first also by the output.
    #[test]
    fn long_runs_come_in_blocks_that_hand_on_what_is_read_later() {
        let graph = Graph::with_rules(Rules::none());
        let [a, b, _] = ["position[0]", "position[1]", "position[2]"].map(|n| graph.input(n));
        let first = a * b;
        let mut y = first;
        for _ in 1..2500 {
            y = y * y + a;
        }
        graph.output("y", y + first);
        let lowered = lower_with(&graph.dag(), Float::F64, Math::Std);
        let heads: Vec<String> = lowered
            .statements
            .iter()
            .map(|block| {
                let text = block.to_string().replace(' ', "");
                text[..text.find('{').unwrap_or(0)].to_string()
            })
            .collect();
        assert_eq!(
            heads,
            ["let[x0,x999]=", "let[x1999]=", "let[x2499]="],
            "three blocks of at most 1,000; x0 stays in scope after the first"
        );
    }
}
