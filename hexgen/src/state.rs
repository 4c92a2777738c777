//! The platform's motion and the models' answers, with the names and
//! meanings of `eval.md` (all vectors in the base frame F0).

use crate::geometry::Geometry;
use crate::limits::ModelError;
use crate::numbers;
use crate::numbers::Numbers;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

numbers! {
    /// Pose and twist of the platform: what both models take.
    pub struct PlatformState {
        /// `p`: the origin of the platform frame Fp in the base frame F0 (m).
        pub position: [T; 3] as "p",
        /// `R`, row by row: its columns are Fp's axes in F0.
        pub rotation: [[T; 3]; 3] as "r",
        /// `v = dp/dt`, in F0 (m/s).
        pub velocity: [T; 3] as "v",
        /// `ω`, the platform's angular velocity, in F0 (rad/s).
        pub angular_velocity: [T; 3] as "omega",
    }
}

numbers! {
    /// The platform's acceleration.
    pub struct PlatformAcceleration {
        /// `a = dv/dt`, in F0 (m/s²).
        pub acceleration: [T; 3] as "a",
        /// `α = dω/dt`, in F0 (rad/s²).
        pub angular_acceleration: [T; 3] as "alpha",
    }
}

numbers! {
    /// What the inverse dynamic model takes: the platform's motion.
    pub struct IdmInput {
        #[serde(flatten)]
        pub state: PlatformState<T>,
        #[serde(flatten)]
        pub accel: PlatformAcceleration<T>,
    }
}

numbers! {
    /// What the direct dynamic model takes: the platform's pose and twist,
    /// and the actuator forces.
    pub struct DdmInput {
        #[serde(flatten)]
        pub state: PlatformState<T>,
        /// The six actuator forces `τ`, in leg order (N for a prismatic
        /// actuator, positive pushing the leg longer; N·m for a revolute one).
        pub forces: [T; 6] as "tau",
    }
}

numbers! {
    /// What the inverse dynamic model gives.
    pub struct IdmOutput {
        /// The six actuator forces `τ`, in leg order (N for a prismatic
        /// actuator, positive pushing the leg longer; N·m for a revolute one).
        pub forces: [T; 6] as "tau",
        /// Per leg, `[q1, q2, q3]`: for a U-P-S leg the U joint's angles
        /// (rad) and the leg length between joint centres (m); for a rotary
        /// or rail leg the actuated coordinate first (`legs.md`).
        pub joint_positions: [[T; 3]; 6] as "q",
        /// Per leg, `[q1d, q2d, q3d]`.
        pub joint_velocities: [[T; 3]; 6] as "qd",
        /// Per leg, `[q1dd, q2dd, q3dd]`.
        pub joint_accelerations: [[T; 3]; 6] as "qdd",
        /// Per leg, the force it applies to the platform at its S joint,
        /// in F0 (N).
        pub spherical_forces: [[T; 3]; 6] as "f",
    }
}

numbers! {
    /// What the direct dynamic model gives.
    pub struct DdmOutput {
        #[serde(flatten)]
        pub accel: PlatformAcceleration<T>,
        /// Per leg, `[q1dd, q2dd, q3dd]`.
        pub joint_accelerations: [[T; 3]; 6] as "qdd",
    }
}

numbers! {
    /// What the generated forward kinematics takes: the six actuators'
    /// positions, and the pose its search starts from (one Newton step
    /// steps from it).
    pub struct FkSearchInput {
        /// Each leg's actuated coordinate, in leg order (`eval.md`'s
        /// `actuator_positions`: m for a U-P-S leg's length).
        pub actuator_positions: [T; 6] as "q",
        /// Where the search starts (`guess_position`, m): the previous
        /// answer when tracking, the home position otherwise.
        pub guess_position: [T; 3] as "p",
        /// Its rotation, row by row (`guess_rotation`): a proper rotation,
        /// the previous answer's or the home one.
        pub guess_rotation: [[T; 3]; 3] as "r",
    }
}

numbers! {
    /// One Newton step of the forward kinematics.
    pub struct FkStepOutput {
        /// Per leg, `q_i(X) − q_i` at the pose the step starts from.
        pub errors: [T; 6] as "e",
        /// The position after the step (m).
        pub position: [T; 3] as "p",
        /// The rotation after the step, row by row.
        pub rotation: [[T; 3]; 3] as "r",
    }
}

