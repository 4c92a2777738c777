//! The forward kinematics against the IDM's own joint coordinates, over any
//! engine: round trips on workspace states, tracking along `simulate`'s
//! manoeuvre, and the basin of the search from home.

use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::fmt;

use hexgen::simulate::Manoeuvre;
use hexgen::state::{
    FkInput, FkOutput, IdmInput, PlatformAcceleration, PlatformState, Pose, WorkspaceSampler,
    rpy_to_rotation,
};
use hexgen::{Engine, Geometry, ModelError};
use nalgebra::{Matrix3, Rotation3, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Each leg's actuated coordinate among its `[q1, q2, q3]`
/// ([`LegKind::actuated`](hexgen::geometry::LegKind::actuated)).
pub fn actuated(geometry: &Geometry, joints: &[[f64; 3]; 6]) -> [f64; 6] {
    std::array::from_fn(|i| joints[i][geometry.legs[i].kind.actuated()])
}

/// What the actuators of a robot in `input`'s motion measure, per the IDM,
/// with `guess` (or none: home) as where to start.
pub fn measured(
    engine: &dyn Engine,
    geometry: &Geometry,
    input: &IdmInput,
    guess: Option<Pose>,
) -> Result<FkInput, ModelError> {
    let idm = engine.idm(input)?;
    Ok(FkInput {
        actuator_positions: actuated(geometry, &idm.joint_positions),
        actuator_rates: Some(actuated(geometry, &idm.joint_velocities)),
        actuator_accelerations: Some(actuated(geometry, &idm.joint_accelerations)),
        guess,
    })
}

/// The pose of a state.
pub fn pose_of(state: &PlatformState) -> Pose {
    Pose {
        position: state.position,
        rotation: state.rotation,
    }
}

fn rotation(rows: &[[f64; 3]; 3]) -> Rotation3<f64> {
    Rotation3::from_matrix_unchecked(Matrix3::from_fn(|i, j| rows[i][j]))
}

/// How far `a` is from `b`: `|p_a − p_b|` (m) and the angle of `R_a R_bᵀ` (rad).
pub fn pose_error(a: &Pose, b: &Pose) -> (f64, f64) {
    let position = (Vector3::from(a.position) - Vector3::from(b.position)).norm();
    let turn = rotation(&a.rotation) * rotation(&b.rotation).inverse();
    let m = turn.matrix();
    // atan2(sin, cos): accurate at every angle (an acos of the trace is blind below 1e-8).
    let sine = Vector3::new(
        m[(2, 1)] - m[(1, 2)],
        m[(0, 2)] - m[(2, 0)],
        m[(1, 0)] - m[(0, 1)],
    )
    .norm()
        / 2.0;
    let angle = sine.atan2((m.trace() - 1.0) / 2.0);
    (position, angle)
}

/// How many answers took each number of steps.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Histogram(pub BTreeMap<usize, usize>);

impl Histogram {
    pub fn add(&mut self, iterations: usize) {
        *self.0.entry(iterations).or_default() += 1;
    }

    pub fn total(&self) -> usize {
        self.0.values().sum()
    }

    pub fn max(&self) -> Option<usize> {
        self.0.keys().next_back().copied()
    }

    pub fn mean(&self) -> f64 {
        let sum: usize = self.0.iter().map(|(k, n)| k * n).sum();
        sum as f64 / self.total() as f64
    }
}

impl fmt::Display for Histogram {
    /// `steps: count (share)`, one entry per number of steps.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let total = self.total() as f64;
        let entries: Vec<String> = self
            .0
            .iter()
            .map(|(k, n)| format!("{k}: {n} ({:.1} %)", 100.0 * *n as f64 / total))
            .collect();
        write!(f, "{}", entries.join(", "))
    }
}

/// The largest deviation of a series of vectors from their true values,
/// relative to the largest true value of the series.
#[derive(Clone, Debug, Default)]
pub struct Series {
    pub deviation: f64,
    pub scale: f64,
    pub at: String,
}

impl Series {
    fn record(&mut self, at: impl FnOnce() -> String, actual: &[f64], expected: &[f64]) {
        let deviation = actual
            .iter()
            .zip(expected)
            .fold(0.0f64, |m, (a, e)| m.max((a - e).abs()));
        self.scale = expected.iter().fold(self.scale, |m, e| m.max(e.abs()));
        if deviation > self.deviation || deviation.is_nan() || self.at.is_empty() {
            self.deviation = if deviation.is_nan() {
                f64::INFINITY
            } else {
                deviation.max(self.deviation)
            };
            self.at = at();
        }
    }

    pub fn relative(&self) -> f64 {
        self.deviation / self.scale
    }
}

impl fmt::Display for Series {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{:.1e} (at {})", self.relative(), self.at)
    }
}

/// What a series of FK answers measured against the states they came from.
#[derive(Clone, Debug, Default)]
pub struct Agreement {
    /// Largest `|p − p_true|` (m).
    pub position: f64,
    /// Largest rotation angle between `R` and `R_true` (rad).
    pub angle: f64,
    /// `v`, `ω`, `a`, `α`, each against the largest true value in the series.
    pub rates: [Series; 4],
    /// Largest final residual.
    pub residual: f64,
    pub iterations: Histogram,
}

