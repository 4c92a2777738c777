//! Generates the example hexapods' models into `$OUT_DIR`.

use std::path::Path;

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    hexgen::Builder::new()
        .geometry(root.join("geometries/sample.toml"))
        .geometry(root.join("geometries/asymmetric.toml"))
        .geometry(root.join("geometries/sample-payload.toml"))
        .geometry(root.join("geometries/rotary.toml"))
        .geometry(root.join("geometries/hexaglide.toml"))
        .compile()
        .unwrap_or_else(|error| panic!("{error}"));
}
