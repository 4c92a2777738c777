//! The `[workspace]` box against the limits: every pose of a grid over it
//! (its corners among them) measured by the reference, the worst margin to
//! each limit kept with the pose where it falls.
//!
//! The box is `home ± translation` and `home rpy ± rotation_deg`
//! (`geometry.md`); the grid takes [`LEVELS`] values per axis, evenly from
//! one face to the other, so `LEVELS⁶` poses. Between grid points nothing is
//! measured: a limit crossed only there goes unseen.

use std::fmt;

use hexgen::Geometry;
use hexgen::geometry::LegKind;
use hexgen::limits::{self, Coordinate};
use hexgen::reference::{Measures, Reference};
use hexgen::state::rpy_to_rotation;

use crate::human::{degrees, number, quantity};

/// Grid values per axis: the two faces, the middle, and the quarter points.
pub const LEVELS: usize = 5;

/// The limits the models check at a pose, in their order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Limit {
    /// A RUS or PUS leg's reach (its closure's radicand over `ℓ²`) against
    /// 0: where the rod cannot reach its S joint, the leg has no coordinate.
    Reach { leg: usize },
    /// A leg's actuated coordinate against its stroke (a crank's range).
    Stroke { leg: usize },
    /// A leg's `|s × u|` against [`limits::U_JOINT_MIN_SINE`].
    UJoint { leg: usize },
    /// A RUS or PUS leg's transmission against [`limits::CRANK_MIN_COSINE`]
    /// or [`limits::RAIL_MIN_COSINE`].
    Transmission { leg: usize },
    /// The platform's conditioning against [`limits::PLATFORM_MIN_RCOND`].
    Platform,
    /// The DDM mass matrix's pivot against [`limits::DDM_MIN_PIVOT`].
    MassMatrix,
}

/// A pose of the box, as its offset from home: x, y, z (m) and roll, pitch,
/// yaw (deg).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Offset(pub [f64; 6]);

impl fmt::Display for Offset {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let o = &self.0;
        write!(
            f,
            "home + (x {}, y {}, z {}; roll {}, pitch {}, yaw {})",
            quantity(o[0], "m"),
            quantity(o[1], "m"),
            quantity(o[2], "m"),
            degrees(o[3]),
            degrees(o[4]),
            degrees(o[5])
        )
    }
}

/// The worst a limit gets over the box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Worst {
    pub limit: Limit,
    /// The measure there: the actuated coordinate (m, or rad), `|s × u|`,
    /// the transmission's cosine, the rcond, or the pivot ratio.
    pub value: f64,
    /// How far inside the limit (same unit as `value`: for a stroke the
    /// distance to its nearer end); negative or NaN when outside.
    pub margin: f64,
    pub at: Offset,
}

impl Worst {
    /// Outside the limit (a NaN measure is).
    pub fn leaves(&self) -> bool {
        self.margin.is_nan() || self.margin < 0.0
    }
}

/// The worst of every limit, in [`Limit`] order (legs in order).
pub struct Scan {
    pub poses: usize,
    pub worst: Vec<Worst>,
    strokes: [[f64; 2]; 6],
    kinds: [LegKind; 6],
}

/// `margin` ranks below `than`: smaller, or NaN (which nothing beats).
fn worse(margin: f64, than: f64) -> bool {
    margin.is_nan() && !than.is_nan() || margin < than
}

/// The grid value `index` of `LEVELS`, from −1 to 1.
fn level(index: usize) -> f64 {
    2.0 * index as f64 / (LEVELS - 1) as f64 - 1.0
}

/// Scans `geometry`'s box.
pub fn scan(geometry: &Geometry) -> Scan {
    let reference = Reference::new(geometry.clone());
    let strokes: [[f64; 2]; 6] = std::array::from_fn(|i| geometry.legs[i].actuator.stroke);
    let kinds: [LegKind; 6] = std::array::from_fn(|i| geometry.legs[i].kind);
    let half = {
        let (t, r) = (
            geometry.workspace.translation,
            geometry.workspace.rotation_deg,
        );
        [t[0], t[1], t[2], r[0], r[1], r[2]]
    };
    let chains = || (0..6).filter(|&leg| transmission(&kinds[leg]).is_some());
    let mut worst: Vec<Worst> = chains()
        .map(|leg| Limit::Reach { leg })
        .chain((0..6).map(|leg| Limit::Stroke { leg }))
        .chain((0..6).map(|leg| Limit::UJoint { leg }))
        .chain(chains().map(|leg| Limit::Transmission { leg }))
        .chain([Limit::Platform, Limit::MassMatrix])
        .map(|limit| Worst {
            limit,
            value: f64::NAN,
            margin: f64::INFINITY,
            at: Offset([0.0; 6]),
        })
        .collect();
    let poses = LEVELS.pow(6);
    for index in 0..poses {
        let offset: [f64; 6] = std::array::from_fn(|axis| {
            let digit = index / LEVELS.pow(axis as u32) % LEVELS;
            level(digit) * half[axis]
        });
        let position = std::array::from_fn(|k| geometry.home.position[k] + offset[k]);
        let rpy = std::array::from_fn(|k| (geometry.home.rpy_deg[k] + offset[3 + k]).to_radians());
        let measures = reference.measures(position, &rpy_to_rotation(rpy));
        for entry in &mut worst {
            let (value, margin) = margin(entry.limit, &measures, &strokes, &kinds);
            if worse(margin, entry.margin) {
                *entry = Worst {
                    limit: entry.limit,
                    value,
                    margin,
                    at: Offset(offset),
                };
            }
        }
    }
    Scan {
        poses,
        worst,
        strokes,
        kinds,
    }
}

