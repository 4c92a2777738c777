//! `hexgen simulate`: computed-torque tracking of a manoeuvre, written as a
//! CSV and three SVG plots, summarized on stdout.
//!
//! The controller's model is GEOMETRY; the manoeuvre is `--manoeuvre`'s
//! waypoints around its `[home]`, or by default a built-in one inside its
//! `[workspace]`; the plant is `--plant` (GEOMETRY by default), starting at
//! rest at the manoeuvre's start. Both run on the `--engine` implementation,
//! chosen by [`EngineName::build`]. The controller samples at `--dt` with
//! the gains `--natural-frequency` and `--damping`; a period at which that
//! sampled loop is unstable ([`Gains::max_stable_dt`]) is refused. With
//! `--feedback encoders` the controller sees the plant through encoders of
//! `--encoder-resolution` and the forward kinematics of its engine (the
//! reference's, for an engine that has none), and the run adds `fk.svg`.
//!
//! Exit status: 0 when the run finished and its files are written; 1 when a
//! model refused a state during the run (the files hold the run up to then,
//! and stderr says why and when) or a file could not be written; 2 when a
//! geometry or manoeuvre file is refused or the duration, step and gains do
//! not make a usable, stable run (message on stderr, no file written).

use std::f64::consts::PI;
use std::fmt;
use std::fs::{self, File};
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::ValueEnum;
use hexgen::limits::Coordinate;
use hexgen::reference::{self, Reference};
use hexgen::simulate::{
    self, ActuatorSummary, Config, Control, Feedback, Gains, Manoeuvre, Motion, Robot, Run,
    SimulationError, Summary, Waypoints,
};
use hexgen::state::{DdmInput, DdmOutput, FkInput, FkOutput, IdmInput, IdmOutput, Pose};
use hexgen::{Engine, Geometry, ModelError};

use crate::EngineName;
use crate::human::{number, quantity};
use crate::plot;

mod samples;

/// `--force-noise`, which goes with `--samples`: a standard deviation ≥ 0.
fn samples_noise(options: &Options) -> Result<f64, String> {
    match (&options.samples, options.force_noise) {
        (None, None) => Ok(0.0),
        (None, Some(_)) => {
            Err("--force-noise is the noise on the samples' forces: it goes with --samples".into())
        }
        (Some(_), noise) => {
            let noise = noise.unwrap_or(0.0);
            if noise.is_finite() && noise >= 0.0 {
                Ok(noise)
            } else {
                Err(format!(
                    "--force-noise must be a standard deviation ≥ 0 (N, or N·m for a crank), not {noise}"
                ))
            }
        }
    }
}

/// `Gains::DEFAULT`'s natural frequency in Hz.
pub const DEFAULT_FREQUENCY_HZ: f64 = 4.0;

/// What `hexgen simulate` was asked.
pub struct Options {
    pub geometry: PathBuf,
    pub plant: Option<PathBuf>,
    pub manoeuvre: Option<PathBuf>,
    pub duration: Option<f64>,
    pub dt: f64,
    /// Hz.
    pub natural_frequency: f64,
    pub damping: f64,
    pub out: PathBuf,
    pub engine: EngineName,
    pub feedback: FeedbackName,
    /// With `--feedback encoders`.
    pub encoder_resolution: Option<f64>,
    /// The controller's model with these identified base parameters
    /// (P.json of `hexgen identify`; reference engine).
    pub parameters: Option<PathBuf>,
    /// Where to write the run as `hexgen identify`'s samples.
    pub samples: Option<PathBuf>,
    /// The standard deviation of the noise on the samples' forces (N, or
    /// N·m for a crank), with `samples`.
    pub force_noise: Option<f64>,
}

/// [`Feedback`] on the command line.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FeedbackName {
    /// The plant's true pose and twist.
    Pose,
    /// The plant's actuators read by encoders, through the forward kinematics.
    Encoders,
}

