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

#[test]
fn malformed_lines_are_invalid_json_or_not_an_object() {
    let idm = good("idm");
    let line = |text: &str| text.as_bytes().to_vec();
    let without_close = &idm[..idm.len() - 1];
    assert_refused(
        "idm",
        &[
            (with(&idm, "velocity", "[NaN, 0, 0]"), "invalid JSON"),
            (with(&idm, "velocity", "[Infinity, 0, 0]"), "invalid JSON"),
            (with(&idm, "velocity", "[-Infinity, 0, 0]"), "invalid JSON"),
            (with(&idm, "velocity", "[0x10, 0, 0]"), "invalid JSON"),
            (with(&idm, "velocity", "[.5, 0, 0]"), "invalid JSON"),
            (with(&idm, "velocity", "[0, 0, 0,]"), "invalid JSON"),
            (line(&format!("{without_close},}}")), "invalid JSON"),
            (
                line(&idm.replacen("\"position\"", "'position'", 1)),
                "invalid JSON",
            ),
            (
                line(&idm.replacen("\"position\"", "position", 1)),
                "invalid JSON",
            ),
            (
                line(&format!("{idm}{idm}")),
                "invalid JSON: trailing characters",
            ),
            (
                line(&format!("{idm},")),
                "invalid JSON: trailing characters",
            ),
            (line(&format!("{idm} // a comment")), "invalid JSON"),
            (line("}"), "invalid JSON"),
            (line("]"), "invalid JSON"),
            (line("nul"), "invalid JSON"),
            (line("null"), "the line is not a JSON object"),
            (line("true"), "the line is not a JSON object"),
            (line("\"a string\""), "the line is not a JSON object"),
            (line("1e999"), "the line is not a JSON object"),
            (line("-1e999"), "the line is not a JSON object"),
            (line(&format!("[{idm}]")), "the line is not a JSON object"),
            // A byte-order mark is not JSON whitespace.
            ([b"\xef\xbb\xbf", idm.as_bytes()].concat(), "invalid JSON"),
            // Nor is a no-break space; alone on its line it is a blank line.
            (line("\u{a0}"), "blank line"),
        ],
    );
}

#[test]
fn keys_are_matched_exactly_after_unescaping() {
    let idm = good("idm");
    let line = |text: String| text.into_bytes();
    assert_refused(
        "idm",
        &[
            (
                line(idm.replacen("\"position\"", "\"Position\"", 1)),
                "missing key \"position\"",
            ),
            (
                line(idm.replacen("\"position\"", "\" position\"", 1)),
                "missing key \"position\"",
            ),
            (
                line(idm.replacen("\"rotation\"", "\"rotation \"", 1)),
                "missing key \"rotation\"",
            ),
            (
                line(format!("{{\"\": 1, \"{}\": 2}}", "k".repeat(100_000))),
                "missing keys \"position\", \"rotation\", \"velocity\", \"angular_velocity\", \"acceleration\", \"angular_acceleration\"",
            ),
            (
                line(idm.replacen('{', "{\"posit\\u0069on\": [0, 0, 0.6], ", 1)),
                "duplicate key \"position\"",
            ),
        ],
    );
    // An escaped key is the key; an escaped extra key is still ignored.
    let escaped = idm.replacen("\"position\"", "\"posit\\u0069on\"", 1);
    let extra = idm.replacen(
        '{',
        "{\"\\u00e9t\\u00e9\": \"\\ud83d\\ude00\", \"\\u0000\": 1, ",
        1,
    );
    let run = eval("idm", format!("{idm}\n{escaped}\n{extra}\n").into_bytes());
    assert_eq!(run.code, 0, "{:?}", run.lines);
    assert_eq!(run.lines[1], run.lines[0]);
    assert_eq!(run.lines[2], run.lines[0]);
}

