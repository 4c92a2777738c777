//! The `hexgen` command.

mod cli;

fn main() -> std::process::ExitCode {
    cli::run()
}
