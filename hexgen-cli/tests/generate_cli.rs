//! `hexgen generate` as a user runs it: the module on stdout or in a file,
//! the same bytes from every run, a refused geometry on stderr with exit 2.

use std::path::{Path, PathBuf};
use std::process::Command;

use hexgen::Geometry;
use hexgen::emit::{self, Math, Options};

const BIN: &str = env!("CARGO_BIN_EXE_hexgen");

fn geometry(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../geometries")
        .join(format!("{name}.toml"))
}

fn generate(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(BIN)
        .arg("generate")
        .args(args)
        .output()
        .expect("the hexgen binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8(out.stdout).expect("UTF-8 code"),
        String::from_utf8(out.stderr).expect("UTF-8 messages"),
    )
}

#[test]
fn stdout_is_the_rendered_module_and_every_run_is_byte_identical() {
    for name in ["sample", "asymmetric"] {
        let path = geometry(name);
        let shown = path.display().to_string();
        let (code, first, stderr) = generate(&[&shown]);
        assert_eq!(code, 0, "{stderr}");
        // Another process: other hash-map keys, the same bytes.
        let (_, second, _) = generate(&[&shown]);
        assert!(first == second, "{name}: two runs differ");
        let options = Options {
            source: Some(shown.clone()),
            ..Options::default()
        };
        let geometry = Geometry::from_path(&path).expect("valid");
        assert!(
            first == emit::render(&geometry, &options),
            "{name}: not emit::render's"
        );
        assert!(first.contains(&format!("pub mod {name} {{")));
    }
}

