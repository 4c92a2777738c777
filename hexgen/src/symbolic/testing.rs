//! Test helpers: a printer and two models written over `Scalar`.

use std::f64::consts::PI;

use super::dag::Dag;
use super::node::{Node, NodeId};
use crate::scalar::Scalar;

/// The expression of `id` as an s-expression over the input names.
pub(crate) fn show(dag: &Dag, id: NodeId) -> String {
    let s = |id| show(dag, id);
    match dag.node(id) {
        Node::Const(c) => format!("{}", c.value()),
        Node::Input(k) => dag.inputs()[k].clone(),
        Node::Add(a, b) => format!("(+ {} {})", s(a), s(b)),
        Node::Sub(a, b) => format!("(- {} {})", s(a), s(b)),
        Node::Mul(a, b) => format!("(* {} {})", s(a), s(b)),
        Node::Div(a, b) => format!("(/ {} {})", s(a), s(b)),
        Node::Copysign(a, b) => format!("(copysign {} {})", s(a), s(b)),
        Node::Min(a, b) => format!("(min {} {})", s(a), s(b)),
        Node::Max(a, b) => format!("(max {} {})", s(a), s(b)),
        Node::Atan2(a, b) => format!("(atan2 {} {})", s(a), s(b)),
        Node::Neg(a) => format!("(neg {})", s(a)),
        Node::Sqrt(a) => format!("(sqrt {})", s(a)),
        Node::Sign(a) => format!("(sign {})", s(a)),
        Node::Abs(a) => format!("(abs {})", s(a)),
        Node::Asin(a) => format!("(asin {})", s(a)),
        Node::Sin(a) => format!("(sin {})", s(a)),
        Node::Cos(a) => format!("(cos {})", s(a)),
    }
}

/// Equal bits, or both zeros (the graph does not keep the sign of zero).
pub(crate) fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a == 0.0 && b == 0.0)
}

type V<S> = [S; 3];

fn add<S: Scalar>(a: V<S>, b: V<S>) -> V<S> {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
fn sub<S: Scalar>(a: V<S>, b: V<S>) -> V<S> {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn scale<S: Scalar>(k: S, a: V<S>) -> V<S> {
    [k * a[0], k * a[1], k * a[2]]
}
fn dot<S: Scalar>(a: V<S>, b: V<S>) -> S {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross<S: Scalar>(a: V<S>, b: V<S>) -> V<S> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
pub(crate) fn rotate<S: Scalar>(r: [V<S>; 3], v: V<S>) -> V<S> {
    [dot(r[0], v), dot(r[1], v), dot(r[2], v)]
}
pub(crate) fn norm<S: Scalar>(v: V<S>) -> S {
    dot(v, v).sqrt()
}

/// Inputs of [`legs`]: position, rotation (rows), velocity, angular
/// velocity, acceleration, angular acceleration.
pub(crate) const LEG_INPUTS: usize = 24;

/// First-order leg kinematics and a gravity-loaded rod force of a planar,
/// symmetric hexapod with the numbers folded in, as the model writes them
/// (method.md): zeros in the attachment points and in the U-joint axis.
pub(crate) fn legs<S: Scalar>(x: &[S]) -> Vec<S> {
    let k = S::constant;
    let v3 = |i: usize| [x[i], x[i + 1], x[i + 2]];
    let (p, r) = (v3(0), [v3(3), v3(6), v3(9)]);
    let (v, w, acc, alpha) = (v3(12), v3(15), v3(18), v3(21));
    let gravity = [k(0.0), k(0.0), k(-9.81)];
    let s = [k(0.0), k(0.0), k(1.0)];
    let mut out = Vec::new();
    for leg in 0..6 {
        let t = leg as f64 * PI / 3.0;
        let a = [k(0.5 * t.cos()), k(0.5 * t.sin()), k(0.0)];
        let b = [k(0.3 * (t + 0.2).cos()), k(0.3 * (t + 0.2).sin()), k(0.0)];
        let rb = rotate(r, b);
        let l = sub(add(p, rb), a);
        let len = norm(l);
        let u = scale(k(1.0) / len, l);
        let n = cross(s, u);
        let nn = norm(n);
        let wv = scale(k(1.0) / nn, n);
        let y = cross(u, wv);
        let vb = add(v, cross(w, rb));
        let qd3 = dot(u, vb);
        let ud = scale(k(1.0) / len, sub(vb, scale(qd3, u)));
        let qd1 = dot(ud, wv) / nn;
        let qd2 = -dot(ud, y);
        let ab = add(add(acc, cross(alpha, rb)), cross(w, cross(w, rb)));
        let force = scale(k(1.5), sub(ab, gravity));
        out.extend([len, qd3, qd1, qd2, dot(force, u) - dot(force, wv) * k(0.0)]);
    }
    out
}

/// A model of `steps` operations drawn at random (deterministically from
/// `seed`) over every operation, each keeping values in [−1, 1] so the
/// model stays finite; its outputs are the last 16 values.
pub(crate) fn random_model<S: Scalar>(x: &[S], steps: usize, seed: u64) -> Vec<S> {
    let k = S::constant;
    let mut pool: Vec<S> = x.to_vec();
    pool.extend([0.0, 1.0, -1.0, 0.5, -0.25].map(k));
    let mut state = seed | 1;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    for _ in 0..steps {
        let n = pool.len();
        // Mostly recent values, so the model is deep, as a real one is.
        let window = n.min(48);
        let a = pool[n - 1 - next() as usize % window];
        let b = pool[n - 1 - next() as usize % window];
        let value = match next() % 12 {
            0 => (a + b) * k(0.5),
            1 => a * b,
            2 => (a - b) * k(0.5),
            3 => -a,
            4 => a / (k(1.0) + b.abs()),
            5 => b.abs().sqrt(),
            6 => a.min(b),
            7 => a.max(b),
            8 => a.sign() * b,
            9 => (a * b).asin() * k(0.5),
            // x > 0: off the branch cut, where the sign of a zero y would show.
            10 => a.atan2(k(1.5) + b) * k(0.25),
            _ => a * k(0.75) - (-b) * k(0.25),
        };
        pool.push(value);
    }
    pool[pool.len() - 16..].to_vec()
}

/// Deterministic inputs in [−1, 1].
pub(crate) fn inputs(count: usize, seed: u64) -> Vec<f64> {
    (0..count)
        .map(|i| {
            let t = (seed as f64 + 1.0) * 0.618_033_988_749_895 + i as f64 * 0.414_213_562_373_095;
            2.0 * (t - t.floor()) - 1.0
        })
        .collect()
}
