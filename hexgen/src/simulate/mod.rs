//! Closed-loop simulation: computed-torque tracking of a manoeuvre, the
//! plant integrated on its DDM (`hexgen simulate`).
//!
//! ```text
//!  Manoeuvre ──target(t)──▶ ComputedTorque (controller's IDM) ──τ──▶ Plant (plant's DDM, RKMK4)
//!      ▲                                 ▲                                  │
//!      └── t                             └──────────── state (p, R, v, ω) ◀─┘
//! ```
//!
//! Everything runs over `&dyn Engine`, so any implementation of the models
//! (the reference, the symbolic interpreter, the generated code) can be the
//! controller's model or the plant. The controller samples at the plant's
//! step: at each `t_k = k · dt` it computes `τ_k` from the state and the
//! target, and the plant integrates one step under `τ_k` held constant
//! (zero-order hold, [`Control::ZeroOrderHold`], what `hexgen simulate`
//! does). [`Control::Continuous`] instead asks the controller at every RK4
//! stage, so that the closed loop is one smooth ODE: with a perfect model its
//! exact solution tracks exactly, and what error remains is the integrator's.
//!
//! What a perfect model leaves: under the hold, the plant's acceleration lags
//! the commanded one by `M⁻¹ τ̇ (t − t_k)` within a step, an error of at most
//! `max |M⁻¹ τ̇| dt / (2 Kp)`, first order in dt (4.8 µm and 0.016 mrad on
//! the sample's default 4 s manoeuvre at 1 ms); under continuous control,
//! the integrator's `O(dt⁴)` (0.2 nm at 1 ms on a 1 s manoeuvre). The tests
//! (`tests/tests/simulate.rs`) hold both orders and the bias of a payload
//! the model lacks.
//!
//! The controller sees the plant's true state ([`Feedback::Pose`]), or what
//! its encoders and forward kinematics make of it ([`Feedback::Encoders`],
//! the `encoders` module: the error that adds, and what a refusal of the
//! forward kinematics does).

mod actuators;
mod controller;
mod encoders;
mod plant;
mod record;
mod rotation;
mod summary;
mod trajectory;
mod waypoints;

pub use actuators::{Actuator, reading_unit};
pub use controller::{ComputedTorque, Gains, pose_error};
pub use encoders::{FkRecord, MAX_CONSECUTIVE_FK_FAULTS};
pub use plant::{ForceLaw, Plant};
pub use record::{CSV_FK_COLUMNS, csv_header, write_csv};
pub use summary::{ActuatorSummary, FkSummary, Summary};
pub use trajectory::{Manoeuvre, Target, WORKSPACE_FRACTION};
pub use waypoints::{Waypoints, WaypointsError};

use std::fmt;

use crate::engine::Engine;
use crate::geometry::Geometry;
use crate::limits::ModelError;
use crate::state::PlatformState;

/// The most steps one run may take (about a day of CPU with the reference
/// in debug; a guard against a mistyped `--dt`).
pub const MAX_STEPS: usize = 10_000_000;

/// When the controller updates the forces.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Control {
    /// Once per plant step, held over the step (a sampled controller).
    ZeroOrderHold,
    /// At every RK4 stage (a continuous-time controller).
    Continuous,
}

/// What the controller knows of the plant's state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Feedback {
    /// The plant's pose and twist, exactly.
    Pose,
    /// The plant's actuated coordinates read by encoders of this resolution
    /// (in the coordinates' unit: m for a U-P-S leg), their rates by
    /// difference, the pose and twist by the controller engine's forward
    /// kinematics from the previous sample's pose. Only with
    /// [`Control::ZeroOrderHold`]: encoders are read at the samples.
    Encoders { resolution: f64 },
}

/// How long, how finely, and how stiffly.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Config {
    /// The manoeuvre's duration `T` (s).
    pub duration: f64,
    /// The plant's fixed step and the controller's sample period (s).
    pub dt: f64,
    pub gains: Gains,
    pub control: Control,
    pub feedback: Feedback,
}

impl Config {
    /// `T = 4 s`, `dt = 1 ms`, [`Gains::DEFAULT`], zero-order hold, the
    /// true pose.
    pub const DEFAULT: Config = Config {
        duration: 4.0,
        dt: 1e-3,
        gains: Gains::DEFAULT,
        control: Control::ZeroOrderHold,
        feedback: Feedback::Pose,
    };

