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
    Copysign,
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
                Node::Copysign(a, b) => (Op::Copysign, a, b),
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
        // A slice, not the Vec: built-in indexing, much faster unoptimised.
        let r = self.registers.as_mut_slice();
        for &(k, slot) in &self.inputs {
            r[slot as usize] = inputs[k];
        }
        let code = self.code.as_slice();
        // An index loop: unoptimised, an iterator's `next` is a call.
        let mut pc = 0;
        while pc < code.len() {
            let i = code[pc];
            pc += 1;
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
                Op::Copysign => x.copysign(y),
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

#[cfg(test)]
mod tests {
    use std::time::Instant;

    use super::*;
    use crate::symbolic::testing::{LEG_INPUTS, inputs, legs, norm, random_model, rotate, same};
    use crate::symbolic::{Expr, Graph, Rules};

    /// `R v` and `|R v|` over nine rotation entries and a vector.
    fn rotated<S: Scalar>(x: &[S]) -> Vec<S> {
        let r = [[x[0], x[1], x[2]], [x[3], x[4], x[5]], [x[6], x[7], x[8]]];
        let w = rotate(r, [x[9], x[10], x[11]]);
        vec![w[0], w[1], w[2], norm(w)]
    }

    /// Builds `model` over `count` inputs in a graph with `rules`.
    fn program(
        rules: Rules,
        count: usize,
        model: impl for<'g> Fn(&[Expr<'g>]) -> Vec<Expr<'g>>,
    ) -> Program {
        let g = Graph::with_rules(rules);
        let x: Vec<_> = (0..count).map(|i| g.input(&format!("x{i}"))).collect();
        for (i, out) in model(&x).into_iter().enumerate() {
            g.output(&format!("y{i}"), out);
        }
        Program::new(&g.dag())
    }

    /// The same bits, and finite: two equal NaNs would be the same bits
    /// of a model that went wrong.
    fn assert_same(got: &[f64], want: &[f64], what: &str) {
        assert_eq!(got.len(), want.len());
        for (i, (g, w)) in got.iter().zip(want).enumerate() {
            assert!(
                same(*g, *w) && w.is_finite(),
                "{what}: output {i}: {g:e} vs {w:e}"
            );
        }
    }

    #[test]
    fn rotation_and_norm_agree_bit_for_bit() {
        let mut p = program(Rules::all(), 12, |x| rotated(x));
        for seed in 0..50 {
            let x = inputs(12, seed);
            let got = p.eval(&x);
            let want = rotated(&x);
            for (g, w) in got.iter().zip(&want) {
                assert_eq!(g.to_bits(), w.to_bits());
            }
        }
    }

    #[test]
    fn constant_rotation_agrees_bit_for_bit() {
        // A rotation about z by 30°: its zeros and one are folded away.
        fn about_z<S: Scalar>(x: &[S]) -> Vec<S> {
            let (c, s) = (30f64.to_radians().cos(), 30f64.to_radians().sin());
            let k = S::constant;
            let r = [
                [k(c), k(-s), k(0.0)],
                [k(s), k(c), k(0.0)],
                [k(0.0), k(0.0), k(1.0)],
            ];
            let w = rotate(r, [x[0], x[1], x[2]]);
            vec![w[0], w[1], w[2], norm(w)]
        }
        let mut p = program(Rules::all(), 3, |x| about_z(x));
        for seed in 0..50 {
            let x = inputs(3, seed);
            assert_same(&p.eval(&x), &about_z(&x), "about z");
        }
    }

    #[test]
    fn exact_rules_keep_f64_results() {
        let mut p = program(Rules::exact(), LEG_INPUTS, |x| legs(x));
        for seed in 0..200 {
            let x = inputs(LEG_INPUTS, seed);
            assert_same(&p.eval(&x), &legs(&x), "legs");
        }
        for seed in 1..=10 {
            let mut p = program(Rules::exact(), 8, |x| random_model(x, 2000, seed));
            for state in 0..20 {
                let x = inputs(8, state);
                assert_same(&p.eval(&x), &random_model(&x, 2000, seed), "random");
            }
        }
    }

    #[test]
    fn all_rules_change_only_the_last_bits() {
        let mut p = program(Rules::all(), LEG_INPUTS, |x| legs(x));
        for seed in 0..200 {
            let x = inputs(LEG_INPUTS, seed);
            for (g, w) in p.eval(&x).iter().zip(legs(&x)) {
                // Per output, so that a NaN fails (a running `max` drops it).
                let difference = (g - w).abs() / w.abs().max(1.0);
                assert!(difference < 1e-12, "seed {seed}: {g} vs {w}");
            }
        }
    }

    #[test]
    fn ten_thousand_states_of_a_ten_thousand_node_graph() {
        let g = Graph::new();
        let x: Vec<_> = (0..24).map(|i| g.input(&format!("x{i}"))).collect();
        for (i, out) in random_model(&x, 7_500, 7).into_iter().enumerate() {
            g.output(&format!("y{i}"), out);
        }
        let dag = g.dag();
        let counts = dag.op_counts();
        assert!(counts.operations() >= 10_000, "{counts}");
        let mut p = Program::new(&dag);
        let mut out = vec![0.0; p.output_count()];
        let start = Instant::now();
        let mut checksum = 0.0;
        for state in 0..10_000 {
            let x = inputs(24, state);
            p.run(&x, &mut out);
            checksum += out.iter().sum::<f64>();
            if state % 1000 == 0 {
                let want = random_model(&x, 7_500, 7);
                let close = out.iter().zip(&want).all(|(a, b)| (a - b).abs() <= 1e-9);
                assert!(close, "state {state}");
            }
        }
        assert!(checksum.is_finite());
        eprintln!(
            "{} operations x 10000 states: {:?}\n{counts}",
            counts.operations(),
            start.elapsed()
        );
    }

    #[test]
    fn run_takes_all_declared_inputs() {
        let g = Graph::new();
        let (_a, b) = (g.input("a"), g.input("b"));
        g.output("b2", b * b);
        let mut p = Program::new(&g.dag());
        assert_eq!(p.input_count(), 2);
        assert_eq!(p.eval(&[5.0, 3.0]), [9.0]);
    }

    #[test]
    #[should_panic(expected = "wrong number of inputs")]
    fn wrong_input_count_is_a_bug() {
        let g = Graph::new();
        g.output("x", g.input("x"));
        Program::new(&g.dag()).eval(&[]);
    }
}
