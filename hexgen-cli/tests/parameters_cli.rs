//! `hexgen parameters`, `hexgen identify` and `hexgen eval --parameters` as
//! a user runs them (`identify.md`): the base parameters written, another
//! robot identified from its forces and its forces predicted, and every
//! refusal with its reason.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use hexgen::Engine;
use hexgen::parameters::{Base, ParametersFile, Standard};
use hexgen::reference::Reference;
use hexgen::state::WorkspaceSampler;
use serde_json::Value;

const BIN: &str = env!("CARGO_BIN_EXE_hexgen");

fn geometry(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../geometries")
        .join(format!("{name}.toml"))
}

/// A unique directory under the system's temp dir, created.
fn scratch(name: &str) -> PathBuf {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    let dir = std::env::temp_dir().join(format!("hexgen-{name}-{}-{nanos}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a scratch folder");
    dir
}

/// `hexgen ARGS < stdin`: exit code, stdout, stderr.
fn hexgen(args: &[&str], stdin: &str) -> (i32, String, String) {
    let mut child = Command::new(BIN)
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the hexgen binary runs");
    // A command that refuses its geometry exits before it reads stdin.
    let written = child
        .stdin
        .take()
        .expect("piped")
        .write_all(stdin.as_bytes());
    if let Err(error) = written {
        assert_eq!(error.kind(), std::io::ErrorKind::BrokenPipe, "{error}");
    }
    let out = child.wait_with_output().expect("it ends");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8(out.stdout).expect("UTF-8"),
        String::from_utf8(out.stderr).expect("UTF-8"),
    )
}

/// `count` random motions of the sample with the forces that `robot`
/// (same kinematics) needs for them, as identify's input lines.
fn samples(robot: &str, seed: u64, count: usize) -> String {
    let truth = hexgen::Geometry::from_path(geometry(robot)).expect("reads");
    samples_of(&truth, seed, count)
}

/// [`samples`] of the robot `truth`.
fn samples_of(truth: &hexgen::Geometry, seed: u64, count: usize) -> String {
    let reference = Reference::new(truth.clone());
    let mut sampler = WorkspaceSampler::new(truth, seed);
    let mut text = String::new();
    for _ in 0..count {
        let input = sampler.idm_input();
        let forces = reference.idm(&input).expect("a workspace state").forces;
        let mut line = serde_json::to_value(input).expect("serializes");
        line["forces"] = serde_json::to_value(forces).expect("serializes");
        text.push_str(&line.to_string());
        text.push('\n');
    }
    text
}

#[test]
fn parameters_lists_and_writes_the_base_parameters() {
    let dir = scratch("parameters");
    let out = dir.join("P.json");
    let sample = geometry("sample").display().to_string();
    let (code, stdout, stderr) = hexgen(
        &["parameters", &sample, "-o", out.to_str().expect("UTF-8")],
        "",
    );
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stdout.starts_with("sample: 112 base parameters of 160 standard"),
        "{stdout}"
    );
    assert!(
        stdout.contains("no effect on the forces: leg1.cylinder.M"),
        "{stdout}"
    );
    assert!(
        stdout.contains("  21  platform.M + leg1.rod.M + leg2.rod.M + leg3.rod.M + leg4.rod.M + leg5.rod.M + leg6.rod.M"),
        "{stdout}"
    );
    let file: ParametersFile =
        serde_json::from_str(&std::fs::read_to_string(&out).expect("written")).expect("P.json");
    let g = hexgen::Geometry::from_path(geometry("sample")).expect("reads");
    assert_eq!(file.kinematics, hexgen::parameters::fingerprint(&g));
    assert_eq!(file.parameters.len(), 112);
    std::fs::remove_dir_all(&dir).expect("clean up");
}

