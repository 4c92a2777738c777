//! The generated functions (`hexgen-generated`) against the reference, on
//! random workspace states: every output in f64 and in f32, and the same
//! refusals outside the workspace.
//!
//! f64: each output array agrees to 1e-10 of its own scale
//! ([`assert_close`]); both sides are f64 computations of the same model by
//! different formulas, so they differ by rounding only (measured ~1e-13).
//!
//! f32: the bound is derived, not fitted. Running in f32 perturbs (1) the
//! inputs and constants, rounded to f32, by a relative `u = 2⁻²⁴` each, and
//! (2) every operation's result by a relative `u`. Call `κ` the
//! state's sensitivity: the largest relative change of an output array
//! when every input is perturbed by a relative `u` (measured per state with
//! the generated f64 functions, over four random perturbations, floored at
//! 1: an f32 output is never closer than its own rounding). A chain of `d`
//! operations, each rounding by at most `u`, moves its result by at most
//! about `d·u` (first order, `γ_d`); taking `d` as the depth of the model's
//! graph (the longest chain from an input to an output, ~90–130 here) and
//! assuming intermediate quantities no worse conditioned than the inputs,
//! each array's relative error is at most `d·u·κ`. Measured on 10,000 states
//! per geometry, the error is at most ~25·u·κ (median 1.5–4·u·κ), well inside
//! `d·u·κ`; `κ` itself reaches ~160 for the DDM's angular acceleration
//! (a small result of large terms), which a fixed tolerance would either
//! miss or hide.

use hexgen::reference::Reference;
use hexgen::state::{DdmInput, DdmOutput, IdmInput, IdmOutput, WorkspaceSampler};
use hexgen::symbolic::Rules;
use hexgen::{Engine, Geometry, expand, limits, model};
use hexgen_tests::generated::{self, Generated, Refusal};
use hexgen_tests::physics::agreement;
use hexgen_tests::{
    EXAMPLES, LEG_KIND_EXAMPLES, assert_close, depth, example, flat, maximum, relative_deviation,
};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

const STATES: usize = 10_000;
const F64_TOL: f64 = 1e-10;
/// f32's unit roundoff.
const U: f64 = f32::EPSILON as f64 / 2.0;

fn generated(name: &str, geometry: &Geometry) -> Box<dyn Generated> {
    generated::example(name, geometry).expect("an example with a generated module")
}

/// What [`assert_close`] bounds: infinite if a number is not finite.
fn deviation(actual: &[f64], expected: &[f64]) -> f64 {
    relative_deviation(actual, expected)
}

const IDM_ARRAYS: [&str; 5] = [
    "forces",
    "joint_positions",
    "joint_velocities",
    "joint_accelerations",
    "spherical_forces",
];
const DDM_ARRAYS: [&str; 3] = [
    "acceleration",
    "angular_acceleration",
    "joint_accelerations",
];

fn idm_arrays(out: &IdmOutput) -> [Vec<f64>; 5] {
    [
        out.forces.to_vec(),
        flat(&out.joint_positions),
        flat(&out.joint_velocities),
        flat(&out.joint_accelerations),
        flat(&out.spherical_forces),
    ]
}

fn ddm_arrays(out: &DdmOutput) -> [Vec<f64>; 3] {
    [
        out.accel.acceleration.to_vec(),
        out.accel.angular_acceleration.to_vec(),
        flat(&out.joint_accelerations),
    ]
}

/// Random workspace states, each with a DDM input whose forces are the
/// reference IDM's for that state plus noise (±10% of their largest).
fn states(
    geometry: &Geometry,
    reference: &Reference,
    seed: u64,
) -> impl Iterator<Item = (IdmInput, IdmOutput, DdmInput)> {
    let mut sampler = WorkspaceSampler::new(geometry, seed);
    let mut noise = ChaCha8Rng::seed_from_u64(seed + 1);
    (0..STATES).map(move |k| {
        let input = sampler.idm_input();
        let want = reference
            .idm(&input)
            .unwrap_or_else(|e| panic!("state #{k}: the reference refuses a workspace state: {e}"));
        let scale = want.forces.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let forces = want
            .forces
            .map(|f| f + 0.1 * scale * (2.0 * noise.random::<f64>() - 1.0));
        let ddm = DdmInput {
            state: input.state,
            forces,
        };
        (input, want, ddm)
    })
}

