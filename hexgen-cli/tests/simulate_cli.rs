//! `hexgen simulate` as a user runs it: the CSV and the three plots it
//! writes, and what it says.

use std::path::{Path, PathBuf};
use std::process::Command;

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
