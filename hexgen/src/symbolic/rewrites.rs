//! The rewrite table: every simplification rule's patterns, in precedence order.
//!
//! Each entry is written `rw!(RULE; "PATTERN => REPLACEMENT"; |builder,
//! OP(operands)| code)`, after egg's `rw!`: the [`Rule`] it belongs to (the
//! name [`Rules`](super::Rules) switches and [`RuleHits`](super::RuleHits)
//! counts), the pattern as an s-expression, and the code that matches it
//! and builds the replacement (through the graph's constructors, so
//! replacements are simplified in turn). In patterns, `?x` and `?y` are any
//! nodes (the same name twice: the same node), `?c` and `?d` constants,
//! `[c+d]` the constant computed from them, and a trailing `if …` a
//! condition. Commutative operands are in canonical order (a constant
//! first), so `(+ 0 ?x)` also matches `x + 0`.
//!
//! Precedence is the place in the table: a node is replaced by the first
//! entry of its operation whose rule is enabled and whose pattern matches.
//! Entries of different operations never compete.

use super::graph::Builder;
use super::node::{Node, NodeId};
use super::rules::Rule;

/// One entry of [`REWRITES`].
pub(super) struct Rewrite {
    pub(super) rule: Rule,
    /// What it matches and what it builds, in the notation of the module doc.
    pub(super) pattern: &'static str,
    /// The replacement of the node if the pattern matches, else `None`
    /// (having built nothing).
    pub(super) apply: fn(&mut Builder, Node) -> Option<NodeId>,
}

/// A [`Rewrite`] of the nodes `Node::OP(operands)`.
macro_rules! rw {
    ($rule:ident; $pattern:literal; |$b:ident, $op:ident($($operand:pat),+)| $apply:expr) => {
        Rewrite {
            rule: Rule::$rule,
            pattern: $pattern,
            apply: |$b, node| match node {
                Node::$op($($operand),+) => $apply,
                _ => None,
            },
        }
    };
}