impl Agreement {
    /// The worst of [`Agreement::rates`].
    pub fn worst_rate(&self) -> &Series {
        self.rates
            .iter()
            .max_by(|a, b| a.relative().total_cmp(&b.relative()))
            .expect("four series")
    }

    fn record(&mut self, at: impl Fn(&str) -> String, out: &FkOutput, truth: &IdmInput) {
        let (position, angle) = pose_error(&out.pose, &pose_of(&truth.state));
        self.position = self.position.max(position);
        self.angle = self.angle.max(angle);
        self.residual = self.residual.max(out.residual);
        self.iterations.add(out.iterations);
        let (twist, accel) = (out.twist.expect("rates given"), out.accel.expect("given"));
        let (state, a) = (&truth.state, &truth.accel);
        let pairs: [(&str, &[f64], &[f64]); 4] = [
            ("velocity", &twist.velocity, &state.velocity),
            (
                "angular_velocity",
                &twist.angular_velocity,
                &state.angular_velocity,
            ),
            ("acceleration", &accel.acceleration, &a.acceleration),
            (
                "angular_acceleration",
                &accel.angular_acceleration,
                &a.angular_acceleration,
            ),
        ];
        for (series, (what, actual, expected)) in self.rates.iter_mut().zip(pairs) {
            series.record(|| at(what), actual, expected);
        }
    }
}

/// `count` random workspace states: the IDM's joint coordinates, rates and
/// accelerations, then the FK from home. Fails on the first refusal.
pub fn round_trip(
    engine: &dyn Engine,
    geometry: &Geometry,
    count: usize,
    seed: u64,
) -> Result<Agreement, String> {
    let mut sampler = WorkspaceSampler::new(geometry, seed);
    let mut agreement = Agreement::default();
    for k in 0..count {
        let truth = sampler.idm_input();
        let at = |what: &str| format!("{} round trip #{k} {what}", geometry.name);
        let input =
            measured(engine, geometry, &truth, None).map_err(|e| format!("{}: {e}", at("idm")))?;
        let out = engine
            .fk(&input)
            .map_err(|e| format!("{}: {e}", at("fk")))?;
        agreement.record(at, &out, &truth);
    }
    Ok(agreement)
}

/// Along `simulate`'s manoeuvre of `duration` sampled every `dt`: the FK
/// of each sample from the previous sample's answer (the first from home).
pub fn tracking(
    engine: &dyn Engine,
    geometry: &Geometry,
    duration: f64,
    dt: f64,
) -> Result<Agreement, String> {
    let manoeuvre = Manoeuvre::new(geometry, duration);
    let steps = (duration / dt).round() as usize;
    let mut agreement = Agreement::default();
    let mut guess = None;
    for k in 0..=steps {
        let target = manoeuvre.at(k as f64 * dt);
        let truth = IdmInput {
            state: target.state,
            accel: target.accel,
        };
        let at = |what: &str| format!("{} tracking t = {} s {what}", geometry.name, k as f64 * dt);
        let input =
            measured(engine, geometry, &truth, guess).map_err(|e| format!("{}: {e}", at("idm")))?;
        let out = engine
            .fk(&input)
            .map_err(|e| format!("{}: {e}", at("fk")))?;
        agreement.record(at, &out, &truth);
        guess = Some(out.pose);
    }
    Ok(agreement)
}

/// Where a search from home ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Outcome {
    /// At the pose the actuator positions came from (within 1e-9 m and rad).
    True,
    /// At another pose with the same actuator positions: another assembly.
    Other,
    /// No convergence within the bound.
    NotConverged,
    /// A singular Jacobian on the way or at the end.
    Singular,
    /// The search refused for another reason (not expected).
    Refused,
}

impl Outcome {
    pub const ALL: [Outcome; 5] = [
        Outcome::True,
        Outcome::Other,
        Outcome::NotConverged,
        Outcome::Singular,
        Outcome::Refused,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Outcome::True => "the true pose",
            Outcome::Other => "another assembly",
            Outcome::NotConverged => "no convergence",
            Outcome::Singular => "singular",
            Outcome::Refused => "refused otherwise",
        }
    }
}

/// One search of the basin study.
#[derive(Clone, Copy, Debug)]
pub struct Trial {
    /// `max_k |offset_k| / half-range_k` over the six axes: 1 on the
    /// workspace box's boundary, 3 on that of the box three times as large.
    pub distance: f64,
    /// Whether every actuator position is inside its stroke in the
    /// geometry as given (the study itself runs with the strokes opened).
    pub in_stroke: bool,
    pub outcome: Outcome,
    /// The answer's own [`Trial::distance`], when there is one.
    pub answer_distance: Option<f64>,
    /// Steps taken (for an answer) or the steps before the refusal.
    pub iterations: usize,
}

