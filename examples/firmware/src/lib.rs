//! A firmware-shaped use of hexgen: the f32 forward kinematics and inverse
//! dynamic model of `geometries/sample.toml` in a fixed-rate control step,
//! with no `std`, no `alloc` and no allocator.
//!
//! [`sample`] is `hexgen_macros::hexapod!`'s expansion of the geometry at
//! compile time (math from `libm`, itself `no_std`); [`STATES`] is a
//! setpoint table computed by `const fn`s into flash; [`Controller`] is the
//! state a timer interrupt owns, and [`Controller::control_step`] the call
//! it makes each tick: it reads the legs' [`Encoders`] (simulated), finds
//! the pose by the FK from the previous sample's, and runs the IDM there. The `firmware-host` binary (feature `host-image`)
//! links all of it into a freestanding image; see `README.md`.
#![no_std]

hexgen_macros::hexapod!("../../geometries/sample.toml");

mod controller;
mod sensors;
mod trajectory;

pub use controller::{Controller, MAX_CONSECUTIVE_FAULTS};
pub use sensors::Encoders;
pub use trajectory::{FREQUENCY, HEIGHT, RADIUS, SAMPLES, STATES, YAW};
