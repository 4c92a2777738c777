//! The models' graphs with the dynamic parameters in them: the regressor `W(X, v, v̇)`, and the IDM and DDM of base parameters given at run time.
//!
//! The regressor's column `j` is [`idm_with`] at the parameter vector `e_j`: with its
//! other parameters folded to zero, only the terms of parameter `j` stay,
//! and a column the kinematics make zero (a cylinder's mass, which turns
//! about the fixed `A`) is the constant zero. The kinematics are built
//! once per column and shared by the graph's hash-consing.
//!
//! With base parameters at run time, the forces are `W_b χ_b`: the IDM of
//! the standard set that puts each base value on its own standard
//! parameter (the column it is named after) and zero on the others, since
//! `W χ = W_b χ_b` for every standard set. So [`idm_with_parameters`] is
//! [`idm_with`] over that set, the own parameters as graph inputs, and
//! [`ddm_with_parameters`] is [`ddm_with`] over it: the DDM follows from
//! the IDM's forces, so from the base parameters alone.

use super::Expanded;
use crate::geometry::Geometry;
use crate::model::standard::StandardParameters;
use crate::model::{Answer, Scalar, ddm_with, idm_with};
use crate::numbers::{Block, Numbers};
use crate::parameters::{Base, COUNT};
use crate::state::{DdmInput, IdmInput, IdmOutput, PlatformAcceleration};
use crate::symbolic::{Expr, Graph, Rules};

/// The graph's one output block: `columns[j][i]`, leg `i`'s force per unit
/// of standard parameter `j`.
fn block() -> Block {
    Block {
        key: "columns",
        symbol: "w",
        shape: vec![COUNT, 6],
        doc: "Per standard parameter, the six actuator forces per unit of it: the regressor's columns.",
    }
}

/// The regressor of `geometry` as a graph over the IDM's input, followed
/// by the IDM's checks' measures.
pub fn regressor(geometry: &Geometry, rules: Rules) -> Expanded {
    let graph = Graph::with_rules(rules);
    let input: IdmInput<Expr<'_>> = super::inputs(&graph);
    let mut checks = Vec::new();
    for j in 0..COUNT {
        let answer = idm_with(geometry, &input, Some(&StandardParameters::unit(j)));
        for (i, &force) in answer.output.forces.iter().enumerate() {
            graph.output(&format!("columns[{j}][{i}]"), force);
        }
        if j == 0 {
            checks = answer.checks;
        }
    }
    for (k, &(_, value)) in checks.iter().enumerate() {
        graph.output(&format!("checks[{k}]"), value);
    }
    Expanded {
        model: "regressor",
        dag: graph.dag(),
        checks: checks.iter().map(|&(check, _)| check).collect(),
        outputs: COUNT * 6,
        blocks: vec![block()],
    }
}

/// The base regressor `W_b` of `geometry` as a graph over the IDM's input:
/// `columns[k][i]`, leg `i`'s force per unit of base parameter `k`, which is
/// the column of the standard parameter it is named after (`Base::reduce`);
/// then the IDM's checks' measures.
pub fn base_regressor(geometry: &Geometry, base: &Base, rules: Rules) -> Expanded {
    let graph = Graph::with_rules(rules);
    let input: IdmInput<Expr<'_>> = super::inputs(&graph);
    let mut output = Vec::new();
    let mut checks = Vec::new();
    for (k, own) in base.columns().into_iter().enumerate() {
        let answer = idm_with(geometry, &input, Some(&StandardParameters::unit(own)));
        for (i, &force) in answer.output.forces.iter().enumerate() {
            output.push((format!("columns[{k}][{i}]"), force));
        }
        checks = answer.checks;
    }
    let block = Block {
        shape: vec![base.len(), 6],
        doc: "Per base parameter, the six actuator forces per unit of it: the base regressor's columns.",
        ..block()
    };
    with_checks(&graph, "regressor", &Answer { output, checks }, vec![block])
}

/// The standard parameters that put base parameter `k`, the graph input
/// `parameters[k]` (after the model's own inputs), on the standard
/// parameter it is named after, and zero on the others.
fn standard_of_base<'g>(graph: &'g Graph, base: &Base) -> StandardParameters<Expr<'g>> {
    let mut standard = [<Expr<'_> as Scalar>::constant(0.0); COUNT];
    for (k, own) in base.columns().into_iter().enumerate() {
        standard[own] = graph.input(&format!("parameters[{k}]"));
    }
    StandardParameters::from_values(&standard)
}

/// The graph of `outputs` (of the output struct's blocks `blocks`) and the
/// model's checks.
fn with_checks<'g>(
    graph: &'g Graph,
    model: &'static str,
    answer: &Answer<Vec<(String, Expr<'g>)>, Expr<'g>>,
    blocks: Vec<Block>,
) -> Expanded {
    for (name, value) in &answer.output {
        graph.output(name, *value);
    }
    for (k, &(_, value)) in answer.checks.iter().enumerate() {
        graph.output(&format!("checks[{k}]"), value);
    }
    Expanded {
        model,
        dag: graph.dag(),
        checks: answer.checks.iter().map(|&(check, _)| check).collect(),
        outputs: answer.output.len(),
        blocks,
    }
}

/// The forces of `geometry`'s kinematics with its base parameters `base`
/// as inputs after the IDM's (`parameters[k]`, base parameter `k`), and the
/// IDM's checks' measures.
pub fn idm_with_parameters(geometry: &Geometry, base: &Base, rules: Rules) -> Expanded {
    let graph = Graph::with_rules(rules);
    let input: IdmInput<Expr<'_>> = super::inputs(&graph);
    let answer = idm_with(geometry, &input, Some(&standard_of_base(&graph, base)));
    let block = IdmOutput::<f64>::block_list()
        .into_iter()
        .find(|block| block.key == "forces")
        .unwrap_or_else(|| unreachable!("the IDM gives forces"));
    let forces = Answer {
        output: block
            .paths()
            .into_iter()
            .zip(answer.output.forces)
            .collect(),
        checks: answer.checks,
    };
    with_checks(&graph, "idm", &forces, vec![block])
}

/// The platform's acceleration of `geometry`'s kinematics with its base
/// parameters `base` as inputs after the DDM's (as for
/// [`idm_with_parameters`]), and the DDM's checks' measures.
pub fn ddm_with_parameters(geometry: &Geometry, base: &Base, rules: Rules) -> Expanded {
    let graph = Graph::with_rules(rules);
    let input: DdmInput<Expr<'_>> = super::inputs(&graph);
    let answer = ddm_with(geometry, &input, Some(&standard_of_base(&graph, base)));
    let blocks = PlatformAcceleration::<f64>::block_list();
    let paths = blocks.iter().flat_map(Block::paths);
    let accel = Answer {
        output: paths.zip(answer.output.accel.to_numbers()).collect(),
        checks: answer.checks,
    };
    with_checks(&graph, "ddm", &accel, blocks)
}
