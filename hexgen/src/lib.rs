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
