//! `hexgen simulate` as a user runs it: the CSV and the three plots it
//! writes, and what it says.

use std::path::{Path, PathBuf};
use std::process::Command;

use hexgen::Engine;
use hexgen::reference::Reference;
use hexgen::state::IdmInput;

const BIN: &str = env!("CARGO_BIN_EXE_hexgen");

fn geometry(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../geometries")
        .join(format!("{name}.toml"))
        .display()
        .to_string()
}

/// A unique directory under the system's temp dir, not yet created.
fn scratch(name: &str) -> PathBuf {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    std::env::temp_dir().join(format!("hexgen-{name}-{}-{nanos}", std::process::id()))
}

/// `hexgen simulate ARGS`: exit code, stdout, stderr.
fn simulate(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(BIN)
        .arg("simulate")
        .args(args)
        .output()
        .expect("the hexgen binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8(out.stdout).expect("UTF-8"),
        String::from_utf8(out.stderr).expect("UTF-8"),
    )
}

#[test]
fn a_run_writes_the_csv_and_three_plots() {
    let dir = scratch("simulate-plots");
    let out = dir.display().to_string();
    let sample = geometry("sample");
    let args = [
        "--duration",
        "0.5",
        "--dt",
        "0.005",
        "--engine",
        "reference",
    ];
    let (code, stdout, stderr) = simulate(&[&[sample.as_str(), "--out", &out][..], &args].concat());
    assert_eq!(code, 0, "{stderr}");
    let csv = std::fs::read_to_string(dir.join("simulation.csv")).expect("the CSV");
    assert_eq!(csv.lines().count(), 1 + 101, "a header and one row per t_k");
    for (name, label) in ["forces.svg", "tracking_error.svg", "leg_lengths.svg"]
        .iter()
        .zip(["force (N)", "position error (mm)", "leg length (m)"])
    {
        let svg = std::fs::read_to_string(dir.join(name)).expect("plot written");
        assert!(svg.starts_with("<svg"), "{name}");
        for text in ["time (s)", label, "</svg>"] {
            assert!(svg.contains(text), "{name} lacks {text:?}");
        }
        assert!(
            stdout.contains(&dir.join(name).display().to_string()),
            "{stdout}"
        );
    }
    let lengths = std::fs::read_to_string(dir.join("leg_lengths.svg")).expect("plot");
    assert!(lengths.contains("stroke min 0.5 m") && lengths.contains("stroke max 0.9 m"));
    std::fs::remove_dir_all(&dir).expect("clean up");
}

/// A rotary hexapod's run speaks of torques and crank angles, never of
/// lengths: its report, CSV header and plot (angles in degrees as in the
/// file, against its `range_deg`), and on encoders its resolution in rad.
#[test]
fn a_rotary_run_names_torques_and_crank_angles() {
    let dir = scratch("simulate-rotary");
    let out = dir.display().to_string();
    let rotary = geometry("rotary");
    let args = [
        rotary.as_str(),
        "--out",
        &out,
        "--duration",
        "0.5",
        "--dt",
        "0.005",
        "--engine",
        "reference",
        "--feedback",
        "encoders",
        "--encoder-resolution",
        "1e-5",
    ];
    let (code, stdout, stderr) = simulate(&args);
    assert_eq!(code, 0, "{stderr}");
    for text in [
        "encoders of 10 µrad resolution",
        "max |torque|: ",
        " N·m (leg ",
        "crank angles: ",
        "nearest range ends: ",
        "° below max",
        "crank_angles.svg",
    ] {
        assert!(stdout.contains(text), "{text:?} not in {stdout}");
    }
    let report = stdout.lines().filter(|l| !l.starts_with("wrote "));
    for line in report {
        for text in ["force", "length", "stroke"] {
            assert!(!line.contains(text), "{text:?} in {line}");
        }
    }
    let csv = std::fs::read_to_string(dir.join("simulation.csv")).expect("the CSV");
    let header = csv.lines().next().expect("a header");
    assert!(header.contains(",torque_1_Nm,") && header.contains(",crank_6_rad,"));
    assert!(!header.contains("length") && !header.contains("force"));
    // The crank angles the CSV holds are in the file's range, in rad.
    let crank = header
        .split(',')
        .position(|c| c == "crank_1_rad")
        .expect("column");
    let range = [-75f64.to_radians(), 75f64.to_radians()];
    for row in rows(&dir) {
        assert!(
            range[0] < row[crank] && row[crank] < range[1],
            "{}",
            row[crank]
        );
    }
    let plot = std::fs::read_to_string(dir.join("crank_angles.svg")).expect("plot");
    for text in [
        "Crank angles against their ranges",
        "crank angle (°)",
        "range min -75°",
    ] {
        assert!(plot.contains(text), "the plot lacks {text:?}");
    }
    assert!(!dir.join("leg_lengths.svg").exists());
    std::fs::remove_dir_all(&dir).expect("clean up");
}