/// Every rewrite, in precedence order.
pub(super) const REWRITES: &[Rewrite] = &[
    // x + y
    rw!(AddZero; "(+ 0 ?x) => ?x"; |b, Add(z, x)| b.is(z, 0.0).then_some(x)),
    rw!(AddNeg; "(+ ?x (neg ?y)) => (- ?x ?y)"; |b, Add(x, n)| {
        let y = b.neg_of(n)?;
        Some(b.sub(x, y))
    }),
    rw!(AddNeg; "(+ (neg ?x) ?y) => (- ?y ?x)"; |b, Add(n, y)| {
        let x = b.neg_of(n)?;
        Some(b.sub(y, x))
    }),
    rw!(ConstAssoc; "(+ ?c (+ ?d ?x)) => (+ [c+d] ?x) if c+d is finite"; |b, Add(c, s)| {
        let (c, (d, x)) = (b.konst(c)?, b.const_then(s, Node::Add)?);
        let s = b.finite(c + d)?;
        Some(b.add(s, x))
    }),
    rw!(ConstAssoc; "(+ ?c (- ?d ?x)) => (- [c+d] ?x) if c+d is finite"; |b, Add(c, s)| {
        let (c, (d, x)) = (b.konst(c)?, b.const_then(s, Node::Sub)?);
        let s = b.finite(c + d)?;
        Some(b.sub(s, x))
    }),
    rw!(Collect; "(+ (* ?c ?x) (* ?d ?x)) => (* [c+d] ?x) if c+d is finite, ?x as (* 1 ?x)";
        |b, Add(p, q)| b.collect(p, q, |c, d| c + d)),
    rw!(Factor; "(+ (* ?c ?x) (* ?c ?y)) => (* ?c (+ ?x ?y))"; |b, Add(p, q)| {
        let ((c, x), (d, y)) = (b.scaled(p)?, b.scaled(q)?);
        (c == d).then(|| b.scale(c, |b| b.add(x, y)))
    }),
    rw!(Factor; "(+ (* ?c ?x) (* [-c] ?y)) => (* ?c (- ?x ?y))"; |b, Add(p, q)| {
        let ((c, x), (d, y)) = (b.scaled(p)?, b.scaled(q)?);
        (c == -d).then(|| b.scale(c, |b| b.sub(x, y)))
    }),
    // x − y
    rw!(SubSelf; "(- ?x ?x) => 0"; |b, Sub(x, y)| (x == y).then(|| b.constant(0.0))),
    rw!(AddZero; "(- ?x 0) => ?x"; |b, Sub(x, z)| b.is(z, 0.0).then_some(x)),
    rw!(AddZero; "(- 0 ?x) => (neg ?x)"; |b, Sub(z, x)| b.is(z, 0.0).then(|| b.neg(x))),
    rw!(SubConst; "(- ?x ?c) => (+ [-c] ?x)"; |b, Sub(x, c)| {
        let c = b.konst(c)?;
        let n = b.constant(-c);
        Some(b.add(n, x))
    }),
    rw!(SubNeg; "(- ?x (neg ?y)) => (+ ?x ?y)"; |b, Sub(x, n)| {
        let y = b.neg_of(n)?;
        Some(b.add(x, y))
    }),
    rw!(ConstAssoc; "(- ?c (+ ?d ?x)) => (- [c-d] ?x) if c-d is finite"; |b, Sub(c, s)| {
        let (c, (d, x)) = (b.konst(c)?, b.const_then(s, Node::Add)?);
        let s = b.finite(c - d)?;
        Some(b.sub(s, x))
    }),
    rw!(ConstAssoc; "(- ?c (- ?d ?x)) => (+ [c-d] ?x) if c-d is finite"; |b, Sub(c, s)| {
        let (c, (d, x)) = (b.konst(c)?, b.const_then(s, Node::Sub)?);
        let s = b.finite(c - d)?;
        Some(b.add(s, x))
    }),
    rw!(Collect; "(- (* ?c ?x) (* ?d ?x)) => (* [c-d] ?x) if c-d is finite, ?x as (* 1 ?x)";
        |b, Sub(p, q)| b.collect(p, q, |c, d| c - d)),
    rw!(Factor; "(- (* ?c ?x) (* ?c ?y)) => (* ?c (- ?x ?y))"; |b, Sub(p, q)| {
        let ((c, x), (d, y)) = (b.scaled(p)?, b.scaled(q)?);
        (c == d).then(|| b.scale(c, |b| b.sub(x, y)))
    }),
    rw!(Factor; "(- (* ?c ?x) (* [-c] ?y)) => (* ?c (+ ?x ?y))"; |b, Sub(p, q)| {
        let ((c, x), (d, y)) = (b.scaled(p)?, b.scaled(q)?);
        (c == -d).then(|| b.scale(c, |b| b.add(x, y)))
    }),
    // x · y
    rw!(MulZero; "(* 0 ?x) => 0"; |b, Mul(z, _)| b.is(z, 0.0).then_some(z)),
    rw!(MulOne; "(* 1 ?x) => ?x"; |b, Mul(one, x)| b.is(one, 1.0).then_some(x)),
    rw!(MulMinusOne; "(* -1 ?x) => (neg ?x)"; |b, Mul(m, x)| b.is(m, -1.0).then(|| b.neg(x))),
    rw!(NegConst; "(* ?c (neg ?x)) => (* [-c] ?x)"; |b, Mul(c, n)| {
        let (c, x) = (b.konst(c)?, b.neg_of(n)?);
        let n = b.constant(-c);
        Some(b.mul(n, x))
    }),
    rw!(ConstAssoc; "(* ?c (* ?d ?x)) => (* [cd] ?x) if cd is finite"; |b, Mul(c, p)| {
        let (c, (d, x)) = (b.konst(c)?, b.const_then(p, Node::Mul)?);
        let p = b.finite(c * d)?;
        Some(b.mul(p, x))
    }),
    rw!(ConstAssoc; "(* ?c (/ ?d ?x)) => (/ [cd] ?x) if cd is finite"; |b, Mul(c, q)| {
        let (c, (d, x)) = (b.konst(c)?, b.const_then(q, Node::Div)?);
        let p = b.finite(c * d)?;
        Some(b.div(p, x))
    }),
    rw!(NegProduct; "(* (neg ?x) (neg ?y)) => (* ?x ?y)"; |b, Mul(m, n)| {
        let (x, y) = (b.neg_of(m)?, b.neg_of(n)?);
        Some(b.mul(x, y))
    }),
    rw!(NegOut; "(* (neg ?x) ?y) => (neg (* ?x ?y)) if ?y is no negation"; |b, Mul(n, y)| {
        let x = b.neg_of(n)?;
        b.neg_of(y).is_none().then(|| b.negated(|b| b.mul(x, y)))
    }),
    rw!(NegOut; "(* ?x (neg ?y)) => (neg (* ?x ?y)) if ?x is no constant or negation";
        |b, Mul(x, n)| {
        let y = b.neg_of(n)?;
        b.plain(x).then(|| b.negated(|b| b.mul(x, y)))
    }),
    rw!(SquareSqrt; "(* (sqrt ?x) (sqrt ?x)) => ?x"; |b, Mul(s, t)| match b.node(s) {
        Node::Sqrt(x) if s == t => Some(x),
        _ => None,
    }),
    rw!(ConstOut; "(* (* ?c ?x) ?y) => (* ?c (* ?x ?y))"; |b, Mul(p, y)| {
        let (c, x) = b.scaled(p)?;
        Some(b.scale(c, |b| b.mul(x, y)))
    }),
    rw!(ConstOut; "(* ?y (* ?c ?x)) => (* ?c (* ?x ?y)) if ?y is no constant"; |b, Mul(y, p)| {
        let (c, x) = b.scaled(p)?;
        b.konst(y).is_none().then(|| b.scale(c, |b| b.mul(x, y)))
    }),
    // x / y
    rw!(DivOne; "(/ ?x 1) => ?x"; |b, Div(x, one)| b.is(one, 1.0).then_some(x)),
    rw!(DivOne; "(/ ?x -1) => (neg ?x)"; |b, Div(x, m)| b.is(m, -1.0).then(|| b.neg(x))),
    rw!(DivConst; "(/ ?x ?c) => (* [1/c] ?x) if 1/c is finite and not 0"; |b, Div(x, c)| {
        let r = 1.0 / b.konst(c)?;
        if r == 0.0 {
            return None;
        }
        let r = b.finite(r)?;
        Some(b.mul(r, x))
    }),
    rw!(ZeroDiv; "(/ 0 ?x) => 0"; |b, Div(z, _)| b.is(z, 0.0).then_some(z)),
    rw!(DivSelf; "(/ ?x ?x) => 1"; |b, Div(x, y)| (x == y).then(|| b.constant(1.0))),
    rw!(ConstOut; "(/ (* ?c ?x) ?y) => (* ?c (/ ?x ?y))"; |b, Div(p, y)| {
        let (c, x) = b.scaled(p)?;
        Some(b.scale(c, |b| b.div(x, y)))
    }),
    rw!(ConstOut; "(/ ?x (* ?c ?y)) => (* [1/c] (/ ?x ?y)) if ?x is no constant and 1/c is finite";
        |b, Div(x, p)| {
        let (c, y) = b.scaled(p)?;
        let r = 1.0 / c;
        (b.konst(x).is_none() && r.is_finite()).then(|| b.scale(r, |b| b.div(x, y)))
    }),
    rw!(NegConst; "(/ ?c (neg ?x)) => (/ [-c] ?x)"; |b, Div(c, n)| {
        let (c, x) = (b.konst(c)?, b.neg_of(n)?);
        let n = b.constant(-c);
        Some(b.div(n, x))
    }),
    rw!(NegProduct; "(/ (neg ?x) (neg ?y)) => (/ ?x ?y)"; |b, Div(m, n)| {
        let (x, y) = (b.neg_of(m)?, b.neg_of(n)?);
        Some(b.div(x, y))
    }),
    rw!(NegOut; "(/ (neg ?x) ?y) => (neg (/ ?x ?y)) if ?y is no negation"; |b, Div(n, y)| {
        let x = b.neg_of(n)?;
        b.neg_of(y).is_none().then(|| b.negated(|b| b.div(x, y)))
    }),
    rw!(NegOut; "(/ ?x (neg ?y)) => (neg (/ ?x ?y)) if ?x is no constant or negation";
        |b, Div(x, n)| {
        let y = b.neg_of(n)?;
        b.plain(x).then(|| b.negated(|b| b.div(x, y)))
    }),
    // −x
    rw!(NegNeg; "(neg (neg ?x)) => ?x"; |b, Neg(n)| b.neg_of(n)),
    rw!(NegSub; "(neg (- ?x ?y)) => (- ?y ?x)"; |b, Neg(s)| match b.node(s) {
        Node::Sub(x, y) => Some(b.sub(y, x)),
        _ => None,
    }),
    rw!(NegConst; "(neg (* ?c ?x)) => (* [-c] ?x)"; |b, Neg(p)| {
        let (c, x) = b.const_then(p, Node::Mul)?;
        let n = b.constant(-c);
        Some(b.mul(n, x))
    }),
    rw!(NegConst; "(neg (/ ?c ?x)) => (/ [-c] ?x)"; |b, Neg(q)| {
        let (c, x) = b.const_then(q, Node::Div)?;
        let n = b.constant(-c);
        Some(b.div(n, x))
    }),
    // √x, |x|
    rw!(SqrtSquare; "(sqrt (* ?x ?x)) => (abs ?x)"; |b, Sqrt(p)| match b.node(p) {
        Node::Mul(x, y) if x == y => Some(b.abs(x)),
        _ => None,
    }),
    rw!(AbsRedundant; "(abs (neg ?x)) => (abs ?x)"; |b, Abs(n)| {
        let x = b.neg_of(n)?;
        Some(b.abs(x))
    }),
    rw!(AbsRedundant; "(abs (abs ?x)) => (abs ?x)"; |b, Abs(a)| {
        matches!(b.node(a), Node::Abs(_)).then_some(a)
    }),
    rw!(AbsRedundant; "(abs (sqrt ?x)) => (sqrt ?x)"; |b, Abs(s)| {
        matches!(b.node(s), Node::Sqrt(_)).then_some(s)
    }),
    rw!(AbsRedundant; "(abs (* ?x ?x)) => (* ?x ?x)"; |b, Abs(p)| {
        matches!(b.node(p), Node::Mul(x, y) if x == y).then_some(p)
    }),
    // min, max
    rw!(MinMaxSelf; "(min ?x ?x) => ?x"; |_b, Min(x, y)| (x == y).then_some(x)),
    rw!(MinMaxSelf; "(max ?x ?x) => ?x"; |_b, Max(x, y)| (x == y).then_some(x)),
];

