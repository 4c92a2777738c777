//! hexgen: customized-symbolic dynamics of Gough-Stewart hexapods.
//!
//! ```text
//! geometry.toml ─▶ geometry ─┬─▶ reference (nalgebra, any geometry at run time) ─▶ eval, tests
//!                            └─▶ model over a Scalar ─(Scalar = Expr)─▶ symbolic graph
//!                                   ─▶ emit (quote, prettyplease) ─▶ builder / macro / `hexgen generate`
//!                                   └─▶ interpreter (`eval --engine symbolic`), op counts
//! ```
//!
//! The reference and the symbolic model are two independent implementations
//! of the Khalil-Guegan method; they share only the geometry, the state types
//! and the [`limits`] where a configuration stops being computable.
//!
//! Each model is described once ([`model::Model`]): its name, the structs
//! it takes and gives (declared with [`numbers!`], whose fields are its
//! `eval.md` keys) and its equations, which list the checks they need
//! ([`limits::Check`]). From that one description follow the graph's inputs
//! and outputs ([`expand`]), the emitted structs, function, checks and
//! `Error` ([`emit`]), the interpreter, `eval`'s keys and the tests'
//! adapters; every engine turns the checks into the same answer with
//! [`limits::verdict`]. A leg is behind [`model::Leg`] (its kind chosen per
//! leg from the geometry), so the platform's equations do not know what
//! kind of leg they balance. One pipeline, [`emit::Module`], serves the
//! Builder, the `hexapod!` macro and `hexgen generate`.

pub mod builder;
pub mod emit;
pub mod engine;
pub mod expand;
pub mod geometry;
pub mod limits;
pub mod macro_support;
pub mod model;
pub mod numbers;
pub mod ops;
pub mod parameters;
pub mod reference;
pub mod scalar;
pub mod simulate;
pub mod state;
pub mod symbolic;

pub use builder::Builder;
pub use engine::Engine;
pub use geometry::Geometry;
pub use limits::ModelError;
pub use scalar::Scalar;
