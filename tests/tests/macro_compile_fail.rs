//! `hexapod!` under trybuild: a refused geometry fails to compile with the
//! refusal (file, line, key) as the error, and so does a file that cannot be
//! read (missing, a directory, not UTF-8); `math = std` compiles and runs.
//!
//! trybuild builds the cases in its own project,
//! `<target>/tests/trybuild/hexgen-tests/`, which is then the callers'
//! `CARGO_MANIFEST_DIR`: the geometry files the cases name (`ui/…`) are
//! copied there first.

use std::path::{Path, PathBuf};

use hexgen_tests::geometry_path;

/// trybuild's project directory for this crate.
fn trybuild_project() -> PathBuf {
    let target = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .parent()
        .expect("CARGO_TARGET_TMPDIR is <target>/tmp");
    target.join("tests/trybuild/hexgen-tests")
}

#[test]
fn the_macro_refuses_a_bad_geometry_at_compile_time() {
    let ui = trybuild_project().join("ui");
    std::fs::create_dir_all(&ui).expect("trybuild's project directory");
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    for (from, to) in [
        (here.join("ui/bad_geometry.toml"), "bad_geometry.toml"),
        (here.join("ui/unknown_key.toml"), "unknown_key.toml"),
        (geometry_path("sample"), "sample.toml"),
    ] {
        std::fs::copy(&from, ui.join(to)).unwrap_or_else(|e| panic!("{}: {e}", from.display()));
    }
    // Written here rather than kept in the repository: Latin-1, not UTF-8.
    std::fs::write(ui.join("not_utf8.toml"), b"name = \"caf\xe9\"\n").expect("written");
    let _ = std::fs::remove_file(ui.join("no_such_geometry.toml"));
    let cases = trybuild::TestCases::new();
    cases.compile_fail("ui/bad_geometry.rs");
    cases.compile_fail("ui/unknown_key.rs");
    cases.compile_fail("ui/missing_geometry.rs");
    cases.compile_fail("ui/directory_geometry.rs");
    cases.compile_fail("ui/not_utf8_geometry.rs");
    cases.pass("ui/std_math.rs");
}
