//! The `hexgen` command line: one module per subcommand.

mod check;
mod eval;
mod ops;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};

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
    },
    /// Count the operations of both models: emitted, and the generic reference's.
    Ops {
        /// The geometry file (TOML).
        geometry: PathBuf,
        /// How to print the counts.
        #[arg(long, value_enum, default_value_t = ops::OpsFormat::Table)]
        format: ops::OpsFormat,
    },
}

/// The two dynamic models.
#[derive(Clone, Copy, ValueEnum)]
pub enum Model {
    /// Inverse dynamic model: forces from motion.
    Idm,
    /// Direct dynamic model: motion from forces.
    Ddm,
}

/// The implementations `eval` can run.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum EngineName {
    /// The generic numeric reference (nalgebra).
    Reference,
    /// The interpreter over the expression graph that the generator emits.
    Symbolic,
}

pub fn run() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Check { geometry } => check::run(&geometry),
        Command::Eval {
            model,
            geometry,
            engine,
        } => eval::run(model, &geometry, engine),
        Command::Ops { geometry, format } => ops::run(&geometry, format),
    }
}