    /// The number of steps, `T / dt`, which must be a whole number from 1
    /// to [`MAX_STEPS`]; the gains must be positive, an encoder resolution
    /// positive and read at samples (zero-order hold).
    pub fn steps(&self) -> Result<usize, String> {
        let (duration, dt) = (self.duration, self.dt);
        if !(duration.is_finite() && duration > 0.0) {
            return Err(format!(
                "the duration must be a positive number of seconds, not {duration}"
            ));
        }
        if !(dt.is_finite() && dt > 0.0) {
            return Err(format!(
                "the time step must be a positive number of seconds, not {dt}"
            ));
        }
        let Gains {
            natural_frequency,
            damping,
        } = self.gains;
        if !(natural_frequency.is_finite() && natural_frequency > 0.0) {
            return Err(format!(
                "the natural frequency must be a positive number of rad/s, not {natural_frequency}"
            ));
        }
        if !(damping.is_finite() && damping > 0.0) {
            return Err(format!(
                "the damping ratio must be a positive number, not {damping}"
            ));
        }
        if let Feedback::Encoders { resolution } = self.feedback {
            if !(resolution.is_finite() && resolution > 0.0) {
                return Err(format!(
                    "the encoder resolution must be a positive number (m, or rad for a crank), \
                     not {resolution}"
                ));
            }
            if self.control != Control::ZeroOrderHold {
                return Err(
                    "encoders are read at the samples: encoder feedback needs a sampled \
                     (zero-order hold) controller"
                        .to_string(),
                );
            }
        }
        let ratio = duration / dt;
        if ratio > MAX_STEPS as f64 {
            return Err(format!(
                "{duration} s at a step of {dt} s is more than {MAX_STEPS} steps"
            ));
        }
        let steps = ratio.round();
        if steps < 1.0 || (steps - ratio).abs() > 1e-9 * ratio {
            return Err(format!(
                "the duration ({duration} s) must be a whole number of time steps ({dt} s)"
            ));
        }
        Ok(steps as usize)
    }
}

impl Default for Config {
    fn default() -> Self {
        Config::DEFAULT
    }
}

/// One robot in the loop: the engine that computes its models and the
/// geometry it was built from.
#[derive(Clone, Copy)]
pub struct Robot<'a> {
    pub engine: &'a dyn Engine,
    pub geometry: &'a Geometry,
}

/// Which side of the loop a model error came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Part {
    /// The controller's IDM.
    Controller,
    /// The plant's DDM.
    Plant,
    /// The controller's forward kinematics, [`MAX_CONSECUTIVE_FK_FAULTS`]
    /// times in a row (or at the first sample).
    Kinematics,
}

impl Part {
    /// What refused, for a person.
    pub fn name(self) -> &'static str {
        match self {
            Part::Controller => "the controller's IDM",
            Part::Plant => "the plant's DDM",
            Part::Kinematics => "the controller's forward kinematics",
        }
    }
}

/// A model that refused a state during the run.
#[derive(Clone, Debug, PartialEq)]
pub struct Failure {
    /// The (stage) time at which it refused (s).
    pub time: f64,
    pub part: Part,
    pub error: ModelError,
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let who = self.part.name();
        write!(
            f,
            "at t = {:.6} s, {who} refused: {}",
            self.time, self.error
        )
    }
}

/// Why a run did not finish.
#[derive(Clone, Debug, PartialEq)]
pub enum SimulationError {
    /// The configuration is not usable.
    Config(String),
    /// A model refused a state: why and when, and the run up to then (every
    /// sample before the refusal).
    Model { failure: Failure, run: Box<Run> },
}

impl fmt::Display for SimulationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SimulationError::Config(message) => write!(f, "{message}"),
            SimulationError::Model { failure, .. } => write!(f, "simulation stopped {failure}"),
        }
    }
}

impl std::error::Error for SimulationError {}

/// The recorded state at one sample time `t_k`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// `t_k` (s).
    pub time: f64,
    /// The plant's state.
    pub state: PlatformState,
    /// Tracking error [`pose_error`]: `p − p_ref` (m), `log(R R_refᵀ)` (rad).
    pub error: [f64; 6],
    /// The forces the controller commands at `t_k` (N, or N·m for a crank).
    pub forces: [f64; 6],
    /// What the plant's six actuators read ([`Actuator`]: a U-P-S leg's
    /// length `|p + R b − A|`, a slider's position, a crank's angle).
    pub actuators: [f64; 6],
    /// With [`Feedback::Encoders`], how the forward kinematics went.
    pub fk: Option<FkRecord>,
}

/// A finished run: one [`Sample`] per `t_k`, `k = 0..=T/dt`.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    pub config: Config,
    pub samples: Vec<Sample>,
    /// The plant's actuators: what each drives, and its stroke.
    pub actuators: [Actuator; 6],
}

