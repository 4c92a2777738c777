//! The finished graph: only what the outputs need, in topological order.

use super::node::{Node, NodeId};
use super::ops::OpCounts;

/// The nodes reachable from the outputs of a [`Graph`](super::Graph), in
/// creation order (operands before their users), numbered from 0. This is
/// what is emitted, interpreted and counted; the same model always gives
/// the same `Dag`.
#[derive(Clone, Debug, PartialEq)]
pub struct Dag {
    nodes: Vec<Node>,
    inputs: Vec<String>,
    outputs: Vec<(String, NodeId)>,
}

impl Dag {
    pub(crate) fn new(
        nodes: Vec<Node>,
        inputs: Vec<String>,
        outputs: Vec<(String, NodeId)>,
    ) -> Self {
        Dag {
            nodes,
            inputs,
            outputs,
        }
    }

    /// The nodes, operands first: `nodes()[i]` uses only ids below `i`.
    pub fn nodes(&self) -> &[Node] {
        &self.nodes
    }

    pub fn node(&self, id: NodeId) -> Node {
        self.nodes[id.index()]
    }

    /// Every declared input in order, used or not (`Node::Input(k)` is
    /// `inputs()[k]`).
    pub fn inputs(&self) -> &[String] {
        &self.inputs
    }

    /// The outputs in declaration order. Several may name the same node.
    pub fn outputs(&self) -> &[(String, NodeId)] {
        &self.outputs
    }

    /// How many times each node is read: as an operand or as an output.
    pub fn uses(&self) -> Vec<usize> {
        let mut uses = vec![0; self.nodes.len()];
        let operands = self.nodes.iter().flat_map(Node::operands);
        for id in operands.chain(self.outputs.iter().map(|&(_, id)| id)) {
            uses[id.index()] += 1;
        }
        uses
    }

    pub fn op_counts(&self) -> OpCounts {
        OpCounts::of(&self.nodes)
    }
}

#[cfg(test)]
mod tests {
    use crate::symbolic::Graph;

    #[test]
    fn uses_count_operands_and_outputs() {
        let g = Graph::new();
        let x = g.input("x");
        let s = x * x;
        g.output("s", s);
        g.output("t", s + x);
        let dag = g.dag();
        // x: twice in x·x, once in s + x; s: once in s + x, once as output.
        assert_eq!(dag.uses(), [3, 2, 1]);
    }
}
