//! `hexapod!("geometry.toml")`: the models of a geometry file, generated at compile time.
//!
//! ```ignore
//! hexgen_macros::hexapod!("geometries/sample.toml"); // pub mod sample { … }
//! hexgen_macros::hexapod!("geometries/sample.toml", math = std);
//! hexgen_macros::hexapod!("geometries/sample.toml", precision = f32); // idm_f32, ddm_f32 only
//! ```
//!
//! The path is relative to the calling crate's `CARGO_MANIFEST_DIR`; with the
//! default `math = libm` that crate depends on `libm`. A refused geometry is
//! a compile error naming its file, line and key. The work is
//! [`hexgen::macro_support::hexapod`].

use std::path::PathBuf;

/// The module of the geometry file's models (see the crate doc).
#[proc_macro]
pub fn hexapod(input: proc_macro::TokenStream) -> proc_macro::TokenStream {
    let manifest_dir = std::env::var_os("CARGO_MANIFEST_DIR").map(PathBuf::from);
    hexgen::macro_support::hexapod(input.into(), manifest_dir.as_deref()).into()
}
