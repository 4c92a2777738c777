//! `hexgen-measure`: the measurements behind `scripts/measure` that are not
//! criterion's.
//!
//! - `hexgen-measure functions`: the measured functions' names, one a line.
//! - `hexgen-measure calls FUNCTION N`: one pass over the states as a
//!   warm-up, then `N` calls of `FUNCTION` cycling through them (run under
//!   callgrind with `N` and `2N`, the difference is `N` calls' instructions).
//! - `hexgen-measure time ROUNDS`: every function timed in `ROUNDS`
//!   rounds, each round one pass of [`TIMED_CALLS`] calls per function, the
//!   functions in turn (the reference among them), so that the load of a
//!   shared machine weighs on all alike; prints `FUNCTION<TAB>ns per call`
//!   per function and round.
//! - `hexgen-measure generation [REPEATS]`: how long generating each
//!   geometry's models takes, as JSON.
//! - `hexgen-measure table DIR CRITERION_DIR`: the markdown report of what
//!   the script collected in `DIR` and criterion wrote in `CRITERION_DIR`.

mod configurations;
mod generation;
mod table;

use std::collections::BTreeMap;
use std::hint::black_box;
use std::process::ExitCode;
use std::time::Instant;

use hexgen::Geometry;
use hexgen_bench::measured::{self, Visitor};
use hexgen_bench::{Function, GEOMETRIES, STATES, Workload, example};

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
        ["time", rounds] => rounds
            .parse()
            .map_err(|_| format!("not a count: {rounds}"))
            .and_then(time),
        ["generation"] => generation::run(5),
        ["generation", repeats] => repeats
            .parse()
            .map_err(|_| format!("not a count: {repeats}"))
            .and_then(generation::run),
        ["table", dir, criterion] => table::run(dir.as_ref(), criterion.as_ref()),
        _ => Err(
            "usage: hexgen-measure functions | calls FUNCTION N | time ROUNDS | generation [REPEATS] \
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
    fn visit<I, O, F: Fn(&I) -> O>(&mut self, inputs: &[I], per_call: usize, call: F) {
        for input in inputs {
            black_box(call(black_box(input)));
        }
        // `calls` states: a batch function is called once per its lanes.
        for input in inputs.iter().cycle().take(self.calls / per_call) {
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

/// Calls per function and round of `hexgen-measure time`: four passes over
/// the states.
const TIMED_CALLS: usize = 4 * STATES;

/// Times `calls` calls of a function (after one untimed pass).
struct Timed {
    calls: usize,
    nanoseconds: f64,
}

impl Visitor for Timed {
    fn visit<I, O, F: Fn(&I) -> O>(&mut self, inputs: &[I], per_call: usize, call: F) {
        for input in inputs {
            black_box(call(black_box(input)));
        }
        let calls = self.calls / per_call;
        let start = Instant::now();
        for input in inputs.iter().cycle().take(calls) {
            black_box(call(black_box(input)));
        }
        #[allow(clippy::cast_precision_loss)] // a few thousand states
        let states = (calls * per_call) as f64;
        self.nanoseconds = start.elapsed().as_secs_f64() * 1e9 / states;
    }
}

fn time(rounds: usize) -> Result<(), String> {
    let mut workloads: BTreeMap<&str, (Geometry, Workload)> = BTreeMap::new();
    for name in GEOMETRIES {
        let geometry = example(name)?;
        let workload = Workload::new(&geometry, STATES);
        workloads.insert(name, (geometry, workload));
    }
    for _ in 0..rounds {
        for function in Function::all() {
            let (geometry, workload) = &workloads[function.geometry];
            let mut timed = Timed {
                calls: TIMED_CALLS,
                nanoseconds: f64::NAN,
            };
            measured::visit(function, geometry, workload, &mut timed)?;
            println!("{function}\t{:.1}", timed.nanoseconds);
        }
    }
    Ok(())
}
