//! The platform's motion and the models' answers, with the names and
//! meanings of `eval.md` (all vectors in the base frame F0).

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::geometry::Geometry;
use crate::limits::ModelError;

/// Pose and twist of the platform: what both models take.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlatformState {
    /// `p`: origin of Fp in F0 (m).
    pub position: [f64; 3],
    /// `R`, row by row: its columns are Fp's axes in F0.
    pub rotation: [[f64; 3]; 3],
    /// `v = dp/dt` (m/s).
    pub velocity: [f64; 3],
    /// `ω` (rad/s).
    pub angular_velocity: [f64; 3],
}

/// The platform's acceleration: `a = dv/dt` (m/s²) and `α = dω/dt` (rad/s²).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlatformAcceleration {
    pub acceleration: [f64; 3],
    pub angular_acceleration: [f64; 3],
}

/// Input of the inverse dynamic model.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct IdmInput {
    #[serde(flatten)]
    pub state: PlatformState,
    #[serde(flatten)]
    pub accel: PlatformAcceleration,
}

/// Input of the direct dynamic model.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DdmInput {
    #[serde(flatten)]
    pub state: PlatformState,
    /// The six actuator forces `tau` (N), positive pushing the leg longer.
    pub forces: [f64; 6],
}

/// Output of the inverse dynamic model.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct IdmOutput {
    /// The six actuator forces `tau` (N).
    pub forces: [f64; 6],
    /// Per leg `[q1, q2, q3]` (rad, rad, m).
    pub joint_positions: [[f64; 3]; 6],
    pub joint_velocities: [[f64; 3]; 6],
    pub joint_accelerations: [[f64; 3]; 6],
    /// The force of each leg on the platform at its S joint, in F0 (N).
    pub spherical_forces: [[f64; 3]; 6],
}

/// Output of the direct dynamic model.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DdmOutput {
    #[serde(flatten)]
    pub accel: PlatformAcceleration,
    /// Per leg `[q1dd, q2dd, q3dd]`.
    pub joint_accelerations: [[f64; 3]; 6],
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
/// or an infinity.
fn first_non_finite(keys: &[(&'static str, &[f64])]) -> Result<(), ModelError> {
    match keys
        .iter()
        .find(|(_, numbers)| numbers.iter().any(|x| !x.is_finite()))
    {
        Some(&(what, _)) => Err(ModelError::NonFinite { what }),
        None => Ok(()),
    }
}

/// `NonFiniteResult` unless every number is finite.
fn all_finite(numbers: &[&[f64]]) -> Result<(), ModelError> {
    if numbers
        .iter()
        .all(|part| part.iter().all(|x| x.is_finite()))
    {
        Ok(())
    } else {
        Err(ModelError::NonFiniteResult)
    }
}

impl PlatformState {
    fn keys(&self) -> [(&'static str, &[f64]); 4] {
        [
            ("position", &self.position),
            ("rotation", self.rotation.as_flattened()),
            ("velocity", &self.velocity),
            ("angular_velocity", &self.angular_velocity),
        ]
    }
}

impl IdmInput {
    /// The first check of every engine: each input number is finite.
    pub fn check_finite(&self) -> Result<(), ModelError> {
        let [p, r, v, w] = self.state.keys();
        let accel = &self.accel;
        first_non_finite(&[
            p,
            r,
            v,
            w,
            ("acceleration", &accel.acceleration),
            ("angular_acceleration", &accel.angular_acceleration),
        ])
    }
}

impl DdmInput {
    /// The first check of every engine: each input number is finite.
    pub fn check_finite(&self) -> Result<(), ModelError> {
        let [p, r, v, w] = self.state.keys();
        first_non_finite(&[p, r, v, w, ("forces", &self.forces)])
    }
}

impl IdmOutput {
    /// The last check of every engine: each output number is finite.
    pub fn check_finite(&self) -> Result<(), ModelError> {
        all_finite(&[
            &self.forces,
            self.joint_positions.as_flattened(),
            self.joint_velocities.as_flattened(),
            self.joint_accelerations.as_flattened(),
            self.spherical_forces.as_flattened(),
        ])
    }
}

impl DdmOutput {
    /// The last check of every engine: each output number is finite.
    pub fn check_finite(&self) -> Result<(), ModelError> {
        all_finite(&[
            &self.accel.acceleration,
            &self.accel.angular_acceleration,
            self.joint_accelerations.as_flattened(),
        ])
    }
}
