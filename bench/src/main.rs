//! `hexgen-measure`: the measurements behind `scripts/measure` that are not
//! criterion's.
//!
//! - `hexgen-measure functions`: the measured functions' names, one a line.
//! - `hexgen-measure calls FUNCTION N`: one pass over the states as a
//!   warm-up, then `N` calls of `FUNCTION` cycling through them (run under
//!   callgrind with `N` and `2N`, the difference is `N` calls' instructions).
//! - `hexgen-measure generation [REPEATS]`: how long generating each
//!   geometry's models takes, as JSON.
//! - `hexgen-measure table DIR CRITERION_DIR`: the markdown report of what
//!   the script collected in `DIR` and criterion wrote in `CRITERION_DIR`.

mod generation;
mod table;

use std::hint::black_box;
use std::process::ExitCode;

use hexgen_bench::measured::{self, Visitor};
use hexgen_bench::{Function, STATES, Workload, example};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let result = match args.as_slice() {
        ["functions"] => {
            for function in Function::all() {
                println!("{function}");
            }
            Ok(())
        }
        ["calls", function, n] => calls(function, n),
        ["generation"] => generation::run(5),
        ["generation", repeats] => repeats
            .parse()
            .map_err(|_| format!("not a count: {repeats}"))
            .and_then(generation::run),
        ["table", dir, criterion] => table::run(dir.as_ref(), criterion.as_ref()),
        _ => Err(
            "usage: hexgen-measure functions | calls FUNCTION N | generation [REPEATS] \
                  | table DIR CRITERION_DIR"
                .to_string(),
        ),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
    }
}

/// Calls a function `calls` times after a warm-up pass.
struct Calls {
    calls: usize,
}

impl Visitor for Calls {
    fn visit<I, O, F: Fn(&I) -> O>(&mut self, inputs: &[I], call: F) {
        for input in inputs {
            black_box(call(black_box(input)));
        }
        for input in inputs.iter().cycle().take(self.calls) {
            black_box(call(black_box(input)));
        }
    }
}

fn calls(function: &str, n: &str) -> Result<(), String> {
    let function: Function = function.parse()?;
    let calls = n.parse().map_err(|_| format!("not a count: {n}"))?;
    let geometry = example(function.geometry)?;
    let workload = Workload::new(&geometry, STATES);
    measured::visit(function, &geometry, &workload, &mut Calls { calls })
}
