//! The interpreter: a `Dag` compiled to a flat instruction list over registers.

use super::dag::Dag;
use super::node::Node;
use crate::model::Scalar;

/// A [`Dag`] ready to evaluate many times. Each node has a register;
/// constants are loaded once, inputs on each run, and each operation is one
/// instruction, in the dag's order. Every operation is the `f64` one the
/// model over `f64` uses, so the interpreter computes what that model
/// computes for the same graph.
#[derive(Clone, Debug)]
pub struct Program {
    code: Vec<Instr>,
    registers: Vec<f64>,
    /// `(input index, register)` of each input the outputs use.
    inputs: Vec<(usize, u32)>,
    input_count: usize,
    outputs: Vec<u32>,
}

#[derive(Clone, Copy, Debug)]
struct Instr {
    op: Op,
    dst: u32,
    a: u32,
    /// Equal to `a` for unary operations.
    b: u32,
}

#[derive(Clone, Copy, Debug)]
enum Op {
    Add,
    Sub,
    Mul,
    Div,
    Neg,
    Sqrt,
    Sign,
    Abs,
    Min,
    Max,
    Atan2,
    Asin,
}

impl Program {
    pub fn new(dag: &Dag) -> Self {
        let mut registers = vec![0.0; dag.nodes().len()];
        let mut inputs = Vec::new();
        let mut code = Vec::new();
        for (dst, node) in dag.nodes().iter().enumerate() {
            let dst = dst as u32;
            let (op, a, b) = match *node {
                Node::Const(c) => {
                    registers[dst as usize] = c.value();
                    continue;
                }
                Node::Input(k) => {
                    inputs.push((k, dst));
                    continue;
                }
                Node::Add(a, b) => (Op::Add, a, b),
                Node::Sub(a, b) => (Op::Sub, a, b),
                Node::Mul(a, b) => (Op::Mul, a, b),
                Node::Div(a, b) => (Op::Div, a, b),
                Node::Min(a, b) => (Op::Min, a, b),
                Node::Max(a, b) => (Op::Max, a, b),
                Node::Atan2(a, b) => (Op::Atan2, a, b),
                Node::Neg(a) => (Op::Neg, a, a),
                Node::Sqrt(a) => (Op::Sqrt, a, a),
                Node::Sign(a) => (Op::Sign, a, a),
                Node::Abs(a) => (Op::Abs, a, a),
                Node::Asin(a) => (Op::Asin, a, a),
            };
            code.push(Instr {
                op,
                dst,
                a: a.0,
                b: b.0,
            });
        }
        Program {
            code,
            registers,
            inputs,
            input_count: dag.inputs().len(),
            outputs: dag.outputs().iter().map(|&(_, id)| id.0).collect(),
        }
    }

    /// How many inputs [`run`](Self::run) takes (the dag's declared inputs).
    pub fn input_count(&self) -> usize {
        self.input_count
    }

    pub fn output_count(&self) -> usize {
        self.outputs.len()
    }

    /// Evaluates the outputs for `inputs`, both in the dag's order. Does not
    /// allocate.
    ///
    /// # Panics
    /// If `inputs` or `outputs` do not have the dag's lengths.
    pub fn run(&mut self, inputs: &[f64], outputs: &mut [f64]) {
        assert_eq!(inputs.len(), self.input_count, "wrong number of inputs");
        assert_eq!(outputs.len(), self.outputs.len(), "wrong number of outputs");
        let r = &mut self.registers;
        for &(k, slot) in &self.inputs {
            r[slot as usize] = inputs[k];
        }
        for i in &self.code {
            let x = r[i.a as usize];
            let y = r[i.b as usize];
            r[i.dst as usize] = match i.op {
                Op::Add => x + y,
                Op::Sub => x - y,
                Op::Mul => x * y,
                Op::Div => x / y,
                Op::Neg => -x,
                Op::Sqrt => x.sqrt(),
                Op::Sign => Scalar::sign(x),
                Op::Abs => x.abs(),
                Op::Min => x.min(y),
                Op::Max => x.max(y),
                Op::Atan2 => x.atan2(y),
                Op::Asin => x.asin(),
            };
        }
        for (out, &slot) in outputs.iter_mut().zip(&self.outputs) {
            *out = r[slot as usize];
        }
    }

    /// [`run`](Self::run) into a new vector.
    pub fn eval(&mut self, inputs: &[f64]) -> Vec<f64> {
        let mut outputs = vec![0.0; self.outputs.len()];
        self.run(inputs, &mut outputs);
        outputs
    }
}
