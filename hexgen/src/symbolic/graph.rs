//! The graph under construction: hash-consed nodes, named inputs and outputs.

use std::cell::RefCell;
use std::collections::HashMap;

use super::dag::Dag;
use super::expr::Expr;
use super::node::{Constant, Node, NodeId};
use super::rules::{Rule, RuleHits, Rules};

/// An expression graph being built through [`Expr`] handles.
///
/// Structurally equal nodes are one node (hash-consing), so a common
/// subexpression is computed once however many times the model writes it.
/// Nodes are simplified by the enabled [`Rules`] as they are built. Node ids
/// follow creation order, which the model's code fixes: the same model
/// always gives the same graph.
///
/// The graph is mutated through shared references (the handles hold
/// `&Graph`), hence the `RefCell`; it is not `Sync`.
pub struct Graph {
    builder: RefCell<Builder>,
}

impl Graph {
    /// A graph applying every rule.
    pub fn new() -> Self {
        Graph::with_rules(Rules::all())
    }

    pub fn with_rules(rules: Rules) -> Self {
        Graph {
            builder: RefCell::new(Builder {
                nodes: Vec::new(),
                index: HashMap::new(),
                rules,
                hits: RuleHits::new(),
                inputs: Vec::new(),
                outputs: Vec::new(),
            }),
        }
    }

    /// Declares the next input (inputs are numbered in declaration order).
    ///
    /// # Panics
    /// If `name` is already an input: that is a bug in the model.
    pub fn input(&self, name: &str) -> Expr<'_> {
        let id = self.with(|b| {
            assert!(
                !b.inputs.iter().any(|n| n == name),
                "input `{name}` declared twice"
            );
            b.inputs.push(name.to_owned());
            b.intern(Node::Input(b.inputs.len() - 1))
        });
        Expr::node(self, id)
    }

    /// Declares the next output (outputs are kept in declaration order).
    ///
    /// # Panics
    /// If `name` is already an output, or `value` belongs to another graph.
    pub fn output(&self, name: &str, value: Expr<'_>) {
        let id = self.id_of(value);
        self.with(|b| {
            assert!(
                !b.outputs.iter().any(|(n, _)| n == name),
                "output `{name}` declared twice"
            );
            b.outputs.push((name.to_owned(), id));
        });
    }

    /// How often each rule fired so far.
    pub fn rule_hits(&self) -> RuleHits {
        self.builder.borrow().hits
    }

    /// Nodes built so far, reachable from an output or not.
    pub fn built(&self) -> usize {
        self.builder.borrow().nodes.len()
    }

    /// The nodes reachable from the outputs, renumbered in creation order.
    pub fn dag(&self) -> Dag {
        let b = self.builder.borrow();
        let mut reachable = vec![false; b.nodes.len()];
        let mut stack: Vec<NodeId> = b.outputs.iter().map(|&(_, id)| id).collect();
        while let Some(id) = stack.pop() {
            if !std::mem::replace(&mut reachable[id.index()], true) {
                stack.extend(b.nodes[id.index()].operands());
            }
        }
        // Operands are older than their users, so creation order is a
        // topological order and renumbering keeps it.
        let mut renumber = vec![NodeId(u32::MAX); b.nodes.len()];
        let mut nodes = Vec::new();
        for (old, node) in b.nodes.iter().enumerate() {
            if reachable[old] {
                renumber[old] = NodeId(nodes.len() as u32);
                nodes.push(node.map(|id| renumber[id.index()]));
            }
        }
        let outputs = b
            .outputs
            .iter()
            .map(|(name, id)| (name.clone(), renumber[id.index()]))
            .collect();
        Dag::new(nodes, b.inputs.clone(), outputs)
    }

    /// Runs `f` on the builder. `f` must not reach the graph again.
    pub(crate) fn with<R>(&self, f: impl FnOnce(&mut Builder) -> R) -> R {
        f(&mut self.builder.borrow_mut())
    }

    /// The node of `value` in this graph, interning a free constant.
    pub(crate) fn id_of(&self, value: Expr<'_>) -> NodeId {
        value.id_in(self)
    }

    pub(crate) fn node(&self, id: NodeId) -> Node {
        self.builder.borrow().node(id)
    }
}

impl Default for Graph {
    fn default() -> Self {
        Graph::new()
    }
}

