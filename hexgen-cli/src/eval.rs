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
//! stderr, nothing on stdout).

mod input;

use std::io::{self, BufRead, BufReader, BufWriter, Read, Write};
use std::path::Path;
use std::process::ExitCode;

use hexgen::model::{Ddm, Idm};
use hexgen::{Engine, Geometry};
use serde::Serialize;

use crate::{EngineName, Model};
use input::LineError;

pub fn run(model: Model, path: &Path, engine: EngineName) -> ExitCode {
    let geometry = match Geometry::from_path(path) {
        Ok(geometry) => geometry,
        Err(error) => {
            eprintln!("error: {error}");
            return ExitCode::from(2);
        }
    };
    let engine = engine.build(geometry);
    let input = BufReader::new(io::stdin().lock());
    let output = BufWriter::new(io::stdout().lock());
    match serve(model, engine.as_ref(), input, output) {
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
    engine: &dyn Engine,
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
            Ok(line) => answer(model, engine, line, &mut output)?,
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
    engine: &dyn Engine,
    line: &str,
    output: &mut impl Write,
) -> io::Result<bool> {
    match model {
        Model::Idm => respond(output, answer_with::<Idm>(engine, line)),
        Model::Ddm => respond(output, answer_with::<Ddm>(engine, line)),
        Model::Fk => respond(
            output,
            input::fk(line).and_then(|x| engine.fk(&x).map_err(LineError::Model)),
        ),
    }
}

/// Model `M`'s answer to one line, or why there is none.
fn answer_with<M: hexgen::model::Model>(
    engine: &dyn Engine,
    line: &str,
) -> Result<M::Output<f64>, LineError>
where
    M::Output<f64>: Serialize,
{
    let input = input::parse::<M>(line)?;
    M::on(engine, &input).map_err(LineError::Model)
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