/// The sample's file with a 5 kg payload (`sample-payload.toml`, the same
/// kinematics) is "measured": identified on the sample's file, its base
/// parameters are the payload robot's, and `eval idm --parameters` then
/// predicts its forces on other motions to 1e-8.
#[test]
fn identify_then_eval_predicts_the_measured_robot() {
    let dir = scratch("identify");
    let out = dir.join("P.json");
    let sample = geometry("sample").display().to_string();
    let (code, stdout, stderr) = hexgen(
        &["identify", &sample, "-o", out.to_str().expect("UTF-8")],
        &samples("sample-payload", 1, 150),
    );
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stdout.contains("from 150 samples (900 equations)"),
        "{stdout}"
    );
    assert!(dir.join("P.svg").exists(), "the plot");
    // A real robot's parameters, recovered exactly: a robot can have them.
    assert!(stdout.contains("\nphysically consistent: "), "{stdout}");
    let file: ParametersFile =
        serde_json::from_str(&std::fs::read_to_string(&out).expect("written")).expect("P.json");
    let identification = file
        .identification
        .as_ref()
        .expect("identify says how it went");
    assert_eq!(identification.samples, 150);
    let payload = hexgen::Geometry::from_path(geometry("sample-payload")).expect("reads");
    let g = hexgen::Geometry::from_path(geometry("sample")).expect("reads");
    let base = Base::of(&g, 0x6261_7365).expect("base");
    let truth = base.values(&Standard::of(&payload));
    // Each parameter's error in the forces it makes, against the forces:
    // one unit for all, whatever each parameter's own.
    let w = base.reduce(&hexgen::parameters::stacked_regressor(&g, 3, 50).expect("states"));
    let forces = (0..w.nrows())
        .map(|i| {
            (0..w.ncols())
                .map(|k| w[(i, k)] * truth[k])
                .sum::<f64>()
                .powi(2)
        })
        .sum::<f64>()
        .sqrt();
    for (k, (entry, expected)) in file.parameters.iter().zip(&truth).enumerate() {
        let error = (entry.value - expected).abs() * w.column(k).norm();
        assert!(
            error <= 1e-8 * forces,
            "{}: {} against {expected}",
            entry.name,
            entry.value
        );
    }

    // Both engines: the reference's regressor and the symbolic graph's.
    let states = samples("sample-payload", 2, 20);
    for engine in ["reference", "symbolic"] {
        let path = out.to_str().expect("UTF-8");
        let args = [
            "eval",
            "idm",
            &sample,
            "--parameters",
            path,
            "--engine",
            engine,
        ];
        let (code, stdout, stderr) = hexgen(&args, &states);
        assert_eq!(code, 0, "{engine}: {stderr}");
        assert_eq!(stdout.lines().count(), 20, "{engine}");
        for (answer, line) in stdout.lines().zip(states.lines()) {
            let answer: Value = serde_json::from_str(answer).expect("JSON");
            let line: Value = serde_json::from_str(line).expect("JSON");
            assert!(answer.get("f").is_none() && answer.get("spherical_forces").is_none());
            let force = |v: &Value, i: usize| v["forces"][i].as_f64().expect("a force");
            let size = (0..6).map(|i| force(&line, i).abs()).fold(0.0, f64::max);
            for i in 0..6 {
                let (ours, theirs) = (force(&answer, i), force(&line, i));
                assert!(
                    (ours - theirs).abs() <= 1e-8 * size,
                    "{engine}: {ours} against {theirs}"
                );
            }
        }
    }
    std::fs::remove_dir_all(&dir).expect("clean up");
}

/// The rotary and the hexaglide: `parameters` names their cranks and
/// sliders; a robot of the same kinematics with a 25 % heavier, higher
/// platform is identified exactly on the example's file (a robot can have
/// its estimate), its residual in the actuators' unit, and `eval idm
/// --parameters` predicts its forces.
#[test]
fn the_leg_kinds_have_their_parameters_identified() {
    for (name, count, body, unit) in [
        ("rotary", 100, "crank", "N·m"),
        ("hexaglide", 88, "slider", "N"),
    ] {
        let dir = scratch(name);
        let out = dir.join("P.json");
        let out_text = out.to_str().expect("UTF-8");
        let path = geometry(name).display().to_string();
        let (code, stdout, stderr) = hexgen(&["parameters", &path, "-o", out_text], "");
        assert_eq!(code, 0, "{stderr}");
        let head = format!("{name}: {count} base parameters of 160 standard");
        assert!(stdout.starts_with(&head), "{stdout}");
        let none = format!("no effect on the forces: leg1.{body}.XX");
        assert!(stdout.contains(&none), "{stdout}");
        let file: ParametersFile =
            serde_json::from_str(&std::fs::read_to_string(&out).expect("written")).expect("P.json");
        let g = hexgen::Geometry::from_path(geometry(name)).expect("reads");
        assert_eq!(file.kinematics, hexgen::parameters::fingerprint(&g));
        assert_eq!(file.parameters.len(), count);

        let mut truth = g.clone();
        truth.platform.mass *= 1.25;
        truth.platform.com[2] *= 1.3;
        truth.platform.inertia[0][0] *= 1.1;
        let (code, stdout, stderr) = hexgen(
            &["identify", &path, "-o", out_text],
            &samples_of(&truth, 1, 150),
        );
        assert_eq!(code, 0, "{stderr}");
        // The first line ends with the residual in the actuators' unit.
        let unit = format!(" {unit}");
        let first = stdout.lines().next().unwrap_or("");
        assert!(first.ends_with(&unit), "{stdout}");
        assert!(
            stdout
                .lines()
                .next()
                .is_some_and(|l| l.ends_with(unit.trim_end())),
            "{stdout}"
        );
        assert!(stdout.contains("\nphysically consistent: "), "{stdout}");
        // The plot says torques of a crank, forces of a slider, in their unit.
        let plot = std::fs::read_to_string(dir.join("P.svg")).expect("the plot");
        let axis = match name {
            "rotary" => "measured torque (N·m)",
            _ => "measured force (N)",
        };
        assert!(plot.contains(axis), "{name}: the plot lacks {axis:?}");
        let file: ParametersFile =
            serde_json::from_str(&std::fs::read_to_string(&out).expect("written")).expect("P.json");
        let base = Base::of(&g, 0x6261_7365).expect("base");
        let expected = base.values(&Standard::of(&truth));
        let scale = expected.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for (entry, expected) in file.parameters.iter().zip(&expected) {
            assert!(
                (entry.value - expected).abs() <= 1e-8 * scale,
                "{name}: {}: {} against {expected}",
                entry.name,
                entry.value
            );
        }
        let states = samples_of(&truth, 2, 20);
        let (code, stdout, stderr) =
            hexgen(&["eval", "idm", &path, "--parameters", out_text], &states);
        assert_eq!(code, 0, "{stderr}");
        assert_eq!(stdout.lines().count(), 20, "{stdout}");
        for (answer, line) in stdout.lines().zip(states.lines()) {
            let answer: Value = serde_json::from_str(answer).expect("JSON");
            let line: Value = serde_json::from_str(line).expect("JSON");
            let forces = |v: &Value| -> Vec<f64> {
                (0..6)
                    .map(|i| v["forces"][i].as_f64().expect("a force"))
                    .collect()
            };
            let (ours, theirs) = (forces(&answer), forces(&line));
            let size = theirs.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            for (a, b) in ours.iter().zip(&theirs) {
                assert!((a - b).abs() <= 1e-8 * size, "{name}: {a} against {b}");
            }
        }
        std::fs::remove_dir_all(&dir).expect("clean up");
    }
}