numbers! {
    /// What the forward kinematics' rate and acceleration maps take: a pose
    /// (the search's answer), and the actuators' rates and accelerations.
    pub struct FkRatesInput {
        /// `p`, m.
        pub position: [T; 3] as "p",
        /// `R`, row by row.
        pub rotation: [[T; 3]; 3] as "r",
        /// Each leg's actuated coordinate's rate, in leg order
        /// (`actuator_rates`: m/s for a U-P-S leg).
        pub actuator_rates: [T; 6] as "qd",
        /// Each leg's actuated coordinate's acceleration
        /// (`actuator_accelerations`: m/s² for a U-P-S leg).
        pub actuator_accelerations: [T; 6] as "qdd",
    }
}

numbers! {
    /// The platform's twist and acceleration that give the actuators'
    /// rates and accelerations at the pose.
    pub struct FkRatesOutput {
        /// `v`, in F0 (m/s).
        pub velocity: [T; 3] as "v",
        /// `ω`, in F0 (rad/s).
        pub angular_velocity: [T; 3] as "omega",
        #[serde(flatten)]
        pub accel: PlatformAcceleration<T>,
    }
}

numbers! {
    /// What the joint-space IDM takes: the pose the forward kinematics
    /// found for the actuators' positions, and the actuators' rates and
    /// (for a controller in joint space, commanded) accelerations.
    pub struct JointIdmInput {
        /// `p`, m (`fk`'s answer).
        pub position: [T; 3] as "p",
        /// `R`, row by row (`fk`'s answer).
        pub rotation: [[T; 3]; 3] as "r",
        /// Each leg's actuated coordinate's rate, in leg order (m/s, or
        /// rad/s for a crank).
        pub actuator_rates: [T; 6] as "qd",
        /// Each leg's actuated coordinate's acceleration (m/s², or rad/s²).
        pub actuator_accelerations: [T; 6] as "qdd",
    }
}

numbers! {
    /// What the joint-space IDM gives: the platform's motion that the
    /// actuators' motion is, and the IDM's answer there.
    pub struct JointIdmOutput {
        /// `v`, in F0 (m/s).
        pub velocity: [T; 3] as "v",
        /// `ω`, in F0 (rad/s).
        pub angular_velocity: [T; 3] as "omega",
        #[serde(flatten)]
        pub accel: PlatformAcceleration<T>,
        /// The six actuator forces `τ`, in leg order (N for a prismatic
        /// actuator, N·m for a revolute one).
        pub forces: [T; 6] as "tau",
        /// Per leg, `[q1, q2, q3]` (as the IDM's).
        pub joint_positions: [[T; 3]; 6] as "q",
        /// Per leg, `[q1d, q2d, q3d]`.
        pub joint_velocities: [[T; 3]; 6] as "qd",
        /// Per leg, `[q1dd, q2dd, q3dd]`.
        pub joint_accelerations: [[T; 3]; 6] as "qdd",
        /// Per leg, the force it applies to the platform at its S joint,
        /// in F0 (N).
        pub spherical_forces: [[T; 3]; 6] as "f",
    }
}

/// Where the platform is: `p` (m) and `R` (row by row).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    pub position: [f64; 3],
    pub rotation: [[f64; 3]; 3],
}

/// How the platform moves: `v` (m/s) and `ω` (rad/s).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Twist {
    pub velocity: [f64; 3],
    pub angular_velocity: [f64; 3],
}

/// Input of the forward kinematics: what the actuators' own sensors give
/// (`eval.md`, `fk`). Each value is a leg's actuated coordinate, its rate or
/// its acceleration, in that coordinate's unit (m for a U-P-S leg's length).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "FkKeys", into = "FkKeys")]
pub struct FkInput {
    pub actuator_positions: [f64; 6],
    pub actuator_rates: Option<[f64; 6]>,
    /// Only with `actuator_rates` (the engines refuse them alone).
    pub actuator_accelerations: Option<[f64; 6]>,
    /// Where the search starts; `None` for the geometry's home pose.
    pub guess: Option<Pose>,
}