#[test]
fn non_finite_numbers_are_refused_by_key_and_tiny_ones_are_zero() {
    let (idm, ddm) = (good("idm"), good("ddm"));
    assert_refused(
        "idm",
        &[
            (
                with(&idm, "acceleration", "[1e999, 0, 0]"),
                "non-finite number in acceleration",
            ),
            (
                with(&idm, "angular_acceleration", "[0, 0, -1e400]"),
                "non-finite number in angular_acceleration",
            ),
            (
                with(&idm, "velocity", "[0, 1e99999999999999999999999999, 0]"),
                "non-finite number in velocity",
            ),
            (
                with(&idm, "rotation", "[[1, 0, 0], [0, 1, 0], [0, 0, -1e999]]"),
                "non-finite number in rotation",
            ),
            // The first bad key in the line's own order.
            (
                format!("{{\"velocity\": [-1e999, 0, 0], {}", &idm[1..]).into_bytes(),
                "non-finite number in velocity",
            ),
        ],
    );
    assert_refused(
        "ddm",
        &[
            (
                with(&ddm, "forces", "[1, 2, 3, 4, 5, -1e999]"),
                "non-finite number in forces",
            ),
            (
                with(&ddm, "forces", "[1e309, 2, 3, 4, 5, 6]"),
                "non-finite number in forces",
            ),
        ],
    );
    // 1e-400 reads as 0 (it is finite); 1e999 under a key the DDM does not read is ignored.
    let tiny = with(&idm, "velocity", "[1e-400, -1e-400, 0]");
    let zero = with(&idm, "velocity", "[0, 0, 0]");
    let unread = with(&ddm, "acceleration", "[1e999, -1e999, 0]");
    let run = eval("idm", [tiny, b"\n".to_vec(), zero, b"\n".to_vec()].concat());
    assert_eq!(run.code, 0, "{:?}", run.lines);
    assert_eq!(run.lines[0], run.lines[1]);
    let run = eval("ddm", [unread, b"\n".to_vec()].concat());
    assert_eq!(run.code, 0, "{:?}", run.lines);
}

/// A rotation as JSON, row by row.
fn rows(r: [[f64; 3]; 3]) -> String {
    serde_json::to_string(&r).unwrap()
}

#[test]
fn rotations_that_are_not_rotations_are_refused() {
    let idm = good("idm");
    let yaw = hexgen::state::rpy_to_rotation([0.0, 0.0, 0.3]);
    let scaled = |k: f64| rows(yaw.map(|row| row.map(|x| x * k)));
    let not_a_rotation = "rotation is not a rotation";
    let mut swapped = yaw;
    swapped.swap(0, 1);
    assert_refused(
        "idm",
        &[
            // Slightly off, just past the 1e-9 tolerance on RᵀR − I.
            (with(&idm, "rotation", &scaled(1.0 + 1e-9)), not_a_rotation),
            // Far off.
            (with(&idm, "rotation", &scaled(2.0)), not_a_rotation),
            (with(&idm, "rotation", &scaled(0.0)), not_a_rotation),
            (
                with(&idm, "rotation", "[[1, 1, 1], [1, 1, 1], [1, 1, 1]]"),
                not_a_rotation,
            ),
            (
                with(&idm, "rotation", "[[1, 0, 0], [0, 1, 0], [0, 0, 0]]"),
                not_a_rotation,
            ),
            (
                with(&idm, "rotation", "[[1e300, 0, 0], [0, 1, 0], [0, 0, 1]]"),
                not_a_rotation,
            ),
            // Orthonormal with det −1: reflections.
            (with(&idm, "rotation", &scaled(-1.0)), "det R = -1"),
            (with(&idm, "rotation", &rows(swapped)), "det R = -1"),
        ],
    );
    // Within the tolerance, a rotation is taken as it is.
    let run = eval(
        "idm",
        [with(&idm, "rotation", &scaled(1.0 + 1e-10)), b"\n".to_vec()].concat(),
    );
    assert_eq!(run.code, 0, "{:?}", run.lines);
}

#[test]
fn an_empty_input_gives_no_output_and_status_0() {
    for model in ["idm", "ddm"] {
        for engine in ["reference", "symbolic"] {
            let run = eval_with(model, engine, Vec::new());
            assert_eq!(run.code, 0, "{model} {engine}");
            assert!(
                run.stdout.is_empty(),
                "{model} {engine}: no line, no output"
            );
            assert!(run.stderr.is_empty(), "{}", run.stderr);
        }
    }
}

#[test]
fn truncated_last_lines_are_answered_or_refused_on_their_own_line() {
    let idm = good("idm");
    let cut = |n: usize| [idm.as_bytes(), b"\n", &idm.as_bytes()[..n]].concat();
    let key_end = idm.find(':').unwrap();
    let in_number = idm.find("0.02").unwrap() + 3;
    for (stdin, last) in [
        // A good last line ending in a lone CR, no LF.
        (
            [idm.as_bytes(), b"\n", idm.as_bytes(), b"\r"].concat(),
            None,
        ),
        (cut(1), Some("invalid JSON: EOF while parsing")),
        (cut(key_end), Some("invalid JSON: EOF while parsing")),
        (cut(in_number), Some("invalid JSON: EOF while parsing")),
        (cut(idm.len() - 1), Some("invalid JSON: EOF while parsing")),
        // Cut inside a two-byte UTF-8 character.
        (
            [
                idm.as_bytes(),
                b"\n",
                &idm.as_bytes()[..idm.len() - 1],
                b", \"\xc3",
            ]
            .concat(),
            Some("the line is not UTF-8"),
        ),
    ] {
        let run = eval("idm", stdin);
        assert_eq!(run.lines.len(), 2, "{last:?}");
        assert!(run.stdout.ends_with(b"\n"), "the last answer ends its line");
        assert!(run.lines[0].get("forces").is_some());
        match last {
            None => {
                assert_eq!(run.code, 0);
                assert_eq!(run.lines[1], run.lines[0]);
            }
            Some(reason) => {
                assert_eq!(run.code, 1);
                let message = error_of(&run.lines[1]);
                assert!(
                    message.contains(reason),
                    "{message:?} should say {reason:?}"
                );
            }
        }
    }
}