/// The graph's state; its simplifying constructors are in `simplify.rs`.
pub(crate) struct Builder {
    nodes: Vec<Node>,
    index: HashMap<Node, NodeId>,
    rules: Rules,
    hits: RuleHits,
    inputs: Vec<String>,
    outputs: Vec<(String, NodeId)>,
}

impl Builder {
    /// The node, shared if it already exists. No rule is applied.
    pub(crate) fn intern(&mut self, node: Node) -> NodeId {
        if let Some(&id) = self.index.get(&node) {
            return id;
        }
        let id = NodeId(u32::try_from(self.nodes.len()).expect("graph exceeds u32 nodes"));
        debug_assert!(node.operands().all(|op| op < id));
        self.nodes.push(node);
        self.index.insert(node, id);
        id
    }

    /// The node holding `value`. A value that is not finite (a free
    /// constant of the model that overflowed, say) becomes the division
    /// that computes it at run time (`0/0`, `±1/0`): the graph computes
    /// what `f64` would, the emitter writes the division as `f64::INFINITY`
    /// or `f64::NAN`, and an output it reaches is refused as a non-finite
    /// result. Nothing refuses the graph itself.
    pub(crate) fn constant(&mut self, value: f64) -> NodeId {
        match Constant::new(value) {
            Some(c) => self.intern(Node::Const(c)),
            None => {
                let numerator = if value.is_nan() { 0.0 } else { value.signum() };
                let n = self.constant(numerator);
                let d = self.constant(0.0);
                self.intern(Node::Div(n, d))
            }
        }
    }

    /// The constant `value` if it is finite, else `node` as it is.
    pub(crate) fn folded(&mut self, value: f64, node: Node) -> NodeId {
        match Constant::new(value) {
            Some(c) => self.intern(Node::Const(c)),
            None => self.intern(node),
        }
    }

    pub(crate) fn node(&self, id: NodeId) -> Node {
        self.nodes[id.index()]
    }

    pub(crate) fn konst(&self, id: NodeId) -> Option<f64> {
        self.node(id).constant()
    }

    pub(crate) fn enabled(&self, rule: Rule) -> bool {
        self.rules.contains(rule)
    }

