//! `hexgen check`: validate a geometry file and show what was understood.
//!
//! Prints the validated model (every default resolved, per-leg overrides
//! merged) and the reference's actuator forces at the home pose at rest.
//! Exit status: 0 when the file is valid, 2 when it is refused, 1 when the
//! home pose cannot be computed or the output fails (a closed pipe quietly).

use std::io::{self, BufWriter, Write};
use std::path::Path;
use std::process::ExitCode;

use hexgen::geometry::{Body, Leg};
use hexgen::reference::Reference;
use hexgen::state::{IdmInput, IdmOutput, PlatformAcceleration, PlatformState, rpy_to_rotation};
use hexgen::{Engine, Geometry};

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
    let mut out = BufWriter::new(io::stdout().lock());
    let printed = summary(&mut out, reference.geometry())
        .and_then(|()| match &home {
            Ok(home) => home_forces(&mut out, home),
            Err(_) => Ok(()),
        })
        .and_then(|()| out.flush());
    if let Err(error) = printed {
        if error.kind() != io::ErrorKind::BrokenPipe {
            eprintln!("error: {error}");
        }
        return ExitCode::from(1);
    }
    match home {
        Ok(_) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: the home pose cannot be computed: {error}");
            ExitCode::from(1)
        }
    }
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

fn body(out: &mut impl Write, name: &str, body: &Body, frame: &str) -> io::Result<()> {
    let inertia: Vec<String> = body.inertia.iter().map(|row| vector(row)).collect();
    writeln!(
        out,
        "  {name:<9} mass {} kg, com {} m, inertia [{}] kg·m² ({frame})",
        body.mass,
        vector(&body.com),
        inertia.join(", ")
    )
}

fn leg(out: &mut impl Write, index: usize, leg: &Leg) -> io::Result<()> {
    let actuator = &leg.actuator;
    writeln!(out, "leg {}", index + 1)?;
    writeln!(
        out,
        "  A         {} m (F0, U-joint centre)",
        vector(&leg.base)
    )?;
    writeln!(
        out,
        "  b         {} m (Fp, S-joint centre)",
        vector(&leg.platform)
    )?;
    writeln!(
        out,
        "  s         {} (first U-joint axis, F0)",
        vector(&leg.u_axis)
    )?;
    writeln!(
        out,
        "  u0        {} (leg direction at q1 = q2 = 0, F0)",
        vector(&leg.zero_direction)
    )?;
    body(out, "cylinder", &leg.cylinder, "leg frame, origin A")?;
    body(out, "rod", &leg.rod, "leg frame, origin B")?;
    writeln!(
        out,
        "  actuator  stroke {} m, inertia {} kg, viscous {} N·s/m, coulomb {} N",
        vector(&actuator.stroke),
        actuator.inertia,
        actuator.viscous,
        actuator.coulomb
    )?;
    writeln!(
        out,
        "  U joint   viscous {} N·m·s/rad",
        vector(&leg.u_joint_viscous)
    )
}

/// Everything the models use, as the reader understood it.
fn summary(out: &mut impl Write, geometry: &Geometry) -> io::Result<()> {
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

/// The reference IDM at home, at rest: joint positions and actuator forces.
fn home_forces(out: &mut impl Write, home: &IdmOutput) -> io::Result<()> {
    writeln!(
        out,
        "home pose at rest (reference IDM):\n  leg  q1 (rad)              q2 (rad)              q3 (m)                tau (N)"
    )?;
    for (i, (q, tau)) in home.joint_positions.iter().zip(&home.forces).enumerate() {
        writeln!(
            out,
            "  {:<4} {:<21} {:<21} {:<21} {}",
            i + 1,
            q[0],
            q[1],
            q[2],
            tau
        )?;
    }
    Ok(())
}
