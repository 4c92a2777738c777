//! The node constructors: constant folding, canonical order, and the rules.
//!
//! Each constructor folds constants, puts commutative operands in canonical
//! order (a constant first, else the older node first), tries the enabled
//! rules in a fixed order and interns what is left. A rule's right-hand side
//! is built with the same constructors, so rules compose.

use super::graph::Builder;
use super::node::{Node, NodeId};
use super::rules::Rule;
use crate::scalar::Scalar;

impl Builder {
    /// Commutative operands in canonical order: a constant first, else by id.
    fn ordered(&self, a: NodeId, b: NodeId) -> (NodeId, NodeId) {
        let key = |id: NodeId| (self.konst(id).is_none(), id);
        if key(b) < key(a) { (b, a) } else { (a, b) }
    }

    fn neg_of(&self, id: NodeId) -> Option<NodeId> {
        match self.node(id) {
            Node::Neg(x) => Some(x),
            _ => None,
        }
    }

    /// `c·x` with `c` a constant (first, by canonical order).
    fn scaled(&self, id: NodeId) -> Option<(f64, NodeId)> {
        match self.node(id) {
            Node::Mul(c, x) => self.konst(c).map(|c| (c, x)),
            _ => None,
        }
    }

    /// `id` as a term `c·x` of a sum: `(c, x)` if it is scaled, else `(1, id)`.
    fn term(&self, id: NodeId) -> (f64, NodeId) {
        self.scaled(id).unwrap_or((1.0, id))
    }

    /// `(c ± d)·x` if `a = c·x` and `b = d·x` are like terms.
    fn collect(&mut self, a: NodeId, b: NodeId, plus: bool) -> Option<NodeId> {
        if self.konst(a).is_some() || self.konst(b).is_some() {
            return None;
        }
        let ((c, x), (d, y)) = (self.term(a), self.term(b));
        let sum = if plus { c + d } else { c - d };
        if x != y || !sum.is_finite() || !self.fire(Rule::Collect) {
            return None;
        }
        let sum = self.constant(sum);
        Some(self.mul(sum, x))
    }

    /// `c ∘ x` for `Add`, `Sub`, `Mul`, `Div` nodes whose first operand is a
    /// constant.
    fn const_first(&self, id: NodeId) -> Option<(Node, f64, NodeId)> {
        let node = self.node(id);
        match node {
            Node::Add(c, x) | Node::Sub(c, x) | Node::Mul(c, x) | Node::Div(c, x) => {
                self.konst(c).map(|c| (node, c, x))
            }
            _ => None,
        }
    }

    pub(crate) fn add(&mut self, a: NodeId, b: NodeId) -> NodeId {
        let (a, b) = self.ordered(a, b);
        if let (Some(x), Some(y)) = (self.konst(a), self.konst(b)) {
            return self.folded(x + y, Node::Add(a, b));
        }
        if self.konst(a) == Some(0.0) && self.fire(Rule::AddZero) {
            return b;
        }
        if let Some(y) = self.neg_of(b) {
            if self.fire(Rule::AddNeg) {
                return self.sub(a, y);
            }
        }
        if let Some(x) = self.neg_of(a) {
            if self.fire(Rule::AddNeg) {
                return self.sub(b, x);
            }
        }
        if let (Some(c), Some((inner, d, y))) = (self.konst(a), self.const_first(b)) {
            // c + (d + y) → (c + d) + y,  c + (d − y) → (c + d) − y
            if matches!(inner, Node::Add(..) | Node::Sub(..))
                && (c + d).is_finite()
                && self.fire(Rule::ConstAssoc)
            {
                let s = self.constant(c + d);
                return if matches!(inner, Node::Add(..)) {
                    self.add(s, y)
                } else {
                    self.sub(s, y)
                };
            }
        }
        if let Some(like) = self.collect(a, b, true) {
            return like;
        }
        if let (Some((c, x)), Some((d, y))) = (self.scaled(a), self.scaled(b)) {
            if (c == d || c == -d) && self.fire(Rule::Factor) {
                let s = if c == d {
                    self.add(x, y)
                } else {
                    self.sub(x, y)
                };
                let c = self.constant(c);
                return self.mul(c, s);
            }
        }
        self.intern(Node::Add(a, b))
    }

