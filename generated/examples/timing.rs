//! A rough per-call timing of the generated functions (proper benchmarks
//! are criterion's): `cargo run --release -p hexgen-generated --example timing`.

use std::hint::black_box;
use std::time::Instant;

use hexgen_generated::{asymmetric, sample};

/// Nanoseconds per call of `f` over `calls` calls.
fn per_call(calls: u32, mut f: impl FnMut(u32)) -> f64 {
    let start = Instant::now();
    for k in 0..calls {
        f(k);
    }
    start.elapsed().as_secs_f64() * 1e9 / f64::from(calls)
}

/// A small motion around home that changes each call, so nothing is hoisted.
fn wobble(k: u32) -> f64 {
    1e-3 * f64::from(k % 1000) / 1000.0
}

macro_rules! time_module {
    ($module:ident, $height:expr) => {{
        use $module as m;
        let calls = 200_000;
        let rotation = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let idm_input = |k| m::IdmInput {
            position: [wobble(k), 0.0, $height],
            rotation,
            velocity: [0.1, -0.05, 0.02],
            angular_velocity: [0.1, 0.2, -0.1],
            acceleration: [0.5, 0.2, -0.3],
            angular_acceleration: [1.0, -0.5, 0.2],
        };
        let forces = m::idm(&idm_input(0))
            .expect("home is in the workspace")
            .forces;
        let ddm_input = |k| m::DdmInput {
            position: [wobble(k), 0.0, $height],
            rotation,
            velocity: [0.1, -0.05, 0.02],
            angular_velocity: [0.1, 0.2, -0.1],
            forces,
        };
        let f32_idm = |k| {
            let i: m::IdmInput<f64> = idm_input(k);
            #[allow(clippy::cast_possible_truncation)]
            let n = |x: [f64; 3]| x.map(|v| v as f32);
            m::IdmInput {
                position: n(i.position),
                rotation: i.rotation.map(n),
                velocity: n(i.velocity),
                angular_velocity: n(i.angular_velocity),
                acceleration: n(i.acceleration),
                angular_acceleration: n(i.angular_acceleration),
            }
        };
        let idm = per_call(calls, |k| {
            black_box(m::idm(black_box(&idm_input(k))).ok());
        });
        let ddm = per_call(calls, |k| {
            black_box(m::ddm(black_box(&ddm_input(k))).ok());
        });
        let idm_f32 = per_call(calls, |k| {
            black_box(m::idm_f32(black_box(&f32_idm(k))).ok());
        });
        println!(
            "{}: idm {idm:.0} ns/call, ddm {ddm:.0} ns/call, idm_f32 {idm_f32:.0} ns/call",
            stringify!($module)
        );
    }};
}

fn main() {
    time_module!(sample, 0.6);
    time_module!(asymmetric, 0.62);
}
