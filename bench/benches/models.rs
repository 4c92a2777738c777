//! Criterion benchmarks: each measured function (`hexgen_bench::Function`)
//! called on the workload's states in turn, one call per iteration.
//!
//! `cargo bench -p hexgen-bench` (scripts/measure passes shorter times);
//! the results are in `target/criterion/GEOMETRY_MODEL/ENGINE/`.

use std::hint::black_box;

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion, criterion_group, criterion_main};
use hexgen_bench::measured::{self, Visitor};
use hexgen_bench::{Function, GEOMETRIES, Model, STATES, Workload, example};

/// Benchmarks one function in a group, cycling through its inputs.
struct Bench<'a, 'c> {
    group: &'a mut BenchmarkGroup<'c, WallTime>,
    id: String,
}

impl Visitor for Bench<'_, '_> {
    fn visit<I, O, F: Fn(&I) -> O>(&mut self, inputs: &[I], _: usize, call: F) {
        self.group.bench_function(&self.id, |b| {
            let mut next = 0;
            b.iter(|| {
                let output = call(black_box(&inputs[next]));
                next += 1;
                if next == inputs.len() {
                    next = 0;
                }
                output
            });
        });
    }
}

fn models(c: &mut Criterion) {
    for name in GEOMETRIES {
        let geometry = example(name).unwrap_or_else(|e| panic!("{e}"));
        let workload = Workload::new(&geometry, STATES);
        for model in [Model::Idm, Model::Ddm] {
            let mut group = c.benchmark_group(format!("{name}_{model}"));
            for function in Function::all()
                .into_iter()
                .filter(|f| f.geometry == name && f.model == model)
                // Criterion's time is per call; `hexgen-measure time` gives the batch's per state.
                .filter(|f| f.engine.states_per_call() == 1)
            {
                let mut bench = Bench {
                    group: &mut group,
                    id: function.engine.to_string(),
                };
                if let Err(message) = measured::visit(function, &geometry, &workload, &mut bench) {
                    eprintln!("skipped: {message}");
                }
            }
            group.finish();
        }
    }
}

criterion_group!(benches, models);
criterion_main!(benches);
