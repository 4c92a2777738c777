//! The expression graph: hash-consed nodes, simplification as they are built.
//!
//! The model, written over [`Scalar`](crate::model::Scalar), is run with
//! [`Expr`] handles into a [`Graph`]: the geometry's numbers enter as free
//! constants and fold, structurally equal nodes are shared, and the enabled
//! [`Rules`] simplify each node as it is built (`x·0 → 0`, `x + (−y) →
//! x − y`, …). Declared outputs then select a [`Dag`]: the reachable nodes
//! in a deterministic topological order, which is emitted as Rust,
//! interpreted by a [`Program`], and counted by [`OpCounts`].
//!
//! Choices:
//! - Subtraction is a node (`Sub`), not `Add` + `Neg`: it is one operation
//!   and reads as written when emitted. `x − c` is written `(−c) + x`, so a
//!   constant offset has one form.
//! - Constants are finite and stored by their bits, with `-0.0` as `0.0`
//!   (see [`Constant`]). A fold whose value would be NaN or infinite is not
//!   done: the operation stays and computes it at run time, as `f64` would
//!   (a non-finite free constant becomes `0/0` or `±1/0`); the emitted
//!   functions refuse an output it reaches as a non-finite result.
//! - Commutative operands (`+`, `×`, `min`, `max`) are ordered: a constant
//!   first, else the older node first; so `a + b` and `b + a` are one node.
//! - The rules assume finite operands and non-zero divisors (`x/x → 1`,
//!   `0/x → 0`, `x·0 → 0`, `x − x → 0`), which the models guarantee at a
//!   valid state; the checks reject the others. With [`Rules::exact`] the
//!   interpreter gives the model over `f64`'s results bit for bit (up to
//!   the sign of a zero); the other rules change last bits only.
//! - Node ids follow creation order and a [`Dag`] keeps it, so the same
//!   model always gives the same `Dag`: no hash-map order reaches it.
//!
//! ```
//! use hexgen::model::Scalar;
//! use hexgen::symbolic::{Expr, Graph, Program};
//!
//! let graph = Graph::new();
//! let x = graph.input("x");
//! let y = graph.input("y");
//! let zero = Expr::constant(0.0);
//! graph.output("r", (x * x + y * y + zero * x).sqrt());
//! let dag = graph.dag();
//! assert_eq!(dag.op_counts().multiplications, 2);
//! assert_eq!(Program::new(&dag).eval(&[3.0, 4.0]), [5.0]);
//! ```

mod ablation;
mod dag;
mod expr;
mod graph;
mod interpret;
mod node;
mod ops;
mod rewrites;
mod rules;
mod simplify;
#[cfg(test)]
mod testing;

pub use ablation::{Ablation, RuleEffect, ablation};
pub use dag::Dag;
pub use expr::Expr;
pub use graph::Graph;
pub use interpret::Program;
pub use node::{Constant, Node, NodeId};
pub use ops::OpCounts;
pub use rules::{Rule, RuleHits, Rules};