/// `simulation.csv`'s rows, each as its numbers.
fn rows(dir: &Path) -> Vec<Vec<f64>> {
    let csv = std::fs::read_to_string(dir.join("simulation.csv")).expect("the CSV");
    csv.lines()
        .skip(1)
        .map(|line| {
            line.split(',')
                .map(|x| x.parse().expect("a number"))
                .collect()
        })
        .collect()
}

/// The sample with a ±0.30 m workspace box: the built-in manoeuvre leaves
/// the strokes.
fn wide_sample(dir: &Path) -> String {
    let sample = std::fs::read_to_string(geometry("sample")).expect("sample");
    let wide = sample.replace(
        "translation = [0.05, 0.05, 0.05]",
        "translation = [0.30, 0.30, 0.30]",
    );
    assert_ne!(wide, sample);
    std::fs::create_dir_all(dir).expect("temp dir");
    let file = dir.join("wide.toml");
    std::fs::write(&file, wide).expect("written");
    file.display().to_string()
}

/// A refusal mid-run: exit 1, the files hold every sample up to it, and
/// stderr says which model refused, why and when.
#[test]
fn a_stop_writes_the_run_so_far_and_says_why_and_when() {
    let dir = scratch("simulate-stop");
    let wide = wide_sample(&dir);
    let out = dir.join("out");
    let out_arg = out.display().to_string();
    let (code, stdout, stderr) = simulate(&[&wide, "--out", &out_arg, "--engine", "reference"]);
    assert_eq!(code, 1, "{stderr}");
    let rows = rows(&out);
    let last = rows.last().expect("samples before the stop")[0];
    assert!(
        rows.len() > 100 && last < 4.0,
        "{} rows to t = {last}",
        rows.len()
    );
    for plot in ["forces.svg", "tracking_error.svg", "leg_lengths.svg"] {
        assert!(out.join(plot).is_file(), "{plot}");
    }
    let message = stderr.trim_end();
    assert!(
        message.starts_with("error: the run stopped at t = "),
        "{message}"
    );
    assert!(
        message.contains(" of 4 s: the plant's DDM refused: leg "),
        "{message}"
    );
    assert!(message.contains("outside its stroke"), "{message}");
    assert!(
        message.ends_with(&format!(
            "the files hold the {} samples up to t = {}",
            rows.len(),
            seconds(last)
        )),
        "{message}"
    );
    assert!(
        stdout.contains(&format!("simulated {} of 4 s", seconds(last))),
        "{stdout}"
    );
    std::fs::remove_dir_all(&dir).expect("clean up");
}

