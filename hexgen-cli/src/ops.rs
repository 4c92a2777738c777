//! `hexgen ops`: operation counts of both models, emitted and reference.
//!
//! Prints [`hexgen::ops::measure`]'s report as a markdown table or as JSON.
//! Exit status: 0 when printed, 2 when the geometry file is refused, 1 when
//! the reference refuses the counting state or the output fails (a closed
//! pipe quietly).

use std::path::Path;
use std::process::ExitCode;

use clap::ValueEnum;
use hexgen::Geometry;
use hexgen::ops::{self, Format};

/// The report's formats on the command line.
#[derive(Clone, Copy, ValueEnum)]
pub enum OpsFormat {
    /// A markdown table.
    Table,
    /// One JSON object.
    Json,
}

pub fn run(path: &Path, format: OpsFormat) -> ExitCode {
    let geometry = match Geometry::from_path(path) {
        Ok(geometry) => geometry,
        Err(error) => {
            eprintln!("error: {error}");
            return ExitCode::from(2);
        }
    };
    let name = path.file_stem().map_or_else(
        || path.display().to_string(),
        |s| s.to_string_lossy().into_owned(),
    );
    let report = match ops::measure(&geometry, &name) {
        Ok(report) => report,
        Err(error) => {
            eprintln!("error: the counting state (home pose, moving) cannot be computed: {error}");
            return ExitCode::from(1);
        }
    };
    let format = match format {
        OpsFormat::Table => Format::Table,
        OpsFormat::Json => Format::Json,
    };
    crate::stdout::report(|out| out.write_all(report.render(format).as_bytes()))
}
