//! Graph nodes: ids, finite constants, and the operations.

/// Index of a node in its graph. Operands always have smaller ids than the
/// nodes that use them, so ascending ids are a topological order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct NodeId(pub(crate) u32);

impl NodeId {
    /// Position of the node in [`Dag::nodes`](super::Dag::nodes).
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// A finite `f64` stored by its bits, so that nodes can be hashed.
///
/// `-0.0` is stored as `0.0`: the graph does not track the sign of zero
/// (it could only show through division by zero, which a valid state never
/// does, or `atan2` exactly on its branch cut). NaN and infinities are never
/// constants: an operation whose folded value would not be finite is kept as
/// a node and computed at run time, as `f64` would.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Constant(u64);

impl Constant {
    /// The constant holding `value`, if it is finite.
    pub(crate) fn new(value: f64) -> Option<Self> {
        value.is_finite().then(|| Constant((value + 0.0).to_bits()))
    }

    pub fn value(self) -> f64 {
        f64::from_bits(self.0)
    }
}

/// One operation of the graph. Operands are [`NodeId`]s of earlier nodes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Node {
    Const(Constant),
    /// The `n`th declared input.
    Input(usize),
    Add(NodeId, NodeId),
    Sub(NodeId, NodeId),
    Mul(NodeId, NodeId),
    Div(NodeId, NodeId),
    Neg(NodeId),
    Sqrt(NodeId),
    /// −1, 0 or +1, with `sign(0) = 0` (and `sign(NaN) = 0`, as `Scalar for f64`).
    Sign(NodeId),
    Abs(NodeId),
    /// `|a|` with the sign of `b`.
    Copysign(NodeId, NodeId),
    Min(NodeId, NodeId),
    Max(NodeId, NodeId),
    /// `atan2(y, x)`.
    Atan2(NodeId, NodeId),
    Asin(NodeId),
    Sin(NodeId),
    Cos(NodeId),
}

impl Node {
    /// The operands, in order.
    pub fn operands(&self) -> impl Iterator<Item = NodeId> {
        let (a, b) = match *self {
            Node::Const(_) | Node::Input(_) => (None, None),
            Node::Neg(a)
            | Node::Sqrt(a)
            | Node::Sign(a)
            | Node::Abs(a)
            | Node::Asin(a)
            | Node::Sin(a)
            | Node::Cos(a) => (Some(a), None),
            Node::Add(a, b)
            | Node::Sub(a, b)
            | Node::Mul(a, b)
            | Node::Div(a, b)
            | Node::Copysign(a, b)
            | Node::Min(a, b)
            | Node::Max(a, b)
            | Node::Atan2(a, b) => (Some(a), Some(b)),
        };
        a.into_iter().chain(b)
    }

    /// The same operation on renumbered operands.
    pub(crate) fn map(self, f: impl Fn(NodeId) -> NodeId) -> Node {
        match self {
            Node::Const(_) | Node::Input(_) => self,
            Node::Add(a, b) => Node::Add(f(a), f(b)),
            Node::Sub(a, b) => Node::Sub(f(a), f(b)),
            Node::Mul(a, b) => Node::Mul(f(a), f(b)),
            Node::Div(a, b) => Node::Div(f(a), f(b)),
            Node::Neg(a) => Node::Neg(f(a)),
            Node::Sqrt(a) => Node::Sqrt(f(a)),
            Node::Sign(a) => Node::Sign(f(a)),
            Node::Abs(a) => Node::Abs(f(a)),
            Node::Copysign(a, b) => Node::Copysign(f(a), f(b)),
            Node::Min(a, b) => Node::Min(f(a), f(b)),
            Node::Max(a, b) => Node::Max(f(a), f(b)),
            Node::Atan2(a, b) => Node::Atan2(f(a), f(b)),
            Node::Asin(a) => Node::Asin(f(a)),
            Node::Sin(a) => Node::Sin(f(a)),
            Node::Cos(a) => Node::Cos(f(a)),
        }
    }

    pub(crate) fn constant(&self) -> Option<f64> {
        match self {
            Node::Const(c) => Some(c.value()),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn negative_zero_is_zero() {
        let z = Constant::new(-0.0).unwrap();
        assert_eq!(z, Constant::new(0.0).unwrap());
        assert_eq!(z.value().to_bits(), 0.0f64.to_bits());
    }

    #[test]
    fn only_finite_constants() {
        assert!(Constant::new(f64::NAN).is_none());
        assert!(Constant::new(f64::INFINITY).is_none());
        assert!(Constant::new(f64::NEG_INFINITY).is_none());
        assert_eq!(Constant::new(-2.5).unwrap().value(), -2.5);
    }

    #[test]
    fn operands_in_order() {
        let (a, b) = (NodeId(3), NodeId(1));
        assert_eq!(Node::Atan2(a, b).operands().collect::<Vec<_>>(), [a, b]);
        assert_eq!(Node::Neg(a).operands().collect::<Vec<_>>(), [a]);
        assert_eq!(Node::Input(0).operands().count(), 0);
    }
}