/// `t` as the command prints a time of at least a second (`1.58 s`).
fn seconds(t: f64) -> String {
    let text = format!("{t:.2}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    format!("{text} s")
}

/// Bad settings are refused before anything is written: exit 2, the reason
/// on stderr, no output folder.
#[test]
fn bad_settings_are_refused_by_name() {
    let sample = geometry("sample");
    let cases: [(&[&str], &str); 10] = [
        (
            &["--encoder-resolution", "1e-6"],
            "--encoder-resolution is the encoders' step: it goes with --feedback encoders",
        ),
        (
            &["--feedback", "encoders"],
            "--feedback encoders needs --encoder-resolution",
        ),
        (
            &[
                "--feedback",
                "encoders",
                "--encoder-resolution",
                "-0.000001",
            ],
            "--encoder-resolution must be a positive number (m, or rad for a crank), not -0.000001",
        ),
        (
            &["--feedback", "encoders", "--encoder-resolution", "0.5"],
            "an encoder resolution of 0.5 m does not resolve leg 1's stroke [0.5, 0.9] m",
        ),
        (
            &["--duration", "-1"],
            "the duration must be a positive number of seconds, not -1",
        ),
        (
            &["--dt", "-0.001"],
            "the time step must be a positive number of seconds, not -0.001",
        ),
        (
            &["--damping", "0"],
            "the damping ratio must be a positive number, not 0",
        ),
        (
            &["--natural-frequency", "-4"],
            "the natural frequency must be a positive number of rad/s",
        ),
        (
            &["--dt", "0.05", "--duration", "1"],
            "the sampled loop is unstable at dt = 50 ms with these gains: ωn·dt = 1.26 must be under min(1/ζ, 4ζ) = 1 (ωn = 2π·4 Hz, ζ = 1); take --dt under 39.8 ms",
        ),
        (
            &[
                "--dt",
                "0.015",
                "--duration",
                "0.3",
                "--natural-frequency",
                "10",
                "--damping",
                "0.2",
            ],
            "the sampled loop is unstable at dt = 15 ms with these gains: ωn·dt = 0.942 must be under min(1/ζ, 4ζ) = 0.8 (ωn = 2π·10 Hz, ζ = 0.2); take --dt under 12.7 ms",
        ),
    ];
    for (args, reason) in cases {
        let dir = scratch("simulate-refused");
        let out = dir.display().to_string();
        let all = [&[sample.as_str(), "--out", &out][..], args].concat();
        let (code, stdout, stderr) = simulate(&all);
        assert_eq!((code, stdout.as_str()), (2, ""), "{args:?}: {stderr}");
        assert!(
            stderr.starts_with(&format!("error: {reason}")),
            "{args:?}: {stderr}"
        );
        assert!(!dir.exists(), "{args:?} wrote {}", dir.display());
    }
    // Under the bound (0.628 < 0.8), the same gains run.
    let dir = scratch("simulate-stable");
    let out = dir.display().to_string();
    let args = [
        "--dt",
        "0.01",
        "--duration",
        "0.3",
        "--natural-frequency",
        "10",
        "--damping",
        "0.2",
    ];
    let (code, _, stderr) = simulate(
        &[
            &[sample.as_str(), "--out", &out, "--engine", "reference"][..],
            &args,
        ]
        .concat(),
    );
    assert_eq!(code, 0, "{stderr}");
    std::fs::remove_dir_all(&dir).expect("clean up");
}

/// The waypoints of a manoeuvre file are where the platform is at their
/// times, and the gains chosen are the ones used.
#[test]
fn a_manoeuvre_file_and_gains_are_followed() {
    let dir = scratch("simulate-waypoints");
    let out = dir.display().to_string();
    let sample = geometry("sample");
    let manoeuvre = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../docs/simulation/manoeuvre.toml")
        .display()
        .to_string();
    let args = [
        sample.as_str(),
        "--manoeuvre",
        &manoeuvre,
        "--out",
        &out,
        "--engine",
        "reference",
        "--dt",
        "0.004",
        "--natural-frequency",
        "3",
        "--damping",
        "0.8",
    ];
    let (code, stdout, stderr) = simulate(&args);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stdout.contains(
            "simulated 3.2 s at dt = 4 ms (801 samples, zero-order hold), gains fn = 3 Hz, ζ = 0.8"
        ),
        "{stdout}"
    );
    // No number for a person in scientific notation.
    let scientific = |text: &str| {
        let chars: Vec<char> = text.chars().collect();
        chars
            .windows(3)
            .any(|w| w[0].is_ascii_digit() && w[1] == 'e' && (w[2] == '-' || w[2].is_ascii_digit()))
    };
    let report = stdout.split("\nwrote ").next().expect("the report");
    assert!(!scientific(report), "{report}");
    assert!(scientific("4.074e0 mm") && scientific("1e-6"));
    let rows = rows(&dir);
    assert_eq!(rows.len(), 801);
    // (time, x, y, z, roll, pitch, yaw) at each waypoint: home + offsets.
    let waypoints = [
        (0.8, [0.0, 0.0, 0.64, 0.0, 0.0, 0.0]),
        (1.6, [0.0, 0.03, 0.62, 8f64.to_radians(), 0.0, 0.0]),
        (
            2.4,
            [-0.03, 0.0, 0.6, 0.0, -6f64.to_radians(), 5f64.to_radians()],
        ),
        (3.2, [0.0, 0.0, 0.6, 0.0, 0.0, 0.0]),
    ];
    for (time, pose) in waypoints {
        let row = rows
            .iter()
            .find(|row| (row[0] - time).abs() < 1e-9)
            .expect("a sample at the waypoint");
        for (k, expected) in pose.iter().enumerate() {
            assert!(
                (row[1 + k] - expected).abs() < 1e-4,
                "t = {time}, column {}: {} vs {expected}",
                k + 1,
                row[1 + k]
            );
        }
    }
    std::fs::remove_dir_all(&dir).expect("clean up");

    // A bad file is refused with its line.
    let dir = scratch("simulate-bad-waypoints");
    std::fs::create_dir_all(&dir).expect("temp dir");
    let bad = dir.join("bad.toml");
    std::fs::write(
        &bad,
        "[[waypoint]]\ntime = 0.0\n\n[[waypoint]]\ntime = -1.0\n",
    )
    .expect("written");
    let bad = bad.display().to_string();
    let out = dir.join("out").display().to_string();
    let (code, _, stderr) = simulate(&[sample.as_str(), "--manoeuvre", &bad, "--out", &out]);
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.starts_with(&format!(
            "error: {bad}:4: waypoint 2: time -1 s is not after"
        )),
        "{stderr}"
    );
    std::fs::remove_dir_all(&dir).expect("clean up");
}

