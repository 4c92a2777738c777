//! The `hexgen` command: one module per subcommand, over the `hexgen` library.

mod check;
mod eval;
mod generate;
mod human;
mod ops;
mod parameters;
mod plot;
mod simulate;
mod stdout;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};
use hexgen::expand::Interpreted;
use hexgen::reference::Reference;
use hexgen::{Engine, Geometry};

#[derive(Parser)]
#[command(
    name = "hexgen",
    version,
    about = "Dynamic models of Gough-Stewart hexapods, generated as flat Rust"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Validate a geometry file and print the model and its home-pose forces.
    Check {
        /// The geometry file (TOML).
        geometry: PathBuf,
    },
    /// Evaluate a model on JSON Lines states read from standard input.
    Eval {
        /// Which model.
        model: Model,
        /// The geometry file (TOML).
        geometry: PathBuf,
        /// Which implementation answers.
        #[arg(long, value_enum, default_value_t = EngineName::Reference)]
        engine: EngineName,
        /// Base parameters (P.json of `hexgen parameters` or `hexgen
        /// identify`) in place of the file's (idm and ddm, either engine).
        #[arg(long)]
        parameters: Option<PathBuf>,
    },
    /// The base parameters of a geometry: the combinations of its standard
    /// inertial and friction parameters that the forces determine.
    Parameters {
        /// The geometry file (TOML).
        geometry: PathBuf,
        /// Write them, with the file's values, to this JSON file.
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
    /// Estimate the base parameters from measured forces (JSON Lines on
    /// standard input: the idm keys and "forces") by weighted least squares.
    Identify {
        /// The geometry file (TOML): the kinematics.
        geometry: PathBuf,
        /// The JSON file of the estimates (the plot goes beside it, as .svg).
        #[arg(short, long)]
        output: PathBuf,
    },
    /// Track a manoeuvre by computed torque; write a CSV and SVG plots.
    Simulate {
        /// The controller's model (TOML); also the plant unless --plant.
        geometry: PathBuf,
        /// The simulated robot, when it differs from the model (e.g. a payload).
        #[arg(long)]
        plant: Option<PathBuf>,
        /// The manoeuvre as a TOML file of waypoints (offsets from home; the
        /// format is in `hexgen::simulate::Waypoints`); by default a built-in
        /// flight-simulator manoeuvre inside the [workspace] box.
        #[arg(long)]
        manoeuvre: Option<PathBuf>,
        /// Length of the run (s); by default 4 s, or the manoeuvre file's last time.
        #[arg(long, allow_negative_numbers = true)]
        duration: Option<f64>,
        /// Plant integration step and controller sample period (s).
        #[arg(long, allow_negative_numbers = true, default_value_t = hexgen::simulate::Config::DEFAULT.dt)]
        dt: f64,
        /// Natural frequency of the tracking error's dynamics, fn = ωn / 2π (Hz).
        #[arg(long, allow_negative_numbers = true, default_value_t = simulate::DEFAULT_FREQUENCY_HZ)]
        natural_frequency: f64,
        /// Damping ratio ζ of the tracking error's dynamics (1: critically damped).
        #[arg(long, allow_negative_numbers = true, default_value_t = hexgen::simulate::Gains::DEFAULT.damping)]
        damping: f64,
        /// Where simulation.csv and the SVG plots go.
        #[arg(long, default_value = "simulation")]
        out: PathBuf,
        /// Which implementation computes the controller's and the plant's
        /// models (by default the graph the generator emits, interpreted).
        #[arg(long, value_enum, default_value_t = EngineName::Symbolic)]
        engine: EngineName,
        /// What the controller sees: the plant's true pose, or its encoders
        /// through the forward kinematics (needs --encoder-resolution).
        #[arg(long, value_enum, default_value_t = simulate::FeedbackName::Pose)]
        feedback: simulate::FeedbackName,
        /// The encoders' step, in the actuated coordinates' unit (m for a
        /// U-P-S leg's length), with --feedback encoders.
        #[arg(long, allow_negative_numbers = true)]
        encoder_resolution: Option<f64>,
        /// The controller's model with these base parameters (the P.json of
        /// `hexgen identify`) instead of its file's.
        #[arg(long)]
        parameters: Option<PathBuf>,
        /// Also write the run as `hexgen identify`'s samples (JSON Lines: the
        /// plant's motion and the commanded forces).
        #[arg(long)]
        samples: Option<PathBuf>,
        /// Noise on the samples' forces: its standard deviation (N, or N·m
        /// for a crank), uniform, seeded.
        #[arg(long, allow_negative_numbers = true)]
        force_noise: Option<f64>,
    },
    /// Write the generated Rust module of a geometry's models.
    Generate {
        /// The geometry file (TOML).
        geometry: PathBuf,
        /// Write to this file instead of standard output.
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// Where square roots, atan2 and asin come from.
        #[arg(long, value_enum, default_value_t = MathName::Libm)]
        math: MathName,
        /// Which float types the functions are emitted for.
        #[arg(long, value_enum, default_value_t = PrecisionName::Both)]
        precision: PrecisionName,
        /// Only these outputs of a model, e.g. `idm=forces` (repeat for
        /// another model); by default every output of every model.
        #[arg(long, value_name = "MODEL=OUTPUT[,OUTPUT…]")]
        outputs: Vec<String>,
        /// Also emit each model's batch function (`idm_batch`: two states
        /// per call, four for `idm_batch_f32`, side by side in SIMD lanes;
        /// the crate using it depends on `wide`).
        #[arg(long)]
        batch: bool,
        /// Also emit the joint-space IDM (`joint_idm`: forces from the
        /// actuators' rates and accelerations at the pose `fk` found).
        #[arg(long)]
        joint_idm: bool,
        /// Also emit the IDM's forces and the DDM's platform acceleration
        /// with base parameters given at run time (`idm_with_parameters`,
        /// `ddm_with_parameters`, `Parameters`, the file's values as
        /// `PARAMETERS`), in `hexgen parameters`' order.
        #[arg(long)]
        run_time_parameters: bool,
        /// Also emit the base regressor (`regressor`: the IDM's forces per
        /// unit of each base parameter, in `hexgen parameters`' order).
        #[arg(long)]
        regressor: bool,
    },
    /// Count the operations of the IDM and DDM (emitted, and the generic
    /// reference's) and of the forward kinematics' calls.
    Ops {
        /// The geometry file (TOML).
        geometry: PathBuf,
        /// How to print the counts.
        #[arg(long, value_enum, default_value_t = ops::OpsFormat::Table)]
        format: ops::OpsFormat,
    },
}

