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
            line.trim_start().starts_with(&format!(
                "leg {} stroke [500 mm, 900 mm]: leg length ",
                leg + 1
            )),
            "{line}"
        );
        assert!(line.contains("past its max, at home + (x "), "{line}");
    }
}

/// A rotary and a hexaglide hexapod are shown in their own terms: the
/// crank's or slider's keys and body, the actuator in its units (a crank's
/// range in degrees, torques in N·m), and the margin of each leg's own
/// singularity (the crank's or the rail's transmission) after its U joint.
#[test]
fn the_leg_kinds_are_shown_in_their_terms() {
    for (name, shown, actuated, transmission) in [
        (
            "rotary",
            [
                "leg 1 (RUS)",
                "(motor axis, F0)",
                "lengths   crank 0.2 m, rod 0.55 m; branch ",
                "(crank frame, origin A)",
                "range [-75, 75] deg, inertia 0.04 kg·m²",
            ],
            "range [-75°, 75°]: crank angle ",
            "crank: |n·(s × e_c)| down to ",
        ),
        (
            "hexaglide",
            [
                "leg 1 (PUS)",
                "rail      [0, -1, 0] (F0)",
                "lengths   rod 0.65 m; branch ",
                "(F0's axes, origin C)",
                "stroke [0.02, 0.62] m, inertia 4 kg",
            ],
            "stroke [20 mm, 620 mm]: slider position ",
            "rail: |n·s| down to ",
        ),
    ] {
        let (code, text, stderr) = check(&geometry(name));
        assert_eq!(code, 0, "{name}: {stderr}");
        for text_shown in shown {
            assert!(
                text.contains(text_shown),
                "{name}: no {text_shown:?} in\n{text}"
            );
        }
        assert!(!text.contains("cylinder"), "{name}:\n{text}");
        let home = text
            .split("home pose at rest (reference IDM):\n")
            .nth(1)
            .expect("the home table");
        let unit = if name == "rotary" { " N·m" } else { " N" };
        for row in home.lines().skip(1).take(6) {
            assert!(row.ends_with(unit), "{name}: {row}");
        }
        let scan = text
            .split_once("worst of each limit:\n")
            .expect("the scan")
            .1;
        let lines: Vec<&str> = scan.lines().collect();
        // Reach, stroke (range), U joint, transmission per leg, then the
        // platform and the mass matrix.
        assert_eq!(lines.len(), 26, "{name}: {scan}");
        for leg in 1..=6 {
            let reach = format!("leg {leg} reach: the closure's radicand over ℓ² down to ");
            assert!(lines[leg - 1].contains(&reach), "{}", lines[leg - 1]);
            let stroke = format!("leg {leg} {actuated}");
            assert!(lines[5 + leg].contains(&stroke), "{}", lines[5 + leg]);
            let own = format!("leg {leg} {transmission}");
            assert!(lines[17 + leg].contains(&own), "{}", lines[17 + leg]);
        }
    }
}

/// A box so wide that a crank's rod cannot reach: the reach is the limit
/// left, and the leg's other measures are said to be undefined there
/// rather than shown as NaN.
#[test]
fn a_box_past_a_rod_s_reach_is_refused_as_out_of_reach() {
    let dir = std::env::temp_dir().join(format!("hexgen-check-reach-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let file = dir.join("wide-rotary.toml");
    let rotary = std::fs::read_to_string(geometry("rotary")).expect("rotary");
    let box_line = rotary
        .lines()
        .find(|l| l.starts_with("translation = "))
        .expect("the box");
    let wide = rotary.replace(box_line, "translation = [0.6, 0.6, 0.6]");
    std::fs::write(&file, wide).expect("written");
    let (code, stdout, stderr) = check(&file);
    std::fs::remove_dir_all(&dir).expect("clean up");
    assert_eq!(code, 3, "{stderr}");
    assert!(!stdout.contains("NaN"), "{stdout}");
    assert!(stdout.contains("LEAVES leg 1 reach: "), "{stdout}");
    assert!(
        stdout.contains("undefined (the rod cannot reach its S joint)"),
        "{stdout}"
    );
    assert!(stderr.contains("leg 1 reach: "), "{stderr}");
}