/// On encoders the run says so, adds the forward kinematics' columns to the
/// CSV and its plot, and reports its iterations and faults.
#[test]
fn a_run_on_encoders_plots_the_forward_kinematics() {
    let dir = scratch("simulate-encoders");
    let out = dir.display().to_string();
    let sample = geometry("sample");
    let args = [
        sample.as_str(),
        "--out",
        &out,
        "--duration",
        "0.5",
        "--dt",
        "0.005",
        "--feedback",
        "encoders",
        "--encoder-resolution",
        "1e-6",
    ];
    let (code, stdout, stderr) = simulate(&args);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stdout.contains("feedback: encoders of 1 µm resolution")
            && stdout.contains("by the symbolic engine's forward kinematics")
            && stdout.contains(", 0 faults;"),
        "{stdout}"
    );
    let csv = std::fs::read_to_string(dir.join("simulation.csv")).expect("the CSV");
    let header = csv.lines().next().expect("a header");
    assert!(
        header.ends_with(&format!(",{}", hexgen::simulate::CSV_FK_COLUMNS)),
        "{header}"
    );
    let columns = header.split(',').count();
    let iterations = header.split(',').position(|c| c == "fk_iterations");
    for line in csv.lines().skip(1) {
        let cells: Vec<&str> = line.split(',').collect();
        assert_eq!(cells.len(), columns, "{line}");
        let n: usize = cells[iterations.expect("the column")]
            .parse()
            .expect("a count");
        assert!(n <= 3, "{line}");
    }
    let svg = std::fs::read_to_string(dir.join("fk.svg")).expect("the fk plot");
    for text in [
        "residual (nm",
        "Newton iterations",
        "faults so far",
        "</svg>",
    ] {
        assert!(svg.contains(text), "fk.svg lacks {text:?}");
    }
    assert!(stdout.contains(&dir.join("fk.svg").display().to_string()));
    std::fs::remove_dir_all(&dir).expect("clean up");
}

