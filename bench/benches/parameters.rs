//! Criterion benchmarks of run-time parameters: the generated
//! `idm_with_parameters` and `ddm_with_parameters` (the file's values,
//! given at run time) beside the folded `idm` and `ddm` (every output, and
//! for the sample the forces or the platform's acceleration only of
//! `controller::sample`), and the base regressor beside the IDM, on the
//! workload of `hexgen_bench::Workload`, f64 and f32.
//!
//! `cargo bench -p hexgen-bench --bench parameters`; the results are in
//! `target/criterion/GEOMETRY_parameters/CASE/`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use hexgen_bench::{STATES, Workload, cycle, example, narrow};

/// `module`'s input structs of `numbers`, in f64 and in f32.
macro_rules! inputs {
    ($numbers:expr, $($input:ident)::+) => {{
        let f64s: Vec<_> = $numbers.iter().map(|n| $($input)::+::from_array(*n)).collect();
        let f32s: Vec<_> = $numbers
            .iter()
            .map(|n| $($input)::+::from_array(n.map(narrow)))
            .collect();
        (f64s, f32s)
    }};
}

/// The workload of `name`'s states (`hexgen_bench::Workload`: the DDM at
/// the IDM's forces there), as numbers.
fn numbers(name: &str) -> (Vec<[f64; 24]>, Vec<[f64; 24]>) {
    let geometry = example(name).unwrap_or_else(|e| panic!("{e}"));
    Workload::new(&geometry, STATES).numbers()
}

macro_rules! compared {
    ($c:expr, $name:literal, $module:ident) => {{
        use hexgen_generated::$module as m;
        let (idm, ddm) = numbers($name);
        let (f64s, f32s) = inputs!(idm, m::IdmInput);
        let (ddm_f64s, ddm_f32s) = inputs!(ddm, m::DdmInput);
        let mut group = $c.benchmark_group(concat!($name, "_parameters"));
        group.bench_function("idm", |b| b.iter(cycle(&f64s, m::idm)));
        group.bench_function("idm_with_parameters", |b| {
            b.iter(cycle(&f64s, |input| {
                m::idm_with_parameters(input, black_box(&m::PARAMETERS))
            }))
        });
        group.bench_function("idm_f32", |b| b.iter(cycle(&f32s, m::idm_f32)));
        group.bench_function("idm_with_parameters_f32", |b| {
            b.iter(cycle(&f32s, |input| {
                m::idm_with_parameters_f32(input, black_box(&m::PARAMETERS_F32))
            }))
        });
        group.bench_function("ddm", |b| b.iter(cycle(&ddm_f64s, m::ddm)));
        group.bench_function("ddm_with_parameters", |b| {
            b.iter(cycle(&ddm_f64s, |input| {
                m::ddm_with_parameters(input, black_box(&m::PARAMETERS))
            }))
        });
        group.bench_function("ddm_f32", |b| b.iter(cycle(&ddm_f32s, m::ddm_f32)));
        group.bench_function("ddm_with_parameters_f32", |b| {
            b.iter(cycle(&ddm_f32s, |input| {
                m::ddm_with_parameters_f32(input, black_box(&m::PARAMETERS_F32))
            }))
        });
        group.finish();
    }};
}

/// The base regressor beside the IDM of the same module, f64 and f32.
macro_rules! regressor {
    ($c:expr, $name:literal, $module:ident) => {{
        use hexgen_generated::regressor::$module as m;
        let (f64s, f32s) = inputs!(numbers($name).0, m::IdmInput);
        let mut group = $c.benchmark_group(concat!($name, "_regressor"));
        group.bench_function("idm", |b| b.iter(cycle(&f64s, m::idm)));
        group.bench_function("regressor", |b| b.iter(cycle(&f64s, m::regressor)));
        group.bench_function("regressor_f32", |b| b.iter(cycle(&f32s, m::regressor_f32)));
        group.finish();
    }};
}

fn parameters(c: &mut Criterion) {
    compared!(c, "sample", sample);
    // The folded forces and platform acceleration alone
    // (`controller::sample`): the fair comparison, since the functions with
    // parameters compute only those.
    {
        use hexgen_generated::controller::sample as m;
        let (idm, ddm) = numbers("sample");
        let (f64s, _) = inputs!(idm, m::IdmInput);
        let (ddm_f64s, _) = inputs!(ddm, m::DdmInput);
        let mut group = c.benchmark_group("sample_parameters");
        group.bench_function("idm (forces only)", |b| b.iter(cycle(&f64s, m::idm)));
        group.bench_function("ddm (acceleration only)", |b| {
            b.iter(cycle(&ddm_f64s, m::ddm))
        });
        group.finish();
    }
    compared!(c, "rotary", rotary);
    regressor!(c, "sample", sample);
    regressor!(c, "rotary", rotary);
}

criterion_group!(benches, parameters);
criterion_main!(benches);
