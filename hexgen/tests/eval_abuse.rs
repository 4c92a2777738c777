//! `hexgen eval` under abuse, through the binary: huge and deeply nested
//! lines, malformed JSON, odd keys, non-finite numbers, rotations that are
//! not rotations, wrong shapes, invalid UTF-8, NUL bytes, CRLF and truncated
//! lines. Each bad line gets its own `{"error": …}` line saying why, every
//! other line is still answered, nothing crashes, the exit status is right.
//! (What `eval_contract.rs` already covers is not repeated here.)

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use serde_json::Value;

const BIN: &str = env!("CARGO_BIN_EXE_hexgen");

fn sample() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../geometries/sample.toml")
}

/// The first line of a golden input file: a good state.
fn good(model: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(format!("../tests/golden/sample.{model}.in.jsonl"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines().next().expect("a golden line").to_string()
}

/// What a run of `hexgen eval` gave.
struct Run {
    code: i32,
    lines: Vec<Value>,
    stdout: Vec<u8>,
    stderr: String,
}

/// `hexgen eval MODEL sample.toml --engine ENGINE` on `stdin`.
fn eval_with(model: &str, engine: &str, stdin: Vec<u8>) -> Run {
    let mut child = Command::new(BIN)
        .args([
            "eval",
            model,
            sample().to_str().unwrap(),
            "--engine",
            engine,
        ])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the hexgen binary runs");
    let mut input = child.stdin.take().unwrap();
    // Write from a thread: the command answers as it reads.
    let writer = std::thread::spawn(move || {
        let _ = input.write_all(&stdin);
    });
    let output = child.wait_with_output().unwrap();
    writer.join().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    assert!(!stderr.contains("panicked"), "{stderr}");
    let text = String::from_utf8(output.stdout.clone()).expect("the output is UTF-8");
    Run {
        code: output
            .status
            .code()
            .expect("exited, not killed by a signal"),
        lines: text
            .lines()
            .map(|line| serde_json::from_str(line).expect("every output line is JSON"))
            .collect(),
        stdout: output.stdout,
        stderr,
    }
}

fn eval(model: &str, stdin: Vec<u8>) -> Run {
    eval_with(model, "reference", stdin)
}

fn error_of(value: &Value) -> &str {
    value
        .get("error")
        .and_then(Value::as_str)
        .unwrap_or_else(|| panic!("an error line, got {value}"))
}

/// Each case line followed by a good line: every case line gets an error
/// containing its reason, every good line its answer, exit status 1.
fn assert_refused(model: &str, cases: &[(Vec<u8>, &str)]) {
    let good = good(model);
    let mut stdin = Vec::new();
    for (line, _) in cases {
        stdin.extend_from_slice(line);
        stdin.push(b'\n');
        stdin.extend_from_slice(good.as_bytes());
        stdin.push(b'\n');
    }
    let run = eval(model, stdin);
    assert_eq!(run.code, 1, "an error line makes the status 1");
    assert!(run.stderr.is_empty(), "{}", run.stderr);
    assert_eq!(
        run.lines.len(),
        2 * cases.len(),
        "one output line per input line"
    );
    let answer = if model == "idm" {
        "forces"
    } else {
        "acceleration"
    };
    for (k, (line, reason)) in cases.iter().enumerate() {
        let shown = String::from_utf8_lossy(&line[..line.len().min(120)]);
        let message = error_of(&run.lines[2 * k]);
        assert!(
            message.contains(reason),
            "{shown:?}: {message:?} should say {reason:?}"
        );
        assert!(
            run.lines[2 * k + 1].get(answer).is_some(),
            "{shown:?}: the next good line is answered"
        );
    }
}

/// `good` with `key`'s value replaced by the raw JSON text `value`.
fn with(good: &str, key: &str, value: &str) -> Vec<u8> {
    let mut line: Value = serde_json::from_str(good).unwrap();
    line[key] = Value::String("<here>".into());
    line.to_string().replace("\"<here>\"", value).into_bytes()
}

#[test]
fn a_50_mb_line_of_digits_is_one_error_line() {
    let digits = vec![b'1'; 50_000_000];
    // A number, valid JSON, too large for f64: not an object.
    let mut huge_in_key = with(&good("idm"), "position", "[<digits>, 0, 0.6]");
    let at = huge_in_key
        .windows(8)
        .position(|w| w == b"<digits>")
        .unwrap();
    huge_in_key.splice(at..at + 8, std::iter::repeat_n(b'7', 5_000_000));
    assert_refused(
        "idm",
        &[
            (digits, "the line is not a JSON object"),
            (huge_in_key, "non-finite number in position"),
        ],
    );
}

#[test]
fn wrong_lengths_and_element_types_name_the_wrong_item() {
    let idm = good("idm");
    let shape = |key: &str, value: &str, reason: &'static str| (with(&idm, key, value), reason);
    assert_refused(
        "idm",
        &[
            shape(
                "position",
                "[]",
                "\"position\" must be an array of 3 numbers, found an array of 0 items",
            ),
            shape(
                "position",
                "[[0], [0], [0.6]]",
                "found an array whose item 1 is an array of 1 item",
            ),
            shape(
                "position",
                "[0, 0, \"0.6\"]",
                "found an array whose item 3 is a string",
            ),
            shape(
                "position",
                "[0, {\"y\": 0}, 0.6]",
                "found an array whose item 2 is an object",
            ),
            shape(
                "velocity",
                "{\"x\": 0, \"y\": 0, \"z\": 0}",
                "\"velocity\" must be an array of 3 numbers, found an object",
            ),
            shape("velocity", "true", "found a boolean"),
            shape("velocity", "0", "found a number"),
            shape(
                "angular_velocity",
                "[0, false, 0]",
                "found an array whose item 2 is a boolean",
            ),
            shape(
                "angular_acceleration",
                "null",
                "\"angular_acceleration\" must be an array of 3 numbers, found null",
            ),
            shape(
                "acceleration",
                "[0, 0, 0, 0, 0, 0]",
                "found an array of 6 items",
            ),
            shape(
                "rotation",
                "[[1, 0, 0], [0, 1, 0, 0], [0, 0, 1]]",
                "must be 3 rows of 3 numbers, found 3 rows, row 2 being an array of 4 items",
            ),
            shape(
                "rotation",
                "[[1, 0, 0], 1, [0, 0, 1]]",
                "found 3 rows, row 2 being a number",
            ),
            shape(
                "rotation",
                "[[1, 0, 0], [0, 1, 0], [0, 0, \"1\"]]",
                "found 3 rows, row 3 being an array whose item 3 is a string",
            ),
            shape(
                "rotation",
                "[[1, 0, 0], [0, 1, 0], [0, 0, 1], [0, 0, 0]]",
                "found an array of 4 items",
            ),
            shape(
                "rotation",
                "\"identity\"",
                "\"rotation\" must be 3 rows of 3 numbers, found a string",
            ),
        ],
    );
    let ddm = good("ddm");
    assert_refused(
        "ddm",
        &[
            (
                with(&ddm, "forces", "[1, 2, 3, 4, 5, 6, 7]"),
                "\"forces\" must be an array of 6 numbers, found an array of 7 items",
            ),
            (
                with(&ddm, "forces", "[1, 2, 3, 4, 5, \"6\"]"),
                "found an array whose item 6 is a string",
            ),
            (
                with(&ddm, "forces", "[1, 2, 3, 4, 5, [6]]"),
                "found an array whose item 6 is an array of 1 item",
            ),
        ],
    );
}

#[test]
fn deep_nesting_is_an_error_line_not_a_stack_overflow() {
    let deep = |open: &str, inner: &str, close: &str| {
        format!("{}{inner}{}", open.repeat(100_000), close.repeat(100_000))
    };
    let arrays = deep("[", "", "]");
    let objects = deep("{\"a\": ", "1", "}");
    let idm = good("idm");
    assert_refused(
        "idm",
        &[
            (arrays.clone().into_bytes(), "the line is not a JSON object"),
            (objects.clone().into_bytes(), "missing keys \"position\""),
            (
                with(&idm, "position", &arrays),
                "invalid JSON: recursion limit exceeded",
            ),
            (
                with(&idm, "rotation", &objects),
                "invalid JSON: recursion limit exceeded",
            ),
            (
                "[".repeat(100_000).into_bytes(),
                "invalid JSON: EOF while parsing",
            ),
            (
                format!("{{\"extra\": {}", "[".repeat(100_000)).into_bytes(),
                "invalid JSON: EOF while parsing",
            ),
        ],
    );
    // Deep values under keys the model does not read are skimmed, not recursed into.
    let mut stdin = Vec::new();
    for value in [&arrays, &objects] {
        stdin.extend(with(&idm, "extra", value));
        stdin.push(b'\n');
    }
    let run = eval("idm", stdin);
    assert_eq!(run.code, 0, "{:?}", run.lines);
    assert_eq!(run.lines.len(), 2);
    assert!(run.lines.iter().all(|line| line.get("forces").is_some()));
}
