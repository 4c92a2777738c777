//! Criterion benchmarks of the forward kinematics: the generated `fk` when
//! tracking (from the previous sample's pose along `simulate`'s manoeuvre
//! at 1 kHz), with its rate maps, and with the IDM after it (what a
//! controller on actuator measurements calls each tick), the latter also
//! as `fk` then the joint-space IDM (`joint_idm`: rate maps and IDM in one
//! graph); from home; and the reference's FK beside it.
//!
//! `cargo bench -p hexgen-bench --bench fk`; the results are in
//! `target/criterion/GEOMETRY_fk/CASE/`.

use criterion::{Criterion, criterion_group, criterion_main};
use hexgen::reference::Reference;
use hexgen::simulate::Manoeuvre;
use hexgen::state::{FkInput, IdmInput, Pose};
use hexgen::{Engine, Geometry};
use hexgen_bench::{cycle, example};

/// Samples of the manoeuvre benchmarked, from its second second at 1 kHz.
const SAMPLES: usize = 1000;

/// One tick: the true motion, its actuators' positions and rates, and the
/// previous sample's pose.
struct Tick {
    truth: IdmInput,
    positions: [f64; 6],
    rates: [f64; 6],
    accelerations: [f64; 6],
    previous: Pose,
}

fn ticks(geometry: &Geometry) -> Vec<Tick> {
    let reference = Reference::new(geometry.clone());
    let manoeuvre = Manoeuvre::new(geometry, 4.0);
    // What each leg's actuator reads: its actuated joint (legs.md).
    let actuated = |joints: &[[f64; 3]; 6]| -> [f64; 6] {
        std::array::from_fn(|i| joints[i][geometry.legs[i].kind.actuated()])
    };
    let at = |k: usize| {
        let target = manoeuvre.at(1.0 + k as f64 * 1e-3);
        IdmInput {
            state: target.state,
            accel: target.accel,
        }
    };
    (1..=SAMPLES)
        .map(|k| {
            let truth = at(k);
            let idm = reference
                .idm(&truth)
                .expect("the manoeuvre is in the workspace");
            let before = at(k - 1).state;
            Tick {
                truth,
                positions: actuated(&idm.joint_positions),
                rates: actuated(&idm.joint_velocities),
                accelerations: actuated(&idm.joint_accelerations),
                previous: Pose {
                    position: before.position,
                    rotation: before.rotation,
                },
            }
        })
        .collect()
}

