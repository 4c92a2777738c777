//! `hexgen simulate`: computed-torque tracking of a manoeuvre, written as a
//! CSV and three SVG plots, summarized on stdout.
//!
//! The controller's model is GEOMETRY, and the manoeuvre is planned in its
//! `[home]` and `[workspace]`; the plant is `--plant` (GEOMETRY by default),
//! starting at rest at that home. Both run on the `--engine` implementation,
//! chosen by [`EngineName::build`]. Exit status: 0 when the run finished and its files
//! are written; 1 when a model refused a state during the run (no file is
//! left behind) or a file could not be written; 2 when a geometry file is
//! refused, the engine is not available, or the duration and step do not fit
//! together (message on stderr, no file written).

use std::fs::{self, File};
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use hexgen::Geometry;
use hexgen::simulate::{self, Config, Report, Robot, Summary};

use crate::EngineName;
use crate::plot;

/// What `hexgen simulate` was asked.
pub struct Options {
    pub geometry: PathBuf,
    pub plant: Option<PathBuf>,
    pub duration: f64,
    pub dt: f64,
    pub out: PathBuf,
    pub engine: EngineName,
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

fn simulate(options: &Options) -> Result<(), (u8, String)> {
    let model = read(&options.geometry)?;
    let plant = match &options.plant {
        Some(path) => read(path)?,
        None => model.clone(),
    };
    let config = Config {
        duration: options.duration,
        dt: options.dt,
        ..Config::DEFAULT
    };
    config.steps().map_err(|e| (2, e))?;
    let controller_engine = options.engine.build(model.clone());
    let plant_engine = options.engine.build(plant.clone());
    // The output directory and file first: a run can take a while.
    let out = &options.out;
    let failed = |what: &Path, e: std::io::Error| (1, format!("{}: {e}", what.display()));
    fs::create_dir_all(out).map_err(|e| failed(out, e))?;
    let csv = out.join("simulation.csv");
    let file = File::create(&csv).map_err(|e| failed(&csv, e))?;
    let run = simulate::simulate(
        Robot {
            engine: controller_engine.as_ref(),
            geometry: &model,
        },
        Robot {
            engine: plant_engine.as_ref(),
            geometry: &plant,
        },
        &config,
    )
    .map_err(|e| {
        drop(fs::remove_file(&csv)); // still empty: leave nothing half-written
        (1, e.to_string())
    })?;

    simulate::write_csv(&run, BufWriter::new(file)).map_err(|e| failed(&csv, e))?;
    plot::write_plots(&run, out).map_err(|e| failed(out, e))?;

    let summary = Summary::of(&run);
    println!("controller model: {}; plant: {}", model.name, plant.name);
    println!(
        "{}",
        Report {
            run: &run,
            summary: &summary
        }
    );
    let files = std::iter::once("simulation.csv").chain(plot::PLOTS);
    let files: Vec<String> = files.map(|f| out.join(f).display().to_string()).collect();
    println!("wrote {}", files.join(", "));
    Ok(())
}
