//! `hexgen check`: validate a geometry file and show what was understood.
//!
//! Prints the validated model (every default resolved, per-leg overrides
//! merged), the reference's actuator forces at the home pose at rest, and
//! the worst margin to each limit over the `[workspace]` box ([`scan`]).
//! Exit status: 0 when the file is valid and its box inside every limit; 2
//! when the reader refuses the file (nothing on stdout); 3 when the box
//! leaves a limit (stdout as for a valid file, and on stderr one line per
//! limit left: which, which leg, at which pose); 1 when the home pose cannot
//! be computed or the output fails (a closed pipe quietly).

mod scan;

use std::io::{self, Write};
use std::path::Path;
use std::process::ExitCode;

use hexgen::geometry::{Body, Leg, LegKind};
use hexgen::limits::Coordinate;
use hexgen::reference::Reference;
use hexgen::state::{IdmInput, IdmOutput, PlatformAcceleration, PlatformState, rpy_to_rotation};
use hexgen::{Engine, Geometry};

use crate::human::{degrees, quantity};
use scan::Scan;

pub fn run(path: &Path) -> ExitCode {
    let geometry = match Geometry::from_path(path) {
        Ok(geometry) => geometry,
        Err(error) => {
            eprintln!("error: {error}");
            return ExitCode::from(2);
        }
    };
    let reference = Reference::new(geometry);
    let home = reference.idm(&at_rest_at_home(reference.geometry()));
    let scan = scan::scan(reference.geometry());
    let printed = crate::stdout::write(|out| {
        summary(out, reference.geometry())?;
        if let Ok(home) = &home {
            home_forces(out, reference.geometry(), home)?;
        }
        margins(out, &scan)
    });
    if let Err(error) = printed {
        return crate::stdout::failed(&error);
    }
    if let Err(error) = home {
        eprintln!("error: the home pose cannot be computed: {error}");
        return ExitCode::from(1);
    }
    let left: Vec<_> = scan.left().collect();
    if left.is_empty() {
        return ExitCode::SUCCESS;
    }
    eprintln!(
        "error: {}: the [workspace] box leaves {} limit{} (worst pose of {} scanned):",
        path.display(),
        left.len(),
        if left.len() == 1 { "" } else { "s" },
        scan.poses
    );
    for worst in left {
        eprintln!("  {}", scan.describe(worst));
    }
    ExitCode::from(3)
}

/// The `[home]` pose with zero twist and acceleration.
fn at_rest_at_home(geometry: &Geometry) -> IdmInput {
    IdmInput {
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
    }
}

/// `[x, y, z]` with each number in its shortest exact form (`-0` as `0`).
fn vector(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{}", x + 0.0)).collect();
    format!("[{}]", items.join(", "))
}

fn body(out: &mut dyn Write, name: &str, body: &Body, frame: &str) -> io::Result<()> {
    let inertia: Vec<String> = body.inertia.iter().map(|row| vector(row)).collect();
    writeln!(
        out,
        "  {name:<9} mass {} kg, com {} m, inertia [{}] kg·m² ({frame})",
        body.mass,
        vector(&body.com),
        inertia.join(", ")
    )
}

