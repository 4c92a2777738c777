//! The node constructors, in three stages: canonical order, constant
//! folding, and the rewrite table.
//!
//! Each constructor builds its node through [`Builder::build`]: commutative
//! operands are put in canonical order (a constant first, else the older
//! node first), an operation on constants is folded, the first matching
//! entry of [`REWRITES`] whose rule is enabled replaces the node, and what
//! is left is interned. A replacement is built with the same constructors,
//! so rewrites compose.

use super::graph::Builder;
use super::node::{Node, NodeId};
use super::rewrites::REWRITES;
use crate::scalar::Scalar;

impl Builder {
    fn build(&mut self, node: Node) -> NodeId {
        let node = self.canonical(node);
        if let Some(folded) = self.fold(node) {
            return folded;
        }
        for (index, rewrite) in REWRITES.iter().enumerate() {
            if self.enabled(rewrite.rule)
                && let Some(replacement) = (rewrite.apply)(self, node)
            {
                self.hit(index);
                return replacement;
            }
        }
        self.intern(node)
    }

    /// Commutative operands in canonical order: a constant first, else by id.
    fn canonical(&self, node: Node) -> Node {
        let ordered = |a: NodeId, b: NodeId, op: fn(NodeId, NodeId) -> Node| {
            let key = |id: NodeId| (self.konst(id).is_none(), id);
            if key(b) < key(a) { op(b, a) } else { op(a, b) }
        };
        match node {
            Node::Add(a, b) => ordered(a, b, Node::Add),
            Node::Mul(a, b) => ordered(a, b, Node::Mul),
            Node::Min(a, b) => ordered(a, b, Node::Min),
            Node::Max(a, b) => ordered(a, b, Node::Max),
            _ => node,
        }
    }

    /// The node of an operation on constants: their value as `f64`
    /// computes it, or the operation itself where that value is not finite
    /// (it is computed at run time, as `f64` would). `copysign` by a
    /// constant is `±|a|`, its sign known. `None` if an operand is not a
    /// constant.
    fn fold(&mut self, node: Node) -> Option<NodeId> {
        let k = |id| self.konst(id);
        let value = match node {
            Node::Const(_) | Node::Input(_) => return None,
            Node::Add(a, b) => k(a)? + k(b)?,
            Node::Sub(a, b) => k(a)? - k(b)?,
            Node::Mul(a, b) => k(a)? * k(b)?,
            Node::Div(a, b) => k(a)? / k(b)?,
            Node::Neg(a) => -k(a)?,
            Node::Sqrt(a) => k(a)?.sqrt(),
            Node::Sign(a) => Scalar::sign(k(a)?),
            Node::Abs(a) => k(a)?.abs(),
            Node::Copysign(a, b) => {
                let sign = k(b)?;
                match k(a) {
                    Some(x) => x.copysign(sign),
                    None => {
                        // A constant zero is +0.
                        let magnitude = self.abs(a);
                        return Some(if sign.is_sign_negative() {
                            self.neg(magnitude)
                        } else {
                            magnitude
                        });
                    }
                }
            }
            Node::Min(a, b) => k(a)?.min(k(b)?),
            Node::Max(a, b) => k(a)?.max(k(b)?),
            Node::Atan2(y, x) => k(y)?.atan2(k(x)?),
            Node::Asin(a) => k(a)?.asin(),
            Node::Sin(a) => k(a)?.sin(),
            Node::Cos(a) => k(a)?.cos(),
        };
        Some(self.folded(value, node))
    }

    pub(crate) fn add(&mut self, a: NodeId, b: NodeId) -> NodeId {
        self.build(Node::Add(a, b))
    }

    pub(crate) fn sub(&mut self, a: NodeId, b: NodeId) -> NodeId {
        self.build(Node::Sub(a, b))
    }

    pub(crate) fn mul(&mut self, a: NodeId, b: NodeId) -> NodeId {
        self.build(Node::Mul(a, b))
    }

    pub(crate) fn div(&mut self, a: NodeId, b: NodeId) -> NodeId {
        self.build(Node::Div(a, b))
    }

    pub(crate) fn neg(&mut self, a: NodeId) -> NodeId {
        self.build(Node::Neg(a))
    }

    pub(crate) fn sqrt(&mut self, a: NodeId) -> NodeId {
        self.build(Node::Sqrt(a))
    }

    pub(crate) fn abs(&mut self, a: NodeId) -> NodeId {
        self.build(Node::Abs(a))
    }

    pub(crate) fn sign(&mut self, a: NodeId) -> NodeId {
        self.build(Node::Sign(a))
    }

    pub(crate) fn copysign(&mut self, a: NodeId, b: NodeId) -> NodeId {
        self.build(Node::Copysign(a, b))
    }

    pub(crate) fn min(&mut self, a: NodeId, b: NodeId) -> NodeId {
        self.build(Node::Min(a, b))
    }

    pub(crate) fn max(&mut self, a: NodeId, b: NodeId) -> NodeId {
        self.build(Node::Max(a, b))
    }

    pub(crate) fn atan2(&mut self, y: NodeId, x: NodeId) -> NodeId {
        self.build(Node::Atan2(y, x))
    }

    pub(crate) fn asin(&mut self, a: NodeId) -> NodeId {
        self.build(Node::Asin(a))
    }

    pub(crate) fn sin(&mut self, a: NodeId) -> NodeId {
        self.build(Node::Sin(a))
    }

    pub(crate) fn cos(&mut self, a: NodeId) -> NodeId {
        self.build(Node::Cos(a))
    }
}

#[cfg(test)]
mod tests {
    use crate::scalar::Scalar;
    use crate::symbolic::testing::show;
    use crate::symbolic::{Expr, Graph, Program, Rules};

    fn k<S: Scalar>(v: f64) -> S {
        S::constant(v)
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
    fn folding_and_canonical_order_are_not_rules() {
        // With no rule, constants still fold and operands are still ordered.
        let g = Graph::with_rules(Rules::none());
        let x = g.input("x");
        let c = g.id_of(k::<Expr>(2.0) + x * k(0.0));
        g.output(
            "o",
            (x * k(3.0)) + Expr::constant(1.0).min(k(4.0)) * x.copysign(k(-1.0)),
        );
        let dag = g.dag();
        assert_eq!(
            show(&dag, dag.outputs()[0].1),
            "(+ (* 3 x) (* 1 (neg (abs x))))"
        );
        assert!(g.node(c).constant().is_none(), "x·0 needs MulZero");
    }
}