/// A reference motion for the controller to track.
pub trait Motion {
    /// Where the platform should be at `t`, and how it should move.
    fn at(&self, t: f64) -> Target;
}

impl Motion for Manoeuvre {
    fn at(&self, t: f64) -> Target {
        Manoeuvre::at(self, t)
    }
}

impl Motion for Waypoints {
    fn at(&self, t: f64) -> Target {
        Waypoints::at(self, t)
    }
}

/// Tracks [`Manoeuvre::new`]`(controller.geometry, T)`: [`track`] of the
/// built-in manoeuvre.
pub fn simulate(
    controller: Robot<'_>,
    plant: Robot<'_>,
    config: &Config,
) -> Result<Run, SimulationError> {
    let manoeuvre = Manoeuvre::new(controller.geometry, config.duration);
    track(controller, plant, &manoeuvre, config)
}

/// Tracks `motion` over `[0, T]` with a [`ComputedTorque`] over
/// `controller.engine`'s IDM, the plant starting at rest at the motion's
/// start and moving by `plant.engine`'s DDM; with [`Feedback::Encoders`],
/// the controller sees the plant through `controller.engine`'s forward
/// kinematics.
pub fn track(
    controller: Robot<'_>,
    plant: Robot<'_>,
    motion: &dyn Motion,
    config: &Config,
) -> Result<Run, SimulationError> {
    let steps = config.steps().map_err(SimulationError::Config)?;
    let mut encoders = match config.feedback {
        Feedback::Pose => None,
        Feedback::Encoders { resolution } => {
            config
                .feedback
                .check(plant.geometry)
                .map_err(SimulationError::Config)?;
            Some(encoders::Encoders::new(
                resolution,
                config.dt,
                controller.engine,
                plant.geometry,
            ))
        }
    };
    let law = ComputedTorque::new(controller.engine, config.gains);
    let robot = Plant::new(plant.engine);
    let forces_at = |time: f64, state: &PlatformState| {
        law.forces(state, &motion.at(time))
            .map_err(|error| Failure {
                time,
                part: Part::Controller,
                error,
            })
    };
    let mut run = Run {
        config: *config,
        samples: Vec::with_capacity(steps + 1),
        actuators: Actuator::all(plant.geometry),
    };
    let stop = |failure: Failure, run: Run| SimulationError::Model {
        failure,
        run: Box::new(run),
    };
    let mut state = motion.at(0.0).state;
    for k in 0..=steps {
        // k·dt rather than a running sum: no drift of the sample times.
        let time = k as f64 * config.dt;
        let (seen, fk) = match encoders.as_mut().map(|e| e.measure(time, &state)) {
            None => (state, None),
            Some(Ok((estimate, record))) => (estimate, Some(record)),
            Some(Err(failure)) => return Err(stop(failure, run)),
        };
        let forces = match forces_at(time, &seen) {
            Ok(forces) => forces,
            Err(failure) => return Err(stop(failure, run)),
        };
        run.samples.push(Sample {
            time,
            state,
            error: pose_error(&state, &motion.at(time).state),
            forces,
            actuators: actuators::positions(plant.geometry, &state),
            fk,
        });
        if k == steps {
            break;
        }
        let next = match config.control {
            Control::ZeroOrderHold => robot.step(time, &state, config.dt, &mut |_, _| Ok(forces)),
            Control::Continuous => robot.step(time, &state, config.dt, &mut |t, s| forces_at(t, s)),
        };
        state = match next {
            Ok(next) => next,
            Err(failure) => return Err(stop(failure, run)),
        };
    }
    Ok(run)
}

impl Feedback {
    /// Whether `plant` can be measured so: an encoder must tell every leg's
    /// stroke ends apart (its resolution under each stroke's span).
    pub fn check(&self, plant: &Geometry) -> Result<(), String> {
        match *self {
            Feedback::Pose => Ok(()),
            Feedback::Encoders { resolution } => resolved(plant, resolution),
        }
    }
}

fn resolved(plant: &Geometry, resolution: f64) -> Result<(), String> {
    for (index, actuator) in Actuator::all(plant).iter().enumerate() {
        let [low, high] = actuator.stroke;
        if resolution >= high - low {
            return Err(format!(
                "an encoder resolution of {resolution} {unit} does not resolve leg {}'s {} \
                 [{low}, {high}] {unit}",
                index + 1,
                actuator.limits_name(),
                unit = actuator.coordinate.unit(),
            ));
        }
    }
    Ok(())
}