fn leg(out: &mut dyn Write, index: usize, leg: &Leg) -> io::Result<()> {
    let actuator = &leg.actuator;
    writeln!(out, "leg {} ({})", index + 1, leg.kind.name())?;
    let line = |out: &mut dyn Write, key: &str, text: String| writeln!(out, "  {key:<9} {text}");
    let branch = |sigma: f64| format!("{}", sigma as i32);
    let platform = format!("{} m (Fp, S-joint centre)", vector(&leg.platform));
    // Per kind: the lines of its numbers, then its two bodies.
    let (lines, bodies) = match &leg.kind {
        LegKind::Ups => (
            vec![
                ("A", format!("{} m (F0, U-joint centre)", vector(&leg.base))),
                ("b", platform),
                (
                    "s",
                    format!("{} (first U-joint axis, F0)", vector(&leg.u_axis)),
                ),
                (
                    "u0",
                    format!(
                        "{} (leg direction at q1 = q2 = 0, F0)",
                        vector(&leg.zero_direction)
                    ),
                ),
            ],
            [
                ("cylinder", &leg.cylinder, "leg frame, origin A"),
                ("rod", &leg.rod, "leg frame, origin B"),
            ],
        ),
        LegKind::Rus(rus) => (
            vec![
                (
                    "A",
                    format!("{} m (F0, on the motor's axis)", vector(&leg.base)),
                ),
                ("b", platform),
                ("s", format!("{} (motor axis, F0)", vector(&rus.crank_axis))),
                (
                    "e1",
                    format!("{} (crank at q1 = 0, F0)", vector(&rus.crank_zero)),
                ),
                (
                    "lengths",
                    format!(
                        "crank {} m, rod {} m; branch {}",
                        rus.crank_length,
                        rus.rod_length,
                        branch(rus.branch)
                    ),
                ),
            ],
            [
                ("crank", &rus.crank, "crank frame, origin A"),
                ("rod", &leg.rod, "rod frame, origin C"),
            ],
        ),
        LegKind::Pus(pus) => (
            vec![
                (
                    "A",
                    format!("{} m (F0, the rail's origin)", vector(&leg.base)),
                ),
                ("b", platform),
                ("rail", format!("{} (F0)", vector(&pus.slide_axis))),
                (
                    "s_u",
                    format!("{} (first U-joint axis, F0)", vector(&leg.u_axis)),
                ),
                (
                    "lengths",
                    format!("rod {} m; branch {}", pus.rod_length, branch(pus.branch)),
                ),
            ],
            [
                ("slider", &pus.slider, "F0's axes, origin C"),
                ("rod", &leg.rod, "rod frame, origin C"),
            ],
        ),
    };
    for (key, text) in lines {
        line(out, key, text)?;
    }
    for (name, inertial, frame) in bodies {
        body(out, name, inertial, frame)?;
    }
    match Coordinate::of(&leg.kind) {
        Coordinate::Length => line(
            out,
            "actuator",
            format!(
                "stroke {} m, inertia {} kg, viscous {} N·s/m, coulomb {} N",
                vector(&actuator.stroke),
                actuator.inertia,
                actuator.viscous,
                actuator.coulomb
            ),
        )?,
        Coordinate::Angle => line(
            out,
            "actuator",
            format!(
                "range {} deg, inertia {} kg·m², viscous {} N·m·s/rad, coulomb {} N·m",
                vector(&actuator.stroke.map(f64::to_degrees)),
                actuator.inertia,
                actuator.viscous,
                actuator.coulomb
            ),
        )?,
    }
    writeln!(
        out,
        "  U joint   viscous {} N·m·s/rad",
        vector(&leg.u_joint_viscous)
    )
}

/// Everything the models use, as the reader understood it.
fn summary(out: &mut dyn Write, geometry: &Geometry) -> io::Result<()> {
    writeln!(out, "geometry \"{}\": valid", geometry.name)?;
    writeln!(out, "gravity   {} m/s² (F0)", vector(&geometry.gravity))?;
    body(out, "platform", &geometry.platform, "Fp")?;
    for (index, l) in geometry.legs.iter().enumerate() {
        leg(out, index, l)?;
    }
    let (home, workspace) = (&geometry.home, &geometry.workspace);
    writeln!(
        out,
        "home      position {} m, rpy {} deg",
        vector(&home.position),
        vector(&home.rpy_deg)
    )?;
    writeln!(
        out,
        "workspace ± {} m, ± {} deg (roll, pitch, yaw)",
        vector(&workspace.translation),
        vector(&workspace.rotation_deg)
    )
}

/// The reference IDM at home, at rest: joint positions and actuator forces
/// (a leg's actuated coordinate and force in its units: `legs.md`).
fn home_forces(out: &mut dyn Write, geometry: &Geometry, home: &IdmOutput) -> io::Result<()> {
    writeln!(out, "home pose at rest (reference IDM):")?;
    writeln!(out, "  leg  {:<10} {:<10} {:<10} tau", "q1", "q2", "q3")?;
    let legs = geometry
        .legs
        .iter()
        .zip(&home.joint_positions)
        .zip(&home.forces);
    for (i, ((leg, q), tau)) in legs.enumerate() {
        let actuated = leg.kind.actuated();
        let coordinate = Coordinate::of(&leg.kind);
        let shown: Vec<String> = (0..3)
            .map(|k| match (k == actuated, coordinate) {
                (true, Coordinate::Length) => quantity(q[k], "m"),
                _ => degrees(q[k].to_degrees()),
            })
            .collect();
        writeln!(
            out,
            "  {:<4} {:<10} {:<10} {:<10} {}",
            i + 1,
            shown[0],
            shown[1],
            shown[2],
            quantity(*tau, coordinate.force_unit())
        )?;
    }
    Ok(())
}

/// The scan's worst margins, one line per limit.
fn margins(out: &mut dyn Write, scan: &Scan) -> io::Result<()> {
    writeln!(
        out,
        "workspace box, {} poses ({} per axis, corners included), worst of each limit:",
        scan.poses,
        scan::LEVELS
    )?;
    for worst in &scan.worst {
        let mark = if worst.leaves() { "LEAVES" } else { "ok" };
        writeln!(out, "  {mark:<6} {}", scan.describe(worst))?;
    }
    Ok(())
}