/// A leg kind's transmission, if it has one: what it is, and its limit.
fn transmission(kind: &LegKind) -> Option<(&'static str, f64)> {
    match kind {
        LegKind::Ups => None,
        LegKind::Rus(_) => Some(("crank: |n·(s × e_c)|", limits::CRANK_MIN_COSINE)),
        LegKind::Pus(_) => Some(("rail: |n·s|", limits::RAIL_MIN_COSINE)),
    }
}

/// The measure of `limit` and its margin.
fn margin(limit: Limit, m: &Measures, strokes: &[[f64; 2]; 6], kinds: &[LegKind; 6]) -> (f64, f64) {
    match limit {
        Limit::Reach { leg } => {
            let reach = m.reaches[leg].unwrap_or(f64::NAN);
            (reach, reach)
        }
        Limit::Stroke { leg } => {
            let (length, [low, high]) = (m.lengths[leg], strokes[leg]);
            (length, (length - low).min(high - length))
        }
        Limit::UJoint { leg } => (m.sines[leg], m.sines[leg] - limits::U_JOINT_MIN_SINE),
        Limit::Transmission { leg } => {
            let limit = transmission(&kinds[leg]).map_or(f64::NAN, |(_, limit)| limit);
            let cosine = m.transmissions[leg].unwrap_or(f64::NAN);
            (cosine, cosine - limit)
        }
        Limit::Platform => (m.rcond, m.rcond - limits::PLATFORM_MIN_RCOND),
        Limit::MassMatrix => (m.mass_pivot, m.mass_pivot - limits::DDM_MIN_PIVOT),
    }
}

impl Scan {
    /// The limits the box leaves, in order.
    pub fn left(&self) -> impl Iterator<Item = &Worst> {
        self.worst.iter().filter(|w| w.leaves())
    }

