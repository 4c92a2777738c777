//! `Expr`, the node handle the model is written over (`Scalar = Expr`).

use std::fmt;
use std::ops::{Add, Div, Mul, Neg, Sub};
use std::ptr;

use super::graph::{Builder, Graph};
use super::node::NodeId;
use crate::scalar::Scalar;

/// A value of the model being expanded: a free constant, or a node of a
/// [`Graph`].
///
/// [`Scalar::constant`] has no graph at hand, so a constant stays free
/// until it meets a node; operations between free constants are folded in
/// plain `f64` arithmetic (exactly what the model over `f64` computes,
/// except that `-0.0` becomes `0.0`).
///
/// # Panics
/// Combining nodes of two different graphs panics: that is a bug in the
/// caller.
#[derive(Clone, Copy)]
pub struct Expr<'g>(Repr<'g>);

#[derive(Clone, Copy)]
enum Repr<'g> {
    Const(f64),
    Node(&'g Graph, NodeId),
}

impl<'g> Expr<'g> {
    pub(crate) fn node(graph: &'g Graph, id: NodeId) -> Self {
        Expr(Repr::Node(graph, id))
    }

    fn free(value: f64) -> Self {
        Expr(Repr::Const(value + 0.0))
    }

    /// The value, if this is a constant (free or a constant node).
    pub fn as_constant(self) -> Option<f64> {
        match self.0 {
            Repr::Const(v) => Some(v),
            Repr::Node(g, id) => g.node(id).constant(),
        }
    }

    /// The node of this value in `graph`, interning a free constant.
    pub(crate) fn id_in(self, graph: &Graph) -> NodeId {
        match self.0 {
            Repr::Const(v) => graph.with(|b| b.constant(v)),
            Repr::Node(g, id) => {
                assert!(ptr::eq(g, graph), "expressions from two graphs");
                id
            }
        }
    }

    fn unary(self, fold: fn(f64) -> f64, build: fn(&mut Builder, NodeId) -> NodeId) -> Self {
        match self.0 {
            Repr::Const(v) => Expr::free(fold(v)),
            Repr::Node(g, a) => Expr::node(g, g.with(|b| build(b, a))),
        }
    }

    fn binary(
        self,
        rhs: Self,
        fold: fn(f64, f64) -> f64,
        build: fn(&mut Builder, NodeId, NodeId) -> NodeId,
    ) -> Self {
        let graph = match (self.0, rhs.0) {
            (Repr::Const(x), Repr::Const(y)) => return Expr::free(fold(x, y)),
            (Repr::Node(g, _), _) | (_, Repr::Node(g, _)) => g,
        };
        let (a, b) = (self.id_in(graph), rhs.id_in(graph));
        Expr::node(graph, graph.with(|bu| build(bu, a, b)))
    }
}

impl fmt::Debug for Expr<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            Repr::Const(v) => write!(f, "Const({v:?})"),
            Repr::Node(g, id) => write!(f, "{id:?} = {:?}", g.node(id)),
        }
    }
}

impl<'g> Add for Expr<'g> {
    type Output = Self;
    fn add(self, rhs: Self) -> Self {
        self.binary(rhs, |x, y| x + y, Builder::add)
    }
}

impl<'g> Sub for Expr<'g> {
    type Output = Self;
    fn sub(self, rhs: Self) -> Self {
        self.binary(rhs, |x, y| x - y, Builder::sub)
    }
}

impl<'g> Mul for Expr<'g> {
    type Output = Self;
    fn mul(self, rhs: Self) -> Self {
        self.binary(rhs, |x, y| x * y, Builder::mul)
    }
}

impl<'g> Div for Expr<'g> {
    type Output = Self;
    fn div(self, rhs: Self) -> Self {
        self.binary(rhs, |x, y| x / y, Builder::div)
    }
}

impl<'g> Neg for Expr<'g> {
    type Output = Self;
    fn neg(self) -> Self {
        self.unary(|x| -x, Builder::neg)
    }
}

impl<'g> Scalar for Expr<'g> {
    fn constant(value: f64) -> Self {
        Expr::free(value)
    }
    fn sqrt(self) -> Self {
        self.unary(f64::sqrt, Builder::sqrt)
    }
    fn sign(self) -> Self {
        self.unary(<f64 as Scalar>::sign, Builder::sign)
    }
    fn abs(self) -> Self {
        self.unary(f64::abs, Builder::abs)
    }
    fn copysign(self, sign: Self) -> Self {
        self.binary(sign, f64::copysign, Builder::copysign)
    }
    fn min(self, other: Self) -> Self {
        self.binary(other, f64::min, Builder::min)
    }
    fn max(self, other: Self) -> Self {
        self.binary(other, f64::max, Builder::max)
    }
    fn atan2(self, x: Self) -> Self {
        self.binary(x, f64::atan2, Builder::atan2)
    }
    fn asin(self) -> Self {
        self.unary(f64::asin, Builder::asin)
    }
    fn sin(self) -> Self {
        self.unary(f64::sin, Builder::sin)
    }
    fn cos(self) -> Self {
        self.unary(f64::cos, Builder::cos)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn free_constants_fold_without_a_graph() {
        let c = Expr::constant(3.0) * Expr::constant(0.5) - Expr::constant(1.0);
        assert_eq!(c.as_constant(), Some(0.5));
        assert_eq!(Expr::constant(-4.0).abs().sqrt().as_constant(), Some(2.0));
        assert_eq!(Expr::constant(-0.0).as_constant().unwrap().to_bits(), 0);
        assert_eq!((-Expr::constant(0.0)).as_constant().unwrap().to_bits(), 0);
    }

    #[test]
    fn a_free_constant_joins_the_graph_it_meets() {
        let g = Graph::new();
        let x = g.input("x");
        let e = Expr::constant(2.0) * x;
        assert!(e.as_constant().is_none());
        assert_eq!((x * Expr::constant(0.0)).as_constant(), Some(0.0));
        assert_eq!(g.id_of(e), g.id_of(x * Expr::constant(2.0)));
    }
}