/// The matchers and builders the table is written with.
impl Builder {
    fn is(&self, id: NodeId, value: f64) -> bool {
        self.konst(id) == Some(value)
    }

    /// The constant `value` if it is finite.
    fn finite(&mut self, value: f64) -> Option<NodeId> {
        value.is_finite().then(|| self.constant(value))
    }

    fn neg_of(&self, id: NodeId) -> Option<NodeId> {
        match self.node(id) {
            Node::Neg(x) => Some(x),
            _ => None,
        }
    }

    /// Neither a constant nor a negation.
    fn plain(&self, id: NodeId) -> bool {
        self.konst(id).is_none() && self.neg_of(id).is_none()
    }

    /// `(c, x)` if `id` is the node `op(c, x)` with `c` a constant.
    fn const_then(&self, id: NodeId, op: fn(NodeId, NodeId) -> Node) -> Option<(f64, NodeId)> {
        let node = self.node(id);
        let mut operands = node.operands();
        let (c, x) = (operands.next()?, operands.next()?);
        if node != op(c, x) {
            return None;
        }
        Some((self.konst(c)?, x))
    }

    /// `(c, x)` if `id` is `c·x` (the constant first, by canonical order).
    fn scaled(&self, id: NodeId) -> Option<(f64, NodeId)> {
        self.const_then(id, Node::Mul)
    }