#[test]
fn invalid_utf8_and_nul_bytes_are_bad_lines() {
    let idm = good("idm");
    let in_extra = |bytes: &[u8]| {
        [
            b"{\"note\": \"".as_slice(),
            bytes,
            b"\", ",
            &idm.as_bytes()[1..],
        ]
        .concat()
    };
    let not_utf8 = "the line is not UTF-8";
    assert_refused(
        "idm",
        &[
            (b"\xff\xfe".to_vec(), not_utf8),
            (b"\xc0\xaf".to_vec(), not_utf8),     // overlong '/'
            (b"\xed\xa0\x80".to_vec(), not_utf8), // an encoded surrogate
            (in_extra(b"caf\xe9"), not_utf8),     // Latin-1, in a key nothing reads
            (in_extra(b"\xf4\x90\x80\x80"), not_utf8), // above U+10FFFF
            (b"\0".to_vec(), "invalid JSON"),
            (vec![0; 1000], "invalid JSON"),
            (
                [idm.as_bytes(), b"\0"].concat(),
                "invalid JSON: trailing characters",
            ),
            (in_extra(b"a\0b"), "invalid JSON: control character"),
            (idm.replacen(", ", ",\0 ", 1).into_bytes(), "invalid JSON"),
        ],
    );
}

#[test]
fn crlf_line_ends_are_accepted_and_a_lone_cr_is_not_a_line_end() {
    let idm = good("idm");
    let crlf = format!("{idm}\r\n{idm}\r\n\r\nnot json\r\n{idm}\r\n");
    let run = eval("idm", crlf.into_bytes());
    assert_eq!(run.code, 1);
    assert_eq!(run.lines.len(), 5);
    for k in [0, 1, 4] {
        assert_eq!(run.lines[k], run.lines[0], "line {}", k + 1);
        assert!(run.lines[k].get("forces").is_some());
    }
    assert_eq!(error_of(&run.lines[2]), "blank line");
    assert!(error_of(&run.lines[3]).starts_with("invalid JSON"));
    // Lines end at LF only: two CR-separated states are one (bad) line.
    let run = eval("idm", format!("{idm}\r{idm}\r\n").into_bytes());
    assert_eq!(run.lines.len(), 1);
    assert!(error_of(&run.lines[0]).contains("trailing characters"));
}

/// Every abuse above, both models, both engines: one output line per input
/// line, the same answers and the same errors from either engine.
#[test]
fn both_engines_answer_abuse_alike() {
    for model in ["idm", "ddm"] {
        let good = good(model);
        let key = if model == "idm" {
            "acceleration"
        } else {
            "forces"
        };
        let lines: Vec<Vec<u8>> = vec![
            good.clone().into_bytes(),
            Vec::new(),
            b"\xff".to_vec(),
            b"\0".to_vec(),
            "[".repeat(10_000).into_bytes(),
            with(&good, "position", &"[".repeat(1000)),
            with(&good, key, "[1e999, 0, 0, 0, 0, 0]"),
            with(&good, key, "[0, 0]"),
            with(&good, "rotation", "[[1, 0, 0], [0, 1, 0], [0, 0, -1]]"),
            with(&good, "position", "[0, 0, 5]"),
            b"{\"position\": [0, 0, 0.6]}".to_vec(),
            good.clone().into_bytes(),
        ];
        let stdin: Vec<u8> = lines
            .iter()
            .flat_map(|l| [l.as_slice(), b"\n"].concat())
            .collect();
        let runs = ["reference", "symbolic"].map(|engine| eval_with(model, engine, stdin.clone()));
        for run in &runs {
            assert_eq!(run.code, 1, "{model}");
            assert_eq!(run.lines.len(), lines.len(), "{model}: one line per line");
            assert!(run.stderr.is_empty(), "{}", run.stderr);
        }
        let errors = |run: &Run| -> Vec<Option<String>> {
            run.lines
                .iter()
                .map(|l| l.get("error").map(|e| e.as_str().unwrap().to_string()))
                .collect()
        };
        assert_eq!(errors(&runs[0]), errors(&runs[1]), "{model}");
        let answered = errors(&runs[0]).iter().filter(|e| e.is_none()).count();
        assert_eq!(answered, 2, "{model}: the two good lines");
    }
}