/// [`FkInput`] as the flat keys of `eval.md`, the guess as two keys.
#[derive(Clone, Serialize, Deserialize)]
struct FkKeys {
    actuator_positions: [f64; 6],
    #[serde(default, skip_serializing_if = "Option::is_none")]
    actuator_rates: Option<[f64; 6]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    actuator_accelerations: Option<[f64; 6]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    guess_position: Option<[f64; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    guess_rotation: Option<[[f64; 3]; 3]>,
}

impl TryFrom<FkKeys> for FkInput {
    type Error = &'static str;

    fn try_from(keys: FkKeys) -> Result<Self, Self::Error> {
        let guess = match (keys.guess_position, keys.guess_rotation) {
            (Some(position), Some(rotation)) => Some(Pose { position, rotation }),
            (None, None) => None,
            _ => return Err("\"guess_position\" and \"guess_rotation\" go together"),
        };
        Ok(FkInput {
            actuator_positions: keys.actuator_positions,
            actuator_rates: keys.actuator_rates,
            actuator_accelerations: keys.actuator_accelerations,
            guess,
        })
    }
}

impl From<FkInput> for FkKeys {
    fn from(input: FkInput) -> Self {
        FkKeys {
            actuator_positions: input.actuator_positions,
            actuator_rates: input.actuator_rates,
            actuator_accelerations: input.actuator_accelerations,
            guess_position: input.guess.map(|pose| pose.position),
            guess_rotation: input.guess.map(|pose| pose.rotation),
        }
    }
}

/// Output of the forward kinematics: the platform's motion, and how the
/// search went.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FkOutput {
    #[serde(flatten)]
    pub pose: Pose,
    /// When `actuator_rates` were given.
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub twist: Option<Twist>,
    /// When `actuator_accelerations` were given.
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub accel: Option<PlatformAcceleration>,
    /// Newton steps taken from the guess (0 when the guess already fits).
    pub iterations: usize,
    /// `max_i |q_i(X) − q_i|` at the answer, in the actuated coordinates' units.
    pub residual: f64,
}

/// `R = Rz(yaw) · Ry(pitch) · Rx(roll)`, angles in radians, row by row.
pub fn rpy_to_rotation([roll, pitch, yaw]: [f64; 3]) -> [[f64; 3]; 3] {
    let (sr, cr) = roll.sin_cos();
    let (sp, cp) = pitch.sin_cos();
    let (sy, cy) = yaw.sin_cos();
    [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
}

/// Largest speeds and accelerations of [`WorkspaceSampler`] (each is a bound
/// on the vector's norm): the ranges of the golden files.
pub const MAX_SPEED: f64 = 0.5;
pub const MAX_ANGULAR_SPEED: f64 = 1.0;
pub const MAX_ACCELERATION: f64 = 5.0;
pub const MAX_ANGULAR_ACCELERATION: f64 = 10.0;

/// Deterministic random states inside a geometry's `[workspace]` box: pose
/// uniform in the box, twist and acceleration uniform per component in
/// `± max / √3` (so each vector's norm stays under its `MAX_*`).
pub struct WorkspaceSampler {
    rng: ChaCha8Rng,
    home: [f64; 3],
    home_rpy: [f64; 3],
    translation: [f64; 3],
    rotation: [f64; 3],
}

impl WorkspaceSampler {
    pub fn new(geometry: &Geometry, seed: u64) -> Self {
        WorkspaceSampler {
            rng: ChaCha8Rng::seed_from_u64(seed),
            home: geometry.home.position,
            home_rpy: geometry.home.rpy_deg.map(f64::to_radians),
            translation: geometry.workspace.translation,
            rotation: geometry.workspace.rotation_deg.map(f64::to_radians),
        }
    }

    fn symmetric(&mut self, half: f64) -> f64 {
        half * (2.0 * self.rng.random::<f64>() - 1.0)
    }

    fn vector(&mut self, norm: f64) -> [f64; 3] {
        let half = norm / 3f64.sqrt();
        [
            self.symmetric(half),
            self.symmetric(half),
            self.symmetric(half),
        ]
    }

    /// A pose in the box and a twist.
    pub fn state(&mut self) -> PlatformState {
        let position = std::array::from_fn(|k| self.home[k] + self.symmetric(self.translation[k]));
        let rpy: [f64; 3] =
            std::array::from_fn(|k| self.home_rpy[k] + self.symmetric(self.rotation[k]));
        PlatformState {
            position,
            rotation: rpy_to_rotation(rpy),
            velocity: self.vector(MAX_SPEED),
            angular_velocity: self.vector(MAX_ANGULAR_SPEED),
        }
    }

    /// A platform acceleration.
    pub fn acceleration(&mut self) -> PlatformAcceleration {
        PlatformAcceleration {
            acceleration: self.vector(MAX_ACCELERATION),
            angular_acceleration: self.vector(MAX_ANGULAR_ACCELERATION),
        }
    }

    /// A full IDM input.
    pub fn idm_input(&mut self) -> IdmInput {
        IdmInput {
            state: self.state(),
            accel: self.acceleration(),
        }
    }
}

/// `NonFinite` naming the first key (in `eval.md`'s order) that holds a NaN
/// or an infinity: the first check of every engine.
pub fn check_finite_input<I: Numbers<f64>>(input: &I) -> Result<(), ModelError> {
    let numbers = input.to_numbers();
    let mut rest = numbers.as_slice();
    for block in I::block_list() {
        let (these, after) = rest.split_at(block.len());
        if these.iter().any(|x| !x.is_finite()) {
            return Err(ModelError::NonFinite { what: block.key });
        }
        rest = after;
    }
    Ok(())
}

/// `NonFiniteResult` unless every number is finite: the last check of
/// every engine.
pub fn check_finite_output<O: Numbers<f64>>(output: &O) -> Result<(), ModelError> {
    if output.to_numbers().iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(ModelError::NonFiniteResult)
    }
}

