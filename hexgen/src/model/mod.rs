//! The Khalil-Guegan equations of one geometry, written once over [`Scalar`],
//! and the [`Model`] trait that describes each model once.
//!
//! Run with `S = f64` they are a direct numeric model; run with
//! `S = symbolic::Expr` they build the expression graph that the generator
//! emits. The geometry's numbers enter as constants, so every term that is
//! zero for this robot vanishes as the graph is built.
//!
//! [`fk`] is the forward kinematics: one Newton step ([`FkStep`]) that
//! `fk`'s bounded search repeats, and its rate maps ([`FkRates`]), over the
//! same legs and the IDM's QR.
//!
//! [`joint_idm`] is the joint-space IDM: the rate maps at a pose, then the
//! IDM, in one graph.
//!
//! [`idm`] and [`ddm`] are built from `leg` (each leg behind the [`Leg`]
//! trait, its kind chosen from the geometry: kinematics, Newton-Euler,
//! inertia at the S joint, checks), `platform` (its wrench and mass matrix
//! about `p`) and `solve` (straight-line 6x6 Householder QR and LDLᵀ), over
//! the tiny fixed-size helpers of `vector`.

mod ddm;
pub mod fk;
mod idm;
mod joint_idm;
pub mod leg;
mod platform;
mod robot;
mod solve;
pub mod standard;
pub mod vector;

pub use ddm::{Ddm, ddm, ddm_with};
pub use fk::{FkRates, FkStep};
pub use idm::{Idm, idm, idm_with};
pub use joint_idm::{JointIdm, joint_idm};
pub use leg::Leg;
pub use robot::Robot;

use crate::engine::Engine;
use crate::geometry::Geometry;
use crate::limits::{Check, ModelError};
use crate::numbers::{Number, Numbers};
pub use crate::scalar::Scalar;

/// What a model computes, over `S`, and the checks that decide whether its
/// numbers may be trusted (with their measures, in the model's order).
#[derive(Clone, Debug)]
pub struct Answer<O, S> {
    pub output: O,
    pub checks: Vec<(Check, S)>,
}

/// One model, described once: its name, what it takes and gives (structs
/// declared with [`numbers!`](crate::numbers!), whose blocks are its
/// `eval.md` keys), and its equations. The expansion into a graph, the
/// emitted function and structs, the interpreter, `eval`'s keys and the
/// tests' adapters all follow from this; adding a model is one
/// implementation of it.
pub trait Model: 'static {
    /// The generated function's name and `eval`'s subcommand: `idm`.
    const NAME: &'static str;
    /// The prefix of its structs' names: `Idm` for `IdmInput`, `IdmOutput`.
    const TYPES: &'static str;
    /// What the generated function computes, one sentence.
    const SUMMARY: &'static str;
    /// What it takes.
    type Input<T: Number>: Numbers<T> + Copy;
    /// What it gives.
    type Output<T: Number>: Numbers<T> + Copy;

    /// What `engine`, built for `geometry`, answers for this model at
    /// `input`.
    fn on(
        engine: &dyn Engine,
        geometry: &Geometry,
        input: &Self::Input<f64>,
    ) -> Result<Self::Output<f64>, ModelError>;

    /// The equations of `geometry` at `input`.
    fn equations<S: Scalar + Number>(
        geometry: &Geometry,
        input: &Self::Input<S>,
    ) -> Answer<Self::Output<S>, S>;
}