/// `--feedback` and `--encoder-resolution`, which go together.
fn feedback(options: &Options) -> Result<Feedback, String> {
    match (options.feedback, options.encoder_resolution) {
        (FeedbackName::Pose, None) => Ok(Feedback::Pose),
        (FeedbackName::Pose, Some(_)) => Err(
            "--encoder-resolution is the encoders' step: it goes with --feedback encoders"
                .to_string(),
        ),
        (FeedbackName::Encoders, None) => Err(
            "--feedback encoders needs --encoder-resolution, the encoders' step (m for a \
             leg's length or a slider's position, rad for a crank's angle)"
                .to_string(),
        ),
        (FeedbackName::Encoders, Some(resolution)) => {
            if resolution.is_finite() && resolution > 0.0 {
                Ok(Feedback::Encoders { resolution })
            } else {
                Err(format!(
                    "--encoder-resolution must be a positive number (m, or rad for a crank), \
                     not {resolution}"
                ))
            }
        }
    }
}

/// An engine's models with a forward kinematics: its own, or the
/// reference's when it has none (`Engine::fk`'s default refuses).
struct WithFk {
    models: Box<dyn Engine>,
    fk: Option<Reference>,
}

impl WithFk {
    fn new(models: Box<dyn Engine>, geometry: &Geometry) -> Self {
        let home = Pose::home(geometry);
        let probe = FkInput {
            actuator_positions: reference::actuator_positions(geometry, &home),
            actuator_rates: None,
            actuator_accelerations: None,
            guess: None,
        };
        let own = !matches!(models.fk(&probe), Err(ModelError::NotSupported { .. }));
        let fk = (!own).then(|| Reference::new(geometry.clone()));
        WithFk { models, fk }
    }

    /// Whose forward kinematics it runs, for a person.
    fn fk_name(&self, engine: EngineName) -> &'static str {
        match (self.fk.is_some(), engine) {
            (true, _) | (false, EngineName::Reference) => "the reference's",
            (false, EngineName::Symbolic) => "the symbolic engine's",
        }
    }
}

impl Engine for WithFk {
    fn idm(&self, input: &IdmInput) -> Result<IdmOutput, ModelError> {
        self.models.idm(input)
    }

    fn ddm(&self, input: &DdmInput) -> Result<DdmOutput, ModelError> {
        self.models.ddm(input)
    }

    fn fk(&self, input: &FkInput) -> Result<FkOutput, ModelError> {
        match &self.fk {
            Some(reference) => reference.fk(input),
            None => self.models.fk(input),
        }
    }
}

pub fn run(options: &Options) -> ExitCode {
    match simulate(options) {
        Ok(()) => ExitCode::SUCCESS,
        Err((code, message)) => {
            eprintln!("error: {message}");
            ExitCode::from(code)
        }
    }
}

fn read(path: &Path) -> Result<Geometry, (u8, String)> {
    Geometry::from_path(path).map_err(|e| (2, e.to_string()))
}

/// The sampled loop must be stable at `dt` (a perfect model's error
/// dynamics, [`Gains::max_stable_dt`]).
fn stable(gains: &Gains, dt: f64) -> Result<(), String> {
    let bound = gains.max_stable_dt();
    if dt < bound {
        return Ok(());
    }
    let zeta = gains.damping;
    Err(format!(
        "the sampled loop is unstable at dt = {} with these gains: ωn·dt = {} must be under \
         min(1/ζ, 4ζ) = {} (ωn = 2π·{} Hz, ζ = {}); take --dt under {} or a lower \
         --natural-frequency",
        quantity(dt, "s"),
        number(gains.natural_frequency * dt),
        number((1.0 / zeta).min(4.0 * zeta)),
        number(gains.natural_frequency / (2.0 * PI)),
        number(zeta),
        quantity(bound, "s"),
    ))
}