    /// `(c ∘ d)·x` if `a = c·x` and `b = d·x` are like terms (`x` as `1·x`)
    /// and `c ∘ d` is finite.
    fn collect(&mut self, a: NodeId, b: NodeId, op: fn(f64, f64) -> f64) -> Option<NodeId> {
        if self.konst(a).is_some() || self.konst(b).is_some() {
            return None;
        }
        let term = |id| self.scaled(id).unwrap_or((1.0, id));
        let ((c, x), (d, y)) = (term(a), term(b));
        let sum = op(c, d);
        if x != y || !sum.is_finite() {
            return None;
        }
        let sum = self.constant(sum);
        Some(self.mul(sum, x))
    }

    /// `c·e`, `e` built first.
    fn scale(&mut self, c: f64, e: impl FnOnce(&mut Self) -> NodeId) -> NodeId {
        let e = e(self);
        let c = self.constant(c);
        self.mul(c, e)
    }

    /// `−e`.
    fn negated(&mut self, e: impl FnOnce(&mut Self) -> NodeId) -> NodeId {
        let e = e(self);
        self.neg(e)
    }
}

#[cfg(test)]
mod tests {
    use super::REWRITES;
    use crate::model::Scalar;
    use crate::symbolic::testing::show;
    use crate::symbolic::{Expr, Graph, Program, Rule, Rules};

