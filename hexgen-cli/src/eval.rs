//! `hexgen eval idm|ddm|fk`: the models over JSON Lines (`eval.md`).
//!
//! One output line per input line, in order, streamed: a line is answered
//! as soon as it is read, and the output is flushed whenever no more input
//! is waiting, so the command also works as an interactive filter. A bad
//! line (see [`input::LineError`]) gets `{"error": "…"}`; the singular
//! thresholds are those of [`hexgen::limits`]. Numbers are exact both ways:
//! read correctly rounded (serde_json's `float_roundtrip`), written in the
//! shortest form that reads back to the same f64. Exit status: 0 when every
//! line was answered, 1 when any line was an error (or the output or input
//! failed; a closed output pipe ends the command quietly), 2 when the
//! geometry file is refused or the engine is not available (message on
//! stderr, nothing on stdout). With `--parameters P.json` the reference
//! answers with those base parameters (`docs/parameters.md`), and the IDM's
//! answer leaves out the spherical joints' forces, which they do not fix;
//! a file of another kinematics is refused (exit 2).

pub(crate) mod input;

use std::io::{self, BufRead, BufReader, BufWriter, Read, Write};
use std::path::Path;
use std::process::ExitCode;

use hexgen::model::{Ddm, Idm};
use hexgen::{Engine, Geometry};
use serde::Serialize;

use crate::{EngineName, Model};
use input::LineError;

pub fn run(model: Model, path: &Path, engine: EngineName, parameters: Option<&Path>) -> ExitCode {
    let geometry = match Geometry::from_path(path) {
        Ok(geometry) => geometry,
        Err(error) => {
            eprintln!("error: {error}");
            return ExitCode::from(2);
        }
    };
    let engine = match parameters {
        None => engine.build(geometry.clone()),
        Some(file) => match with_parameters(model, &geometry, engine, file) {
            Ok(engine) => engine,
            Err(message) => {
                eprintln!("error: {message}");
                return ExitCode::from(2);
            }
        },
    };
    let parameterised = parameters.is_some();
    let input = BufReader::new(io::stdin().lock());
    let output = BufWriter::new(io::stdout().lock());
    match serve(
        model,
        &geometry,
        engine.as_ref(),
        parameterised,
        input,
        output,
    ) {
        Ok(Answered::All) => ExitCode::SUCCESS,
        Ok(Answered::SomeErrors) => ExitCode::from(1),
        Err(error) if error.kind() == io::ErrorKind::BrokenPipe => ExitCode::from(1),
        Err(error) => {
            eprintln!("error: {error}");
            ExitCode::from(1)
        }
    }
}

/// Whether every line got an answer.
#[derive(Debug, PartialEq)]
enum Answered {
    All,
    SomeErrors,
}

/// Answers every line of `input` on `output`. Fails only when reading or
/// writing fails.
fn serve<R: Read, W: Write>(
    model: Model,
    geometry: &Geometry,
    engine: &dyn Engine,
    parameterised: bool,
    mut input: BufReader<R>,
    mut output: W,
) -> io::Result<Answered> {
    let mut answered = Answered::All;
    let mut bytes = Vec::new();
    loop {
        bytes.clear();
        if input.read_until(b'\n', &mut bytes)? == 0 {
            break;
        }
        // The last line may lack its newline; a CRLF file is accepted too.
        let line = bytes.strip_suffix(b"\n").unwrap_or(&bytes);
        let line = line.strip_suffix(b"\r").unwrap_or(line);
        let written = match std::str::from_utf8(line) {
            Ok(line) if parameterised && matches!(model, Model::Idm) => respond(
                &mut output,
                without_spherical_forces(engine, geometry, line),
            )?,
            Ok(line) => answer(model, geometry, engine, line, &mut output)?,
            Err(_) => respond::<()>(&mut output, Err(LineError::NotUtf8))?,
        };
        if !written {
            answered = Answered::SomeErrors;
        }
        if input.buffer().is_empty() {
            output.flush()?; // about to wait for input: show what is done
        }
    }
    output.flush()?;
    Ok(answered)
}

/// Writes the answer to one line; `Ok(false)` when the answer is an error.
fn answer(
    model: Model,
    geometry: &Geometry,
    engine: &dyn Engine,
    line: &str,
    output: &mut impl Write,
) -> io::Result<bool> {
    match model {
        Model::Idm => respond(output, answer_with::<Idm>(engine, geometry, line)),
        Model::Ddm => respond(output, answer_with::<Ddm>(engine, geometry, line)),
        Model::Fk => respond(
            output,
            input::fk(line).and_then(|x| engine.fk(&x).map_err(LineError::Model)),
        ),
    }
}

/// Model `M`'s answer to one line, or why there is none.
fn answer_with<M: hexgen::model::Model>(
    engine: &dyn Engine,
    geometry: &Geometry,
    line: &str,
) -> Result<M::Output<f64>, LineError>
where
    M::Output<f64>: Serialize,
{
    let input = input::parse::<M>(line)?;
    M::on(engine, geometry, &input).map_err(LineError::Model)
}

/// `{"error": "…"}`.
#[derive(Serialize)]
struct Failure {
    error: String,
}

/// Writes `result` as one JSON line: the answer, or a [`Failure`].
/// `Ok(false)` for a failure.
fn respond<T: Serialize>(
    output: &mut impl Write,
    result: Result<T, LineError>,
) -> io::Result<bool> {
    match result {
        Ok(answer) => write_json(output, &answer).map(|()| true),
        Err(error) => {
            let failure = Failure {
                error: error.to_string(),
            };
            write_json(output, &failure).map(|()| false)
        }
    }
}

/// serde_json writes every f64 so that it reads back exactly.
fn write_json(output: &mut impl Write, value: &impl Serialize) -> io::Result<()> {
    serde_json::to_writer(&mut *output, value).map_err(io::Error::from)?;
    output.write_all(b"\n")
}

/// `engine`'s models with the base parameters of `file` (P.json).
fn with_parameters(
    model: Model,
    geometry: &Geometry,
    engine: EngineName,
    file: &Path,
) -> Result<Box<dyn Engine>, String> {
    if matches!(model, Model::Fk) {
        return Err("--parameters: the forward kinematics has no dynamic parameters".into());
    }
    crate::parameters::with_parameters(geometry, engine, file)
}

/// The IDM's answer without its spherical joints' forces, in `eval.md`'s
/// order: base parameters do not determine them (`identify.md`).
#[derive(Serialize)]
struct WithoutSphericalForces {
    forces: [f64; 6],
    joint_positions: [[f64; 3]; 6],
    joint_velocities: [[f64; 3]; 6],
    joint_accelerations: [[f64; 3]; 6],
}

fn without_spherical_forces(
    engine: &dyn Engine,
    geometry: &Geometry,
    line: &str,
) -> Result<WithoutSphericalForces, LineError> {
    let output = answer_with::<Idm>(engine, geometry, line)?;
    Ok(WithoutSphericalForces {
        forces: output.forces,
        joint_positions: output.joint_positions,
        joint_velocities: output.joint_velocities,
        joint_accelerations: output.joint_accelerations,
    })
}