/// Each refusal: exit 2, the reason on stderr, no file written.
#[test]
fn identify_and_eval_refuse_by_name() {
    let dir = scratch("identify-refused");
    let out = dir.join("P.json");
    let out = out.to_str().expect("UTF-8");
    let sample = geometry("sample").display().to_string();
    let good = samples("sample", 3, 30);
    let mut lines: Vec<&str> = good.lines().collect();
    let broken = lines[6].replace("\"forces\"", "\"forks\"");
    lines[6] = &broken;
    let with_bad_line = lines.join("\n");
    let at_rest: String = good
        .lines()
        .map(|line| {
            let mut v: Value = serde_json::from_str(line).expect("JSON");
            for key in [
                "velocity",
                "angular_velocity",
                "acceleration",
                "angular_acceleration",
            ] {
                v[key] = serde_json::json!([0.0, 0.0, 0.0]);
            }
            v.to_string() + "\n"
        })
        .collect();
    let few = samples("sample", 4, 10);
    let cases: [(&str, &str); 3] = [
        (&with_bad_line, "error: line 7: missing key \"forces\""),
        (
            &few,
            "error: 10 samples give 60 equations for the base parameters: at least 19 samples are needed",
        ),
        (&at_rest, "the samples do not excite every base parameter"),
    ];
    for (input, reason) in cases {
        let (code, stdout, stderr) = hexgen(&["identify", &sample, "-o", out], input);
        assert_eq!((code, stdout.as_str()), (2, ""), "{stderr}");
        assert!(stderr.contains(reason), "{stderr}");
        assert!(!Path::new(out).exists());
    }

    // Parameters of another robot's kinematics.
    let asymmetric = geometry("asymmetric").display().to_string();
    let (code, _, stderr) = hexgen(&["parameters", &asymmetric, "-o", out], "");
    assert_eq!(code, 0, "{stderr}");
    let line = samples("sample", 5, 1);
    for model in ["idm", "ddm"] {
        let (code, stdout, stderr) = hexgen(&["eval", model, &sample, "--parameters", out], &line);
        assert_eq!((code, stdout.as_str()), (2, ""), "{stderr}");
        assert!(
            stderr.contains("these parameters are of the kinematics of `asymmetric`"),
            "{stderr}"
        );
    }
    let (code, _, stderr) = hexgen(
        &[
            "eval",
            "idm",
            &sample,
            "--parameters",
            out,
            "--engine",
            "symbolic",
        ],
        &line,
    );
    assert_eq!(code, 2);
    assert!(
        stderr.contains("these parameters are of the kinematics of `asymmetric`"),
        "{stderr}"
    );
    std::fs::remove_dir_all(&dir).expect("clean up");
}

/// A reader that closes its end before the table is printed (`| head -0`)
/// ends the command with status 1, quietly, and the file is written first.
#[test]
fn a_closed_output_pipe_ends_parameters_quietly_after_the_file() {
    let dir = scratch("parameters-closed");
    let file = dir.join("P.json");
    let sample = geometry("sample");
    let mut child = Command::new(BIN)
        .args(["parameters", sample.to_str().expect("UTF-8"), "-o"])
        .arg(&file)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the hexgen binary runs");
    drop(child.stdout.take());
    let out = child.wait_with_output().expect("it ends");
    let stderr = String::from_utf8(out.stderr).expect("UTF-8");
    assert!(stderr.is_empty(), "quietly: {stderr}");
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    let written: ParametersFile =
        serde_json::from_str(&std::fs::read_to_string(&file).expect("written")).expect("JSON");
    assert!(!written.parameters.is_empty());
    std::fs::remove_dir_all(&dir).expect("clean up");
}