/// `geometry` with every stroke opened to `[0, 2 · max]`: the basin of the
/// search itself, without the stroke check that would refuse most poses
/// far outside the workspace. (The FK's tolerance grows by 2 with it.)
pub fn opened(geometry: &Geometry) -> Geometry {
    let mut opened = geometry.clone();
    for leg in &mut opened.legs {
        leg.actuator.stroke = [0.0, 2.0 * leg.actuator.stroke[1]];
    }
    opened
}

/// A pose at box distance `scale · |offset|∞` from home, `offset` in the
/// unit box `[−1, 1]⁶` scaled by each axis' half-range (x, y, z, roll,
/// pitch, yaw).
fn pose_at(geometry: &Geometry, offset: [f64; 6]) -> PlatformState {
    let home = geometry.home.position;
    let rpy = geometry.home.rpy_deg.map(f64::to_radians);
    let half = geometry.workspace.translation;
    let turn = geometry.workspace.rotation_deg.map(f64::to_radians);
    PlatformState {
        position: std::array::from_fn(|k| home[k] + offset[k] * half[k]),
        rotation: rpy_to_rotation(std::array::from_fn(|k| rpy[k] + offset[3 + k] * turn[k])),
        velocity: [0.0; 3],
        angular_velocity: [0.0; 3],
    }
}

/// The inverse of [`pose_at`]'s scaling: `max_k |offset_k|` of `pose`.
fn box_distance(geometry: &Geometry, pose: &Pose) -> f64 {
    let (roll, pitch, yaw) = rotation(&pose.rotation).euler_angles();
    let home = geometry.home.position;
    let rpy = geometry.home.rpy_deg.map(f64::to_radians);
    let half = geometry.workspace.translation;
    let turn = geometry.workspace.rotation_deg.map(f64::to_radians);
    let angles = [roll, pitch, yaw];
    (0..3)
        .map(|k| ((pose.position[k] - home[k]) / half[k]).abs())
        .chain((0..3).map(|k| {
            let turned = (angles[k] - rpy[k] + PI).rem_euclid(2.0 * PI) - PI;
            (turned / turn[k]).abs()
        }))
        .fold(0.0, f64::max)
}

/// The search from home for the actuator positions of the pose at `offset`
/// (box units, see [`pose_at`]), on `engine` built for [`opened`]`(geometry)`.
pub fn trial(engine: &dyn Engine, geometry: &Geometry, offset: [f64; 6]) -> Trial {
    let truth = IdmInput {
        state: pose_at(geometry, offset),
        accel: PlatformAcceleration {
            acceleration: [0.0; 3],
            angular_acceleration: [0.0; 3],
        },
    };
    let distance = offset.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let positions = match measured(engine, geometry, &truth, None) {
        Ok(input) => input.actuator_positions,
        Err(_) => {
            // The IDM refuses the pose itself (a singular one): no FK to try.
            return Trial {
                distance,
                in_stroke: false,
                outcome: Outcome::Singular,
                answer_distance: None,
                iterations: 0,
            };
        }
    };
    let in_stroke = geometry
        .legs
        .iter()
        .zip(&positions)
        .all(|(leg, q)| (leg.actuator.stroke[0]..=leg.actuator.stroke[1]).contains(q));
    let input = FkInput {
        actuator_positions: positions,
        actuator_rates: None,
        actuator_accelerations: None,
        guess: None,
    };
    let (outcome, answer_distance, iterations) = match engine.fk(&input) {
        Ok(out) => {
            let (position, angle) = pose_error(&out.pose, &pose_of(&truth.state));
            let true_pose = position <= 1e-9 && angle <= 1e-9;
            let outcome = if true_pose {
                Outcome::True
            } else {
                Outcome::Other
            };
            (
                outcome,
                Some(box_distance(geometry, &out.pose)),
                out.iterations,
            )
        }
        Err(ModelError::FkNotConverged { iterations, .. }) => {
            (Outcome::NotConverged, None, iterations)
        }
        Err(ModelError::FkSingular { iteration, .. }) => (Outcome::Singular, None, iteration),
        Err(_) => (Outcome::Refused, None, 0),
    };
    Trial {
        distance,
        in_stroke,
        outcome,
        answer_distance,
        iterations,
    }
}

/// `count` trials uniform in the workspace box scaled by `scale`.
pub fn basin_box(
    engine: &dyn Engine,
    geometry: &Geometry,
    scale: f64,
    count: usize,
    seed: u64,
) -> Vec<Trial> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..count)
        .map(|_| {
            let offset = std::array::from_fn(|_| scale * (2.0 * rng.random::<f64>() - 1.0));
            trial(engine, geometry, offset)
        })
        .collect()
}

/// `count` trials on the boundary of the box scaled by `distance` (a
/// uniform point of the unit box pushed out along its largest axis).
pub fn basin_shell(
    engine: &dyn Engine,
    geometry: &Geometry,
    distance: f64,
    count: usize,
    seed: u64,
) -> Vec<Trial> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..count)
        .map(|_| {
            let mut offset: [f64; 6] = std::array::from_fn(|_| 2.0 * rng.random::<f64>() - 1.0);
            let axis = rng.random_range(0..6);
            offset[axis] = offset[axis].signum();
            trial(engine, geometry, offset.map(|x| x * distance))
        })
        .collect()
}