/// The worst deviation of each named array, for the report.
struct Worst<const N: usize>([f64; N]);

impl<const N: usize> Worst<N> {
    fn record(&mut self, k: usize, deviation: f64) {
        self.0[k] = maximum(self.0[k], deviation);
    }
    fn report(&self, what: &str, names: &[&str; N]) {
        for (name, worst) in names.iter().zip(&self.0) {
            eprintln!("{what} {name}: worst {worst:.2e}");
        }
    }
}

#[test]
fn f64_functions_agree_with_the_reference_on_every_output() {
    for name in EXAMPLES.into_iter().chain(LEG_KIND_EXAMPLES) {
        let geometry = example(name);
        let reference = Reference::new(geometry.clone());
        let generated = generated(name, &geometry);
        let (mut idm_worst, mut ddm_worst) = (Worst([0.0; 5]), Worst([0.0; 3]));
        for (k, (input, want, ddm_input)) in states(&geometry, &reference, 1).enumerate() {
            let got = generated
                .idm_f64(&input)
                .unwrap_or_else(|e| panic!("{name} #{k}: generated idm refuses: {e:?}"));
            for (j, (got, want)) in idm_arrays(&got).iter().zip(idm_arrays(&want)).enumerate() {
                let what = format!("{name} #{k} idm {}", IDM_ARRAYS[j]);
                assert_close(&what, got, &want, F64_TOL);
                idm_worst.record(j, deviation(got, &want));
            }
            let want = reference.ddm(&ddm_input).expect("reference ddm");
            let got = generated
                .ddm_f64(&ddm_input)
                .unwrap_or_else(|e| panic!("{name} #{k}: generated ddm refuses: {e:?}"));
            for (j, (got, want)) in ddm_arrays(&got).iter().zip(ddm_arrays(&want)).enumerate() {
                let what = format!("{name} #{k} ddm {}", DDM_ARRAYS[j]);
                assert_close(&what, got, &want, F64_TOL);
                ddm_worst.record(j, deviation(got, &want));
            }
        }
        idm_worst.report(&format!("{name} f64 idm ({STATES} states)"), &IDM_ARRAYS);
        ddm_worst.report(&format!("{name} f64 ddm ({STATES} states)"), &DDM_ARRAYS);
    }
}

/// Every input number times `1 + δ`, `|δ| ≤ U` random.
fn perturbed<const N: usize>(x: [f64; N], rng: &mut ChaCha8Rng) -> [f64; N] {
    x.map(|v| v * (1.0 + U * (2.0 * rng.random::<f64>() - 1.0)))
}

fn perturbed_idm(input: &IdmInput, rng: &mut ChaCha8Rng) -> IdmInput {
    let mut p = *input;
    p.state.position = perturbed(p.state.position, rng);
    p.state.rotation = p.state.rotation.map(|row| perturbed(row, rng));
    p.state.velocity = perturbed(p.state.velocity, rng);
    p.state.angular_velocity = perturbed(p.state.angular_velocity, rng);
    p.accel.acceleration = perturbed(p.accel.acceleration, rng);
    p.accel.angular_acceleration = perturbed(p.accel.angular_acceleration, rng);
    p
}

fn perturbed_ddm(input: &DdmInput, rng: &mut ChaCha8Rng) -> DdmInput {
    let mut p = *input;
    p.state.position = perturbed(p.state.position, rng);
    p.state.rotation = p.state.rotation.map(|row| perturbed(row, rng));
    p.state.velocity = perturbed(p.state.velocity, rng);
    p.state.angular_velocity = perturbed(p.state.angular_velocity, rng);
    p.forces = perturbed(p.forces, rng);
    p
}

/// Per array, the sensitivity `κ` (see the module doc) of `outputs` at
/// `base` to `perturbations` of the inputs. A non-finite output panics: an
/// infinite `κ` would excuse any error.
fn sensitivity<const N: usize>(
    base: &[Vec<f64>; N],
    perturbations: impl Iterator<Item = [Vec<f64>; N]>,
) -> [f64; N] {
    let mut kappa = [1.0f64; N];
    for outputs in perturbations {
        for (k, (out, base)) in outputs.iter().zip(base).enumerate() {
            let d = deviation(out, base);
            assert!(d.is_finite(), "a perturbed output {out:?} against {base:?}");
            kappa[k] = kappa[k].max(d / U);
        }
    }
    kappa
}

