//! The markdown report of a measurement run.

use std::path::Path;

pub fn run(_dir: &Path, _criterion: &Path) -> Result<(), String> {
    Err("not written yet".to_string())
}