macro_rules! generated {
    ($c:expr, $name:literal, $module:ident) => {{
        use hexgen_generated::$module as m;
        let geometry = example($name).unwrap_or_else(|e| panic!("{e}"));
        let ticks = ticks(&geometry);
        let tracking: Vec<m::FkInput<f64>> = ticks
            .iter()
            .map(|t| m::FkInput {
                actuator_positions: t.positions,
                guess_position: t.previous.position,
                guess_rotation: t.previous.rotation,
            })
            .collect();
        let from_home: Vec<m::FkInput<f64>> = tracking
            .iter()
            .map(|t| m::FkInput {
                guess_position: m::HOME_POSITION,
                guess_rotation: m::HOME_ROTATION,
                ..*t
            })
            .collect();
        let full: Vec<(m::FkInput<f64>, [f64; 6], [f64; 3], [f64; 3])> = ticks
            .iter()
            .zip(&tracking)
            .map(|(t, input)| {
                let a = t.truth.accel;
                (*input, t.rates, a.acceleration, a.angular_acceleration)
            })
            .collect();
        let mut group = $c.benchmark_group(concat!($name, "_fk"));
        group.bench_function("generated tracking", |b| b.iter(cycle(&tracking, m::fk)));
        group.bench_function("generated tracking + rates + idm", |b| {
            b.iter(cycle(&full, |(input, rates, a, alpha)| {
                let pose = m::fk(input)?;
                let twist = m::fk_rates(&m::FkRatesInput {
                    position: pose.position,
                    rotation: pose.rotation,
                    actuator_rates: *rates,
                    actuator_accelerations: [0.0; 6],
                })?;
                m::idm(&m::IdmInput {
                    position: pose.position,
                    rotation: pose.rotation,
                    velocity: twist.velocity,
                    angular_velocity: twist.angular_velocity,
                    acceleration: *a,
                    angular_acceleration: *alpha,
                })
                .map(|out| out.forces)
            }))
        });
        let joint: Vec<(m::FkInput<f64>, [f64; 6], [f64; 6])> = ticks
            .iter()
            .zip(&tracking)
            .map(|(t, input)| (*input, t.rates, t.accelerations))
            .collect();
        group.bench_function("generated tracking + joint_idm", |b| {
            b.iter(cycle(&joint, |(input, rates, accelerations)| {
                let pose = m::fk(input)?;
                m::joint_idm(&m::JointIdmInput {
                    position: pose.position,
                    rotation: pose.rotation,
                    actuator_rates: *rates,
                    actuator_accelerations: *accelerations,
                })
                .map(|out| out.forces)
            }))
        });
        group.bench_function("generated from home", |b| b.iter(cycle(&from_home, m::fk)));
        let reference = Reference::new(geometry.clone());
        let fk_input = |t: &Tick, guess: Option<Pose>| FkInput {
            actuator_positions: t.positions,
            actuator_rates: None,
            actuator_accelerations: None,
            guess,
        };
        let tracking: Vec<FkInput> = ticks
            .iter()
            .map(|t| fk_input(t, Some(t.previous)))
            .collect();
        let from_home: Vec<FkInput> = ticks.iter().map(|t| fk_input(t, None)).collect();
        group.bench_function("reference tracking", |b| {
            b.iter(cycle(&tracking, |input| reference.fk(input)))
        });
        group.bench_function("reference from home", |b| {
            b.iter(cycle(&from_home, |input| reference.fk(input)))
        });
        group.finish();
    }};
}

/// A controller's tick on actuator sensors with the module it would
/// generate (`controller::sample`: forces only), without and with the
/// joint-space IDM.
fn controller(c: &mut Criterion) {
    use hexgen_generated::controller::sample as m;
    let geometry = example("sample").unwrap_or_else(|e| panic!("{e}"));
    let ticks: Vec<(m::FkInput<f64>, [f64; 6], [f64; 6])> = ticks(&geometry)
        .iter()
        .map(|t| {
            let input = m::FkInput {
                actuator_positions: t.positions,
                guess_position: t.previous.position,
                guess_rotation: t.previous.rotation,
            };
            (input, t.rates, t.accelerations)
        })
        .collect();
    let mut group = c.benchmark_group("sample_controller_tick");
    group.bench_function("fk + fk_rates + idm (forces)", |b| {
        b.iter(cycle(&ticks, |(input, rates, accelerations)| {
            let pose = m::fk(input)?;
            let motion = m::fk_rates(&m::FkRatesInput {
                position: pose.position,
                rotation: pose.rotation,
                actuator_rates: *rates,
                actuator_accelerations: *accelerations,
            })?;
            m::idm(&m::IdmInput {
                position: pose.position,
                rotation: pose.rotation,
                velocity: motion.velocity,
                angular_velocity: motion.angular_velocity,
                acceleration: motion.acceleration,
                angular_acceleration: motion.angular_acceleration,
            })
            .map(|out| out.forces)
        }))
    });
    group.bench_function("fk + joint_idm (forces)", |b| {
        b.iter(cycle(&ticks, |(input, rates, accelerations)| {
            let pose = m::fk(input)?;
            m::joint_idm(&m::JointIdmInput {
                position: pose.position,
                rotation: pose.rotation,
                actuator_rates: *rates,
                actuator_accelerations: *accelerations,
            })
            .map(|out| out.forces)
        }))
    });
    group.finish();
}

fn fk(c: &mut Criterion) {
    controller(c);
    generated!(c, "sample", sample);
    generated!(c, "asymmetric", asymmetric);
    generated!(c, "rotary", rotary);
    generated!(c, "hexaglide", hexaglide);
}

criterion_group!(benches, fk);
criterion_main!(benches);