/// `hexgen::emit::Precision` on the command line.
#[derive(Clone, Copy, ValueEnum)]
pub enum PrecisionName {
    /// Every function over f64 (`idm`, `ddm`, `fk`, …).
    F64,
    /// Every function over f32 (`idm_f32`, `ddm_f32`, `fk_f32`, …).
    F32,
    /// Both: each function and its `_f32` twin.
    Both,
}

/// `hexgen::emit::Math` on the command line.
#[derive(Clone, Copy, ValueEnum)]
pub enum MathName {
    /// The `libm` crate (no_std; the crate using the code depends on libm).
    Libm,
    /// std's float methods.
    Std,
}

/// The models `eval` answers.
#[derive(Clone, Copy, ValueEnum)]
pub enum Model {
    /// Inverse dynamic model: forces from motion.
    Idm,
    /// Direct dynamic model: motion from forces.
    Ddm,
    /// Forward kinematics: the platform's motion from the actuators'.
    Fk,
}

/// The implementations `eval` can run.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum EngineName {
    /// The generic numeric reference (nalgebra).
    Reference,
    /// The interpreter over the expression graph that the generator emits.
    Symbolic,
}

impl EngineName {
    /// The one place where an engine is chosen.
    pub fn build(self, geometry: Geometry) -> Box<dyn Engine> {
        match self {
            EngineName::Reference => Box::new(Reference::new(geometry)),
            EngineName::Symbolic => Box::new(Interpreted::new(geometry)),
        }
    }

    /// The same engine, with its regressor (`--parameters`).
    pub fn regressor(self, geometry: Geometry) -> Box<dyn hexgen::parameters::Regressor> {
        match self {
            EngineName::Reference => Box::new(Reference::new(geometry)),
            EngineName::Symbolic => Box::new(Interpreted::new(geometry)),
        }
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Check { geometry } => check::run(&geometry),
        Command::Eval {
            model,
            geometry,
            engine,
            parameters,
        } => eval::run(model, &geometry, engine, parameters.as_deref()),
        Command::Parameters { geometry, output } => {
            parameters::run_parameters(&geometry, output.as_deref())
        }
        Command::Identify { geometry, output } => parameters::run_identify(&geometry, &output),
        Command::Simulate {
            geometry,
            plant,
            manoeuvre,
            duration,
            dt,
            natural_frequency,
            damping,
            out,
            engine,
            feedback,
            encoder_resolution,
            parameters,
            samples,
            force_noise,
        } => simulate::run(&simulate::Options {
            geometry,
            plant,
            manoeuvre,
            duration,
            dt,
            natural_frequency,
            damping,
            out,
            engine,
            feedback,
            encoder_resolution,
            parameters,
            samples,
            force_noise,
        }),
        Command::Generate {
            geometry,
            output,
            math,
            precision,
            outputs,
            batch,
            joint_idm,
            run_time_parameters,
            regressor,
        } => generate::run(
            &geometry,
            output.as_deref(),
            math,
            precision,
            &outputs,
            generate::OptIns {
                batch,
                joint_idm,
                parameters: run_time_parameters,
                regressor,
            },
        ),
        Command::Ops { geometry, format } => ops::run(&geometry, format),
    }
}