    pub(crate) fn sub(&mut self, a: NodeId, b: NodeId) -> NodeId {
        if let (Some(x), Some(y)) = (self.konst(a), self.konst(b)) {
            return self.folded(x - y, Node::Sub(a, b));
        }
        if a == b && self.fire(Rule::SubSelf) {
            return self.constant(0.0);
        }
        if self.konst(b) == Some(0.0) && self.fire(Rule::AddZero) {
            return a;
        }
        if self.konst(a) == Some(0.0) && self.fire(Rule::AddZero) {
            return self.neg(b);
        }
        if let Some(d) = self.konst(b) {
            if self.fire(Rule::SubConst) {
                let n = self.constant(-d);
                return self.add(n, a);
            }
        }
        if let Some(y) = self.neg_of(b) {
            if self.fire(Rule::SubNeg) {
                return self.add(a, y);
            }
        }
        if let (Some(c), Some((inner, d, y))) = (self.konst(a), self.const_first(b)) {
            // c − (d + y) → (c − d) − y,  c − (d − y) → (c − d) + y
            if matches!(inner, Node::Add(..) | Node::Sub(..))
                && (c - d).is_finite()
                && self.fire(Rule::ConstAssoc)
            {
                let s = self.constant(c - d);
                return if matches!(inner, Node::Add(..)) {
                    self.sub(s, y)
                } else {
                    self.add(s, y)
                };
            }
        }
        if let Some(like) = self.collect(a, b, false) {
            return like;
        }
        if let (Some((c, x)), Some((d, y))) = (self.scaled(a), self.scaled(b)) {
            if (c == d || c == -d) && self.fire(Rule::Factor) {
                let s = if c == d {
                    self.sub(x, y)
                } else {
                    self.add(x, y)
                };
                let c = self.constant(c);
                return self.mul(c, s);
            }
        }
        self.intern(Node::Sub(a, b))
    }

    pub(crate) fn mul(&mut self, a: NodeId, b: NodeId) -> NodeId {
        let (a, b) = self.ordered(a, b);
        if let (Some(x), Some(y)) = (self.konst(a), self.konst(b)) {
            return self.folded(x * y, Node::Mul(a, b));
        }
        if let Some(c) = self.konst(a) {
            if c == 0.0 && self.fire(Rule::MulZero) {
                return a;
            }
            if c == 1.0 && self.fire(Rule::MulOne) {
                return b;
            }
            if c == -1.0 && self.fire(Rule::MulMinusOne) {
                return self.neg(b);
            }
            if let Some(y) = self.neg_of(b) {
                if self.fire(Rule::NegConst) {
                    let n = self.constant(-c);
                    return self.mul(n, y);
                }
            }
            if let Some((inner, d, y)) = self.const_first(b) {
                // c·(d·y) → (cd)·y,  c·(d/y) → (cd)/y
                if matches!(inner, Node::Mul(..) | Node::Div(..))
                    && (c * d).is_finite()
                    && self.fire(Rule::ConstAssoc)
                {
                    let p = self.constant(c * d);
                    return if matches!(inner, Node::Mul(..)) {
                        self.mul(p, y)
                    } else {
                        self.div(p, y)
                    };
                }
            }
        } else {
            match (self.neg_of(a), self.neg_of(b)) {
                (Some(x), Some(y)) if self.fire(Rule::NegProduct) => return self.mul(x, y),
                (Some(x), None) if self.fire(Rule::NegOut) => {
                    let p = self.mul(x, b);
                    return self.neg(p);
                }
                (None, Some(y)) if self.fire(Rule::NegOut) => {
                    let p = self.mul(a, y);
                    return self.neg(p);
                }
                _ => {}
            }
            if let (true, Node::Sqrt(x)) = (a == b, self.node(a)) {
                if self.fire(Rule::SquareSqrt) {
                    return x;
                }
            }
            // (c·x)·y → c·(x·y)
            let scaled = match (self.scaled(a), self.scaled(b)) {
                (Some(cx), _) => Some((cx, b)),
                (None, Some(cy)) => Some((cy, a)),
                (None, None) => None,
            };
            if let Some(((c, x), y)) = scaled {
                if self.fire(Rule::ConstOut) {
                    let p = self.mul(x, y);
                    let c = self.constant(c);
                    return self.mul(c, p);
                }
            }
        }
        self.intern(Node::Mul(a, b))
    }