/// The README's worked example, shorter: the controller's model lacks the
/// plant's 5 kg payload; the run's samples (forces with 0.5 N of noise)
/// identify the plant's base parameters, and the controller with them
/// tracks the payload robot without the sag: its worst position error
/// falls by more than ten times, on either engine's regressor. With no
/// noise the samples are exact: the plant's IDM gives their forces back.
#[test]
fn a_run_s_samples_identify_the_payload_and_the_identified_model_tracks_it() {
    let dir = scratch("simulate-identify");
    let (model, plant) = (geometry("sample"), geometry("sample-payload"));
    let path = |name: &str| dir.join(name).display().to_string();
    let common = ["--engine", "reference", "--duration", "1", "--dt", "0.002"];
    let run = |extra: &[&str]| {
        let args: Vec<&str> = [model.as_str(), "--plant", plant.as_str()]
            .into_iter()
            .chain(common)
            .chain(extra.iter().copied())
            .collect();
        let (code, stdout, stderr) = simulate(&args);
        assert_eq!(code, 0, "{extra:?}: {stderr}");
        stdout
    };
    let worst = |stdout: &str| {
        let line = stdout
            .lines()
            .find(|l| l.starts_with("max tracking error: "))
            .expect("the summary");
        let text = line["max tracking error: ".len()..]
            .split(" (t")
            .next()
            .expect("a length");
        let (number, unit) = text.split_once(' ').expect("number and unit");
        let scale = match unit {
            "mm" => 1e-3,
            "µm" => 1e-6,
            "nm" => 1e-9,
            other => panic!("unit {other}"),
        };
        number.parse::<f64>().expect("a number") * scale
    };
    let (before_out, samples) = (path("before"), path("samples.jsonl"));
    let before = run(&[
        "--out",
        &before_out,
        "--samples",
        &samples,
        "--force-noise",
        "0.5",
    ]);
    assert!(before.contains(&samples), "{before}");
    let identify = Command::new(BIN)
        .args(["identify", &model, "-o", &path("P.json")])
        .stdin(std::fs::File::open(&samples).expect("the samples"))
        .output()
        .expect("identify runs");
    assert!(
        identify.status.success(),
        "{}",
        String::from_utf8_lossy(&identify.stderr)
    );
    let after = run(&["--out", &path("after"), "--parameters", &path("P.json")]);
    let (was, is) = (worst(&before), worst(&after));
    assert!(was > 1e-3, "the payload sags the platform: {was} m");
    assert!(is < was / 10.0, "identified: {is} m against {was} m");

    // Noise-free samples are the plant's own motion and forces.
    let exact = path("exact.jsonl");
    run(&["--out", &path("exact"), "--samples", &exact]);
    let reference = Reference::new(hexgen::Geometry::from_path(&plant).expect("the plant"));
    let text = std::fs::read_to_string(&exact).expect("written");
    assert_eq!(text.lines().count(), 501, "one line per sample");
    for line in text.lines().step_by(50) {
        let value: serde_json::Value = serde_json::from_str(line).expect("JSON");
        let input: IdmInput = serde_json::from_value(value.clone()).expect("the idm keys");
        let forces: [f64; 6] = serde_json::from_value(value["forces"].clone()).expect("forces");
        let idm = reference.idm(&input).expect("a state of the run").forces;
        let scale = idm.iter().fold(0.0f64, |m, g| m.max(g.abs()));
        for (f, g) in forces.iter().zip(idm) {
            assert!((f - g).abs() <= 1e-9 * scale, "{forces:?} vs {idm:?}");
        }
    }
    for (bad, says) in [
        (vec!["--force-noise", "0.5"], "it goes with --samples"),
        (
            vec!["--samples", "x.jsonl", "--force-noise", "-1"],
            "standard deviation ≥ 0",
        ),
    ] {
        let bad_out = path("bad");
        let args: Vec<&str> = [model.as_str(), "--out", &bad_out]
            .into_iter()
            .chain(bad.iter().copied())
            .collect();
        let (code, _, stderr) = simulate(&args);
        assert_eq!(code, 2, "{bad:?}");
        assert!(stderr.contains(says), "{bad:?}: {stderr}");
    }
    // The symbolic engine's regressor with the same parameters tracks the
    // same (the summary's three digits; the engines differ by rounding).
    let (code, stdout, stderr) = simulate(&[
        &model,
        "--plant",
        &plant,
        "--engine",
        "symbolic",
        "--duration",
        "1",
        "--dt",
        "0.002",
        "--out",
        &path("symbolic"),
        "--parameters",
        &path("P.json"),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let symbolic = worst(&stdout);
    assert!(
        (symbolic - is).abs() <= 1e-2 * is,
        "{symbolic} m against {is} m"
    );
    std::fs::remove_dir_all(&dir).expect("clean up");
}
