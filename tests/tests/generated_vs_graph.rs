//! The emitted code computes exactly its graph: compiled here by the
//! `hexapod!` macro with `math = std` (the interpreter's `sqrt`, `atan2`,
//! `asin`), it gives the graph interpreter's results bit for bit, so no
//! parenthesis, literal or operand order is off; and it refuses states as
//! `limits::verdict` does on the graph's own checks.

use hexgen::expand::{Expanded, expand};
use hexgen::limits::{self, Check};
use hexgen::model::{Ddm, Idm, Model};
use hexgen::numbers::Numbers;
use hexgen::state::{DdmInput, WorkspaceSampler};
use hexgen::symbolic::{Program, Rules};
use hexgen_tests::example;
use hexgen_tests::generated::{Generated, Precision, Refusal};

hexgen_macros::hexapod!("../geometries/sample.toml", math = std);
hexgen_macros::hexapod!("../geometries/asymmetric.toml", math = std);
hexgen_tests::adapter!(SampleStd, sample);
hexgen_tests::adapter!(AsymmetricStd, asymmetric);

const STATES: usize = 2000;

fn bits(x: &[f64]) -> Vec<u64> {
    x.iter().map(|v| v.to_bits()).collect()
}

/// One model's graph, run by the interpreter.
struct Graph {
    program: Program,
    expanded: Expanded,
}

impl Graph {
    fn new<M: Model>(geometry: &hexgen::Geometry) -> Self {
        let expanded = expand::<M>(geometry, Rules::all());
        Graph {
            program: Program::new(&expanded.dag),
            expanded,
        }
    }

    /// The graph's outputs, or the refusal its own checks give.
    fn answer(&mut self, input: &[f64]) -> Result<Vec<f64>, Refusal> {
        let values = self.program.eval(input);
        let (outputs, measures) = values.split_at(self.expanded.outputs);
        let checks: Vec<(Check, f64)> = self
            .expanded
            .checks
            .iter()
            .copied()
            .zip(measures.iter().copied())
            .collect();
        match limits::verdict(&checks) {
            Ok(()) => Ok(outputs.to_vec()),
            Err(error) => Err(Refusal::of(&error)),
        }
    }
}

/// Model `M`'s generated code against its graph on one input: the same bits,
/// or the same refusal. Whether it answered.
fn same<M: Model>(
    code: &dyn Generated,
    graph: &mut Graph,
    input: &M::Input<f64>,
    what: &str,
) -> Option<Vec<f64>> {
    let numbers = input.to_numbers();
    let want = graph.answer(&numbers);
    let got = code
        .call(M::NAME, Precision::F64, &numbers)
        .expect("the module has the model");
    match (&got, &want) {
        (Ok(got), Ok(want)) => {
            assert_eq!(bits(got), bits(want), "{what} {}", M::NAME);
            Some(want.clone())
        }
        (Err(got), Err(want)) => {
            assert_eq!(got, want, "{what} {}", M::NAME);
            None
        }
        _ => panic!("{what} {}: generated {got:?}, graph {want:?}", M::NAME),
    }
}

fn same_as_graph(name: &str, code: &dyn Generated) {
    let geometry = example(name);
    let (mut idm, mut ddm) = (Graph::new::<Idm>(&geometry), Graph::new::<Ddm>(&geometry));
    let mut wide = geometry.clone();
    wide.workspace.translation = wide.workspace.translation.map(|x| 3.0 * x);
    wide.workspace.rotation_deg = wide.workspace.rotation_deg.map(|x| 3.0 * x);
    let (mut inside, mut outside) = (
        WorkspaceSampler::new(&geometry, 3),
        WorkspaceSampler::new(&wide, 4),
    );
    let (mut compared, mut refused) = (0, 0);
    for k in 0..2 * STATES {
        let sampler = if k % 2 == 0 {
            &mut inside
        } else {
            &mut outside
        };
        let input = sampler.idm_input();
        let what = format!("{name} #{k}");
        let answer = same::<Idm>(code, &mut idm, &input, &what);
        // The DDM, fed the graph's IDM forces when it had them.
        let forces = match &answer {
            Some(outputs) => std::array::from_fn(|i| outputs[i]),
            None => [10.0; 6],
        };
        let ddm_input = DdmInput {
            state: input.state,
            forces,
        };
        same::<Ddm>(code, &mut ddm, &ddm_input, &what);
        match answer {
            Some(_) => compared += 1,
            None => refused += 1,
        }
    }
    eprintln!("{name}: {compared} states bit for bit, {refused} refused alike");
    assert!(compared >= STATES && refused > STATES / 10);
}

#[test]
fn sample_computes_its_graph_bit_for_bit() {
    same_as_graph("sample", &SampleStd(example("sample")));
}

#[test]
fn asymmetric_computes_its_graph_bit_for_bit() {
    same_as_graph("asymmetric", &AsymmetricStd(example("asymmetric")));
}
