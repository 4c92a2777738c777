//! `hexgen::Builder` (what a build.rs calls) on files it cannot use: each
//! error's message names the file, and for a refused geometry its line and
//! key; nothing is written unless every geometry was read.

use std::path::{Path, PathBuf};

use hexgen::Builder;
use hexgen::builder::BuildError;

fn sample() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../geometries/sample.toml")
}

/// A fresh directory for one test, under the target's temporary directory.
fn scratch(test: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("builder-errors-{test}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a scratch directory");
    dir
}

/// The files in `dir`, sorted.
fn files(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("readable")
        .map(|entry| entry.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// Compiles `sample.toml` then `bad` into `dir/out`: it must fail, write
/// nothing, and its message must contain every one of `parts`.
fn refused(dir: &Path, bad: &Path, parts: &[&str]) -> BuildError {
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    let error = Builder::new()
        .geometry(sample())
        .geometry(bad)
        .out_dir(&out)
        .compile()
        .expect_err("refused");
    let message = error.to_string();
    for part in parts {
        assert!(
            message.contains(part),
            "{message:?} should contain {part:?}"
        );
    }
    assert!(files(&out).is_empty(), "nothing written: {:?}", files(&out));
    assert!(
        std::error::Error::source(&error).is_some(),
        "the cause is kept"
    );
    error
}

#[test]
fn a_missing_file_is_named() {
    let dir = scratch("missing");
    let bad = dir.join("no_such.toml");
    let error = refused(
        &dir,
        &bad,
        &[&bad.display().to_string(), "cannot read the geometry file"],
    );
    assert!(matches!(error, BuildError::Geometry(_)), "{error:?}");
}

#[test]
fn a_directory_is_named() {
    let dir = scratch("directory");
    refused(
        &dir,
        &dir,
        &[&format!("{}: cannot read the geometry file", dir.display())],
    );
}

/// Tests run as root here, whom permission bits do not stop: a file that
/// is not UTF-8 is the unreadable file.
#[test]
fn a_file_that_is_not_utf8_is_named() {
    let dir = scratch("latin1");
    let bad = dir.join("latin1.toml");
    std::fs::write(&bad, b"name = \"caf\xe9\"\n").unwrap();
    refused(
        &dir,
        &bad,
        &[
            &bad.display().to_string(),
            "cannot read the geometry file",
            "UTF-8",
        ],
    );
}

#[test]
fn a_refused_key_is_named_with_its_file_and_line() {
    let dir = scratch("key");
    let text = std::fs::read_to_string(sample()).unwrap();
    let third = text
        .match_indices("[[legs]]")
        .nth(2)
        .expect("a third leg")
        .0;
    let end = text[third..].find("\n\n").expect("the leg's end") + third;
    let bad_text = format!("{}\n\n[legs.rod]\nmas = 1.2{}", &text[..end], &text[end..]);
    let line = bad_text.lines().position(|l| l == "mas = 1.2").unwrap() + 1;
    let bad = dir.join("misspelt.toml");
    std::fs::write(&bad, &bad_text).unwrap();
    let error = refused(
        &dir,
        &bad,
        &[
            &format!("{}:{line}: `legs[3].rod.mas`", bad.display()),
            "unknown key `mas`",
        ],
    );
    let BuildError::Geometry(refusal) = error else {
        panic!("a geometry refusal: {error:?}");
    };
    assert_eq!(refusal.key.as_deref(), Some("legs[3].rod.mas"));
    assert_eq!(refusal.line, Some(line));
    assert_eq!(refusal.origin, bad.display().to_string());
}

#[test]
fn an_output_directory_that_does_not_exist_is_named() {
    let dir = scratch("no-out");
    let out = dir.join("not/there");
    let error = Builder::new()
        .geometry(sample())
        .out_dir(&out)
        .compile()
        .expect_err("no directory to write to");
    let file = out.join("sample.rs");
    assert!(
        matches!(&error, BuildError::Write { path, .. } if *path == file),
        "{error:?}"
    );
    assert!(
        error
            .to_string()
            .starts_with(&format!("cannot write {}", file.display()))
    );
}

#[test]
fn an_unchanged_module_is_not_rewritten_and_a_changed_one_is() {
    let dir = scratch("unchanged");
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    let compile = || Builder::new().geometry(sample()).out_dir(&out).compile();
    compile().expect("the sample compiles");
    let file = out.join("sample.rs");
    let written = std::fs::metadata(&file).unwrap().modified().unwrap();
    // A second run over the same geometry leaves the file as it was.
    std::thread::sleep(std::time::Duration::from_millis(20));
    compile().expect("the sample compiles again");
    let again = std::fs::metadata(&file).unwrap().modified().unwrap();
    assert_eq!(written, again, "an identical module is not written again");
    // Different bytes are written.
    std::fs::write(&file, "stale").unwrap();
    compile().expect("the sample compiles a third time");
    let code = std::fs::read_to_string(&file).unwrap();
    assert!(code.starts_with("// @generated by hexgen"), "{code:.60}");
}

#[test]
fn generate_hands_back_the_code_compile_writes() {
    let dir = scratch("generate");
    let builder = Builder::new().geometry(sample()).out_dir(&dir);
    let modules = builder.generate().expect("the sample generates");
    let names: Vec<&str> = modules.iter().map(|(name, _)| name.as_str()).collect();
    assert_eq!(names, ["sample"]);
    assert!(files(&dir).is_empty(), "generate writes nothing");
    builder.compile().expect("the sample compiles");
    let written = std::fs::read_to_string(dir.join("sample.rs")).unwrap();
    assert_eq!(written, modules[0].1);
}