/// `error / (U κ)` per array: the bound holds where it is at most the depth.
struct Ratios<const N: usize>([Vec<f64>; N]);

impl<const N: usize> Ratios<N> {
    fn report(&mut self, what: &str, names: &[&str; N], depth: usize) {
        for (name, ratios) in names.iter().zip(&mut self.0) {
            ratios.sort_by(f64::total_cmp);
            let at = |q: f64| ratios[((ratios.len() - 1) as f64 * q) as usize];
            eprintln!(
                "{what} {name}: error / (u κ): median {:.2}, 99% {:.2}, max {:.2} (bound: depth {depth})",
                at(0.5),
                at(0.99),
                at(1.0)
            );
        }
    }
}

#[test]
fn f32_functions_are_within_depth_times_u_times_the_sensitivity() {
    for name in EXAMPLES.into_iter().chain(LEG_KIND_EXAMPLES) {
        let geometry = example(name);
        let reference = Reference::new(geometry.clone());
        let generated = generated(name, &geometry);
        let idm_depth = depth(&expand::idm(&geometry, Rules::all()).dag);
        let ddm_depth = depth(&expand::ddm(&geometry, Rules::all()).dag);
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut idm_ratios = Ratios(std::array::from_fn(|_| Vec::with_capacity(STATES)));
        let mut ddm_ratios = Ratios(std::array::from_fn(|_| Vec::with_capacity(STATES)));
        for (k, (input, want, ddm_input)) in states(&geometry, &reference, 2).enumerate() {
            let want = idm_arrays(&want);
            let kappa = sensitivity(
                &want,
                (0..4).map(|_| {
                    let p = perturbed_idm(&input, &mut rng);
                    idm_arrays(&generated.idm_f64(&p).expect("a perturbed workspace state"))
                }),
            );
            let got = generated
                .idm_f32(&input)
                .unwrap_or_else(|e| panic!("{name} #{k}: idm_f32 refuses: {e:?}"));
            for (j, (got, want)) in idm_arrays(&got).iter().zip(&want).enumerate() {
                let ratio = deviation(got, want) / (U * kappa[j]);
                assert!(
                    ratio <= idm_depth as f64,
                    "{name} #{k} idm_f32 {}: error {:.2e} > depth {idm_depth} x u x κ {:.1}",
                    IDM_ARRAYS[j],
                    deviation(got, want),
                    kappa[j]
                );
                idm_ratios.0[j].push(ratio);
            }
            let want = ddm_arrays(&reference.ddm(&ddm_input).expect("reference ddm"));
            let kappa = sensitivity(
                &want,
                (0..4).map(|_| {
                    let p = perturbed_ddm(&ddm_input, &mut rng);
                    ddm_arrays(&generated.ddm_f64(&p).expect("a perturbed workspace state"))
                }),
            );
            let got = generated
                .ddm_f32(&ddm_input)
                .unwrap_or_else(|e| panic!("{name} #{k}: ddm_f32 refuses: {e:?}"));
            for (j, (got, want)) in ddm_arrays(&got).iter().zip(&want).enumerate() {
                let ratio = deviation(got, want) / (U * kappa[j]);
                assert!(
                    ratio <= ddm_depth as f64,
                    "{name} #{k} ddm_f32 {}: error {:.2e} > depth {ddm_depth} x u x κ {:.1}",
                    DDM_ARRAYS[j],
                    deviation(got, want),
                    kappa[j]
                );
                ddm_ratios.0[j].push(ratio);
            }
        }
        idm_ratios.report(&format!("{name} idm_f32"), &IDM_ARRAYS, idm_depth);
        ddm_ratios.report(&format!("{name} ddm_f32"), &DDM_ARRAYS, ddm_depth);
    }
}

/// On states from a workspace box three times too large, the generated
/// engine refuses exactly what the reference refuses, with the same error
/// (same kind, same leg), in both models.
#[test]
fn f64_functions_refuse_what_the_reference_refuses() {
    for name in EXAMPLES.into_iter().chain(LEG_KIND_EXAMPLES) {
        let geometry = example(name);
        let reference = Reference::new(geometry.clone());
        let generated = generated(name, &geometry);
        let refused = agreement::refusals_agree(
            generated.as_engine(),
            &reference,
            &geometry,
            3.0,
            STATES,
            11,
        );
        eprintln!("{name}: same verdict on {STATES} wide states ({refused} refused)");
        assert!(
            refused > STATES / 10,
            "the wide box should leave the stroke often"
        );
    }
}

