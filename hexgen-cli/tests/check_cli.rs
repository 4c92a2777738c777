//! `hexgen check` as a user runs it: the model as understood, the home
//! forces, the workspace box against the limits, and the exit status.

use std::path::{Path, PathBuf};
use std::process::Command;

use hexgen::Engine;
use hexgen::reference::Reference;
use hexgen::state::{IdmInput, PlatformAcceleration, PlatformState, rpy_to_rotation};

const BIN: &str = env!("CARGO_BIN_EXE_hexgen");

fn geometry(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../geometries")
        .join(format!("{name}.toml"))
}

/// `hexgen check FILE`: exit code, stdout, stderr.
fn check(file: &Path) -> (i32, String, String) {
    let out = Command::new(BIN)
        .arg("check")
        .arg(file)
        .output()
        .expect("the hexgen binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8(out.stdout).expect("UTF-8"),
        String::from_utf8(out.stderr).expect("UTF-8"),
    )
}

/// `text` as printed by `human::quantity` (`39.6 N`, `1.25 kN`), in the base unit.
fn read_quantity(text: &str, unit: &str) -> f64 {
    let (number, prefixed) = text.split_once(' ').expect("a number and a unit");
    let prefix = prefixed.strip_suffix(unit).expect("the unit");
    let scale = match prefix {
        "k" => 1e3,
        "" => 1.0,
        "m" => 1e-3,
        other => panic!("prefix {other:?}"),
    };
    number.parse::<f64>().expect("a number") * scale
}

#[test]
fn check_summarizes_the_model_and_its_home_forces() {
    let (code, text, stderr) = check(&geometry("asymmetric"));
    assert_eq!(code, 0, "{stderr}");
    assert!(text.contains("geometry \"asymmetric\": valid"));
    assert!(text.contains("mass 11.5 kg"));
    assert!(text.contains("leg 6"));
    // The resolved (normalized) U axis of leg 2 and the per-leg actuator of leg 5.
    assert!(text.contains("0.20091598413205805"), "{text}");
    assert!(text.contains("inertia 1.2 kg, viscous 45 N·s/m, coulomb 9 N"));
    // The home forces are those of the reference, to the three digits shown.
    let geometry = hexgen::Geometry::from_path(geometry("asymmetric")).unwrap();
    let home = IdmInput {
        state: PlatformState {
            position: geometry.home.position,
            rotation: rpy_to_rotation(geometry.home.rpy_deg.map(f64::to_radians)),
            velocity: [0.0; 3],
            angular_velocity: [0.0; 3],
        },
        accel: PlatformAcceleration {
            acceleration: [0.0; 3],
            angular_acceleration: [0.0; 3],
        },
    };
    let forces = Reference::new(geometry).idm(&home).unwrap().forces;
    let table = text
        .split("home pose at rest (reference IDM):\n")
        .nth(1)
        .expect("the home table");
    let rows: Vec<&str> = table.lines().skip(1).take(6).collect();
    for (leg, (row, tau)) in rows.iter().zip(forces).enumerate() {
        assert!(
            row.trim_start().starts_with(&format!("{}", leg + 1)),
            "{row}"
        );
        let shown = row.rsplitn(3, ' ').take(2).collect::<Vec<_>>();
        let shown = read_quantity(&format!("{} {}", shown[1], shown[0]), "N");
        assert!(
            (shown - tau).abs() <= 5e-3 * tau.abs(),
            "{tau} N shown as {row}"
        );
    }
    let (code, stdout, stderr) = check(Path::new("no/such/file.toml"));
    assert_eq!(code, 2);
    assert!(stdout.is_empty());
    assert!(stderr.starts_with("error: "));
}

#[test]
fn the_workspace_margins_are_shown_for_every_limit() {
    let (code, text, stderr) = check(&geometry("sample"));
    assert_eq!(code, 0, "{stderr}");
    assert!(stderr.is_empty(), "{stderr}");
    let scan = text
        .split_once("workspace box, 15625 poses")
        .expect("the scan")
        .1;
    let lines: Vec<&str> = scan.lines().skip(1).collect();
    assert_eq!(lines.len(), 14, "{scan}");
    for (line, start) in lines.iter().zip(
        (1..=6)
            .map(|leg| format!("ok     leg {leg} stroke"))
            .chain((1..=6).map(|leg| format!("ok     leg {leg} U joint")))
            .chain(["ok     platform".into(), "ok     DDM mass matrix".into()]),
    ) {
        assert!(line.trim_start().starts_with(&start), "{line}");
        assert!(line.contains("at home + ("), "{line}");
    }
}

/// The case: a ±0.30 m box that the reader accepts and the models
/// refuse in: exit 3, and on stderr each stroke left, its leg and its pose.
#[test]
fn a_box_past_the_strokes_is_refused() {
    let dir = std::env::temp_dir().join(format!("hexgen-check-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let file = dir.join("wide.toml");
    let sample = std::fs::read_to_string(geometry("sample")).expect("sample");
    let wide = sample.replace(
        "translation = [0.05, 0.05, 0.05]",
        "translation = [0.30, 0.30, 0.30]",
    );
    assert_ne!(wide, sample);
    std::fs::write(&file, wide).expect("written");
    let (code, stdout, stderr) = check(&file);
    std::fs::remove_dir_all(&dir).expect("clean up");
    assert_eq!(code, 3, "{stderr}");
    assert!(stdout.contains("LEAVES leg 1 stroke"), "{stdout}");
    let mut lines = stderr.lines();
    let head = lines.next().expect("a message");
    assert!(
        head.starts_with("error: ")
            && head.contains("wide.toml: the [workspace] box leaves 6 limits"),
        "{head}"
    );
    let lines: Vec<&str> = lines.collect();
    assert_eq!(lines.len(), 6, "{stderr}");
    for (leg, line) in lines.iter().enumerate() {
        assert!(
            line.trim_start()
                .starts_with(&format!("leg {} stroke [500 mm, 900 mm]: length ", leg + 1)),
            "{line}"
        );
        assert!(line.contains("past its max, at home + (x "), "{line}");
    }
}
