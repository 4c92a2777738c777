//! Feedback from the actuators' encoders: the pose and twist a controller gets from its own sensors through the forward kinematics.
//!
//! At each sample `t_k` the encoders read the plant's six actuated
//! coordinates rounded to the resolution `r` (`q̃ = r · round(q / r)`),
//! and the rates are their second-order backward difference
//! `(3 q̃_k − 4 q̃_{k−1} + q̃_{k−2}) / (2 dt)`, as an encoder-based
//! controller has them (the readings before `t_0` are `q̃_0`: the plant
//! starts at rest). The first-order difference `(q̃_k − q̃_{k−1}) / dt`
//! would be the rate at `t_k − dt/2`, a lag that costs the sample's 4 s
//! manoeuvre at 1 ms 31 µm of tracking error (against 4.8 µm on the true
//! pose); the second-order one lags by `O(dt²)`. The forward kinematics of the controller's engine turns them
//! into the pose and twist that the control law uses, searching from the
//! previous sample's pose (from home at `t_0`).
//!
//! Either reading errs: the pose by the rounding, at most `r/2` per leg,
//! and the rates by the rounding of three readings, `(3 + 4 + 1) (r/2) /
//! (2 dt) = 2 r/dt`, plus the difference's own error, `dt²/3 · max |q⃛|`. Through the
//! error dynamics (`controller`) the tracking error moves by at most
//! `|δX| + (Kd/Kp) |δV|` (the impulse response of a critically damped loop
//! is non-negative with integral `1/Kp`): `tests/tests/simulate_encoders.rs`
//! holds a run to that bound.
//!
//! A refusal of the forward kinematics is a fault: the controller keeps its
//! last good pose and twist, the next search starts from that pose, and
//! after [`MAX_CONSECUTIVE_FK_FAULTS`] in a row (or one before any good
//! answer) the run stops, as a firmware controller trips and brakes.

use super::{Failure, Part};
use crate::engine::Engine;
use crate::geometry::Geometry;
use crate::limits::ModelError;
use crate::reference;
use crate::state::{FkInput, PlatformState, Pose};

/// Consecutive refusals of the forward kinematics after which the run
/// stops: past a few periods, the last good pose is stale.
pub const MAX_CONSECUTIVE_FK_FAULTS: usize = 3;

/// What the controller's forward kinematics did at one sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FkRecord {
    /// Newton steps taken (0 on a fault).
    pub iterations: usize,
    /// `max_i |q_i(X̂) − q̃_i|` at the answer, in the actuated coordinates'
    /// unit (m for a U-P-S leg; NaN on a fault).
    pub residual: f64,
    /// Whether the forward kinematics refused, so that the controller used
    /// its last good pose and twist.
    pub fault: bool,
    /// The pose the controller used against the plant's,
    /// [`pose_error`](super::pose_error)`(estimate, truth)`: `p̂ − p` (m),
    /// `log(R̂ Rᵀ)` (rad).
    pub estimate_error: [f64; 6],
}

/// The encoders and the forward kinematics between the plant and the
/// controller.
pub(super) struct Encoders<'a> {
    resolution: f64,
    dt: f64,
    kinematics: &'a dyn Engine,
    plant: &'a Geometry,
    /// `[q̃_{k−1}, q̃_{k−2}]`, none before the first reading.
    previous: Option<[[f64; 6]; 2]>,
    /// The last pose and twist the forward kinematics gave.
    estimate: Option<PlatformState>,
    consecutive: usize,
}

impl<'a> Encoders<'a> {
    pub fn new(resolution: f64, dt: f64, kinematics: &'a dyn Engine, plant: &'a Geometry) -> Self {
        Encoders {
            resolution,
            dt,
            kinematics,
            plant,
            previous: None,
            estimate: None,
            consecutive: 0,
        }
    }

    /// The plant's six actuated coordinates at `state`, as the encoders
    /// read them.
    pub fn read(&self, state: &PlatformState) -> [f64; 6] {
        let pose = Pose {
            position: state.position,
            rotation: state.rotation,
        };
        let r = self.resolution;
        reference::actuator_positions(self.plant, &pose).map(|q| r * (q / r).round())
    }

    /// The pose and twist the controller uses at `time`, the plant being
    /// at `state`, and how the search went.
    pub fn measure(
        &mut self,
        time: f64,
        state: &PlatformState,
    ) -> Result<(PlatformState, FkRecord), Failure> {
        let reading = self.read(state);
        let [one, two] = self.previous.unwrap_or([reading; 2]);
        self.previous = Some([reading, one]);
        let rates =
            std::array::from_fn(|i| (3.0 * reading[i] - 4.0 * one[i] + two[i]) / (2.0 * self.dt));
        let input = FkInput {
            actuator_positions: reading,
            actuator_rates: Some(rates),
            actuator_accelerations: None,
            guess: self.estimate.map(|s| Pose {
                position: s.position,
                rotation: s.rotation,
            }),
        };
        let answer = self.kinematics.fk(&input).and_then(|out| {
            let twist = out.twist.ok_or(ModelError::NotSupported {
                model: "the forward kinematics' rate map",
            })?;
            let estimate = PlatformState {
                position: out.pose.position,
                rotation: out.pose.rotation,
                velocity: twist.velocity,
                angular_velocity: twist.angular_velocity,
            };
            Ok((estimate, out.iterations, out.residual))
        });
        let (estimate, iterations, residual, fault) = match answer {
            Ok((estimate, iterations, residual)) => {
                self.consecutive = 0;
                self.estimate = Some(estimate);
                (estimate, iterations, residual, false)
            }
            Err(error) => {
                self.consecutive += 1;
                match self.estimate {
                    Some(last) if self.consecutive < MAX_CONSECUTIVE_FK_FAULTS => {
                        (last, 0, f64::NAN, true)
                    }
                    _ => {
                        return Err(Failure {
                            time,
                            part: Part::Kinematics,
                            error,
                        });
                    }
                }
            }
        };
        let record = FkRecord {
            iterations,
            residual,
            fault,
            estimate_error: super::pose_error(&estimate, state),
        };
        Ok((estimate, record))
    }
}