fn simulate(options: &Options) -> Result<(), (u8, String)> {
    let model = read(&options.geometry)?;
    let plant = match &options.plant {
        Some(path) => read(path)?,
        None => model.clone(),
    };
    let waypoints = match &options.manoeuvre {
        Some(path) => Some(Waypoints::from_path(path, &model).map_err(|e| (2, e.to_string()))?),
        None => None,
    };
    let duration = options.duration.unwrap_or_else(|| {
        waypoints
            .as_ref()
            .map_or(Config::DEFAULT.duration, Waypoints::duration)
    });
    let config = Config {
        duration,
        dt: options.dt,
        gains: Gains {
            natural_frequency: 2.0 * PI * options.natural_frequency,
            damping: options.damping,
        },
        control: Control::ZeroOrderHold,
        feedback: feedback(options).map_err(|e| (2, e))?,
    };
    config.steps().map_err(|e| (2, e))?;
    config.feedback.check(&plant).map_err(|e| (2, e))?;
    stable(&config.gains, config.dt).map_err(|e| (2, e))?;
    let built_in;
    let motion: &dyn Motion = match &waypoints {
        Some(waypoints) => waypoints,
        None => {
            built_in = Manoeuvre::new(&model, duration);
            &built_in
        }
    };
    let noise = samples_noise(options).map_err(|e| (2, e))?;
    let models = match &options.parameters {
        Some(file) => {
            crate::parameters::with_parameters(&model, options.engine, file).map_err(|e| (2, e))?
        }
        None => options.engine.build(model.clone()),
    };
    let controller_engine = WithFk::new(models, &model);
    let plant_engine = options.engine.build(plant.clone());
    // The output directory and file first: a run can take a while.
    let out = &options.out;
    let failed = |what: &Path, e: std::io::Error| (1, format!("{}: {e}", what.display()));
    fs::create_dir_all(out).map_err(|e| failed(out, e))?;
    let csv = out.join("simulation.csv");
    let file = File::create(&csv).map_err(|e| failed(&csv, e))?;
    let result = simulate::track(
        Robot {
            engine: &controller_engine,
            geometry: &model,
        },
        Robot {
            engine: plant_engine.as_ref(),
            geometry: &plant,
        },
        motion,
        &config,
    );
    let (run, stop) = match result {
        Ok(run) => (run, None),
        Err(SimulationError::Model { failure, run }) => (*run, Some(failure)),
        Err(SimulationError::Config(message)) => return Err((2, message)),
    };

    simulate::write_csv(&run, BufWriter::new(file)).map_err(|e| failed(&csv, e))?;
    let mut files = vec![csv.display().to_string()];
    if let Some(path) = &options.samples {
        samples::write(&run, plant_engine.as_ref(), noise, path).map_err(|e| failed(path, e))?;
        files.push(path.display().to_string());
    }
    if !run.samples.is_empty() {
        let written = plot::write_plots(&run, out).map_err(|e| failed(out, e))?;
        files.extend(written.iter().map(|f| out.join(f).display().to_string()));
    }
    crate::stdout::write(|out| {
        writeln!(
            out,
            "controller model: {}; plant: {}",
            model.name, plant.name
        )?;
        if let Feedback::Encoders { resolution } = config.feedback {
            writeln!(
                out,
                "feedback: encoders of {} resolution, rates by difference, pose and twist by {} \
                 forward kinematics from the previous sample's",
                quantity(resolution, simulate::reading_unit(&run.actuators)),
                controller_engine.fk_name(options.engine)
            )?;
        }
        if !run.samples.is_empty() {
            writeln!(out, "{}", Report(&run))?;
        }
        writeln!(out, "wrote {}", files.join(", "))?;
        Ok(())
    })
    .map_err(|e| (1, format!("cannot write standard output: {e}")))?;
    match stop {
        None => Ok(()),
        Some(failure) => {
            let computed = match run.samples.last() {
                Some(last) => format!(
                    "the files hold the {} samples up to t = {}",
                    run.samples.len(),
                    quantity(last.time, "s")
                ),
                None => "no sample was computed".to_string(),
            };
            let who = failure.part.name();
            Err((
                1,
                format!(
                    "the run stopped at t = {} of {}: {who} refused: {}; {computed}",
                    quantity(failure.time, "s"),
                    quantity(duration, "s"),
                    failure.error
                ),
            ))
        }
    }
}

