//! `hexapod!` under trybuild: a refused geometry fails to compile with the
//! refusal (file, line, key) as the error, and so does a file that cannot be
//! read (missing, a directory, not UTF-8); `math = std` compiles and runs.
//!
//! trybuild builds the cases in its own project,
//! `<target>/tests/trybuild/hexgen-macros/`, which is then the callers'
//! `CARGO_MANIFEST_DIR`: the geometry files the cases name (`ui/…`) are
//! copied there first. The test lives in this crate, not in `tests/`, so
//! that trybuild's project builds only the macro's dependencies.

use std::path::{Path, PathBuf};

/// trybuild's project directory for this crate.
fn trybuild_project() -> PathBuf {
    let target = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .parent()
        .expect("CARGO_TARGET_TMPDIR is <target>/tmp");
    target.join("tests/trybuild/hexgen-macros")
}

#[test]
fn the_macro_refuses_a_bad_geometry_at_compile_time() {
    let ui = trybuild_project().join("ui");
    std::fs::create_dir_all(&ui).expect("trybuild's project directory");
    let here = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests");
    for (from, to) in [
        (here.join("ui/bad_geometry.toml"), "bad_geometry.toml"),
        (here.join("ui/unknown_key.toml"), "unknown_key.toml"),
        (here.join("../../geometries/sample.toml"), "sample.toml"),
    ] {
        std::fs::copy(&from, ui.join(to)).unwrap_or_else(|e| panic!("{}: {e}", from.display()));
    }
    // Written here rather than kept in the repository: Latin-1, not UTF-8.
    std::fs::write(ui.join("not_utf8.toml"), b"name = \"caf\xe9\"\n").expect("written");
    let _ = std::fs::remove_file(ui.join("no_such_geometry.toml"));
    let cases = trybuild::TestCases::new();
    cases.compile_fail("tests/ui/bad_geometry.rs");
    cases.compile_fail("tests/ui/unknown_key.rs");
    cases.compile_fail("tests/ui/missing_geometry.rs");
    cases.compile_fail("tests/ui/directory_geometry.rs");
    cases.compile_fail("tests/ui/not_utf8_geometry.rs");
    cases.pass("tests/ui/std_math.rs");
}
