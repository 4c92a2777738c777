//! The generated models of the example hexapods: what a firmware crate
//! looks like.
//!
//! `build.rs` runs `hexgen::Builder` on `geometries/sample.toml`,
//! `geometries/asymmetric.toml` and `geometries/sample-payload.toml` (the
//! sample carrying a payload, the plant of the closed-loop simulation); each
//! becomes `$OUT_DIR/<name>.rs`, one
//! `pub mod` that this file includes. The crate is `no_std` without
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
