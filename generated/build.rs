//! Generates the example hexapods' models into `$OUT_DIR`.

use std::path::Path;

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    // The examples, with the joint-space IDM and run-time parameters (the
    // payload variant, which only `simulate`'s tests use, without).
    hexgen::Builder::new()
        .geometry(root.join("geometries/sample.toml"))
        .geometry(root.join("geometries/asymmetric.toml"))
        .geometry(root.join("geometries/rotary.toml"))
        .geometry(root.join("geometries/hexaglide.toml"))
        .joint_idm(true)
        .parameters(true)
        .compile()
        .unwrap_or_else(|error| panic!("{error}"));
    hexgen::Builder::new()
        .geometry(root.join("geometries/sample-payload.toml"))
        .compile()
        .unwrap_or_else(|error| panic!("{error}"));
    // What a controller reads: the IDM's forces, the DDM's platform
    // acceleration, and on actuator sensors the joint-space IDM's forces.
    let controller =
        Path::new(&std::env::var_os("OUT_DIR").expect("set by Cargo")).join("controller");
    std::fs::create_dir_all(&controller).unwrap_or_else(|error| panic!("{error}"));
    hexgen::Builder::new()
        .geometry(root.join("geometries/sample.toml"))
        .outputs("idm", &["forces"])
        .outputs("ddm", &["acceleration", "angular_acceleration"])
        .joint_idm(true)
        .outputs("joint_idm", &["forces"])
        .out_dir(controller)
        .compile()
        .unwrap_or_else(|error| panic!("{error}"));
    // With the feature `regressor`, the base regressor, on one leg kind of
    // each family: the sample's U-P-S legs and the rotary's chains.
    if std::env::var_os("CARGO_FEATURE_REGRESSOR").is_some() {
        let regressor =
            Path::new(&std::env::var_os("OUT_DIR").expect("set by Cargo")).join("regressor");
        std::fs::create_dir_all(&regressor).unwrap_or_else(|error| panic!("{error}"));
        hexgen::Builder::new()
            .geometry(root.join("geometries/sample.toml"))
            .geometry(root.join("geometries/rotary.toml"))
            .regressor(true)
            .out_dir(regressor)
            .compile()
            .unwrap_or_else(|error| panic!("{error}"));
    }
    // Several states per call: every function, and `idm_batch`, `ddm_batch`, ….
    let batch = Path::new(&std::env::var_os("OUT_DIR").expect("set by Cargo")).join("batch");
    std::fs::create_dir_all(&batch).unwrap_or_else(|error| panic!("{error}"));
    hexgen::Builder::new()
        .geometry(root.join("geometries/sample.toml"))
        .batch(true)
        .out_dir(batch)
        .compile()
        .unwrap_or_else(|error| panic!("{error}"));
}
