//! The models of one geometry expanded into expression graphs, with the
//! place of every input and output number recorded.
//!
//! The model (`crate::model`) runs once over [`Expr`] handles: each number
//! of its input struct becomes a graph input and each number of its output
//! struct (the checks included) a graph output, in field order
//! ([`Numbers`]). The layouts (`IdmIn<usize>`, `IdmOut<usize>`, …) say
//! which index holds which number, so the emitter and the interpreter read
//! the graph back into the same structs.

mod interpreted;

pub use interpreted::Interpreted;

use crate::geometry::Geometry;
use crate::model::{self, DdmIn, DdmOut, IdmIn, IdmOut, Kind, Numbers, layout};
use crate::symbolic::{Dag, Expr, Graph, Rules};

/// One model of one geometry as a graph: its [`Dag`], and where each number
/// of its input and output structs sits among the graph's inputs and outputs.
#[derive(Clone, Debug)]
pub struct Expanded<In, Out> {
    pub kind: Kind,
    pub dag: Dag,
    /// The input struct holding indices into `dag.inputs()`.
    pub inputs: In,
    /// The output struct holding indices into `dag.outputs()`.
    pub outputs: Out,
}

/// The inverse dynamic model as a graph.
pub type IdmGraph = Expanded<IdmIn<usize>, IdmOut<usize>>;
/// The direct dynamic model as a graph.
pub type DdmGraph = Expanded<DdmIn<usize>, DdmOut<usize>>;

/// Expands the IDM of `geometry`, simplified by `rules`.
pub fn idm(geometry: &Geometry, rules: Rules) -> IdmGraph {
    let graph = Graph::with_rules(rules);
    let input = declare_inputs::<IdmIn<usize>, IdmIn<Expr>>(&graph);
    let output = model::idm(geometry, &input);
    finish(Kind::Idm, &graph, &output)
}

/// Expands the DDM of `geometry`, simplified by `rules`.
pub fn ddm(geometry: &Geometry, rules: Rules) -> DdmGraph {
    let graph = Graph::with_rules(rules);
    let input = declare_inputs::<DdmIn<usize>, DdmIn<Expr>>(&graph);
    let output = model::ddm(geometry, &input);
    finish(Kind::Ddm, &graph, &output)
}

/// One graph input per number of the input struct, named by its path.
fn declare_inputs<'g, L: Numbers<usize>, E: Numbers<Expr<'g>>>(graph: &'g Graph) -> E {
    let names = layout::<L>().numbers();
    let mut inputs = names.iter().map(|(name, _)| graph.input(name));
    E::from_numbers(&mut inputs).expect("one input per number of the struct")
}

/// One graph output per number of the output struct; the graph's [`Dag`].
fn finish<'g, In, Out>(
    kind: Kind,
    graph: &'g Graph,
    output: &impl Numbers<Expr<'g>>,
) -> Expanded<In, Out>
where
    In: Numbers<usize>,
    Out: Numbers<usize>,
{
    for (name, value) in output.numbers() {
        graph.output(&name, value);
    }
    Expanded {
        kind,
        dag: graph.dag(),
        inputs: layout(),
        outputs: layout(),
    }
}
