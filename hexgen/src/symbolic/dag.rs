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

    /// The graph of the outputs whose name `keep` accepts, with only the
    /// nodes they need, renumbered in the same order: what building just
    /// these outputs would have given (a node never depends on which
    /// outputs are declared).
    pub fn keep(&self, keep: impl Fn(&str) -> bool) -> Dag {
        let outputs: Vec<&(String, NodeId)> =
            self.outputs.iter().filter(|(name, _)| keep(name)).collect();
        let mut reachable = vec![false; self.nodes.len()];
        for &&(_, id) in &outputs {
            reachable[id.index()] = true;
        }
        // Users come after their operands: one pass from the last node back.
        for index in (0..self.nodes.len()).rev() {
            if reachable[index] {
                for id in self.nodes[index].operands() {
                    reachable[id.index()] = true;
                }
            }
        }
        let mut renumber = vec![NodeId(u32::MAX); self.nodes.len()];
        let mut nodes = Vec::new();
        for (old, node) in self.nodes.iter().enumerate() {
            if reachable[old] {
                renumber[old] = NodeId(nodes.len() as u32);
                nodes.push(node.map(|id| renumber[id.index()]));
            }
        }
        let outputs = outputs
            .into_iter()
            .map(|(name, id)| (name.clone(), renumber[id.index()]))
            .collect();
        Dag::new(nodes, self.inputs.clone(), outputs)
    }
}

#[cfg(test)]
mod tests {
    use crate::scalar::Scalar;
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

    #[test]
    fn keeping_some_outputs_is_building_only_them() {
        let build = |both: bool| {
            let g = Graph::new();
            let (x, y) = (g.input("x"), g.input("y"));
            let s = x * y;
            if both {
                g.output("a", (s + x).sqrt());
            }
            g.output("b", s - y);
            g.dag()
        };
        let kept = build(true).keep(|name| name == "b");
        assert_eq!(kept, build(false));
        assert_eq!(kept.nodes().len(), 4, "x, y, x·y, x·y − y");
        assert_eq!(build(true).keep(|_| true), build(true));
    }
}
