//! The few numbers that say how a run went: worst tracking error, largest
//! force, the actuators' travel against their strokes.

use super::{Actuator, FkRecord, Run, actuators};

/// The extremes of a [`Run`].
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    /// `max_k |p − p_ref|` (m) and the time it happens (s).
    pub max_position_error: (f64, f64),
    /// `max_k |log(R R_refᵀ)|` (rad) and its time.
    pub max_orientation_error: (f64, f64),
    /// The mean error over the samples, per component (m, m, m, rad, rad, rad).
    pub mean_error: [f64; 6],
    /// The actuators, one entry per leg kind (their units differ).
    pub actuators: Vec<ActuatorSummary>,
    /// With encoder feedback, how the forward kinematics went.
    pub fk: Option<FkSummary>,
}

/// The actuators of one leg kind over a run, in their coordinate's unit
/// ([`Actuator`]).
#[derive(Clone, Debug, PartialEq)]
pub struct ActuatorSummary {
    /// The kind's actuator (the first leg's: the others differ in stroke
    /// only).
    pub actuator: Actuator,
    /// Its legs (0-based).
    pub legs: Vec<usize>,
    /// `max |τ|` (N, or N·m), its leg and time.
    pub max_force: (f64, usize, f64),
    /// The least position and its leg.
    pub min: (f64, usize),
    /// The greatest position and its leg.
    pub max: (f64, usize),
    /// The least distance of any of these legs to its stroke's lower and
    /// upper end (negative when outside, which the models refuse, so never).
    pub stroke_margins: [f64; 2],
}

impl ActuatorSummary {
    fn of(run: &Run, actuator: Actuator, legs: Vec<usize>) -> ActuatorSummary {
        let mut summary = ActuatorSummary {
            actuator,
            legs,
            max_force: (0.0, 0, 0.0),
            min: (f64::INFINITY, 0),
            max: (f64::NEG_INFINITY, 0),
            stroke_margins: [f64::INFINITY; 2],
        };
        for sample in &run.samples {
            for &leg in &summary.legs {
                let force = sample.forces[leg].abs();
                if force > summary.max_force.0 {
                    summary.max_force = (force, leg, sample.time);
                }
                let q = sample.actuators[leg];
                if q < summary.min.0 {
                    summary.min = (q, leg);
                }
                if q > summary.max.0 {
                    summary.max = (q, leg);
                }
                let [low, high] = run.actuators[leg].stroke;
                let margins = &mut summary.stroke_margins;
                margins[0] = margins[0].min(q - low);
                margins[1] = margins[1].min(high - q);
            }
        }
        summary
    }
}

/// The forward kinematics over a run on encoders.
#[derive(Clone, Debug, PartialEq)]
pub struct FkSummary {
    /// The fewest and most Newton steps of a good answer, and their mean.
    pub iterations: (usize, usize, f64),
    /// The largest residual of a good answer (the actuated coordinates' unit).
    pub max_residual: f64,
    /// The samples at which it refused.
    pub faults: usize,
    /// `max_k |p̂ − p|` (m) and `max_k |log(R̂ Rᵀ)|` (rad): how far the pose
    /// the controller used was from the plant's.
    pub max_estimate_error: [f64; 2],
}

impl FkSummary {
    fn of(records: &[FkRecord]) -> Option<FkSummary> {
        if records.is_empty() {
            return None;
        }
        let good: Vec<&FkRecord> = records.iter().filter(|r| !r.fault).collect();
        let iterations = good.iter().map(|r| r.iterations);
        let mean = iterations.clone().sum::<usize>() as f64 / good.len().max(1) as f64;
        let norm = |e: &[f64]| (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt();
        // f64::max would skip a NaN: a NaN error stays NaN.
        let max = |a: f64, b: f64| {
            if a.is_nan() || b.is_nan() {
                f64::NAN
            } else {
                a.max(b)
            }
        };
        Some(FkSummary {
            iterations: (
                iterations.clone().min().unwrap_or(0),
                iterations.max().unwrap_or(0),
                mean,
            ),
            max_residual: good.iter().map(|r| r.residual).fold(0.0, max),
            faults: records.len() - good.len(),
            max_estimate_error: [0, 3].map(|k| {
                records
                    .iter()
                    .map(|r| norm(&r.estimate_error[k..k + 3]))
                    .fold(0.0, max)
            }),
        })
    }
}

impl Summary {
    pub fn of(run: &Run) -> Summary {
        let mut summary = Summary {
            max_position_error: (0.0, 0.0),
            max_orientation_error: (0.0, 0.0),
            mean_error: [0.0; 6],
            actuators: actuators::groups(&run.actuators)
                .into_iter()
                .map(|(actuator, legs)| ActuatorSummary::of(run, actuator, legs))
                .collect(),
            fk: None,
        };
        for sample in &run.samples {
            let e = &sample.error;
            let position = (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt();
            let orientation = (e[3] * e[3] + e[4] * e[4] + e[5] * e[5]).sqrt();
            if position > summary.max_position_error.0 {
                summary.max_position_error = (position, sample.time);
            }
            if orientation > summary.max_orientation_error.0 {
                summary.max_orientation_error = (orientation, sample.time);
            }
            for (mean, x) in summary.mean_error.iter_mut().zip(e) {
                *mean += x / run.samples.len() as f64;
            }
        }
        let records: Vec<FkRecord> = run.samples.iter().filter_map(|s| s.fk).collect();
        summary.fk = FkSummary::of(&records);
        summary
    }
}
