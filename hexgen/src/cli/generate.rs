//! `hexgen generate`: the Rust module of a geometry's models, to a file or
//! standard output.
//!
//! Exit status: 0 when written, 2 when the geometry file is refused
//! (message on stderr, nothing on stdout), 1 when the output fails (a
//! closed pipe quietly).

use std::io::{self, Write};
use std::path::Path;
use std::process::ExitCode;

use hexgen::Geometry;
use hexgen::emit::{self, Math, Options};

use super::MathName;

pub fn run(path: &Path, output: Option<&Path>, math: MathName) -> ExitCode {
    let geometry = match Geometry::from_path(path) {
        Ok(geometry) => geometry,
        Err(error) => {
            eprintln!("error: {error}");
            return ExitCode::from(2);
        }
    };
    let options = Options {
        math: match math {
            MathName::Libm => Math::Libm,
            MathName::Std => Math::Std,
        },
        source: Some(path.display().to_string()),
        ..Options::default()
    };
    let code = emit::render(&geometry, &options);
    let written = match output {
        Some(file) => std::fs::write(file, &code).map_err(|e| (file.display().to_string(), e)),
        None => {
            let mut out = io::stdout().lock();
            out.write_all(code.as_bytes())
                .and_then(|()| out.flush())
                .map_err(|e| ("standard output".to_string(), e))
        }
    };
    match written {
        Ok(()) => ExitCode::SUCCESS,
        Err((_, error)) if error.kind() == io::ErrorKind::BrokenPipe => ExitCode::from(1),
        Err((to, error)) => {
            eprintln!("error: cannot write {to}: {error}");
            ExitCode::from(1)
        }
    }
}