#[test]
fn output_file_and_math_std() {
    let dir = std::env::temp_dir().join(format!("hexgen-generate-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    let file = dir.join("sample.rs");
    let path = geometry("sample").display().to_string();
    let out = file.display().to_string();
    let (code, stdout, stderr) = generate(&[&path, "-o", &out, "--math", "std"]);
    assert_eq!((code, stdout.as_str()), (0, ""), "{stderr}");
    let written = std::fs::read_to_string(&file).expect("written");
    let options = Options {
        math: Math::Std,
        source: Some(path),
        ..Options::default()
    };
    let geometry = Geometry::from_path(geometry("sample")).expect("valid");
    let (rendered, cost) = emit::render_with_cost(&geometry, &options);
    assert!(written == rendered);
    assert!(!written.contains("libm"));
    // The summary says where the code went and what it costs.
    assert!(
        stderr.starts_with(&format!(
            "wrote {out}: module `sample`, {} lines",
            written.lines().count()
        )),
        "{stderr}"
    );
    let idm = format!(
        "idm  {:>5} operations per call",
        cost.of("idm").unwrap().operations()
    );
    let ddm = format!(
        "ddm  {:>5} operations per call",
        cost.of("ddm").unwrap().operations()
    );
    assert!(stderr.contains(&idm) && stderr.contains(&ddm), "{stderr}");
    // No libm in the code, none in the hint.
    assert!(!stderr.contains("libm"), "{stderr}");
    std::fs::remove_dir_all(&dir).expect("cleaned up");
}

/// A unique directory under the system's temp dir, not yet created.
fn scratch(name: &str) -> PathBuf {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    std::env::temp_dir().join(format!("hexgen-{name}-{}-{nanos}", std::process::id()))
}

/// The file goes into a folder that does not exist yet (a fresh clone's
/// `target/` when CARGO_TARGET_DIR is elsewhere), and the hint names it by
/// an absolute path that `include!` resolves from any file, with libm.
#[test]
fn a_missing_folder_is_created_and_the_include_hint_works_from_anywhere() {
    let dir = scratch("generate-folder");
    let file = dir.join("not/yet/sample.rs");
    let path = geometry("sample").display().to_string();
    let (code, _, stderr) = generate(&[&path, "-o", &file.display().to_string()]);
    assert_eq!(code, 0, "{stderr}");
    let written = std::fs::read_to_string(&file).expect("written");
    assert!(written.contains("::libm::"));
    let absolute = std::fs::canonicalize(&file).expect("exists");
    assert!(absolute.is_absolute());
    let hint = format!(
        "include it from any file with `include!({:?});` (the crate needs `libm = \"0.2\"` in its [dependencies])\n",
        absolute.display().to_string()
    );
    assert!(stderr.ends_with(&hint), "{stderr}");
    std::fs::remove_dir_all(&dir).expect("cleaned up");
}

/// The hint names every crate the code uses: `wide` with the batch
/// functions, and not `libm` with std math.
#[test]
fn the_include_hint_names_the_crates_the_code_needs() {
    let dir = scratch("generate-needs");
    let file = dir.join("sample.rs").display().to_string();
    let path = geometry("sample").display().to_string();
    let hint = |args: &[&str]| {
        let (code, _, stderr) = generate(&[&[path.as_str(), "-o", &file], args].concat());
        assert_eq!(code, 0, "{stderr}");
        let last = stderr.lines().last().unwrap_or_default().to_string();
        last.split_once(");`")
            .map(|(_, hint)| hint.to_string())
            .unwrap_or(last)
    };
    assert_eq!(
        hint(&["--batch"]),
        " (the crate needs `libm = \"0.2\"` and `wide = { version = \"1.7\", default-features = false }` in its [dependencies])"
    );
    assert_eq!(
        hint(&["--batch", "--math", "std"]),
        " (the crate needs `wide = { version = \"1.7\", default-features = false }` in its [dependencies])"
    );
    assert_eq!(hint(&["--math", "std"]), "");
    std::fs::remove_dir_all(&dir).expect("cleaned up");
}

#[test]
fn a_refused_geometry_exits_2_with_the_reason_on_stderr() {
    let dir = std::env::temp_dir().join(format!("hexgen-generate-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "name = \"bad\"\ngravity = [0.0, -9.81]\n").expect("written");
    let (code, stdout, stderr) = generate(&[&bad.display().to_string()]);
    std::fs::remove_dir_all(&dir).expect("cleaned up");
    assert_eq!(code, 2);
    assert_eq!(stdout, "");
    assert!(stderr.contains("bad.toml:2: `gravity`"), "{stderr}");
    let (code, stdout, _) = generate(&["/no/such/geometry.toml"]);
    assert_eq!((code, stdout.as_str()), (2, ""));
}

/// A mass whose products overflow f64 is refused where it is written, by
/// `generate` and by `check` alike (`check` once said "valid", then failed).
#[test]
fn a_mass_the_models_cannot_compute_is_refused_by_generate_and_check() {
    let dir = std::env::temp_dir().join(format!("hexgen-generate-huge-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    let sample = std::fs::read_to_string(geometry("sample")).expect("sample");
    assert_eq!(sample.matches("mass = 15.0").count(), 1);
    let huge = dir.join("huge.toml");
    let text = sample.replace("mass = 15.0", "mass = 1.7976931348623157e308");
    std::fs::write(&huge, &text).expect("written");
    let line = text
        .lines()
        .position(|l| l.contains("e308"))
        .expect("the mass")
        + 1;
    let path = huge.display().to_string();
    let (code, stdout, stderr) = generate(&[&path]);
    let check = Command::new(BIN)
        .args(["check", &path])
        .output()
        .expect("the hexgen binary runs");
    std::fs::remove_dir_all(&dir).expect("cleaned up");
    assert_eq!((code, stdout.as_str()), (2, ""), "{stderr}");
    let at =
        format!("huge.toml:{line}: `platform.mass`: 1.7976931348623157e308 is out of the range");
    assert!(stderr.contains(&at), "{stderr}");
    assert_eq!(check.status.code(), Some(2));
    assert!(check.stdout.is_empty(), "check printed a summary");
    let check_stderr = String::from_utf8(check.stderr).expect("UTF-8 messages");
    assert!(check_stderr.contains(&at), "{check_stderr}");
}

#[test]
fn outputs_on_demand_are_emit_s_and_a_bad_name_exits_2() {
    let path = geometry("sample");
    let shown = path.display().to_string();
    let (code, printed, stderr) = generate(&[
        &shown,
        "--outputs",
        "idm=forces",
        "--outputs",
        "ddm=acceleration,angular_acceleration",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let outputs = emit::Outputs::all()
        .keep("idm", &["forces"])
        .and_then(|o| o.keep("ddm", &["acceleration", "angular_acceleration"]))
        .expect("known names");
    let options = Options {
        source: Some(shown.clone()),
        outputs,
        ..Options::default()
    };
    let geometry = Geometry::from_path(&path).expect("valid");
    assert!(
        printed == emit::render(&geometry, &options),
        "not emit::render's"
    );
    assert!(printed != emit::render(&geometry, &Options::default()));
    for (bad, says) in [
        (
            "idm=force",
            "model `idm` has no output `force`: its outputs are forces, ",
        ),
        ("idn=forces", "no model `idn`: the models are idm, ddm"),
        ("idm", "`idm` is not MODEL=OUTPUT[,OUTPUT…]"),
    ] {
        let (code, printed, stderr) = generate(&[&shown, "--outputs", bad]);
        assert_eq!(code, 2, "{bad}: {stderr}");
        assert!(printed.is_empty(), "{bad}: nothing on stdout");
        assert!(stderr.contains(says), "{bad}: {stderr}");
    }
}

/// `--joint-idm` is `Options::joint_idm`: emit's module with the
/// joint-space IDM, only its forces with `--outputs joint_idm=forces`.
#[test]
fn joint_idm_is_opt_in() {
    let path = geometry("sample");
    let shown = path.display().to_string();
    let geometry = Geometry::from_path(&path).expect("valid");
    let (code, printed, stderr) = generate(&[&shown, "--joint-idm"]);
    assert_eq!(code, 0, "{stderr}");
    let options = Options {
        source: Some(shown.clone()),
        joint_idm: true,
        ..Options::default()
    };
    assert!(
        printed == emit::render(&geometry, &options),
        "not emit::render's"
    );
    assert!(printed.contains("pub fn joint_idm("), "the joint-space IDM");
    let (_, plain, _) = generate(&[&shown]);
    assert!(!plain.contains("fn joint_idm"), "opt-in");
    let (code, forces_only, stderr) =
        generate(&[&shown, "--joint-idm", "--outputs", "joint_idm=forces"]);
    assert_eq!(code, 0, "{stderr}");
    let output = forces_only
        .split("pub struct JointIdmOutput")
        .nth(1)
        .and_then(|rest| rest.split("pub struct").next())
        .expect("the joint IDM's output struct");
    assert!(
        output.contains("pub forces") && !output.contains("pub velocity"),
        "{output}"
    );
    // Its outputs without it would choose nothing: refused, not ignored.
    let (code, printed, stderr) = generate(&[&shown, "--outputs", "joint_idm=forces"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(printed.is_empty());
    assert!(stderr.contains("model `joint_idm` is opt-in"), "{stderr}");
}