    pub(crate) fn div(&mut self, a: NodeId, b: NodeId) -> NodeId {
        if let (Some(x), Some(y)) = (self.konst(a), self.konst(b)) {
            return self.folded(x / y, Node::Div(a, b));
        }
        if let Some(d) = self.konst(b) {
            if d == 1.0 && self.fire(Rule::DivOne) {
                return a;
            }
            if d == -1.0 && self.fire(Rule::DivOne) {
                return self.neg(a);
            }
            let r = 1.0 / d;
            if r.is_finite() && r != 0.0 && self.fire(Rule::DivConst) {
                let r = self.constant(r);
                return self.mul(r, a);
            }
        }
        if self.konst(a) == Some(0.0) && self.fire(Rule::ZeroDiv) {
            return a;
        }
        if a == b && self.fire(Rule::DivSelf) {
            return self.constant(1.0);
        }
        if self.konst(a).is_none() {
            // (c·x)/y → c·(x/y),  x/(c·y) → (1/c)·(x/y)
            let scaled = match (self.scaled(a), self.scaled(b)) {
                (Some((c, x)), _) => Some((c, x, b)),
                (None, Some((c, y))) if (1.0 / c).is_finite() => Some((1.0 / c, a, y)),
                _ => None,
            };
            if let Some((c, x, y)) = scaled {
                if self.fire(Rule::ConstOut) {
                    let q = self.div(x, y);
                    let c = self.constant(c);
                    return self.mul(c, q);
                }
            }
        }
        match (self.konst(a), self.neg_of(a), self.neg_of(b)) {
            (Some(c), _, Some(y)) if self.fire(Rule::NegConst) => {
                let n = self.constant(-c);
                return self.div(n, y);
            }
            (_, Some(x), Some(y)) if self.fire(Rule::NegProduct) => return self.div(x, y),
            (_, Some(x), None) if self.fire(Rule::NegOut) => {
                let q = self.div(x, b);
                return self.neg(q);
            }
            (None, None, Some(y)) if self.fire(Rule::NegOut) => {
                let q = self.div(a, y);
                return self.neg(q);
            }
            _ => {}
        }
        self.intern(Node::Div(a, b))
    }

    pub(crate) fn neg(&mut self, a: NodeId) -> NodeId {
        if let Some(x) = self.konst(a) {
            return self.constant(-x);
        }
        match self.node(a) {
            Node::Neg(x) if self.fire(Rule::NegNeg) => return x,
            Node::Sub(x, y) if self.fire(Rule::NegSub) => return self.sub(y, x),
            _ => {}
        }
        if let Some((inner, c, x)) = self.const_first(a) {
            // −(c·x) → (−c)·x,  −(c/x) → (−c)/x
            if matches!(inner, Node::Mul(..) | Node::Div(..)) && self.fire(Rule::NegConst) {
                let n = self.constant(-c);
                return if matches!(inner, Node::Mul(..)) {
                    self.mul(n, x)
                } else {
                    self.div(n, x)
                };
            }
        }
        self.intern(Node::Neg(a))
    }

    pub(crate) fn sqrt(&mut self, a: NodeId) -> NodeId {
        if let Some(x) = self.konst(a) {
            return self.folded(x.sqrt(), Node::Sqrt(a));
        }
        if let Node::Mul(x, y) = self.node(a) {
            if x == y && self.fire(Rule::SqrtSquare) {
                return self.abs(x);
            }
        }
        self.intern(Node::Sqrt(a))
    }

    pub(crate) fn abs(&mut self, a: NodeId) -> NodeId {
        if let Some(x) = self.konst(a) {
            return self.constant(x.abs());
        }
        match self.node(a) {
            Node::Neg(x) if self.fire(Rule::AbsRedundant) => return self.abs(x),
            Node::Abs(_) | Node::Sqrt(_) if self.fire(Rule::AbsRedundant) => return a,
            Node::Mul(x, y) if x == y && self.fire(Rule::AbsRedundant) => return a,
            _ => {}
        }
        self.intern(Node::Abs(a))
    }

