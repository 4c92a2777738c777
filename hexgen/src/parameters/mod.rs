//! The dynamic parameters (`identify.md`): the standard ones, the base ones the forces determine, and their estimation from measured forces.
//!
//! The IDM is linear in the standard parameters, `Γ = W(X, v, v̇) χ`; the
//! reference computes `W` ([`Reference::regressor`](crate::reference::Reference::regressor)),
//! [`base`] finds the combinations `χ_b` that the forces determine
//! (`W χ = W_b χ_b`), and [`identify`] estimates them by weighted least
//! squares. A set of base parameters belongs to one kinematics: its
//! [`fingerprint`].

mod base;
mod consistency;
mod file;
mod fingerprint;
mod identify;
mod models;
mod standard;

pub use base::{
    Base, BaseError, RANK_TOLERANCE, SEED, STATES, combination_name, stacked_regressor,
};
pub use consistency::{
    Consistency, Found, MAX_ITERATIONS, SIGMAS, consistency, possible, search, search_within,
    witness,
};
pub use file::{Entry, Identification, ParametersFile};
pub use fingerprint::fingerprint;
pub use identify::{Estimate, IdentifyError, MAX_CONDITION, Measurement, identify};
pub use models::{Regressor, WithParameters};
pub use standard::{
    BODY_PARAMETERS, COUNT, Inertial, LEG_PARAMETERS, LegParameters, PER_LEG, Standard, names,
};
