//! The hexapod geometry file: reading, merging per-leg overrides, validation.
//!
//! [`Geometry`] is the one validated, typed description of a robot that the
//! rest of the crate sees. It is only ever built by [`Geometry::from_toml_str`]
//! (or [`Geometry::from_path`]), which refuses every file that
//! `geometry.md` says must be refused; nothing of a bad file is half-used.
//! Defaults that the file may leave out (the first U-joint axis, the zero
//! direction of the passive joints) are resolved here, once. Every refusal
//! names the key as a dotted path (`legs[3].rod.mass`, legs counted from 1)
//! and its line; the decisions taken where `geometry.md` is silent are listed
//! in `validate.rs`.

mod error;
mod kind;
mod read;
mod spanned;
mod validate;
mod vector;

pub use error::GeometryError;
pub use kind::{LegKind, Pus, Rus};

use std::path::Path;

/// A validated hexapod: a Gough-Stewart platform (6-UPS), or one whose legs
/// are of the other kinds of `legs.md` (RUS, PUS; mixed or not). SI units;
/// angles in degrees only where the field name ends in `_deg`.
#[derive(Clone, Debug, PartialEq)]
pub struct Geometry {
    /// The `name` key.
    pub name: String,
    /// Gravity acceleration in the base frame F0 (m/s²).
    pub gravity: [f64; 3],
    /// The moving platform; `com` and `inertia` in the platform frame Fp.
    pub platform: Body,
    /// The six legs, in file order.
    pub legs: [Leg; 6],
    /// The reference pose.
    pub home: Home,
    /// The box that tests and benchmarks sample poses from.
    pub workspace: Workspace,
}

/// A rigid body: mass (kg), centre of mass (m) and inertia tensor about the
/// centre of mass (kg·m²), both in the body's own frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Body {
    pub mass: f64,
    pub com: [f64; 3],
    /// The full symmetric tensor `[[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]]`.
    pub inertia: [[f64; 3]; 3],
}

/// One leg, with every default of the file resolved. The fields are those
/// of a U-P-S leg (`geometry.md`); a leg of another kind (`legs.md`) has
/// its own keys in [`Leg::kind`], and the common fields read as that kind's
/// (each field says how).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Leg {
    /// `A`: centre of the U joint (UPS), of the motor's axis (RUS), or the
    /// rail's origin (PUS), in F0.
    pub base: [f64; 3],
    /// `b`: centre of the S joint, in Fp.
    pub platform: [f64; 3],
    /// `s`: the first U-joint axis; unit, in F0. Fixed in the base (UPS),
    /// the motor's axis `crank_axis` (RUS), the slider's `s_u` (PUS).
    pub u_axis: [f64; 3],
    /// `u0`: the leg direction at `q1 = q2 = 0`; unit, orthogonal to `s`,
    /// in F0 (UPS). PUS: the rod's `n0` at `q2 = q3 = 0`; RUS: the crank's
    /// `e1` at `q1 = 0`.
    pub zero_direction: [f64; 3],
    /// Cylinder: leg frame with origin `A` (UPS; massless for the other
    /// kinds, whose first body is in [`Leg::kind`]: read a leg's first
    /// body of any kind with [`Leg::first_body`]).
    pub cylinder: Body,
    /// Rod: leg frame with origin `B` (UPS), or the rod frame with origin
    /// `C` (RUS, PUS: `legs.md`).
    pub rod: Body,
    /// The actuator on the actuated joint (`q3` UPS, `q1` RUS and PUS); a
    /// RUS leg's `stroke` is its range in radians.
    pub actuator: Actuator,
    /// Viscous friction on the passive joints: `q1`, `q2` (UPS), `q2`, `q3`
    /// (RUS, PUS) (N·m·s/rad).
    pub u_joint_viscous: [f64; 2],
    /// The leg's kind and the keys only that kind has.
    pub kind: LegKind,
}

/// The prismatic actuator of a leg.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Actuator {
    /// Reflected rotor inertia along the leg (kg).
    pub inertia: f64,
    /// Viscous friction (N·s/m).
    pub viscous: f64,
    /// Coulomb friction (N), times `sign(dq3/dt)`.
    pub coulomb: f64,
    /// Allowed leg lengths `[min, max]` (m), between joint centres.
    pub stroke: [f64; 2],
}

/// The `[home]` pose.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Home {
    pub position: [f64; 3],
    pub rpy_deg: [f64; 3],
}

/// The `[workspace]` box around home.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Workspace {
    /// ± translation around home, per axis (m).
    pub translation: [f64; 3],
    /// ± roll, pitch, yaw around home (degrees).
    pub rotation_deg: [f64; 3],
}

impl Leg {
    /// The body next to the base, [`LegKind::body`]: the cylinder (frame
    /// origin `A`), the crank (origin `A`) or the slider (origin `C`, F0's
    /// axes).
    pub fn first_body(&self) -> &Body {
        match &self.kind {
            LegKind::Ups => &self.cylinder,
            LegKind::Rus(rus) => &rus.crank,
            LegKind::Pus(pus) => &pus.slider,
        }
    }

    /// [`Leg::first_body`], to change it.
    pub fn first_body_mut(&mut self) -> &mut Body {
        match &mut self.kind {
            LegKind::Ups => &mut self.cylinder,
            LegKind::Rus(rus) => &mut rus.crank,
            LegKind::Pus(pus) => &mut pus.slider,
        }
    }
}

impl Geometry {
    /// Reads and validates a geometry from TOML text. `origin` names the
    /// source in error messages (a file path, or e.g. `"<stdin>"`).
    pub fn from_toml_str(src: &str, origin: &str) -> Result<Geometry, GeometryError> {
        let source = spanned::Source::new(src, origin);
        let (mut geometry, places) = read::read(src, &source)?;
        validate::branches(&mut geometry, &places, &source)?;
        validate::at_home(&geometry, &places, &source)?;
        Ok(geometry)
    }

    /// Reads and validates the geometry file at `path`.
    pub fn from_path(path: impl AsRef<Path>) -> Result<Geometry, GeometryError> {
        let path = path.as_ref();
        let origin = path.display().to_string();
        let src = std::fs::read_to_string(path).map_err(|e| GeometryError::io(&origin, &e))?;
        Geometry::from_toml_str(&src, &origin)
    }
}
