//! `hexgen check`: validate a geometry file and show what was understood.

use std::path::Path;
use std::process::ExitCode;

use hexgen::Geometry;

pub fn run(path: &Path) -> ExitCode {
    match Geometry::from_path(path) {
        Ok(geometry) => {
            println!("{geometry:#?}");
            ExitCode::SUCCESS
        }
        Err(error) => {
            eprintln!("error: {error}");
            ExitCode::from(2)
        }
    }
}
