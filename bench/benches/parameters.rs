//! Criterion benchmarks of run-time parameters: the generated
//! `idm_with_parameters` and `ddm_with_parameters` (the file's values,
//! given at run time) beside the folded `idm` and `ddm` (every output, and
//! for the sample the forces or the platform's acceleration only of
//! `controller::sample`), and the base regressor beside the IDM, on the
//! same workspace states, f64 and f32.
//!
//! `cargo bench -p hexgen-bench --bench parameters`; the results are in
//! `target/criterion/GEOMETRY_parameters/CASE/`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use hexgen::numbers::Numbers;
use hexgen::state::WorkspaceSampler;
use hexgen_bench::{STATES, example};

/// Cycles through `inputs`, one call per iteration.
fn cycle<I, O>(inputs: &[I], call: impl Fn(&I) -> O) -> impl FnMut() -> O {
    let mut next = 0;
    move || {
        let output = call(black_box(&inputs[next]));
        next = (next + 1) % inputs.len();
        output
    }
}

#[allow(clippy::cast_possible_truncation)] // f32 is the point
fn to_f32(x: f64) -> f32 {
    x as f32
}

macro_rules! compared {
    ($c:expr, $name:literal, $module:ident) => {{
        use hexgen_generated::$module as m;
        let geometry = example($name).unwrap_or_else(|e| panic!("{e}"));
        let mut sampler = WorkspaceSampler::new(&geometry, 5);
        let numbers: Vec<[f64; 24]> = (0..STATES)
            .map(|_| {
                sampler
                    .idm_input()
                    .to_numbers()
                    .try_into()
                    .expect("24 numbers")
            })
            .collect();
        let f64s: Vec<_> = numbers
            .iter()
            .map(|n| m::IdmInput::from_array(*n))
            .collect();
        let f32s: Vec<_> = numbers
            .iter()
            .map(|n| m::IdmInput::from_array(n.map(to_f32)))
            .collect();
        // The DDM at the forces of the IDM there: a workspace motion.
        let ddm_numbers: Vec<[f64; 24]> = f64s
            .iter()
            .zip(&numbers)
            .map(|(input, n)| {
                let forces = m::idm(input).expect("a workspace state").forces;
                let mut numbers = *n;
                numbers[18..].copy_from_slice(&forces);
                numbers
            })
            .collect();
        let ddm_f64s: Vec<_> = ddm_numbers
            .iter()
            .map(|n| m::DdmInput::from_array(*n))
            .collect();
        let ddm_f32s: Vec<_> = ddm_numbers
            .iter()
            .map(|n| m::DdmInput::from_array(n.map(to_f32)))
            .collect();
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
        let geometry = example($name).unwrap_or_else(|e| panic!("{e}"));
        let mut sampler = WorkspaceSampler::new(&geometry, 5);
        let numbers: Vec<[f64; 24]> = (0..STATES)
            .map(|_| sampler.idm_input().to_numbers().try_into().expect("24"))
            .collect();
        let f64s: Vec<_> = numbers
            .iter()
            .map(|n| m::IdmInput::from_array(*n))
            .collect();
        let f32s: Vec<_> = numbers
            .iter()
            .map(|n| m::IdmInput::from_array(n.map(to_f32)))
            .collect();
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
        let geometry = example("sample").unwrap_or_else(|e| panic!("{e}"));
        let mut sampler = WorkspaceSampler::new(&geometry, 5);
        let f64s: Vec<_> = (0..STATES)
            .map(|_| {
                let numbers = sampler.idm_input().to_numbers().try_into().expect("24");
                m::IdmInput::from_array(numbers)
            })
            .collect();
        let ddm_f64s: Vec<_> = f64s
            .iter()
            .map(|input| m::DdmInput {
                position: input.position,
                rotation: input.rotation,
                velocity: input.velocity,
                angular_velocity: input.angular_velocity,
                forces: m::idm(input).expect("a workspace state").forces,
            })
            .collect();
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
