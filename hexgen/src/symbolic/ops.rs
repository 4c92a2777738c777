//! Operation counts of a finished graph.

use std::fmt;

use super::node::Node;

/// What evaluating a [`Dag`](super::Dag) costs, counted over its nodes
/// (each node is computed once).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct OpCounts {
    /// Every node, constants and inputs included.
    pub nodes: usize,
    pub constants: usize,
    /// Inputs the outputs depend on.
    pub inputs: usize,
    /// Additions and subtractions.
    pub additions: usize,
    pub multiplications: usize,
    pub divisions: usize,
    pub negations: usize,
    pub square_roots: usize,
    /// `sign`, `abs`, `copysign`, `min`, `max`, `atan2`, `asin`, `sin`, `cos`.
    pub calls: usize,
}

impl OpCounts {
    pub(crate) fn of(nodes: &[Node]) -> Self {
        let mut c = OpCounts {
            nodes: nodes.len(),
            ..OpCounts::default()
        };
        for node in nodes {
            let slot = match node {
                Node::Const(_) => &mut c.constants,
                Node::Input(_) => &mut c.inputs,
                Node::Add(..) | Node::Sub(..) => &mut c.additions,
                Node::Mul(..) => &mut c.multiplications,
                Node::Div(..) => &mut c.divisions,
                Node::Neg(_) => &mut c.negations,
                Node::Sqrt(_) => &mut c.square_roots,
                Node::Sign(_)
                | Node::Abs(_)
                | Node::Copysign(..)
                | Node::Min(..)
                | Node::Max(..)
                | Node::Atan2(..)
                | Node::Asin(_)
                | Node::Sin(_)
                | Node::Cos(_) => &mut c.calls,
            };
            *slot += 1;
        }
        c
    }

    /// Every operation: all nodes but constants and inputs.
    pub fn operations(&self) -> usize {
        self.nodes - self.constants - self.inputs
    }
}

impl fmt::Display for OpCounts {
    /// Two rows, the header and the counts, right-aligned.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let columns = [
            ("mul", self.multiplications),
            ("add", self.additions),
            ("div", self.divisions),
            ("neg", self.negations),
            ("sqrt", self.square_roots),
            ("call", self.calls),
            ("ops", self.operations()),
            ("const", self.constants),
            ("input", self.inputs),
            ("nodes", self.nodes),
        ];
        let width = |n: usize, name: &str| n.to_string().len().max(name.len());
        for (i, (name, n)) in columns.iter().enumerate() {
            let sep = if i == 0 { "" } else { " " };
            write!(f, "{sep}{name:>w$}", w = width(*n, name))?;
        }
        writeln!(f)?;
        for (i, (name, n)) in columns.iter().enumerate() {
            let sep = if i == 0 { "" } else { " " };
            write!(f, "{sep}{n:>w$}", w = width(*n, name))?;
        }
        writeln!(f)
    }
}

#[cfg(test)]
mod tests {
    use crate::scalar::Scalar;
    use crate::symbolic::{Expr, Graph, OpCounts};

    #[test]
    fn counts_a_known_expression() {
        let g = Graph::new();
        let (x, y) = (g.input("x"), g.input("y"));
        let _z = g.input("z");
        let two = Expr::constant(2.0);
        // (x·y + 2)/(x − y) + √(x·y) − sign(y)·|x|, with x·y shared.
        let xy = x * y;
        g.output("o", (xy + two) / (x - y) + xy.sqrt() - y.sign() * x.abs());
        let counts = g.dag().op_counts();
        let expected = OpCounts {
            nodes: 13,
            constants: 1,
            inputs: 2,
            additions: 4,
            multiplications: 2,
            divisions: 1,
            negations: 0,
            square_roots: 1,
            calls: 2,
        };
        assert_eq!(counts, expected);
        assert_eq!(counts.operations(), 10);
        assert_eq!(
            counts.to_string(),
            "mul add div neg sqrt call ops const input nodes\n  \
               2   4   1   0    1    2  10     1     2    13\n"
        );
    }
}