    /// Counts a hit of the `index`th rewrite of the table.
    pub(crate) fn hit(&mut self, index: usize) {
        self.hits.count(index);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Scalar;
    use crate::symbolic::Program;

    #[test]
    fn equal_subexpressions_are_one_node() {
        let g = Graph::new();
        let (x, y) = (g.input("x"), g.input("y"));
        let before = g.built();
        let a = x + y;
        let b = x + y;
        let c = y + x;
        assert_eq!(g.built(), before + 1);
        assert_eq!(g.id_of(a), g.id_of(b));
        assert_eq!(g.id_of(a), g.id_of(c));
        // And through a whole expression: (x + y)·(y + x) is a square.
        g.output("p", a * c);
        let dag = g.dag();
        assert_eq!(dag.op_counts().additions, 1);
        assert_eq!(dag.op_counts().multiplications, 1);
    }

    #[test]
    fn commutative_operands_in_canonical_order() {
        let g = Graph::new();
        let (x, y) = (g.input("x"), g.input("y"));
        let (ix, iy) = (g.id_of(x), g.id_of(y));
        for e in [y + x, y * x, y.min(x), y.max(x)] {
            let ops: Vec<_> = g.node(g.id_of(e)).operands().collect();
            assert_eq!(ops, [ix, iy]);
        }
        // A constant goes first whatever the ids: the constant 3 is newer than y.
        let e = y * Expr::constant(3.0);
        let first = g.node(g.id_of(e)).operands().next().unwrap();
        assert_eq!(g.node(first), Node::Const(Constant::new(3.0).unwrap()));
        // Non-commutative operations keep their order.
        let ops: Vec<_> = g.node(g.id_of(y - x)).operands().collect();
        assert_eq!(ops, [iy, ix]);
    }

    #[test]
    fn unused_nodes_are_not_reachable() {
        let g = Graph::new();
        let (x, y) = (g.input("x"), g.input("y"));
        let _unused = (x * y).sqrt();
        g.output("s", x + y);
        assert_eq!(g.built(), 5);
        let dag = g.dag();
        assert_eq!(dag.nodes().len(), 3);
        let counts = dag.op_counts();
        assert_eq!(counts.multiplications, 0);
        assert_eq!(counts.square_roots, 0);
        assert_eq!(counts.additions, 1);
        // Every input stays declared, used or not.
        assert_eq!(dag.inputs(), ["x", "y"]);
    }

    #[test]
    fn unused_input_is_declared_but_not_a_node() {
        let g = Graph::new();
        let x = g.input("x");
        let _y = g.input("y");
        g.output("twice", x + x);
        let dag = g.dag();
        assert_eq!(dag.inputs(), ["x", "y"]);
        assert!(!dag.nodes().contains(&Node::Input(1)));
    }

    #[test]
    fn outputs_keep_declaration_order() {
        let g = Graph::new();
        let x = g.input("x");
        g.output("z", x * x);
        g.output("a", x);
        g.output("m", Expr::constant(2.0));
        let dag = g.dag();
        let names: Vec<_> = dag.outputs().iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(names, ["z", "a", "m"]);
    }

    #[test]
    fn dag_is_topological_and_renumbered() {
        let g = Graph::new();
        let (x, y) = (g.input("x"), g.input("y"));
        let _dead = x * x * x;
        g.output("o", (x - y).sqrt() / (y * y + Expr::constant(1.0)));
        let dag = g.dag();
        for (i, node) in dag.nodes().iter().enumerate() {
            assert!(node.operands().all(|op| op.index() < i), "{node:?} at {i}");
        }
        assert_eq!(dag.outputs()[0].1.index(), dag.nodes().len() - 1);
    }

    #[test]
    fn non_finite_constants_are_computed_at_run_time() {
        let g = Graph::new();
        let x = g.input("x");
        let nan = Expr::constant(0.0) / Expr::constant(0.0);
        let inf = Expr::constant(1.0) / Expr::constant(0.0);
        g.output("a", x + nan);
        g.output("b", x * inf);
        g.output("c", x - inf);
        let dag = g.dag();
        assert!(
            dag.nodes()
                .iter()
                .all(|n| n.constant().is_none_or(f64::is_finite))
        );
        let constant = |id: NodeId| dag.node(id).constant();
        let divisions: Vec<_> = dag
            .nodes()
            .iter()
            .filter_map(|n| match *n {
                Node::Div(a, b) => Some((constant(a)?, constant(b)?)),
                _ => None,
            })
            .collect();
        assert_eq!(divisions, [(0.0, 0.0), (1.0, 0.0)]);
        let out = Program::new(&dag).eval(&[2.0]);
        assert!(out[0].is_nan());
        assert_eq!(out[1], f64::INFINITY);
        assert_eq!(out[2], f64::NEG_INFINITY);
    }

    #[test]
    #[should_panic(expected = "input `x` declared twice")]
    fn duplicate_input_is_a_bug() {
        let g = Graph::new();
        g.input("x");
        g.input("x");
    }

    #[test]
    #[should_panic(expected = "two graphs")]
    fn mixing_graphs_is_a_bug() {
        let (g, h) = (Graph::new(), Graph::new());
        let _ = g.input("x") + h.input("x");
    }
}

#[cfg(test)]
mod determinism {
    use super::*;
    use crate::symbolic::testing::{LEG_INPUTS, legs, random_model};

    type Model = for<'g> fn(&[Expr<'g>]) -> Vec<Expr<'g>>;

    fn build(g: &Graph, model: Model) {
        let x: Vec<_> = (0..LEG_INPUTS).map(|i| g.input(&format!("x{i}"))).collect();
        for (i, out) in model(&x).into_iter().enumerate() {
            g.output(&format!("y{i}"), out);
        }
    }

    #[test]
    fn the_same_model_gives_the_same_dag() {
        let models: [Model; 2] = [|x| legs(x), |x| random_model(x, 3000, 5)];
        for model in models {
            let (g, h) = (Graph::new(), Graph::new());
            build(&g, model);
            build(&h, model);
            assert_eq!(g.built(), h.built());
            assert_eq!(g.dag(), h.dag());
            assert_eq!(g.rule_hits(), h.rule_hits());
        }
    }

    #[test]
    fn building_a_model_again_adds_no_node() {
        let g = Graph::new();
        let x: Vec<_> = (0..LEG_INPUTS).map(|i| g.input(&format!("x{i}"))).collect();
        let first = legs(&x);
        let built = g.built();
        let again = legs(&x);
        assert_eq!(g.built(), built);
        for (a, b) in first.into_iter().zip(again) {
            assert_eq!(g.id_of(a), g.id_of(b));
        }
    }
}