    /// One line saying where `worst` falls and how it compares.
    pub fn describe(&self, worst: &Worst) -> String {
        let (value, at) = (worst.value, worst.at);
        // Where a rod cannot reach, its leg's other measures do not exist.
        let unreachable = || format!("undefined (the rod cannot reach its S joint) at {at}");
        match worst.limit {
            Limit::Reach { leg } => format!(
                "leg {} reach: the closure's radicand over ℓ² down to {} (limit 0) at {at}",
                leg + 1,
                number(value)
            ),
            Limit::Stroke { leg } if value.is_nan() => {
                let kind = &self.kinds[leg];
                format!(
                    "leg {} {}: {} {}",
                    leg + 1,
                    kind.travel_name(),
                    kind.actuated_name(),
                    unreachable()
                )
            }
            Limit::UJoint { leg } | Limit::Transmission { leg } if value.is_nan() => {
                let what = match worst.limit {
                    Limit::UJoint { .. } => "U joint",
                    _ => transmission(&self.kinds[leg]).map_or("?", |(what, _)| what),
                };
                format!("leg {} {what}: {}", leg + 1, unreachable())
            }
            Limit::Stroke { leg } => {
                let [low, high] = self.strokes[leg];
                let end = if value - low < high - value {
                    "min"
                } else {
                    "max"
                };
                let kind = &self.kinds[leg];
                let (limits, coordinate) = (kind.travel_name(), kind.actuated_name());
                let show = |x: f64| match Coordinate::of(kind) {
                    Coordinate::Length => quantity(x, "m"),
                    Coordinate::Angle => degrees(x.to_degrees()),
                };
                let spare = if worst.leaves() {
                    format!("{} past its {end}", show(-worst.margin))
                } else {
                    format!("{} from its {end}", show(worst.margin))
                };
                format!(
                    "leg {} {limits} [{}, {}]: {coordinate} {}, {spare}, at {at}",
                    leg + 1,
                    show(low),
                    show(high),
                    show(value)
                )
            }
            Limit::Transmission { leg } => {
                let (what, limit) = transmission(&self.kinds[leg]).unwrap_or(("?", f64::NAN));
                format!(
                    "leg {} {what} down to {} (limit {}) at {at}",
                    leg + 1,
                    number(value),
                    number(limit)
                )
            }
            Limit::UJoint { leg } => format!(
                "leg {} U joint: |s x u| down to {} (limit {}) at {at}",
                leg + 1,
                number(value),
                number(limits::U_JOINT_MIN_SINE)
            ),
            Limit::Platform => format!(
                "platform conditioning: rcond down to {} (limit {}) at {at}",
                number(value),
                number(limits::PLATFORM_MIN_RCOND)
            ),
            Limit::MassMatrix => format!(
                "DDM mass matrix: pivot ratio down to {} (limit {}) at {at}",
                number(value),
                number(limits::DDM_MIN_PIVOT)
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use hexgen::Engine;
    use hexgen::ModelError;
    use hexgen::geometry::Body;
    use hexgen::state::{IdmInput, PlatformAcceleration, PlatformState};

    fn sample() -> Geometry {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../geometries/sample.toml");
        Geometry::from_path(path).unwrap_or_else(|e| panic!("{e}"))
    }

    /// The IDM at rest at `offset` from home.
    fn idm_at(geometry: &Geometry, offset: &Offset) -> Result<(), ModelError> {
        let o = offset.0;
        let rpy = std::array::from_fn(|k| (geometry.home.rpy_deg[k] + o[3 + k]).to_radians());
        let state = PlatformState {
            position: std::array::from_fn(|k| geometry.home.position[k] + o[k]),
            rotation: rpy_to_rotation(rpy),
            velocity: [0.0; 3],
            angular_velocity: [0.0; 3],
        };
        let accel = PlatformAcceleration {
            acceleration: [0.0; 3],
            angular_acceleration: [0.0; 3],
        };
        Reference::new(geometry.clone())
            .idm(&IdmInput { state, accel })
            .map(|_| ())
    }

    #[test]
    fn the_sample_box_is_inside_every_limit_and_its_corners_are_scanned() {
        let geometry = sample();
        let scan = scan(&geometry);
        assert_eq!(scan.poses, LEVELS.pow(6));
        assert_eq!(scan.worst.len(), 14, "six strokes, six U joints, two");
        assert_eq!(scan.left().count(), 0);
        // The legs come closest to their strokes at corners of the box.
        for worst in &scan.worst[..6] {
            let half = [0.05, 0.05, 0.05, 10.0, 10.0, 10.0];
            let at_corner = worst
                .at
                .0
                .iter()
                .zip(half)
                .all(|(o, h)| (o.abs() - h).abs() < 1e-12);
            assert!(at_corner, "{:?}", worst.at);
            assert!(idm_at(&geometry, &worst.at).is_ok());
        }
    }

    /// The case: ±0.30 m around the sample's home is accepted by the
    /// reader, and the models refuse at the poses the scan names.
    #[test]
    fn a_box_past_the_strokes_is_left_at_the_pose_the_models_refuse() {
        let mut geometry = sample();
        geometry.workspace.translation = [0.3; 3];
        let scan = scan(&geometry);
        let left: Vec<_> = scan.left().collect();
        assert_eq!(left.len(), 6, "every leg's stroke, nothing else");
        for (leg, worst) in left.iter().enumerate() {
            assert_eq!(worst.limit, Limit::Stroke { leg });
            let [low, high] = geometry.legs[leg].actuator.stroke;
            assert!(worst.value > high || worst.value < low, "{worst:?}");
            let refused = idm_at(&geometry, &worst.at);
            assert!(
                matches!(refused, Err(ModelError::OutOfStroke { .. })),
                "{refused:?}"
            );
            let line = scan.describe(worst);
            assert!(
                line.starts_with(&format!("leg {} stroke", leg + 1)),
                "{line}"
            );
            assert!(
                line.contains("past its") && line.contains("at home + (x "),
                "{line}"
            );
        }
    }

    #[test]
    fn a_massless_robot_leaves_the_mass_matrix_limit_only() {
        let mut geometry = sample();
        let none = Body {
            mass: 0.0,
            com: [0.0; 3],
            inertia: [[0.0; 3]; 3],
        };
        geometry.platform = none;
        for leg in &mut geometry.legs {
            (leg.cylinder, leg.rod) = (none, none);
            leg.actuator.inertia = 0.0;
        }
        let scan = scan(&geometry);
        let left: Vec<_> = scan.left().map(|w| w.limit).collect();
        assert_eq!(left, [Limit::MassMatrix]);
    }

    #[test]
    fn a_nan_margin_is_worse_than_any_number() {
        assert!(worse(f64::NAN, 1.0) && worse(f64::NAN, f64::INFINITY));
        assert!(!worse(1.0, f64::NAN) && !worse(f64::NAN, f64::NAN));
        assert!(worse(-1.0, 0.0) && !worse(0.0, -1.0));
        let nan = Worst {
            limit: Limit::Platform,
            value: f64::NAN,
            margin: f64::NAN,
            at: Offset([0.0; 6]),
        };
        assert!(nan.leaves());
    }
}
