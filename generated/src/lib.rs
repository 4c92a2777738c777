//! The generated models of the example hexapods: what a firmware crate
//! looks like.
//!
//! `build.rs` runs `hexgen::Builder` on `geometries/sample.toml`,
//! `geometries/asymmetric.toml`, `geometries/sample-payload.toml` (the
//! sample carrying a payload, the plant of the closed-loop simulation),
//! `geometries/rotary.toml` and `geometries/hexaglide.toml` (the leg kinds
//! of `docs/legs.md`); each becomes `$OUT_DIR/<name>.rs`, one
//! `pub mod` that this file includes; [`controller::sample`] is the same
//! geometry with only what a controller reads (`hexgen::Builder::outputs`),
//! [`batch::sample`] the same with the batch functions too
//! (`hexgen::Builder::batch`: `idm_batch`, two states per call, four over f32), and
//! `regressor::sample` and `regressor::rotary` with their base regressors
//! (`hexgen::Builder::regressor`; with the feature `regressor`).
//! The crate is `no_std` without
//! `alloc`: it needs only `core` and `libm` (square roots, `atan2`,
//! `asin`), so the same code runs on a microcontroller.
//!
//! ```
//! use hexgen_generated::sample::{IdmInput, idm};
//!
//! let input = IdmInput {
//!     position: [0.0, 0.0, 0.6],
//!     rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
//!     ..IdmInput::default()
//! };
//! let out = idm(&input).expect("the platform at rest, 0.6 m up, is in the workspace");
//! let weight: f64 = out.forces.iter().sum();
//! assert!(weight > 0.0, "the legs push the platform up");
//! ```
#![no_std]

include!(concat!(env!("OUT_DIR"), "/sample.rs"));
include!(concat!(env!("OUT_DIR"), "/asymmetric.rs"));
include!(concat!(env!("OUT_DIR"), "/sample_payload.rs"));
include!(concat!(env!("OUT_DIR"), "/rotary.rs"));
include!(concat!(env!("OUT_DIR"), "/hexaglide.rs"));

/// The sample's models with only what a controller reads: the IDM computes
/// the forces alone (no joint angles, no spherical forces), the DDM the
/// platform's acceleration alone (no joint accelerations).
pub mod controller {
    include!(concat!(env!("OUT_DIR"), "/controller/sample.rs"));
}

/// The sample's and the rotary's models with their base regressors
/// (`hexgen::Builder::regressor`: `regressor`, `regressor_f32`); with the
/// feature `regressor`.
#[cfg(feature = "regressor")]
pub mod regressor {
    include!(concat!(env!("OUT_DIR"), "/regressor/sample.rs"));
    include!(concat!(env!("OUT_DIR"), "/regressor/rotary.rs"));
}

/// The sample's models with their batch functions: `idm_batch`,
/// `ddm_batch` on two states per call (and `_f32` on four).
pub mod batch {
    include!(concat!(env!("OUT_DIR"), "/batch/sample.rs"));
}
