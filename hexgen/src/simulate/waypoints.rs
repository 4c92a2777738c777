//! A manoeuvre from a file of waypoints (`hexgen simulate --manoeuvre`).
//!
//! The file is TOML, one `[[waypoint]]` table per pose:
//!
//! ```toml
//! [[waypoint]]
//! time = 0.0                   # s; the first is 0, then strictly increasing
//! position = [0.0, 0.0, 0.0]   # m, offset from the geometry's [home] position (default 0)
//! rpy_deg = [0.0, 0.0, 0.0]    # deg, added to [home] rpy_deg (default 0)
//!
//! [[waypoint]]
//! time = 1.5
//! position = [0.0, 0.0, 0.04]
//! rpy_deg = [5.0, 0.0, 0.0]
//! ```
//!
//! at least two of them. The offsets are those of `[workspace]`
//! (`geometry.md`): position added to home's, roll, pitch, yaw added to
//! home's, `R = Rz(yaw) Ry(pitch) Rx(roll)`. Between two waypoints each of
//! the six coordinates follows the minimum-jerk profile
//! `a + (b − a)(10τ³ − 15τ⁴ + 6τ⁵)`, `τ` the fraction of the segment's
//! time: the platform is at rest with zero acceleration at every waypoint,
//! each coordinate moves monotonically from one waypoint to the next (so it
//! stays between their values), and the motion is twice differentiable, as
//! the controller's reference acceleration needs. Before the first and after
//! the last waypoint it holds still.

use std::fmt;
use std::path::Path;

use serde::Deserialize;
use toml::Spanned;

use super::trajectory::{Target, target};
use crate::geometry::Geometry;

/// A file of waypoints refused, with where.
#[derive(Clone, Debug, PartialEq)]
pub struct WaypointsError {
    /// The file as named to [`Waypoints::from_path`] (or the origin given).
    pub origin: String,
    /// The 1-based line, when the refusal belongs to one.
    pub line: Option<usize>,
    pub message: String,
}

impl fmt::Display for WaypointsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "{}:{line}: {}", self.origin, self.message),
            None => write!(f, "{}: {}", self.origin, self.message),
        }
    }
}

impl std::error::Error for WaypointsError {}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    waypoint: Vec<Spanned<Entry>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Entry {
    time: f64,
    #[serde(default)]
    position: [f64; 3],
    #[serde(default)]
    rpy_deg: [f64; 3],
}

/// One pose of the manoeuvre: time (s), and the offsets from home x, y, z
/// (m) and roll, pitch, yaw (rad).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Waypoint {
    time: f64,
    offset: [f64; 6],
}

/// A validated manoeuvre through waypoints around a geometry's home.
#[derive(Clone, Debug, PartialEq)]
pub struct Waypoints {
    home_position: [f64; 3],
    home_rpy: [f64; 3],
    points: Vec<Waypoint>,
}

impl Waypoints {
    /// Reads the file at `path` for `geometry`'s home.
    pub fn from_path(path: impl AsRef<Path>, geometry: &Geometry) -> Result<Self, WaypointsError> {
        let path = path.as_ref();
        let origin = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| WaypointsError {
            origin: origin.clone(),
            line: None,
            message: format!("cannot read the file: {e}"),
        })?;
        Waypoints::parse(&text, &origin, geometry)
    }

    /// Reads `text` (named `origin` in messages) for `geometry`'s home.
    pub fn parse(text: &str, origin: &str, geometry: &Geometry) -> Result<Self, WaypointsError> {
        let line_of = |offset: usize| 1 + text[..offset.min(text.len())].matches('\n').count();
        let refuse = |line: Option<usize>, message: String| WaypointsError {
            origin: origin.to_string(),
            line,
            message,
        };
        let file: File = toml::from_str(text).map_err(|e| {
            let line = e.span().map(|span| line_of(span.start));
            refuse(line, e.message().to_string())
        })?;
        if file.waypoint.len() < 2 {
            return Err(refuse(
                None,
                format!(
                    "a manoeuvre needs at least two [[waypoint]] tables, not {}",
                    file.waypoint.len()
                ),
            ));
        }
        let mut points: Vec<Waypoint> = Vec::with_capacity(file.waypoint.len());
        for (index, entry) in file.waypoint.iter().enumerate() {
            let line = Some(line_of(entry.span().start));
            let Entry {
                time,
                position,
                rpy_deg,
            } = *entry.get_ref();
            let numbers = std::iter::once(time).chain(position).chain(rpy_deg);
            if numbers.clone().any(|x| !x.is_finite()) {
                return Err(refuse(
                    line,
                    format!("waypoint {}: every number must be finite", index + 1),
                ));
            }
            match points.last() {
                None if time != 0.0 => {
                    return Err(refuse(
                        line,
                        format!("the first waypoint's time must be 0, not {time}"),
                    ));
                }
                Some(previous) if time <= previous.time => {
                    return Err(refuse(
                        line,
                        format!(
                            "waypoint {}: time {time} s is not after the previous one's, {} s",
                            index + 1,
                            previous.time
                        ),
                    ));
                }
                _ => {}
            }
            let angles = rpy_deg.map(f64::to_radians);
            points.push(Waypoint {
                time,
                offset: [
                    position[0],
                    position[1],
                    position[2],
                    angles[0],
                    angles[1],
                    angles[2],
                ],
            });
        }
        Ok(Waypoints {
            home_position: geometry.home.position,
            home_rpy: geometry.home.rpy_deg.map(f64::to_radians),
            points,
        })
    }

    /// The last waypoint's time (s).
    pub fn duration(&self) -> f64 {
        self.points[self.points.len() - 1].time
    }

    /// The target at time `t`.
    pub fn at(&self, t: f64) -> Target {
        let points = &self.points;
        // The segment [a, b] holding t; held still outside the first and last.
        let after = points.partition_point(|p| p.time <= t);
        let axes: [[f64; 3]; 6] = if after == 0 || after == points.len() {
            let held = if after == 0 {
                &points[0]
            } else {
                &points[after - 1]
            };
            std::array::from_fn(|k| [held.offset[k], 0.0, 0.0])
        } else {
            let (a, b) = (&points[after - 1], &points[after]);
            let span = b.time - a.time;
            let tau = (t - a.time) / span;
            let (s, ds, dds) = minimum_jerk(tau);
            std::array::from_fn(|k| {
                let change = b.offset[k] - a.offset[k];
                [
                    a.offset[k] + change * s,
                    change * ds / span,
                    change * dds / (span * span),
                ]
            })
        };
        target(self.home_position, self.home_rpy, &axes)
    }
}