    pub(crate) fn sign(&mut self, a: NodeId) -> NodeId {
        match self.konst(a) {
            Some(x) => self.constant(Scalar::sign(x)),
            None => self.intern(Node::Sign(a)),
        }
    }

    pub(crate) fn copysign(&mut self, a: NodeId, b: NodeId) -> NodeId {
        match (self.konst(a), self.konst(b)) {
            (Some(x), Some(y)) => self.constant(x.copysign(y)),
            // A constant sign is known (a constant zero is +0): |a| or −|a|.
            (_, Some(y)) => {
                let magnitude = self.abs(a);
                if y.is_sign_negative() {
                    self.neg(magnitude)
                } else {
                    magnitude
                }
            }
            _ => self.intern(Node::Copysign(a, b)),
        }
    }

    pub(crate) fn min(&mut self, a: NodeId, b: NodeId) -> NodeId {
        self.min_max(a, b, Node::Min, f64::min)
    }

    pub(crate) fn max(&mut self, a: NodeId, b: NodeId) -> NodeId {
        self.min_max(a, b, Node::Max, f64::max)
    }

    fn min_max(
        &mut self,
        a: NodeId,
        b: NodeId,
        node: fn(NodeId, NodeId) -> Node,
        fold: fn(f64, f64) -> f64,
    ) -> NodeId {
        let (a, b) = self.ordered(a, b);
        if let (Some(x), Some(y)) = (self.konst(a), self.konst(b)) {
            return self.constant(fold(x, y));
        }
        if a == b && self.fire(Rule::MinMaxSelf) {
            return a;
        }
        self.intern(node(a, b))
    }

    pub(crate) fn atan2(&mut self, y: NodeId, x: NodeId) -> NodeId {
        match (self.konst(y), self.konst(x)) {
            (Some(b), Some(a)) => self.constant(b.atan2(a)),
            _ => self.intern(Node::Atan2(y, x)),
        }
    }

    pub(crate) fn asin(&mut self, a: NodeId) -> NodeId {
        match self.konst(a) {
            Some(x) => self.folded(x.asin(), Node::Asin(a)),
            None => self.intern(Node::Asin(a)),
        }
    }

    pub(crate) fn sin(&mut self, a: NodeId) -> NodeId {
        match self.konst(a) {
            Some(x) => self.folded(x.sin(), Node::Sin(a)),
            None => self.intern(Node::Sin(a)),
        }
    }

    pub(crate) fn cos(&mut self, a: NodeId) -> NodeId {
        match self.konst(a) {
            Some(x) => self.folded(x.cos(), Node::Cos(a)),
            None => self.intern(Node::Cos(a)),
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::scalar::Scalar;
    use crate::symbolic::testing::show;
    use crate::symbolic::{Expr, Graph, Program, Rule, Rules};

    fn k<S: Scalar>(v: f64) -> S {
        S::constant(v)
    }

    /// Builds `e` over the inputs x, y, z with `base` and with `base`
    /// without `rule`; checks the expression each gives, that the rule fired
    /// only in the first, and that both compute `f` (the same model over
    /// `f64`) at a point where the rules' assumptions hold.
    fn check(
        rule: Rule,
        base: Rules,
        e: impl for<'g> Fn([Expr<'g>; 3]) -> Expr<'g>,
        f: fn([f64; 3]) -> f64,
        with: &str,
        without: &str,
    ) {
        let point = [1.7, -0.6, 2.3];
        for (rules, expected, fires) in [(base, with, true), (base.without(rule), without, false)] {
            let g = Graph::with_rules(rules);
            g.output("out", e([g.input("x"), g.input("y"), g.input("z")]));
            let dag = g.dag();
            let shown = show(&dag, dag.outputs()[0].1);
            assert_eq!(shown, expected, "{rule} enabled: {fires}");
            assert_eq!(g.rule_hits().get(rule) > 0, fires, "{rule} hits");
            let (got, want) = (Program::new(&dag).eval(&point)[0], f(point));
            assert!(
                (got - want).abs() <= 1e-15 * want.abs().max(1.0),
                "{rule}: {got} vs {want}"
            );
        }
    }

