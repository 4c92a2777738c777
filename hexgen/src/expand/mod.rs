//! The models of one geometry expanded into expression graphs.
//!
//! A [`Model`] runs once over [`Expr`] handles: each number of its input
//! struct becomes a graph input and each number of its output struct a
//! graph output, in field order (their [`Numbers`] blocks, named by their
//! `eval.md` paths: `position[0]`, `rotation[1][2]`, …), followed by the
//! measure of each of its checks. So the emitter and the interpreter read
//! the graph back with the model's own structs, and know which check each
//! trailing output measures.

mod interpreted;
mod parameters;

pub use interpreted::Interpreted;
pub use parameters::{base_regressor, ddm_with_parameters, idm_with_parameters, regressor};

use crate::geometry::Geometry;
use crate::limits::Check;
use crate::model::{Ddm, Idm, Model};
use crate::numbers::{Block, Numbers};
use crate::symbolic::{Dag, Expr, Graph, Rules};

/// One model of one geometry as a graph.
#[derive(Clone, Debug)]
pub struct Expanded {
    /// The model's [`Model::NAME`].
    pub model: &'static str,
    /// Inputs: the input struct's numbers in field order. Outputs: the
    /// output struct's numbers, then one measure per check.
    pub dag: Dag,
    /// The model's checks, in its order: graph output `outputs + k` is
    /// the measure of `checks[k]`.
    pub checks: Vec<Check>,
    /// How many graph outputs the output struct holds.
    pub outputs: usize,
    /// The output struct's blocks the graph computes, in field order: all
    /// of them unless [`Expanded::keep`] chose some.
    pub blocks: Vec<Block>,
}

impl Expanded {
    /// The graph of only the output blocks named in `keep` (by their
    /// `eval.md` keys; the checks' measures always stay), with only the
    /// nodes they need: the forces without the joint angles' `atan2` and
    /// `asin`, say. Blocks keep their field order; a key that is not a block
    /// of the output is ignored (the caller checks names, as
    /// `emit::Outputs` does).
    pub fn keep(&self, keep: &[&str]) -> Expanded {
        let blocks: Vec<Block> = self
            .blocks
            .iter()
            .filter(|block| keep.contains(&block.key))
            .cloned()
            .collect();
        let kept = |name: &str| {
            let key = name.split('[').next().unwrap_or(name);
            key == "checks" || blocks.iter().any(|block| block.key == key)
        };
        Expanded {
            model: self.model,
            dag: self.dag.keep(kept),
            checks: self.checks.clone(),
            outputs: blocks.iter().map(Block::len).sum(),
            blocks,
        }
    }
}

/// The struct `I` with each of its numbers a graph input, named by its
/// path, in field order.
fn inputs<'g, I: Numbers<Expr<'g>>>(graph: &'g Graph) -> I {
    let paths = I::block_list()
        .iter()
        .flat_map(Block::paths)
        .collect::<Vec<_>>();
    I::from_numbers(paths.iter().map(|path| graph.input(path)))
        .unwrap_or_else(|| unreachable!("one input per number of the struct"))
}

/// Expands model `M` of `geometry`, simplified by `rules`.
pub fn expand<M: Model>(geometry: &Geometry, rules: Rules) -> Expanded {
    let graph = Graph::with_rules(rules);
    let input: M::Input<Expr<'_>> = inputs(&graph);
    let answer = M::equations(geometry, &input);
    let blocks = M::Output::<Expr<'_>>::block_list();
    let names = blocks.iter().flat_map(Block::paths).collect::<Vec<_>>();
    let values = answer.output.to_numbers();
    for (name, &value) in names.iter().zip(&values) {
        graph.output(name, value);
    }
    for (k, &(_, value)) in answer.checks.iter().enumerate() {
        graph.output(&format!("checks[{k}]"), value);
    }
    Expanded {
        model: M::NAME,
        dag: graph.dag(),
        checks: answer.checks.iter().map(|&(check, _)| check).collect(),
        outputs: values.len(),
        blocks,
    }
}

/// The inverse dynamic model as a graph.
pub fn idm(geometry: &Geometry, rules: Rules) -> Expanded {
    expand::<Idm>(geometry, rules)
}

/// The direct dynamic model as a graph.
pub fn ddm(geometry: &Geometry, rules: Rules) -> Expanded {
    expand::<Ddm>(geometry, rules)
}
