//! The legs' actuators as a run records them: each leg's actuated coordinate, in its kind's words and unit.
//!
//! A U-P-S leg's actuator sets its length (m, a force in N), a P-U-S leg's
//! its slider's position on the rail (m, N), an R-U-S leg's its crank's
//! angle (rad, a torque in N·m) (`legs.md`). The record, the summary and
//! the plots say which, so that a rotary hexapod's crank angles are never
//! read as lengths, nor compared with a stroke in metres.

use crate::geometry::{Geometry, Leg, LegKind};
use crate::limits::Coordinate;
use crate::reference;
use crate::state::{PlatformState, Pose};

/// What one leg's actuator drives, and its limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Actuator {
    pub kind: LegKind,
    /// The actuated coordinate's unit.
    pub coordinate: Coordinate,
    /// `[min, max]` of the coordinate (a crank's range in rad).
    pub stroke: [f64; 2],
}

impl Actuator {
    pub fn of(leg: &Leg) -> Actuator {
        Actuator {
            kind: leg.kind,
            coordinate: Coordinate::of(&leg.kind),
            stroke: leg.actuator.stroke,
        }
    }

    /// The six actuators of `geometry`.
    pub fn all(geometry: &Geometry) -> [Actuator; 6] {
        geometry.legs.each_ref().map(Actuator::of)
    }

    /// The coordinates of a kind, for a person: `"leg lengths"`,
    /// `"crank angles"`, `"slider positions"` ([`LegKind::actuated_name`]).
    pub fn positions_name(&self) -> String {
        format!("{}s", self.kind.actuated_name())
    }

    /// What bounds them: `"stroke"` or (a crank's) `"range"`.
    pub fn limits_name(&self) -> &'static str {
        self.kind.travel_name()
    }

    /// The force on it: `"force"` or `"torque"`.
    pub fn force_name(&self) -> &'static str {
        self.coordinate.force_name()
    }

    /// Leg `leg`'s (1-based) CSV columns, position and force:
    /// `length_1_m`/`force_1_N`, `slider_1_m`/`force_1_N` or
    /// `crank_1_rad`/`torque_1_Nm`.
    pub fn columns(&self, leg: usize) -> [String; 2] {
        let stem = match self.kind {
            LegKind::Ups => "length",
            LegKind::Rus(_) => "crank",
            LegKind::Pus(_) => "slider",
        };
        let force_unit = match self.coordinate {
            Coordinate::Length => "N",
            Coordinate::Angle => "Nm",
        };
        [
            format!("{stem}_{leg}_{}", self.coordinate.unit()),
            format!("{}_{leg}_{force_unit}", self.force_name()),
        ]
    }
}

/// The legs of each kind among `actuators`, kinds in the order of their
/// first leg: one group for a robot of one kind.
pub fn groups(actuators: &[Actuator; 6]) -> Vec<(Actuator, Vec<usize>)> {
    let mut groups: Vec<(Actuator, Vec<usize>)> = Vec::new();
    for (leg, actuator) in actuators.iter().enumerate() {
        let name = actuator.kind.name();
        match groups.iter_mut().find(|(a, _)| a.kind.name() == name) {
            Some((_, legs)) => legs.push(leg),
            None => groups.push((*actuator, vec![leg])),
        }
    }
    groups
}

/// The unit a single reading of every actuator is in (an encoder's
/// resolution, the forward kinematics' residual): `"m"` or `"rad"`, or
/// `"m or rad"` for a robot of both.
pub fn reading_unit(actuators: &[Actuator; 6]) -> &'static str {
    let first = actuators[0].coordinate;
    if actuators.iter().all(|a| a.coordinate == first) {
        first.unit()
    } else {
        "m or rad"
    }
}

/// What `geometry`'s actuators read at `state`'s pose (`legs.md`'s actuated
/// coordinates, a crank's angle in the turn of its range).
pub fn positions(geometry: &Geometry, state: &PlatformState) -> [f64; 6] {
    let pose = Pose {
        position: state.position,
        rotation: state.rotation,
    };
    reference::actuator_positions(geometry, &pose)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn example(name: &str) -> Geometry {
        let path = format!("{}/../geometries/{name}.toml", env!("CARGO_MANIFEST_DIR"));
        Geometry::from_path(&path).expect("the example reads")
    }

    #[test]
    fn each_kind_says_what_its_actuator_is() {
        let sample = Actuator::all(&example("sample"));
        assert_eq!(sample[0].columns(1), ["length_1_m", "force_1_N"]);
        assert_eq!(reading_unit(&sample), "m");
        let rotary = Actuator::all(&example("rotary"));
        assert_eq!(rotary[5].columns(6), ["crank_6_rad", "torque_6_Nm"]);
        assert_eq!(rotary[0].positions_name(), "crank angles");
        assert_eq!(rotary[0].limits_name(), "range");
        assert_eq!(reading_unit(&rotary), "rad");
        let hexaglide = Actuator::all(&example("hexaglide"));
        assert_eq!(hexaglide[0].columns(1), ["slider_1_m", "force_1_N"]);
        let mixed = [
            sample[0],
            rotary[1],
            rotary[2],
            hexaglide[3],
            sample[4],
            sample[5],
        ];
        let groups: Vec<(&str, Vec<usize>)> = groups(&mixed)
            .into_iter()
            .map(|(a, legs)| (a.kind.name(), legs))
            .collect();
        assert_eq!(
            groups,
            [
                ("UPS", vec![0, 4, 5]),
                ("RUS", vec![1, 2]),
                ("PUS", vec![3])
            ]
        );
        assert_eq!(reading_unit(&mixed), "m or rad");
    }

    /// A U-P-S leg's actuator reads its length `|p + R b − A|`.
    #[test]
    fn a_ups_actuator_reads_the_leg_length() {
        let geometry = example("sample");
        let home = Pose::home(&geometry);
        let state = PlatformState {
            position: home.position,
            rotation: home.rotation,
            velocity: [0.0; 3],
            angular_velocity: [0.0; 3],
        };
        let read = positions(&geometry, &state);
        for (leg, q) in geometry.legs.iter().zip(read) {
            let b: [f64; 3] = std::array::from_fn(|k| {
                home.position[k]
                    + (0..3)
                        .map(|j| home.rotation[k][j] * leg.platform[j])
                        .sum::<f64>()
            });
            let length = (0..3)
                .map(|k| (b[k] - leg.base[k]).powi(2))
                .sum::<f64>()
                .sqrt();
            assert!((q - length).abs() <= 1e-15 * length, "{q} vs {length}");
        }
    }
}