/// `NonFinite` naming the first of `keys` holding a NaN or an infinity.
fn first_non_finite(keys: &[(&'static str, &[f64])]) -> Result<(), ModelError> {
    match keys
        .iter()
        .find(|(_, numbers)| numbers.iter().any(|x| !x.is_finite()))
    {
        Some(&(what, _)) => Err(ModelError::NonFinite { what }),
        None => Ok(()),
    }
}

impl Pose {
    /// The geometry's home pose.
    pub fn home(geometry: &Geometry) -> Pose {
        Pose {
            position: geometry.home.position,
            rotation: rpy_to_rotation(geometry.home.rpy_deg.map(f64::to_radians)),
        }
    }
}

impl FkInput {
    /// The checks every engine makes before its search, in this order:
    /// every number finite, accelerations only with rates, the guess's
    /// rotation; then the pose the search starts from (the guess, or home).
    ///
    /// # Errors
    ///
    /// The first failed check.
    pub fn start(&self, geometry: &Geometry) -> Result<Pose, ModelError> {
        self.check_finite()?;
        if self.actuator_accelerations.is_some() && self.actuator_rates.is_none() {
            return Err(ModelError::AccelerationsWithoutRates);
        }
        match self.guess {
            Some(guess) => {
                crate::limits::check_rotation(&guess.rotation)?;
                Ok(guess)
            }
            None => Ok(Pose::home(geometry)),
        }
    }

    /// The first check of every engine: each input number is finite.
    pub fn check_finite(&self) -> Result<(), ModelError> {
        let none: &[f64] = &[];
        let guess = self.guess.as_ref();
        first_non_finite(&[
            ("actuator_positions", &self.actuator_positions),
            (
                "actuator_rates",
                self.actuator_rates.as_ref().map_or(none, |x| x),
            ),
            (
                "actuator_accelerations",
                self.actuator_accelerations.as_ref().map_or(none, |x| x),
            ),
            ("guess_position", guess.map_or(none, |g| &g.position)),
            (
                "guess_rotation",
                guess.map_or(none, |g| g.rotation.as_flattened()),
            ),
        ])
    }
}

impl FkOutput {
    /// The last check of every engine: each output number is finite.
    pub fn check_finite(&self) -> Result<(), ModelError> {
        let none: &[f64] = &[];
        let twist = self.twist.as_ref();
        let accel = self.accel.as_ref();
        let parts: [&[f64]; 7] = [
            &self.pose.position,
            self.pose.rotation.as_flattened(),
            twist.map_or(none, |t| &t.velocity),
            twist.map_or(none, |t| &t.angular_velocity),
            accel.map_or(none, |a| &a.acceleration),
            accel.map_or(none, |a| &a.angular_acceleration),
            &[self.residual],
        ];
        if parts.iter().all(|part| part.iter().all(|x| x.is_finite())) {
            Ok(())
        } else {
            Err(ModelError::NonFiniteResult)
        }
    }
}