/// The f32 functions refuse what the f64 ones refuse, except where a
/// checked quantity lies so close to its threshold that f32's rounding
/// (relative `depth · u`, as for the outputs) can put it on either side.
#[test]
fn f32_functions_refuse_what_f64_refuses_up_to_rounding_at_the_threshold() {
    for name in EXAMPLES.into_iter().chain(LEG_KIND_EXAMPLES) {
        let mut wide = example(name);
        let geometry = wide.clone();
        wide.workspace.translation = wide.workspace.translation.map(|x| 3.0 * x);
        wide.workspace.rotation_deg = wide.workspace.rotation_deg.map(|x| 3.0 * x);
        let generated = generated(name, &geometry);
        let idm_depth = depth(&expand::idm(&geometry, Rules::all()).dag) as f64;
        let mut sampler = WorkspaceSampler::new(&wide, 13);
        let (mut refused, mut borderline) = (0, 0);
        for k in 0..STATES {
            let input = sampler.idm_input();
            let f64_verdict = generated.idm_f64(&input).err();
            let f32_verdict = generated.idm_f32(&input).err();
            refused += usize::from(f64_verdict.is_some());
            if f64_verdict == f32_verdict {
                continue;
            }
            borderline += 1;
            let checks = model::idm(&geometry, &input).checks;
            let near = |x: f64, limit: f64| (x - limit).abs() <= idm_depth * U * limit.abs();
            // f32 has thresholds of its own, above the f64 ones.
            let between = |x: f64, f64_limit: f64, f32_limit: f64| f64_limit <= x && x < f32_limit;
            let explained = checks
                .iter()
                .any(|&(check, x)| match (check, check.threshold()) {
                    (limits::Check::Stroke { stroke, .. }, _) => {
                        near(x, stroke[0]) || near(x, stroke[1])
                    }
                    (_, Some(threshold)) => between(x, threshold.f64, threshold.f32),
                    (_, None) => false,
                });
            assert!(
                explained,
                "{name} wide #{k}: f64 {f64_verdict:?} vs f32 {f32_verdict:?}, no leg length at a stroke bound, no check between the f64 and f32 thresholds: {checks:?}"
            );
        }
        eprintln!(
            "{name}: f32 and f64 verdicts on {STATES} wide states: {refused} refused, {borderline} differ (at a stroke bound or between the thresholds)"
        );
        assert!(refused > STATES / 10);
    }
}

/// A NaN or an infinity in any input number is refused first, in f64 and
/// f32; through the engine it names the same key as the reference does.
#[test]
fn a_non_finite_input_is_refused_first() {
    for name in EXAMPLES.into_iter().chain(LEG_KIND_EXAMPLES) {
        let geometry = example(name);
        let reference = Reference::new(geometry.clone());
        let generated = generated(name, &geometry);
        let mut sampler = WorkspaceSampler::new(&geometry, 17);
        let good = sampler.idm_input();
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for k in 0..24 {
                let mut input = good;
                let numbers = input
                    .state
                    .position
                    .iter_mut()
                    .chain(input.state.rotation.iter_mut().flatten())
                    .chain(&mut input.state.velocity)
                    .chain(&mut input.state.angular_velocity)
                    .chain(&mut input.accel.acceleration)
                    .chain(&mut input.accel.angular_acceleration);
                if let Some(x) = numbers.into_iter().nth(k) {
                    *x = bad;
                }
                assert_eq!(
                    generated.idm_f64(&input).err(),
                    Some(Refusal::NonFiniteInput)
                );
                assert_eq!(
                    generated.idm_f32(&input).err(),
                    Some(Refusal::NonFiniteInput)
                );
                assert_eq!(
                    generated.as_engine().idm(&input).err(),
                    reference.idm(&input).err()
                );
                let mut ddm = DdmInput {
                    state: input.state,
                    forces: [0.0; 6],
                };
                if k >= 18 {
                    ddm.state = good.state;
                    ddm.forces[k - 18] = bad;
                }
                assert_eq!(generated.ddm_f64(&ddm).err(), Some(Refusal::NonFiniteInput));
                assert_eq!(generated.ddm_f32(&ddm).err(), Some(Refusal::NonFiniteInput));
                assert_eq!(
                    generated.as_engine().ddm(&ddm).err(),
                    reference.ddm(&ddm).err()
                );
            }
        }
    }
}
