//! `hexgen eval` as a user runs it: the contract of `eval.md`.

use std::io::{BufRead, BufReader, Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::mpsc;
use std::time::Duration;

use hexgen::Engine;
use hexgen::reference::Reference;
use hexgen::state::{FkInput, FkOutput, IdmInput};
use serde_json::Value;

const BIN: &str = env!("CARGO_BIN_EXE_hexgen");

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn geometry(name: &str) -> PathBuf {
    root().join("geometries").join(format!("{name}.toml"))
}

fn golden(name: &str, model: &str, end: &str) -> String {
    let path = root()
        .join("tests/golden")
        .join(format!("{name}.{model}.{end}.jsonl"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// What a run of the command gave.
struct Run {
    code: i32,
    stdout: String,
    stderr: String,
}

impl Run {
    fn lines(&self) -> Vec<Value> {
        self.stdout
            .lines()
            .map(|line| serde_json::from_str(line).expect("every output line is JSON"))
            .collect()
    }
}

fn run(args: &[&str], stdin: &str) -> Run {
    let mut child = Command::new(BIN)
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the hexgen binary runs");
    let mut input = child.stdin.take().unwrap();
    let stdin = stdin.to_string();
    // Write from a thread: the command answers as it reads, so a large
    // input would otherwise fill both pipes and deadlock.
    let writer = std::thread::spawn(move || {
        let _ = input.write_all(stdin.as_bytes());
    });
    let output = child.wait_with_output().unwrap();
    writer.join().unwrap();
    Run {
        code: output.status.code().expect("exited, not killed"),
        stdout: String::from_utf8(output.stdout).unwrap(),
        stderr: String::from_utf8(output.stderr).unwrap(),
    }
}

fn eval(model: &str, geometry: &Path, stdin: &str) -> Run {
    run(&["eval", model, geometry.to_str().unwrap()], stdin)
}

/// A geometry file derived from `sample.toml` by text replacements, written
/// under the target's temporary directory.
fn variant(name: &str, replacements: &[(&str, &str)]) -> PathBuf {
    let mut text = std::fs::read_to_string(geometry("sample")).unwrap();
    for (from, to) in replacements {
        assert!(text.contains(from), "sample.toml has {from:?}");
        text = text.replace(from, to);
    }
    let path = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    path
}

fn numbers(value: &Value) -> Vec<f64> {
    match value {
        Value::Number(n) => vec![n.as_f64().unwrap()],
        Value::Array(items) => items.iter().flat_map(numbers).collect(),
        other => panic!("not numbers: {other}"),
    }
}

/// `max |actual − expected| ≤ tol · max |expected|` over one output array.
fn assert_close(what: &str, actual: &Value, expected: &Value, tol: f64) {
    let (a, e) = (numbers(actual), numbers(expected));
    assert_eq!(a.len(), e.len(), "{what}: lengths differ");
    let scale = e.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let worst = a
        .iter()
        .zip(&e)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    assert!(
        worst <= tol * scale,
        "{what}: {worst:e} > {tol:e} x {scale:e}"
    );
}

/// One IDM input line, as JSON, from the golden file.
fn golden_idm_line(k: usize) -> Value {
    let text = golden("sample", "idm", "in");
    serde_json::from_str(text.lines().nth(k).unwrap()).unwrap()
}

fn error_of(value: &Value) -> &str {
    value
        .get("error")
        .and_then(Value::as_str)
        .unwrap_or_else(|| panic!("an error line, got {value}"))
}

#[test]
fn golden_inputs_reproduce_the_golden_outputs() {
    for (name, engine) in [
        ("sample", "reference"),
        ("asymmetric", "reference"),
        ("sample", "symbolic"),
        ("asymmetric", "symbolic"),
    ] {
        for (model, keys) in [
            (
                "idm",
                &[
                    "forces",
                    "joint_positions",
                    "joint_velocities",
                    "joint_accelerations",
                    "spherical_forces",
                ][..],
            ),
            (
                "ddm",
                &[
                    "acceleration",
                    "angular_acceleration",
                    "joint_accelerations",
                ][..],
            ),
        ] {
            let path = geometry(name);
            let args = ["eval", model, path.to_str().unwrap(), "--engine", engine];
            let result = run(&args, &golden(name, model, "in"));
            assert_eq!(
                result.code, 0,
                "{name}.{model} ({engine}): {}",
                result.stderr
            );
            let expected: Vec<Value> = golden(name, model, "out")
                .lines()
                .map(|line| serde_json::from_str(line).unwrap())
                .collect();
            let actual = result.lines();
            assert_eq!(actual.len(), 200);
            assert_eq!(expected.len(), 200);
            for (line, (a, e)) in actual.iter().zip(&expected).enumerate() {
                let object = a.as_object().unwrap();
                assert_eq!(
                    object.len(),
                    keys.len(),
                    "{name}.{model}: exactly the keys of eval.md"
                );
                for key in keys {
                    let what = format!("{name}.{model} line {} {key}", line + 1);
                    assert_close(&what, &a[key], &e[key], 1e-9);
                }
            }
        }
    }
}

#[test]
fn output_numbers_read_back_to_the_very_f64_the_reference_computed() {
    let reference = Reference::new(hexgen::Geometry::from_path(geometry("asymmetric")).unwrap());
    let text = golden("asymmetric", "idm", "in");
    let result = eval("idm", &geometry("asymmetric"), &text);
    for (input, output) in text.lines().zip(result.stdout.lines()) {
        let input: IdmInput = serde_json::from_str(input).unwrap();
        let expected = reference.idm(&input).unwrap();
        let parsed: hexgen::state::IdmOutput = serde_json::from_str(output).unwrap();
        // Exact both ways: serde_json writes the shortest exact form, and
        // reads exactly with its `float_roundtrip` feature.
        assert_eq!(parsed, expected, "bit for bit");
    }
}

#[test]
fn every_bad_line_gets_its_reason_and_the_others_are_still_answered() {
    let good = golden_idm_line(0);
    let with = |key: &str, value: &str| {
        let mut line = good.clone();
        line[key] = Value::Null;
        serde_json::to_string(&line)
            .unwrap()
            .replace(&format!("\"{key}\":null"), &format!("\"{key}\":{value}"))
    };
    let without = |key: &str| {
        let mut line = good.clone();
        line.as_object_mut().unwrap().remove(key);
        line.to_string()
    };
    let home_rotation = "[[1,0,0],[0,1,0],[0,0,1]]";
    let cases: Vec<(String, &str)> = vec![
        (String::new(), "blank line"),
        ("   \t".into(), "blank line"),
        ("{".into(), "invalid JSON"),
        ("not json".into(), "invalid JSON"),
        (format!("{good} trailing"), "invalid JSON"),
        ("[1, 2, 3]".into(), "not a JSON object"),
        ("42".into(), "not a JSON object"),
        (without("velocity"), "missing key \"velocity\""),
        (
            without("angular_acceleration"),
            "missing key \"angular_acceleration\"",
        ),
        ("{}".into(), "missing keys \"position\", \"rotation\""),
        (
            with("position", "[0, 0, 1e999]"),
            "non-finite number in position",
        ),
        (
            with("rotation", "[[1,0,0],[0,-1e999,0],[0,0,1]]"),
            "non-finite number in rotation",
        ),
        (
            with("angular_velocity", "[0, 0, -2e308]"),
            "non-finite number in angular_velocity",
        ),
        (
            with("velocity", "[0, 0]"),
            "\"velocity\" must be an array of 3 numbers",
        ),
        (
            with("velocity", "[0, 0, 0, 0]"),
            "\"velocity\" must be an array of 3 numbers",
        ),
        (
            with("acceleration", "\"fast\""),
            "\"acceleration\" must be an array of 3 numbers",
        ),
        (
            with("acceleration", "[0, null, 0]"),
            "\"acceleration\" must be an array of 3 numbers",
        ),
        (
            with("rotation", "[[1,0,0],[0,1,0]]"),
            "\"rotation\" must be 3 rows of 3 numbers",
        ),
        (
            with("rotation", "[1,0,0,0,1,0,0,0,1]"),
            "\"rotation\" must be 3 rows of 3 numbers",
        ),
        (
            format!("{{\"position\": [0,0,0.6], {}", &good.to_string()[1..]),
            "duplicate key \"position\"",
        ),
        (
            with("rotation", "[[1.00000001,0,0],[0,1,0],[0,0,1]]"),
            "rotation is not a rotation",
        ),
        (
            with("rotation", "[[1,0,0],[0,1,0],[0,0,-1]]"),
            "rotation is not a rotation",
        ),
        (
            with("position", "[0, 0, 1.2]").replace(&good["rotation"].to_string(), home_rotation),
            "legs 1, 2, 3, 4, 5, 6 outside their strokes: leg 1 at 1.245",
        ),
    ];
    let mut stdin = String::new();
    for (line, _) in &cases {
        stdin.push_str(line);
        stdin.push('\n');
        stdin.push_str(&good.to_string()); // a good line between every bad one
        stdin.push('\n');
    }
    let result = eval("idm", &geometry("sample"), &stdin);
    assert_eq!(result.code, 1, "an error line makes the status 1");
    let lines = result.lines();
    assert_eq!(
        lines.len(),
        2 * cases.len(),
        "one output line per input line"
    );
    for (k, (line, reason)) in cases.iter().enumerate() {
        let message = error_of(&lines[2 * k]);
        assert!(
            message.contains(reason),
            "{line:?}: {message:?} should say {reason:?}"
        );
        assert!(
            lines[2 * k + 1].get("forces").is_some(),
            "the next good line is answered"
        );
    }
}

#[test]
fn singular_configurations_are_refused_per_line() {
    let rest = |position: [f64; 3]| {
        serde_json::json!({
            "position": position, "rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
            "velocity": [0, 0, 0], "angular_velocity": [0, 0, 0],
            "acceleration": [0, 0, 0], "angular_acceleration": [0, 0, 0],
            "forces": [1, 1, 1, 1, 1, 1]
        })
        .to_string()
    };
    // Leg 1's first U-joint axis vertical, and a pose where leg 1 is vertical.
    let vertical_axis = variant(
        "vertical_u_axis",
        &[(
            "platform = [0.192836, -0.229813, 0.0]",
            "platform = [0.192836, -0.229813, 0.0]\nu_axis = [0.0, 0.0, 1.0]",
        )],
    );
    let upright = rest([0.492404 - 0.192836, -0.086824 + 0.229813, 0.6]);
    for model in ["idm", "ddm"] {
        let result = eval(
            model,
            &vertical_axis,
            &format!("{}\n{upright}\n", rest([0.0, 0.0, 0.6])),
        );
        assert_eq!(result.code, 1, "{}", result.stderr);
        let lines = result.lines();
        assert!(
            lines[0].get("error").is_none(),
            "home is regular: {}",
            lines[0]
        );
        assert!(
            error_of(&lines[1]).contains("leg 1 U joint singular"),
            "{}",
            lines[1]
        );
    }

    // The torsion singularity of a semi-regular hexapod: the platform turned
    // by 90 degrees about the vertical (on a variant whose stroke lets the
    // legs get there), where no axial forces balance a moment about z.
    let wide = variant(
        "wide_stroke",
        &[("stroke = [0.50, 0.90]", "stroke = [0.10, 3.00]")],
    );
    let yaw = std::f64::consts::FRAC_PI_2;
    let turned = |yaw: f64| {
        serde_json::json!({
            "position": [0, 0, 0.6], "rotation": hexgen::state::rpy_to_rotation([0.0, 0.0, yaw]),
            "velocity": [0, 0, 0], "angular_velocity": [0, 0, 0],
            "acceleration": [0, 0, 0], "angular_acceleration": [0, 0, 0]
        })
    };
    let result = eval(
        "idm",
        &wide,
        &format!("{}\n{}\n", turned(yaw), turned(yaw - 0.1)),
    );
    assert_eq!(result.code, 1, "{}", result.stderr);
    let lines = result.lines();
    assert!(
        error_of(&lines[0]).contains("singular platform configuration"),
        "{}",
        lines[0]
    );
    assert!(
        lines[1].get("forces").is_some(),
        "0.1 rad away it is regular: {}",
        lines[1]
    );

    // Nothing has mass: the direct model has no mass matrix to invert.
    let massless = variant(
        "massless",
        &[
            ("mass = 15.0", "mass = 0.0"),
            ("mass = 2.0", "mass = 0.0"),
            ("mass = 1.0", "mass = 0.0"),
            (
                "{ xx = 0.35, yy = 0.35, zz = 0.65 }",
                "{ xx = 0.0, yy = 0.0, zz = 0.0 }",
            ),
            (
                "{ xx = 0.02, yy = 0.02, zz = 0.001 }",
                "{ xx = 0.0, yy = 0.0, zz = 0.0 }",
            ),
            (
                "{ xx = 0.012, yy = 0.012, zz = 0.0003 }",
                "{ xx = 0.0, yy = 0.0, zz = 0.0 }",
            ),
        ],
    );
    let result = eval("ddm", &massless, &format!("{}\n", rest([0.0, 0.0, 0.6])));
    assert_eq!(result.code, 1, "{}", result.stderr);
    assert!(error_of(&result.lines()[0]).contains("mass matrix is not positive definite"));
}

#[test]
fn extra_keys_are_ignored_even_unparsable_numbers() {
    let good = golden_idm_line(3);
    let plain = eval("idm", &geometry("sample"), &format!("{good}\n"));
    let mut extra = good.clone();
    extra["comment"] = Value::String("from a log".into());
    extra["forces"] = serde_json::json!([1, 2, 3, 4, 5, 6]);
    extra["nested"] = serde_json::json!({"deep": [[1, 2], {"x": null}]});
    let extra = extra.to_string().replacen('{', "{\"huge\": 1e999, ", 1);
    let result = eval("idm", &geometry("sample"), &format!("{extra}\n"));
    assert_eq!(result.code, 0, "{}", result.stdout);
    assert_eq!(result.stdout, plain.stdout);
}

#[test]
fn one_output_line_per_input_line_with_a_truncated_last_line() {
    let good = golden_idm_line(1).to_string();
    // Blank lines in the middle and a last line without its newline.
    let stdin = format!("{good}\n\n{good}\r\n\n{good}");
    let result = eval("idm", &geometry("sample"), &stdin);
    assert_eq!(result.code, 1);
    let lines = result.lines();
    assert_eq!(lines.len(), 5);
    assert!(result.stdout.ends_with('\n'));
    for k in [0, 2, 4] {
        assert_eq!(lines[k], lines[0], "the same state, the same answer");
        assert!(lines[k].get("forces").is_some());
    }
    for k in [1, 3] {
        assert_eq!(error_of(&lines[k]), "blank line");
    }
    // A truncated JSON object as the last line is a bad line, not a crash.
    let result = eval(
        "idm",
        &geometry("sample"),
        &format!("{good}\n{}", &good[..40]),
    );
    assert_eq!(result.code, 1);
    let lines = result.lines();
    assert_eq!(lines.len(), 2);
    assert!(error_of(&lines[1]).contains("invalid JSON"));
}

#[test]
fn ddm_lines_need_forces_and_ignore_accelerations() {
    let text = golden("sample", "ddm", "in");
    let first = text.lines().next().unwrap();
    let mut line: Value = serde_json::from_str(first).unwrap();
    line["acceleration"] = serde_json::json!([1e300, 0, 0]);
    let result = eval("ddm", &geometry("sample"), &format!("{line}\n{first}\n"));
    assert_eq!(result.code, 0);
    let lines = result.lines();
    assert_eq!(lines[0], lines[1]);
    line.as_object_mut().unwrap().remove("forces");
    line["forces"] = serde_json::json!([1, 2, 3, 4, 5]);
    let result = eval("ddm", &geometry("sample"), &format!("{line}\n"));
    assert_eq!(result.code, 1);
    assert!(error_of(&result.lines()[0]).contains("\"forces\" must be an array of 6 numbers"));
    let result = eval(
        "ddm",
        &geometry("sample"),
        &format!("{}\n", golden_idm_line(0)),
    );
    assert!(error_of(&result.lines()[0]).contains("missing key \"forces\""));
}

#[test]
fn exit_status_is_0_1_or_2_as_eval_md_says() {
    let good = golden_idm_line(0).to_string();
    assert_eq!(
        eval("idm", &geometry("sample"), &format!("{good}\n{good}\n")).code,
        0
    );
    assert_eq!(
        eval("idm", &geometry("sample"), "").code,
        0,
        "no line, no error"
    );
    assert_eq!(
        eval("idm", &geometry("sample"), &format!("{good}\nx\n")).code,
        1
    );
    // A refused geometry: a message on stderr, nothing on stdout.
    let broken = variant("six_legs_missing", &[("[[legs]]", "[[leg]]")]);
    for path in [broken, PathBuf::from("no/such/file.toml")] {
        for model in ["idm", "ddm", "fk"] {
            let result = eval(model, &path, &format!("{good}\n"));
            assert_eq!(result.code, 2, "{}", path.display());
            assert!(result.stdout.is_empty());
            assert!(result.stderr.starts_with("error: "), "{}", result.stderr);
        }
    }
    // Both engines answer a mix of good and bad lines identically, errors included.
    let far = good.to_string().replace("0.58", "0.98");
    let mixed = format!("{good}\n\n{far}\nnot json\n{good}\n");
    let path = geometry("sample");
    let by_engine = ["reference", "symbolic"].map(|engine| {
        run(
            &["eval", "idm", path.to_str().unwrap(), "--engine", engine],
            &mixed,
        )
    });
    assert_eq!(by_engine[0].code, 1);
    assert_eq!(by_engine[1].code, 1);
    let errors = |run: &Run| {
        run.lines()
            .iter()
            .map(|line| line.get("error").cloned())
            .collect::<Vec<_>>()
    };
    assert_eq!(errors(&by_engine[0]), errors(&by_engine[1]));
    assert_eq!(
        errors(&by_engine[0]).iter().filter(|e| e.is_some()).count(),
        3
    );
}

#[test]
fn answers_stream_before_the_input_ends() {
    let mut child = Command::new(BIN)
        .args(["eval", "idm", geometry("sample").to_str().unwrap()])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let stdout = child.stdout.take().unwrap();
    let (sender, receiver) = mpsc::channel();
    std::thread::spawn(move || {
        let mut reader = BufReader::new(stdout);
        let mut line = String::new();
        let _ = reader.read_line(&mut line);
        let _ = sender.send(line);
    });
    writeln!(stdin, "{}", golden_idm_line(0)).unwrap();
    stdin.flush().unwrap();
    // The input stays open: the answer must come anyway.
    let answer = receiver.recv_timeout(Duration::from_secs(60));
    drop(stdin);
    let _ = child.kill();
    let _ = child.wait();
    let answer = answer.expect("the first line is answered while stdin is still open");
    assert!(answer.contains("\"forces\""), "{answer}");
}

#[test]
fn a_closed_output_pipe_ends_the_command_quietly() {
    let mut child = Command::new(BIN)
        .args(["eval", "idm", geometry("sample").to_str().unwrap()])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let line = format!("{}\n", golden_idm_line(0));
    let writer = std::thread::spawn(move || {
        // Far more output than a pipe holds; stops when the command is gone.
        for _ in 0..20_000 {
            if stdin.write_all(line.as_bytes()).is_err() {
                break;
            }
        }
    });
    let mut stdout = child.stdout.take().unwrap();
    let mut first = [0u8; 100];
    stdout.read_exact(&mut first).unwrap();
    drop(stdout);
    let mut stderr = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut stderr)
        .unwrap();
    let status = child.wait().unwrap();
    writer.join().unwrap();
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(stderr.is_empty(), "quietly: {stderr}");
    assert_eq!(status.code(), Some(1), "not every line was answered");
}

/// One FK input line, as JSON, from the golden file (positions, rates and
/// accelerations, no guess).
fn golden_fk_line(k: usize) -> Value {
    let text = golden("sample", "fk", "in");
    serde_json::from_str(text.lines().nth(k).unwrap()).unwrap()
}

fn keys_of(value: &Value) -> Vec<&str> {
    let mut keys: Vec<&str> = value
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect();
    keys.sort_unstable();
    keys
}

#[test]
fn fk_golden_inputs_reproduce_the_golden_outputs_bit_for_bit_with_the_reference() {
    for name in ["sample", "asymmetric"] {
        let path = geometry(name);
        let text = golden(name, "fk", "in");
        let result = eval("fk", &path, &text);
        assert_eq!(result.code, 0, "{name}: {}", result.stderr);
        let reference = Reference::new(hexgen::Geometry::from_path(&path).unwrap());
        let expected: Vec<Value> = golden(name, "fk", "out")
            .lines()
            .map(|line| serde_json::from_str(line).unwrap())
            .collect();
        let lines: Vec<&str> = result.stdout.lines().collect();
        assert_eq!(lines.len(), 200);
        for (k, ((line, input), e)) in lines.iter().zip(text.lines()).zip(&expected).enumerate() {
            let a: Value = serde_json::from_str(line).unwrap();
            assert_eq!(
                keys_of(&a),
                [
                    "acceleration",
                    "angular_acceleration",
                    "angular_velocity",
                    "iterations",
                    "position",
                    "residual",
                    "rotation",
                    "velocity"
                ],
                "{name} line {}: the keys of eval.md",
                k + 1
            );
            for key in keys_of(e) {
                let what = format!("{name}.fk line {} {key}", k + 1);
                assert_close(&what, &a[key], &e[key], 1e-9);
            }
            let input: FkInput = serde_json::from_str(input).unwrap();
            let parsed: FkOutput = serde_json::from_str(line).unwrap();
            assert_eq!(parsed, reference.fk(&input).unwrap(), "bit for bit");
            assert!(a["iterations"].is_u64(), "a count: {}", a["iterations"]);
        }
    }
}

#[test]
fn fk_answers_only_the_levels_it_was_given_and_starts_from_the_guess() {
    let full = golden_fk_line(2);
    let mut positions_only = full.clone();
    positions_only
        .as_object_mut()
        .unwrap()
        .remove("actuator_rates");
    positions_only
        .as_object_mut()
        .unwrap()
        .remove("actuator_accelerations");
    let mut with_rates = full.clone();
    with_rates
        .as_object_mut()
        .unwrap()
        .remove("actuator_accelerations");
    let stdin = format!("{positions_only}\n{with_rates}\n{full}\n");
    let result = eval("fk", &geometry("sample"), &stdin);
    assert_eq!(result.code, 0, "{}", result.stdout);
    let lines = result.lines();
    let pose = ["iterations", "position", "residual", "rotation"];
    assert_eq!(keys_of(&lines[0]), pose);
    let mut twist = [&pose[..], &["angular_velocity", "velocity"]].concat();
    twist.sort_unstable();
    assert_eq!(keys_of(&lines[1]), twist);
    assert_eq!(keys_of(&lines[2]).len(), 8);
    // The rates do not change the pose, nor the accelerations the twist.
    for key in ["position", "rotation", "velocity", "angular_velocity"] {
        if key.ends_with("velocity") {
            assert_eq!(lines[1][key], lines[2][key], "{key}");
        } else {
            assert_eq!(lines[0][key], lines[2][key], "{key}");
            assert_eq!(lines[1][key], lines[2][key], "{key}");
        }
    }

    // Started at its own answer, the search has nothing to do.
    let mut guessed = full.clone();
    guessed["guess_position"] = lines[2]["position"].clone();
    guessed["guess_rotation"] = lines[2]["rotation"].clone();
    let again = eval("fk", &geometry("sample"), &format!("{guessed}\n"));
    let again = &again.lines()[0];
    assert_eq!(again["iterations"], 0, "{again}");
    assert_eq!(again["position"], lines[2]["position"]);
    assert!(lines[2]["iterations"].as_u64().unwrap() > 0);
}

/// `|p + R b_i − A_i|` of the sample geometry's legs (its file's numbers).
fn sample_lengths(position: [f64; 3], rotation: [[f64; 3]; 3]) -> Vec<f64> {
    let legs = [
        ([0.492404, -0.086824], [0.192836, -0.229813]),
        ([0.492404, 0.086824], [0.192836, 0.229813]),
        ([-0.17101, 0.469846], [0.102606, 0.281908]),
        ([-0.321394, 0.383022], [-0.295442, 0.052094]),
        ([-0.321394, -0.383022], [-0.295442, -0.052094]),
        ([-0.17101, -0.469846], [0.102606, -0.281908]),
    ];
    legs.iter()
        .map(|(a, b)| {
            let rb: Vec<f64> = (0..3)
                .map(|i| rotation[i][0] * b[0] + rotation[i][1] * b[1])
                .collect();
            let l = [
                position[0] + rb[0] - a[0],
                position[1] + rb[1] - a[1],
                position[2] + rb[2],
            ];
            l.iter().map(|x| x * x).sum::<f64>().sqrt()
        })
        .collect()
}

#[test]
fn every_bad_fk_line_gets_its_reason_and_the_others_are_still_answered() {
    let good = golden_fk_line(0);
    let with = |key: &str, value: &str| {
        let mut line = good.clone();
        line[key] = Value::Null;
        serde_json::to_string(&line)
            .unwrap()
            .replace(&format!("\"{key}\":null"), &format!("\"{key}\":{value}"))
    };
    let without = |key: &str| {
        let mut line = good.clone();
        line.as_object_mut().unwrap().remove(key);
        line.to_string()
    };
    let identity = "[[1,0,0],[0,1,0],[0,0,1]]";
    let cases: Vec<(String, &str)> = vec![
        (String::new(), "blank line"),
        ("[0.6, 0.6]".into(), "not a JSON object"),
        (
            without("actuator_positions"),
            "missing key \"actuator_positions\"",
        ),
        (
            with("actuator_positions", "[0.6, 0.6, 0.6, 0.6, 0.6]"),
            "\"actuator_positions\" must be an array of 6 numbers",
        ),
        (
            with("actuator_rates", "[0, 0, 0, 0, 0, 1e999]"),
            "non-finite number in actuator_rates",
        ),
        (
            without("actuator_rates"),
            "\"actuator_accelerations\" need \"actuator_rates\"",
        ),
        (
            with("guess_position", "[0, 0, 0.6]"),
            "\"guess_position\" without \"guess_rotation\"",
        ),
        (
            with("guess_rotation", identity),
            "\"guess_rotation\" without \"guess_position\"",
        ),
        (
            with("guess_position", "[0, 0, 0.6]")
                .replace("}", ", \"guess_rotation\": [[1,0,0],[0,1,0],[0,0,-1]]}"),
            "rotation is not a rotation",
        ),
        (
            with("guess_rotation", "[[1,0,0],[0,1,0]]"),
            "\"guess_rotation\" must be 3 rows of 3 numbers",
        ),
        (
            with("actuator_positions", "[0.6, 0.6, 0.95, 0.6, 0.6, 0.4]"),
            "legs 3, 6 outside their strokes: leg 3 at 0.95 m",
        ),
    ];
    let mut stdin = String::new();
    for (line, _) in &cases {
        stdin.push_str(line);
        stdin.push('\n');
        stdin.push_str(&good.to_string());
        stdin.push('\n');
    }
    let result = eval("fk", &geometry("sample"), &stdin);
    assert_eq!(result.code, 1, "an error line makes the status 1");
    let lines = result.lines();
    assert_eq!(lines.len(), 2 * cases.len());
    for (k, (line, reason)) in cases.iter().enumerate() {
        let message = error_of(&lines[2 * k]);
        assert!(
            message.contains(reason),
            "{line:?}: {message:?} should say {reason:?}"
        );
        assert!(
            lines[2 * k + 1].get("position").is_some(),
            "the next good line is answered"
        );
    }
}

#[test]
fn fk_refuses_unreachable_positions_and_singular_configurations() {
    // A stroke wide enough for the positions below to be inside it.
    let wide = variant(
        "wide_stroke_fk",
        &[("stroke = [0.50, 0.90]", "stroke = [0.10, 3.00]")],
    );
    // Legs 1 and 2: |q1 − q2| ≤ |A1 A2| + |B1 B2| = 0.63 m for any pose, so
    // no pose has these lengths: the search cannot converge.
    let unreachable = serde_json::json!({"actuator_positions": [0.5, 1.5, 0.6, 0.6, 0.6, 0.6]});
    // The torsion singularity (turned by 90 degrees about the vertical),
    // from the singular pose itself and from home, and 0.1 rad before it.
    let turned = |yaw: f64, guess: bool| {
        let rotation = hexgen::state::rpy_to_rotation([0.0, 0.0, yaw]);
        let mut line = serde_json::json!({
            "actuator_positions": sample_lengths([0.0, 0.0, 0.6], rotation)
        });
        if guess {
            line["guess_position"] = serde_json::json!([0.0, 0.0, 0.6]);
            line["guess_rotation"] = serde_json::json!(rotation);
        }
        line
    };
    let yaw = std::f64::consts::FRAC_PI_2;
    let stdin = format!(
        "{unreachable}\n{}\n{}\n{}\n",
        turned(yaw, true),
        turned(yaw, false),
        turned(yaw - 0.1, true)
    );
    let result = eval("fk", &wide, &stdin);
    assert_eq!(result.code, 1, "{}", result.stderr);
    let lines = result.lines();
    let message = error_of(&lines[0]);
    assert!(
        message.contains("did not converge") || message.contains("singular"),
        "{message}"
    );
    assert!(
        error_of(&lines[1]).contains("singular platform configuration at step 0"),
        "{}",
        lines[1]
    );
    assert!(lines[2].get("error").is_some(), "{}", lines[2]);
    assert_eq!(
        lines[3]["iterations"], 0,
        "regular 0.1 rad away: {}",
        lines[3]
    );
}

#[test]
fn the_symbolic_engine_answers_fk_as_the_reference() {
    let input: String = (0..20)
        .map(|k| format!("{}\n", golden_fk_line(k)))
        .collect();
    let path = geometry("sample");
    let [reference, symbolic] = ["reference", "symbolic"].map(|engine| {
        run(
            &["eval", "fk", path.to_str().unwrap(), "--engine", engine],
            &input,
        )
    });
    assert_eq!(
        (reference.code, symbolic.code),
        (0, 0),
        "{}",
        symbolic.stderr
    );
    let (reference, symbolic) = (reference.lines(), symbolic.lines());
    assert_eq!(reference.len(), 20);
    fn numbers(v: &Value) -> Vec<f64> {
        match v {
            Value::Array(items) => items.iter().flat_map(numbers).collect(),
            other => other.as_f64().into_iter().collect(),
        }
    }
    for (r, s) in reference.iter().zip(&symbolic) {
        assert_eq!(keys_of(r), keys_of(s));
        assert_eq!(r["iterations"], s["iterations"], "{s}");
        for key in [
            "position",
            "rotation",
            "velocity",
            "angular_velocity",
            "acceleration",
        ] {
            let (a, b) = (numbers(&r[key]), numbers(&s[key]));
            assert_eq!(a.len(), b.len(), "{key}");
            let scale = a.iter().fold(1.0f64, |m, x| m.max(x.abs()));
            for (x, y) in a.iter().zip(&b) {
                // Written so that a NaN fails.
                assert!((x - y).abs() <= 1e-10 * scale, "{key}: {x} vs {y}");
            }
        }
    }
}
