//! The Khalil-Guegan equations of one geometry, written once over [`Scalar`].

mod scalar;

pub use scalar::Scalar;