    /// The case `$body` over `[x, y, z]` (`k` makes a constant), written once
    /// for both `Expr` and `f64`.
    macro_rules! case {
        ($rule:expr, $base:expr, |$k:ident, $x:ident, $y:ident, $z:ident| $body:expr
            => $with:expr, $without:expr) => {{
            #[allow(unused_variables)]
            fn model<S: Scalar>([$x, $y, $z]: [S; 3]) -> S {
                let $k = S::constant;
                $body
            }
            check($rule, $base, |v| model(v), model::<f64>, $with, $without)
        }};
    }

    #[test]
    fn mul_zero() {
        case! { Rule::MulZero, Rules::all(), |k, x, y, z| x * k(0.0) => "0", "(* 0 x)" }
    }

    #[test]
    fn mul_one() {
        case! { Rule::MulOne, Rules::all(), |k, x, y, z| k(1.0) * x => "x", "(* 1 x)" }
    }

    #[test]
    fn mul_minus_one() {
        case! { Rule::MulMinusOne, Rules::all(), |k, x, y, z| x * k(-1.0) => "(neg x)", "(* -1 x)" }
    }

    #[test]
    fn add_zero() {
        case! { Rule::AddZero, Rules::all(), |k, x, y, z| x + k(0.0) => "x", "(+ 0 x)" }
        case! { Rule::AddZero, Rules::all(), |k, x, y, z| k(0.0) - x => "(neg x)", "(- 0 x)" }
        let base = Rules::all().without(Rule::SubConst);
        case! { Rule::AddZero, base, |k, x, y, z| x - k(0.0) => "x", "(- x 0)" }
    }

    #[test]
    fn neg_neg() {
        case! { Rule::NegNeg, Rules::all(), |k, x, y, z| -(-x) => "x", "(neg (neg x))" }
    }

    #[test]
    fn sub_self() {
        // Collect would also find it, as (1 − 1)·x.
        let base = Rules::all().without(Rule::Collect);
        case! { Rule::SubSelf, base, |k, x, y, z| x * y - y * x => "0", "(- (* x y) (* x y))" }
        // x + (−x) reaches it through AddNeg.
        case! { Rule::SubSelf, base, |k, x, y, z| z + -z => "0", "(- z z)" }
    }

    #[test]
    fn div_one() {
        // DivConst would also turn x/1 into 1·x → x.
        let base = Rules::all().without(Rule::DivConst);
        case! { Rule::DivOne, base, |k, x, y, z| x / k(1.0) => "x", "(/ x 1)" }
        case! { Rule::DivOne, base, |k, x, y, z| x / k(-1.0) => "(neg x)", "(/ x -1)" }
    }

    #[test]
    fn div_self() {
        case! { Rule::DivSelf, Rules::all(), |k, x, y, z| (x + y) / (y + x)
        => "1", "(/ (+ x y) (+ x y))" }
    }

    #[test]
    fn zero_div() {
        case! { Rule::ZeroDiv, Rules::all(), |k, x, y, z| k(0.0) / x => "0", "(/ 0 x)" }
    }

    #[test]
    fn div_const() {
        case! { Rule::DivConst, Rules::all(), |k, x, y, z| x / k(4.0) => "(* 0.25 x)", "(/ x 4)" }
        // Not when the reciprocal is not a finite non-zero number.
        let g = Graph::new();
        g.output("o", g.input("x") / k(1e-320));
        assert_eq!(g.rule_hits().get(Rule::DivConst), 0);
    }

    #[test]
    fn const_assoc() {
        let all = Rules::all();
        case! { Rule::ConstAssoc, all, |k, x, y, z| k(2.0) * (k(3.0) * x)
        => "(* 6 x)", "(* 2 (* 3 x))" }
        case! { Rule::ConstAssoc, all, |k, x, y, z| k(2.0) * (k(3.0) / x)
        => "(/ 6 x)", "(* 2 (/ 3 x))" }
        case! { Rule::ConstAssoc, all, |k, x, y, z| (x + k(1.0)) + k(2.0)
        => "(+ 3 x)", "(+ 2 (+ 1 x))" }
        case! { Rule::ConstAssoc, all, |k, x, y, z| k(2.0) + (k(1.0) - x)
        => "(- 3 x)", "(+ 2 (- 1 x))" }
        case! { Rule::ConstAssoc, all, |k, x, y, z| k(5.0) - (x + k(1.0))
        => "(- 4 x)", "(- 5 (+ 1 x))" }
        case! { Rule::ConstAssoc, all, |k, x, y, z| k(5.0) - (k(1.0) - x)
        => "(+ 4 x)", "(- 5 (- 1 x))" }
    }

