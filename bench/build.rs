//! The sample's models with `math = std`, which `hexgen-generated` (a
//! `no_std` crate) cannot hold: `$OUT_DIR/std/sample.rs`.

use std::path::Path;

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let out = Path::new(&std::env::var_os("OUT_DIR").expect("set by Cargo")).join("std");
    std::fs::create_dir_all(&out).unwrap_or_else(|error| panic!("{error}"));
    hexgen::Builder::new()
        .geometry(root.join("geometries/sample.toml"))
        .math(hexgen::emit::Math::Std)
        .out_dir(out)
        .compile()
        .unwrap_or_else(|error| panic!("{error}"));
}
