//! How long generating a geometry's models takes: expanding each model into
//! its graph, and the whole module (both expansions, emission, formatting:
//! [`hexgen::emit::render`] with the default options, f64 and f32).

use std::time::{Duration, Instant};

use hexgen::emit::{self, Options};
use hexgen::expand;
use hexgen::symbolic::Rules;
use hexgen_bench::{GEOMETRIES, example};
use serde::Serialize;

/// The median over the repeats, in milliseconds.
#[derive(Serialize)]
struct Generation {
    geometry: &'static str,
    repeats: usize,
    expand_idm_ms: f64,
    expand_ddm_ms: f64,
    module_ms: f64,
    /// The module's size, as a check that it is the whole of it.
    module_bytes: usize,
}

/// The median of `repeats` runs of `f`.
fn median(repeats: usize, mut f: impl FnMut()) -> f64 {
    let mut times: Vec<Duration> = (0..repeats)
        .map(|_| {
            let start = Instant::now();
            f();
            start.elapsed()
        })
        .collect();
    times.sort();
    times[times.len() / 2].as_secs_f64() * 1e3
}

/// Prints one JSON line per geometry.
pub fn run(repeats: usize) -> Result<(), String> {
    if repeats == 0 {
        return Err("at least one repeat".to_string());
    }
    for name in GEOMETRIES {
        let geometry = example(name)?;
        let generation = Generation {
            geometry: name,
            repeats,
            expand_idm_ms: median(repeats, || {
                std::hint::black_box(expand::idm(&geometry, Rules::all()));
            }),
            expand_ddm_ms: median(repeats, || {
                std::hint::black_box(expand::ddm(&geometry, Rules::all()));
            }),
            module_ms: median(repeats, || {
                std::hint::black_box(emit::render(&geometry, &Options::default()));
            }),
            module_bytes: emit::render(&geometry, &Options::default()).len(),
        };
        println!(
            "{}",
            serde_json::to_string(&generation).map_err(|e| e.to_string())?
        );
    }
    Ok(())
}