    #[test]
    fn const_out() {
        let all = Rules::all();
        case! { Rule::ConstOut, all, |k, x, y, z| (k(2.0) * x) * y
        => "(* 2 (* x y))", "(* y (* 2 x))" }
        case! { Rule::ConstOut, all, |k, x, y, z| (k(2.0) * x) * (k(3.0) * y)
        => "(* 6 (* x y))", "(* (* 2 x) (* 3 y))" }
        case! { Rule::ConstOut, all, |k, x, y, z| (k(2.0) * x) / y
        => "(* 2 (/ x y))", "(/ (* 2 x) y)" }
        case! { Rule::ConstOut, all, |k, x, y, z| x / (k(4.0) * y)
        => "(* 0.25 (/ x y))", "(/ x (* 4 y))" }
    }

    #[test]
    fn neg_product() {
        // NegOut would also cancel the two negations, one at a time.
        let base = Rules::all().without(Rule::NegOut);
        case! { Rule::NegProduct, base, |k, x, y, z| (-x) * (-y)
        => "(* x y)", "(* (neg x) (neg y))" }
        case! { Rule::NegProduct, base, |k, x, y, z| (-x) / (-y)
        => "(/ x y)", "(/ (neg x) (neg y))" }
    }

    #[test]
    fn neg_out() {
        let all = Rules::all();
        case! { Rule::NegOut, all, |k, x, y, z| z + (-x) * y
        => "(- z (* x y))", "(+ z (* y (neg x)))" }
        case! { Rule::NegOut, all, |k, x, y, z| z + (-x) / y
        => "(- z (/ x y))", "(+ z (/ (neg x) y))" }
        case! { Rule::NegOut, all, |k, x, y, z| z + x / (-y)
        => "(- z (/ x y))", "(+ z (/ x (neg y)))" }
    }

    #[test]
    fn neg_const() {
        let all = Rules::all();
        case! { Rule::NegConst, all, |k, x, y, z| k(2.0) * (-x) => "(* -2 x)", "(* 2 (neg x))" }
        case! { Rule::NegConst, all, |k, x, y, z| -(k(3.0) * x) => "(* -3 x)", "(neg (* 3 x))" }
        case! { Rule::NegConst, all, |k, x, y, z| k(2.0) / (-x) => "(/ -2 x)", "(/ 2 (neg x))" }
        case! { Rule::NegConst, all, |k, x, y, z| -(k(2.0) / x) => "(/ -2 x)", "(neg (/ 2 x))" }
    }

    #[test]
    fn add_neg() {
        case! { Rule::AddNeg, Rules::all(), |k, x, y, z| x + (-y) => "(- x y)", "(+ x (neg y))" }
        case! { Rule::AddNeg, Rules::all(), |k, x, y, z| (-x) + y => "(- y x)", "(+ y (neg x))" }
    }

    #[test]
    fn sub_neg() {
        case! { Rule::SubNeg, Rules::all(), |k, x, y, z| x - (-y) => "(+ x y)", "(- x (neg y))" }
    }

    #[test]
    fn neg_sub() {
        case! { Rule::NegSub, Rules::all(), |k, x, y, z| -(x - y) => "(- y x)", "(neg (- x y))" }
    }

    #[test]
    fn sub_const() {
        case! { Rule::SubConst, Rules::all(), |k, x, y, z| x - k(2.0) => "(+ -2 x)", "(- x 2)" }
    }

    #[test]
    fn collect() {
        let all = Rules::all();
        case! { Rule::Collect, all, |k, x, y, z| y + y => "(* 2 y)", "(+ y y)" }
        case! { Rule::Collect, all, |k, x, y, z| k(3.0) * y + y => "(* 4 y)", "(+ y (* 3 y))" }
        case! { Rule::Collect, all, |k, x, y, z| k(3.0) * y - y => "(* 2 y)", "(- (* 3 y) y)" }
        case! { Rule::Collect, all, |k, x, y, z| y - k(3.0) * y => "(* -2 y)", "(- y (* 3 y))" }
        case! { Rule::Collect, all, |k, x, y, z| k(3.0) * y + k(0.5) * y
        => "(* 3.5 y)", "(+ (* 3 y) (* 0.5 y))" }
        // Terms that cancel leave nothing (Factor would also find it, by y − y).
        let base = all.without(Rule::Factor);
        case! { Rule::Collect, base, |k, x, y, z| k(3.0) * y + k(-3.0) * y
        => "0", "(+ (* 3 y) (* -3 y))" }
    }

