//! `hexgen eval idm|ddm`: the models over JSON Lines (`eval.md`).

use std::path::Path;
use std::process::ExitCode;

use super::{EngineName, Model};

pub fn run(_model: Model, _path: &Path, _engine: EngineName) -> ExitCode {
    eprintln!("error: not built yet");
    ExitCode::from(2)
}