    /// A model over the inputs x, y, z that the rewrite `pattern` simplifies
    /// with the rules `base`: the expression it gives with them (`with`)
    /// and with them but the pattern's rule (`without`).
    struct Case {
        pattern: &'static str,
        base: Rules,
        graph: for<'g> fn([Expr<'g>; 3]) -> Expr<'g>,
        float: fn([f64; 3]) -> f64,
        with: &'static str,
        without: &'static str,
    }

    /// A [`Case`] whose model `$body` over `[x, y, z]` (`k` makes a
    /// constant) is written once for both `Expr` and `f64`.
    macro_rules! case {
        ($pattern:literal, $base:expr, |$k:ident, $x:ident, $y:ident, $z:ident| $body:expr
            => $with:literal, $without:literal) => {{
            #[allow(unused_variables)]
            fn model<S: Scalar>([$x, $y, $z]: [S; 3]) -> S {
                let $k = S::constant;
                $body
            }
            Case {
                pattern: $pattern,
                base: $base,
                graph: |v| model(v),
                float: model::<f64>,
                with: $with,
                without: $without,
            }
        }};
    }

    fn cases() -> Vec<Case> {
        let all = Rules::all();
        vec![
            // x + y
            case! { "(+ 0 ?x) => ?x", all, |k, x, y, z| x + k(0.0) => "x", "(+ 0 x)" },
            case! { "(+ ?x (neg ?y)) => (- ?x ?y)", all, |k, x, y, z| x + (-y)
            => "(- x y)", "(+ x (neg y))" },
            // y is older than −x: the negation comes second.
            case! { "(+ ?x (neg ?y)) => (- ?x ?y)", all, |k, x, y, z| (-x) + y
            => "(- y x)", "(+ y (neg x))" },
            case! { "(+ (neg ?x) ?y) => (- ?y ?x)", all, |k, x, y, z| (-x) + y * z
            => "(- (* y z) x)", "(+ (neg x) (* y z))" },
            case! { "(+ ?c (+ ?d ?x)) => (+ [c+d] ?x) if c+d is finite", all,
            |k, x, y, z| (x + k(1.0)) + k(2.0) => "(+ 3 x)", "(+ 2 (+ 1 x))" },
            case! { "(+ ?c (- ?d ?x)) => (- [c+d] ?x) if c+d is finite", all,
            |k, x, y, z| k(2.0) + (k(1.0) - x) => "(- 3 x)", "(+ 2 (- 1 x))" },
            case! { "(+ (* ?c ?x) (* ?d ?x)) => (* [c+d] ?x) if c+d is finite, ?x as (* 1 ?x)",
            all, |k, x, y, z| y + y => "(* 2 y)", "(+ y y)" },
            case! { "(+ (* ?c ?x) (* ?d ?x)) => (* [c+d] ?x) if c+d is finite, ?x as (* 1 ?x)",
            all, |k, x, y, z| k(3.0) * y + y => "(* 4 y)", "(+ y (* 3 y))" },
            case! { "(+ (* ?c ?x) (* ?d ?x)) => (* [c+d] ?x) if c+d is finite, ?x as (* 1 ?x)",
            all, |k, x, y, z| k(3.0) * y + k(0.5) * y => "(* 3.5 y)", "(+ (* 3 y) (* 0.5 y))" },
            // Terms that cancel leave nothing (Factor would also find it, by y − y).
            case! { "(+ (* ?c ?x) (* ?d ?x)) => (* [c+d] ?x) if c+d is finite, ?x as (* 1 ?x)",
            all.without(Rule::Factor), |k, x, y, z| k(3.0) * y + k(-3.0) * y
            => "0", "(+ (* 3 y) (* -3 y))" },
            case! { "(+ (* ?c ?x) (* ?c ?y)) => (* ?c (+ ?x ?y))", all,
            |k, x, y, z| k(2.0) * x + k(2.0) * y => "(* 2 (+ x y))", "(+ (* 2 x) (* 2 y))" },
            case! { "(+ (* ?c ?x) (* [-c] ?y)) => (* ?c (- ?x ?y))", all,
            |k, x, y, z| k(2.0) * x + k(-2.0) * y => "(* 2 (- x y))", "(+ (* 2 x) (* -2 y))" },
            // x − y
            // Collect would also find it, as (1 − 1)·x.
            case! { "(- ?x ?x) => 0", all.without(Rule::Collect), |k, x, y, z| x * y - y * x
            => "0", "(- (* x y) (* x y))" },
            // x + (−x) reaches it through AddNeg.
            case! { "(- ?x ?x) => 0", all.without(Rule::Collect), |k, x, y, z| z + -z
            => "0", "(- z z)" },
            case! { "(- ?x 0) => ?x", all.without(Rule::SubConst), |k, x, y, z| x - k(0.0)
            => "x", "(- x 0)" },
            case! { "(- 0 ?x) => (neg ?x)", all, |k, x, y, z| k(0.0) - x => "(neg x)", "(- 0 x)" },
            case! { "(- ?x ?c) => (+ [-c] ?x)", all, |k, x, y, z| x - k(2.0) => "(+ -2 x)", "(- x 2)" },
            case! { "(- ?x (neg ?y)) => (+ ?x ?y)", all, |k, x, y, z| x - (-y)
            => "(+ x y)", "(- x (neg y))" },
            case! { "(- ?c (+ ?d ?x)) => (- [c-d] ?x) if c-d is finite", all,
            |k, x, y, z| k(5.0) - (x + k(1.0)) => "(- 4 x)", "(- 5 (+ 1 x))" },
            case! { "(- ?c (- ?d ?x)) => (+ [c-d] ?x) if c-d is finite", all,
            |k, x, y, z| k(5.0) - (k(1.0) - x) => "(+ 4 x)", "(- 5 (- 1 x))" },
            case! { "(- (* ?c ?x) (* ?d ?x)) => (* [c-d] ?x) if c-d is finite, ?x as (* 1 ?x)",
            all, |k, x, y, z| k(3.0) * y - y => "(* 2 y)", "(- (* 3 y) y)" },
            case! { "(- (* ?c ?x) (* ?d ?x)) => (* [c-d] ?x) if c-d is finite, ?x as (* 1 ?x)",
            all, |k, x, y, z| y - k(3.0) * y => "(* -2 y)", "(- y (* 3 y))" },
            case! { "(- (* ?c ?x) (* ?c ?y)) => (* ?c (- ?x ?y))", all,
            |k, x, y, z| k(2.0) * x - k(2.0) * y => "(* 2 (- x y))", "(- (* 2 x) (* 2 y))" },
            case! { "(- (* ?c ?x) (* [-c] ?y)) => (* ?c (+ ?x ?y))", all,
            |k, x, y, z| k(2.0) * x - k(-2.0) * y => "(* 2 (+ x y))", "(- (* 2 x) (* -2 y))" },
            // x · y
            case! { "(* 0 ?x) => 0", all, |k, x, y, z| x * k(0.0) => "0", "(* 0 x)" },
            case! { "(* 1 ?x) => ?x", all, |k, x, y, z| k(1.0) * x => "x", "(* 1 x)" },
            case! { "(* -1 ?x) => (neg ?x)", all, |k, x, y, z| x * k(-1.0) => "(neg x)", "(* -1 x)" },
            case! { "(* ?c (neg ?x)) => (* [-c] ?x)", all, |k, x, y, z| k(2.0) * (-x)
            => "(* -2 x)", "(* 2 (neg x))" },
            case! { "(* ?c (* ?d ?x)) => (* [cd] ?x) if cd is finite", all,
            |k, x, y, z| k(2.0) * (k(3.0) * x) => "(* 6 x)", "(* 2 (* 3 x))" },
            case! { "(* ?c (/ ?d ?x)) => (/ [cd] ?x) if cd is finite", all,
            |k, x, y, z| k(2.0) * (k(3.0) / x) => "(/ 6 x)", "(* 2 (/ 3 x))" },
            case! { "(* (neg ?x) (neg ?y)) => (* ?x ?y)", all, |k, x, y, z| (-x) * (-y)
            => "(* x y)", "(* (neg x) (neg y))" },
            case! { "(* (neg ?x) ?y) => (neg (* ?x ?y)) if ?y is no negation", all,
            |k, x, y, z| (-x) * (y + z) => "(neg (* x (+ y z)))", "(* (neg x) (+ y z))" },
            case! { "(* ?x (neg ?y)) => (neg (* ?x ?y)) if ?x is no constant or negation", all,
            |k, x, y, z| z + (-x) * y => "(- z (* x y))", "(+ z (* y (neg x)))" },
            case! { "(* (sqrt ?x) (sqrt ?x)) => ?x", all, |k, x, y, z| x.sqrt() * x.sqrt()
            => "x", "(* (sqrt x) (sqrt x))" },
            case! { "(* (* ?c ?x) ?y) => (* ?c (* ?x ?y))", all,
            |k, x, y, z| (k(2.0) * x) * (k(3.0) * y) => "(* 6 (* x y))", "(* (* 2 x) (* 3 y))" },
            case! { "(* ?y (* ?c ?x)) => (* ?c (* ?x ?y)) if ?y is no constant", all,
            |k, x, y, z| (k(2.0) * x) * y => "(* 2 (* x y))", "(* y (* 2 x))" },
            // x / y
            // DivConst would also turn x/±1 into ±1·x → ±x.
            case! { "(/ ?x 1) => ?x", all.without(Rule::DivConst), |k, x, y, z| x / k(1.0)
            => "x", "(/ x 1)" },
            case! { "(/ ?x -1) => (neg ?x)", all.without(Rule::DivConst), |k, x, y, z| x / k(-1.0)
            => "(neg x)", "(/ x -1)" },
            case! { "(/ ?x ?c) => (* [1/c] ?x) if 1/c is finite and not 0", all,
            |k, x, y, z| x / k(4.0) => "(* 0.25 x)", "(/ x 4)" },
            case! { "(/ 0 ?x) => 0", all, |k, x, y, z| k(0.0) / x => "0", "(/ 0 x)" },
            case! { "(/ ?x ?x) => 1", all, |k, x, y, z| (x + y) / (y + x)
            => "1", "(/ (+ x y) (+ x y))" },
            case! { "(/ (* ?c ?x) ?y) => (* ?c (/ ?x ?y))", all, |k, x, y, z| (k(2.0) * x) / y
            => "(* 2 (/ x y))", "(/ (* 2 x) y)" },
            case! { "(/ ?x (* ?c ?y)) => (* [1/c] (/ ?x ?y)) if ?x is no constant and 1/c is finite",
            all, |k, x, y, z| x / (k(4.0) * y) => "(* 0.25 (/ x y))", "(/ x (* 4 y))" },
            case! { "(/ ?c (neg ?x)) => (/ [-c] ?x)", all, |k, x, y, z| k(2.0) / (-x)
            => "(/ -2 x)", "(/ 2 (neg x))" },
            case! { "(/ (neg ?x) (neg ?y)) => (/ ?x ?y)", all, |k, x, y, z| (-x) / (-y)
            => "(/ x y)", "(/ (neg x) (neg y))" },
            case! { "(/ (neg ?x) ?y) => (neg (/ ?x ?y)) if ?y is no negation", all,
            |k, x, y, z| z + (-x) / y => "(- z (/ x y))", "(+ z (/ (neg x) y))" },
            case! { "(/ ?x (neg ?y)) => (neg (/ ?x ?y)) if ?x is no constant or negation", all,
            |k, x, y, z| z + x / (-y) => "(- z (/ x y))", "(+ z (/ x (neg y)))" },
            // −x
            case! { "(neg (neg ?x)) => ?x", all, |k, x, y, z| -(-x) => "x", "(neg (neg x))" },
            case! { "(neg (- ?x ?y)) => (- ?y ?x)", all, |k, x, y, z| -(x - y)
            => "(- y x)", "(neg (- x y))" },
            case! { "(neg (* ?c ?x)) => (* [-c] ?x)", all, |k, x, y, z| -(k(3.0) * x)
            => "(* -3 x)", "(neg (* 3 x))" },
            case! { "(neg (/ ?c ?x)) => (/ [-c] ?x)", all, |k, x, y, z| -(k(2.0) / x)
            => "(/ -2 x)", "(neg (/ 2 x))" },
            // √x, |x|
            case! { "(sqrt (* ?x ?x)) => (abs ?x)", all, |k, x, y, z| (y * y).sqrt()
            => "(abs y)", "(sqrt (* y y))" },
            case! { "(abs (neg ?x)) => (abs ?x)", all, |k, x, y, z| (-y).abs()
            => "(abs y)", "(abs (neg y))" },
            case! { "(abs (abs ?x)) => (abs ?x)", all, |k, x, y, z| y.abs().abs()
            => "(abs y)", "(abs (abs y))" },
            case! { "(abs (sqrt ?x)) => (sqrt ?x)", all, |k, x, y, z| x.sqrt().abs()
            => "(sqrt x)", "(abs (sqrt x))" },
            case! { "(abs (* ?x ?x)) => (* ?x ?x)", all, |k, x, y, z| (y * y).abs()
            => "(* y y)", "(abs (* y y))" },
            // min, max
            case! { "(min ?x ?x) => ?x", all, |k, x, y, z| (x * y).min(y * x)
            => "(* x y)", "(min (* x y) (* x y))" },
            case! { "(max ?x ?x) => ?x", all, |k, x, y, z| (x * y).max(y * x)
            => "(* x y)", "(max (* x y) (* x y))" },
        ]
    }

    /// Builds the case with its rules and with them but the pattern's rule;
    /// checks the expression each gives, that they differ, that the
    /// pattern's rewrite fired in the first (counted by the graph), and
    /// that both compute the model over `f64` at a point where the rules'
    /// assumptions hold. Returns the index of the rewrite in the table.
    fn check(case: &Case) -> usize {
        let index = REWRITES
            .iter()
            .position(|rewrite| rewrite.pattern == case.pattern)
            .unwrap_or_else(|| panic!("no rewrite `{}` in the table", case.pattern));
        let rule = REWRITES[index].rule;
        assert_ne!(case.with, case.without, "{}", case.pattern);
        let point = [1.7, -0.6, 2.3];
        let runs = [
            (case.base, case.with, true),
            (case.base.without(rule), case.without, false),
        ];
        for (rules, expected, enabled) in runs {
            let g = Graph::with_rules(rules);
            g.output(
                "out",
                (case.graph)([g.input("x"), g.input("y"), g.input("z")]),
            );
            let dag = g.dag();
            let what = format!("`{}` ({rule} enabled: {enabled})", case.pattern);
            assert_eq!(show(&dag, dag.outputs()[0].1), expected, "{what}");
            assert_eq!(g.rule_hits().of_rewrite(index) > 0, enabled, "{what}: hits");
            let (got, want) = (Program::new(&dag).eval(&point)[0], (case.float)(point));
            assert!(
                (got - want).abs() <= 1e-15 * want.abs().max(1.0),
                "{what}: {got} vs {want}"
            );
        }
        index
    }

    #[test]
    fn every_rewrite_has_a_case_that_fires_it() {
        let mut fired = vec![false; REWRITES.len()];
        for case in cases() {
            fired[check(&case)] = true;
        }
        for (rewrite, fired) in REWRITES.iter().zip(fired) {
            assert!(
                fired,
                "no case fires `{}` ({})",
                rewrite.pattern, rewrite.rule
            );
        }
    }

    #[test]
    fn the_table_names_every_rule_and_each_pattern_once() {
        for rule in Rule::ALL {
            assert!(rule.patterns().next().is_some(), "{rule} has no rewrite");
        }
        for (i, rewrite) in REWRITES.iter().enumerate() {
            let again = REWRITES[i + 1..]
                .iter()
                .any(|r| r.pattern == rewrite.pattern);
            assert!(!again, "`{}` twice", rewrite.pattern);
        }
    }

    #[test]
    fn div_const_needs_a_finite_non_zero_reciprocal() {
        let g = Graph::new();
        g.output("o", g.input("x") / Expr::constant(1e-320));
        assert_eq!(g.rule_hits().get(Rule::DivConst), 0);
    }
}