    #[test]
    fn factor() {
        let all = Rules::all();
        case! { Rule::Factor, all, |k, x, y, z| k(2.0) * x + k(2.0) * y
        => "(* 2 (+ x y))", "(+ (* 2 x) (* 2 y))" }
        case! { Rule::Factor, all, |k, x, y, z| k(2.0) * x + k(-2.0) * y
        => "(* 2 (- x y))", "(+ (* 2 x) (* -2 y))" }
        case! { Rule::Factor, all, |k, x, y, z| k(2.0) * x - k(2.0) * y
        => "(* 2 (- x y))", "(- (* 2 x) (* 2 y))" }
        case! { Rule::Factor, all, |k, x, y, z| k(2.0) * x - k(-2.0) * y
        => "(* 2 (+ x y))", "(- (* 2 x) (* -2 y))" }
    }

    #[test]
    fn sqrt_square() {
        case! { Rule::SqrtSquare, Rules::all(), |k, x, y, z| (y * y).sqrt()
        => "(abs y)", "(sqrt (* y y))" }
    }

    #[test]
    fn square_sqrt() {
        case! { Rule::SquareSqrt, Rules::all(), |k, x, y, z| x.sqrt() * x.sqrt()
        => "x", "(* (sqrt x) (sqrt x))" }
    }

    #[test]
    fn abs_redundant() {
        let all = Rules::all();
        case! { Rule::AbsRedundant, all, |k, x, y, z| (-y).abs() => "(abs y)", "(abs (neg y))" }
        case! { Rule::AbsRedundant, all, |k, x, y, z| y.abs().abs() => "(abs y)", "(abs (abs y))" }
        case! { Rule::AbsRedundant, all, |k, x, y, z| x.sqrt().abs()
        => "(sqrt x)", "(abs (sqrt x))" }
        case! { Rule::AbsRedundant, all, |k, x, y, z| (y * y).abs() => "(* y y)", "(abs (* y y))" }
    }

    #[test]
    fn min_max_self() {
        let all = Rules::all();
        case! { Rule::MinMaxSelf, all, |k, x, y, z| (x * y).min(y * x)
        => "(* x y)", "(min (* x y) (* x y))" }
        case! { Rule::MinMaxSelf, all, |k, x, y, z| (x * y).max(y * x)
        => "(* x y)", "(max (* x y) (* x y))" }
    }

    #[test]
    fn constants_fold_free_and_in_the_graph() {
        // Free constants fold before they meet the graph: |−4|^½ is 2.
        let g = Graph::new();
        let (x, y) = (g.input("x"), g.input("y"));
        let e = (k::<Expr>(3.0) * x + k(1.0)).sqrt() - k(2.0) + (k::<Expr>(-4.0)).abs().sqrt() * y;
        g.output("e", e);
        let dag = g.dag();
        assert_eq!(
            show(&dag, dag.outputs()[0].1),
            "(+ (+ -2 (sqrt (+ 1 (* 3 x)))) (* 2 y))"
        );
        // Two constant nodes fold too (−1 + 0, the 0 from x·0), but a
        // non-finite result is not folded: it stays an operation.
        let g = Graph::new();
        g.output("n", (k::<Expr>(-1.0) + g.input("x") * k(0.0)).sqrt());
        let dag = g.dag();
        assert_eq!(show(&dag, dag.outputs()[0].1), "(sqrt -1)");
        assert!(Program::new(&dag).eval(&[0.0])[0].is_nan());
    }

    #[test]
    fn every_rule_has_a_case() {
        // Keeps this file honest when a rule is added: each must be named
        // in a `case!` above.
        let source = include_str!("simplify.rs");
        for rule in Rule::ALL {
            let needle = format!("case! {{ Rule::{rule:?},");
            assert!(source.contains(&needle), "no test case for {rule:?}");
        }
    }
}
