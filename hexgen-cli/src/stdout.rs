//! A command's report on standard output: a reader that closes it early (`| head`) ends the command with status 1, never a panic (`println!` panics).

use std::io::{self, BufWriter, Write};
use std::process::ExitCode;

/// Runs `report` on buffered standard output and flushes it: success, or
/// status 1 (with a message on stderr unless the reader merely closed the
/// pipe).
pub fn report(report: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> ExitCode {
    match write(report) {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => failed(&error),
    }
}

/// Runs `report` on buffered standard output and flushes it.
pub fn write(report: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> io::Result<()> {
    let mut out = BufWriter::new(io::stdout().lock());
    report(&mut out)?;
    out.flush()
}

/// Status 1 for a failed write to standard output.
pub fn failed(error: &io::Error) -> ExitCode {
    if error.kind() != io::ErrorKind::BrokenPipe {
        eprintln!("error: cannot write standard output: {error}");
    }
    ExitCode::from(1)
}