/// `s(τ) = 10τ³ − 15τ⁴ + 6τ⁵` and its first two derivatives in `τ`: from 0
/// to 1 with zero rate and acceleration at both ends.
fn minimum_jerk(tau: f64) -> (f64, f64, f64) {
    let (t2, t3) = (tau * tau, tau * tau * tau);
    (
        t3 * (10.0 - 15.0 * tau + 6.0 * t2),
        30.0 * t2 * (1.0 - 2.0 * tau + t2),
        60.0 * tau * (1.0 - 3.0 * tau + 2.0 * t2),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simulate::rotation;

    fn sample() -> Geometry {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../geometries/sample.toml");
        Geometry::from_path(path).expect("the sample geometry is valid")
    }

    const HEAVE_AND_ROLL: &str = "\
[[waypoint]]
time = 0.0

[[waypoint]]
time = 1.0
position = [0.0, 0.0, 0.04]
rpy_deg = [5.0, 0.0, 0.0]

[[waypoint]]
time = 2.5
position = [0.01, 0.0, -0.02]
";

    #[test]
    fn at_each_waypoint_the_platform_is_there_at_rest() {
        let geometry = sample();
        let waypoints = Waypoints::parse(HEAVE_AND_ROLL, "heave.toml", &geometry).expect("valid");
        assert_eq!(waypoints.duration(), 2.5);
        let expected = [
            (0.0, [0.0, 0.0, 0.6], 0.0),
            (1.0, [0.0, 0.0, 0.64], 5.0),
            (2.5, [0.01, 0.0, 0.58], 0.0),
            (9.0, [0.01, 0.0, 0.58], 0.0),
        ];
        for (t, position, roll_deg) in expected {
            let target = waypoints.at(t);
            let s = target.state;
            for (a, b) in s.position.iter().zip(position) {
                assert!((a - b).abs() < 1e-15, "{t}: {:?}", s.position);
            }
            let rpy = rotation::rpy(&rotation::matrix(&s.rotation));
            assert!(
                (rpy[0] - f64::to_radians(roll_deg)).abs() < 1e-15,
                "{t}: {rpy:?}"
            );
            let rates = [
                &s.velocity[..],
                &s.angular_velocity,
                &target.accel.acceleration,
                &target.accel.angular_acceleration,
            ]
            .concat();
            assert!(rates.iter().all(|x| x.abs() < 1e-12), "{t}: {rates:?}");
        }
    }

    /// Central differences of the pose against the analytic rates inside
    /// segments; across a waypoint the acceleration is continuous (zero on
    /// both sides) though the jerk jumps, so it vanishes like the distance.
    #[test]
    fn the_rates_are_the_derivatives_of_the_pose() {
        let waypoints = Waypoints::parse(HEAVE_AND_ROLL, "heave.toml", &sample()).expect("valid");
        // Each quantity's largest component over the motion: what its
        // errors are measured against, in its own units.
        let peak = |f: &dyn Fn(&Target) -> [f64; 3]| -> f64 {
            (0..=2500)
                .flat_map(|i| f(&waypoints.at(f64::from(i) * 1e-3)))
                .fold(0.0, |m: f64, x| m.max(x.abs()))
        };
        let peak_acceleration = peak(&|x| x.accel.acceleration);
        let peak_angular_acceleration = peak(&|x| x.accel.angular_acceleration);
        // At rest at a waypoint, the acceleration grows as the jerk: a
        // minimum-jerk segment's peak jerk is 10.4 peak accelerations per
        // span (60 D/T³ against 10 D/(√3 T²)); the shortest span bounds all.
        let times: Vec<f64> = waypoints.points.iter().map(|p| p.time).collect();
        let shortest = times
            .windows(2)
            .map(|t| t[1] - t[0])
            .fold(f64::INFINITY, f64::min);
        for h in [1e-4, 1e-6] {
            for side in [waypoints.at(1.0 - h), waypoints.at(1.0 + h)] {
                let near_rest = |a: [f64; 3], peak: f64| {
                    assert!(
                        a.iter().all(|x| x.abs() <= 11.0 * h / shortest * peak),
                        "{h}: {a:?} against a peak of {peak}"
                    );
                };
                near_rest(side.accel.acceleration, peak_acceleration);
                near_rest(side.accel.angular_acceleration, peak_angular_acceleration);
            }
        }
        let h = 1e-5;
        let peak_velocity = peak(&|x| x.state.velocity);
        for t in [0.21, 0.77, 1.63, 2.2] {
            let (before, now, after) = (waypoints.at(t - h), waypoints.at(t), waypoints.at(t + h));
            let close = |what: &str, numeric: [f64; 3], analytic: [f64; 3], size: f64| {
                for (n, a) in numeric.iter().zip(analytic) {
                    assert!(
                        (n - a).abs() <= 1e-6 * size,
                        "{what} at {t}: {numeric:?} vs {analytic:?}"
                    );
                }
            };
            let diff = |f: &dyn Fn(&Target) -> [f64; 3]| -> [f64; 3] {
                let (a, b) = (f(&after), f(&before));
                std::array::from_fn(|k| (a[k] - b[k]) / (2.0 * h))
            };
            close(
                "velocity",
                diff(&|x| x.state.position),
                now.state.velocity,
                peak_velocity,
            );
            close(
                "acceleration",
                diff(&|x| x.state.velocity),
                now.accel.acceleration,
                peak_acceleration,
            );
            close(
                "angular acceleration",
                diff(&|x| x.state.angular_velocity),
                now.accel.angular_acceleration,
                peak_angular_acceleration,
            );
        }
    }

    #[test]
    fn each_coordinate_stays_between_its_waypoints() {
        let waypoints = Waypoints::parse(HEAVE_AND_ROLL, "heave.toml", &sample()).expect("valid");
        for i in 0..=1000 {
            let t = 1.0 * f64::from(i) / 1000.0;
            let z = waypoints.at(t).state.position[2];
            assert!((0.6..=0.64 + 1e-15).contains(&z), "{t}: {z}");
        }
    }

    #[test]
    fn a_bad_file_is_refused_with_its_line() {
        let geometry = sample();
        let cases = [
            ("[[waypoint]]\ntime = 0.0\n", None, "at least two"),
            (
                "[[waypoint]]\ntime = 0.5\n\n[[waypoint]]\ntime = 1.0\n",
                Some(1),
                "first waypoint's time must be 0",
            ),
            (
                "[[waypoint]]\ntime = 0.0\n\n[[waypoint]]\ntime = 1.0\n\n[[waypoint]]\ntime = 1.0\n",
                Some(7),
                "waypoint 3: time 1 s is not after",
            ),
            (
                "[[waypoint]]\ntime = 0.0\n\n[[waypoint]]\ntime = 1.0\nposition = [0.0, nan, 0.0]\n",
                Some(4),
                "waypoint 2: every number must be finite",
            ),
            (
                "[[waypoint]]\ntime = 0.0\nspeed = 3\n\n[[waypoint]]\ntime = 1.0\n",
                Some(3),
                "unknown field `speed`",
            ),
            (
                "[[waypoint]]\ntime = 0.0\n\n[[waypoint]]\nposition = [0.0, 0.0, 0.1]\n",
                Some(4),
                "missing field `time`",
            ),
        ];
        for (text, line, message) in cases {
            let error = Waypoints::parse(text, "bad.toml", &geometry).expect_err(text);
            assert_eq!(
                (error.line, error.origin.as_str()),
                (line, "bad.toml"),
                "{error}"
            );
            assert!(error.message.contains(message), "{error}");
        }
    }
}