/// `leg lengths: 557 mm (leg 5) to 638 mm (leg 6); nearest stroke ends: …`,
/// a crank's angles in degrees as in the file.
fn travel(group: &ActuatorSummary) -> String {
    let a = &group.actuator;
    let value = |x: f64| match a.coordinate {
        Coordinate::Length => quantity(x, "m"),
        Coordinate::Angle => format!("{}°", number(x.to_degrees())),
    };
    format!(
        "{}: {} (leg {}) to {} (leg {}); nearest {} ends: {} above min, {} below max",
        a.positions_name(),
        value(group.min.0),
        group.min.1 + 1,
        value(group.max.0),
        group.max.1 + 1,
        a.limits_name(),
        value(group.stroke_margins[0]),
        value(group.stroke_margins[1])
    )
}

/// What a person reads of a run: its settings and [`Summary`]'s extremes,
/// the errors in mm and mrad.
struct Report<'a>(&'a Run);

impl fmt::Display for Report<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let run = self.0;
        let s = Summary::of(run);
        let c = &run.config;
        let control = match c.control {
            Control::ZeroOrderHold => "zero-order hold",
            Control::Continuous => "continuous control",
        };
        let length = |x: f64| quantity(x, "m");
        let angle = |x: f64| quantity(x, "rad");
        let time = |x: f64| quantity(x, "s");
        // A stopped run covers less than its duration.
        let covered = run.samples.last().map_or(0.0, |s| s.time);
        let span = if covered < c.duration - 0.5 * c.dt {
            format!("{} of {}", time(covered), time(c.duration))
        } else {
            time(c.duration)
        };
        writeln!(
            f,
            "simulated {span} at dt = {} ({} samples, {control}), gains fn = {} Hz, ζ = {}",
            time(c.dt),
            run.samples.len(),
            number(c.gains.natural_frequency / (2.0 * PI)),
            number(c.gains.damping)
        )?;
        writeln!(
            f,
            "max tracking error: {} (t = {}), {} (t = {})",
            length(s.max_position_error.0),
            time(s.max_position_error.1),
            angle(s.max_orientation_error.0),
            time(s.max_orientation_error.1)
        )?;
        let m = s.mean_error;
        writeln!(
            f,
            "mean tracking error: [{}, {}, {}], [{}, {}, {}]",
            length(m[0]),
            length(m[1]),
            length(m[2]),
            angle(m[3]),
            angle(m[4]),
            angle(m[5])
        )?;
        let several = s.actuators.len() > 1;
        for group in &s.actuators {
            let a = &group.actuator;
            // A robot of one kind reads as before; several kinds say whose.
            let whose = if several {
                format!(" ({} legs)", a.kind.name())
            } else {
                String::new()
            };
            writeln!(
                f,
                "max |{}|{whose}: {} (leg {}, t = {})",
                a.force_name(),
                quantity(group.max_force.0, a.coordinate.force_unit()),
                group.max_force.1 + 1,
                time(group.max_force.2)
            )?;
        }
        if let Some(fk) = &s.fk {
            let (fewest, most, mean) = fk.iterations;
            writeln!(
                f,
                "forward kinematics: {fewest} to {most} iterations (mean {}), max residual {}, \
                 {} faults; max error of the pose it gave: {}, {}",
                number(mean),
                quantity(fk.max_residual, simulate::reading_unit(&run.actuators)),
                fk.faults,
                length(fk.max_estimate_error[0]),
                angle(fk.max_estimate_error[1])
            )?;
        }
        let lines: Vec<String> = s.actuators.iter().map(travel).collect();
        write!(f, "{}", lines.join("\n"))
    }
}
