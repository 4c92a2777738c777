//! Closed-loop simulation: tracking with a perfect model (the error of the
//! hold, first order in dt; the error of the integrator, fourth order), the
//! bias of a payload the controller does not know, the files a run writes,
//! how a refusal stops it, and the sample period past which the sampled
//! loop is unstable.

use std::cell::Cell;

use hexgen::reference::Reference;
use hexgen::simulate::{
    self, Config, Control, Feedback, Gains, Manoeuvre, Part, Robot, Run, Sample, SimulationError,
    Summary,
};
use hexgen::state::{DdmInput, DdmOutput, IdmInput, IdmOutput, PlatformAcceleration};
use hexgen::{Engine, ModelError};
use hexgen_tests::{LEG_KIND_EXAMPLES, example, maximum};

fn config(duration: f64, dt: f64, control: Control) -> Config {
    Config {
        duration,
        dt,
        control,
        ..Config::DEFAULT
    }
}

/// The generated code of `geometry` (the bundled examples are compiled
/// into `hexgen-generated`).
fn generated(geometry: &hexgen::Geometry) -> Box<dyn Engine> {
    let mut engines = hexgen_tests::generated::engines(geometry);
    assert!(!engines.is_empty(), "{} is generated", geometry.name);
    engines.swap_remove(0).1
}

/// The controller on `controller`'s generated IDM, the plant integrating
/// `plant`'s generated DDM.
fn run(controller: &str, plant: &str, config: &Config) -> Run {
    let (model, robot) = (example(controller), example(plant));
    let (model_engine, robot_engine) = (generated(&model), generated(&robot));
    simulate::simulate(
        Robot {
            engine: model_engine.as_ref(),
            geometry: &model,
        },
        Robot {
            engine: robot_engine.as_ref(),
            geometry: &robot,
        },
        config,
    )
    .unwrap_or_else(|e| panic!("{e}"))
}

fn norm3(x: &[f64]) -> f64 {
    (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt()
}

/// `max_k |e_k|` of the position (m) and orientation (rad) errors. The
/// summary's maxima would skip a NaN error: none may be.
fn max_errors(run: &Run) -> [f64; 2] {
    let not_finite = |s: &&Sample| s.error.iter().any(|e| !e.is_finite());
    if let Some(bad) = run.samples.iter().find(not_finite) {
        panic!("a non-finite error at t = {} s: {:?}", bad.time, bad.error);
    }
    let s = Summary::of(run);
    [s.max_position_error.0, s.max_orientation_error.0]
}

const AT_REST: PlatformAcceleration = PlatformAcceleration {
    acceleration: [0.0; 3],
    angular_acceleration: [0.0; 3],
};

/// The six components of an acceleration.
fn components(a: &PlatformAcceleration) -> [f64; 6] {
    let (l, w) = (a.acceleration, a.angular_acceleration);
    [l[0], l[1], l[2], w[0], w[1], w[2]]
}

/// `max_t |M⁻¹ τ̇|` (linear m/s³, angular rad/s³) along the reference path,
/// sampled every 5 ms: the rate of the forces, seen as the acceleration it
/// buys. `τ(t) = IDM(target(t))`, `τ̇` by central differences (h = 1e-5 s,
/// relative error ~1e-9), and since the DDM is affine in the forces,
/// `M⁻¹ τ̇ = DDM(τ + τ̇) − DDM(τ)` exactly.
fn max_force_rate_response(engine: &dyn Engine, manoeuvre: &Manoeuvre) -> [f64; 2] {
    let (end, h) = (manoeuvre.duration(), 1e-5);
    let forces = |t: f64| {
        let target = manoeuvre.at(t);
        let input = IdmInput {
            state: target.state,
            accel: target.accel,
        };
        engine
            .idm(&input)
            .expect("the reference path is computable")
            .forces
    };
    let n = (end / 5e-3).round() as usize;
    let mut max = [0.0f64; 2];
    for k in 0..=n {
        let t = k as f64 * 5e-3;
        let (ahead, behind) = ((t + h).min(end), (t - h).max(0.0));
        let (tau_ahead, tau_behind, tau) = (forces(ahead), forces(behind), forces(t));
        let rate: [f64; 6] =
            std::array::from_fn(|i| (tau_ahead[i] - tau_behind[i]) / (ahead - behind));
        let state = manoeuvre.at(t).state;
        let ddm = |forces: [f64; 6]| {
            let output = engine.ddm(&DdmInput { state, forces });
            components(&output.expect("computable").accel)
        };
        let (pushed, plain) = (ddm(std::array::from_fn(|i| tau[i] + rate[i])), ddm(tau));
        let response: [f64; 6] = std::array::from_fn(|i| pushed[i] - plain[i]);
        max[0] = maximum(max[0], norm3(&response[..3]));
        max[1] = maximum(max[1], norm3(&response[3..]));
    }
    max
}

/// Perfect model, sampled controller (what `hexgen simulate` runs). Over a
/// step the forces are held at `τ_k`, while the forces that would keep
/// `a = a_cmd` move on at `τ̇`: the plant's acceleration lags by
/// `M⁻¹ τ̇ (t − t_k)`, on average `M⁻¹ τ̇ dt/2`. That disturbance drives the
/// error dynamics `ë + Kd ė + Kp e = d`; critically damped, their impulse
/// response `t e^(−ωn t)` is non-negative with integral `1/Kp`, so
/// `|e| ≤ max |d| / Kp = max |M⁻¹ τ̇| dt / (2 Kp)` =: B, per position and
/// orientation. The hold, not the integrator (whose share is ~dt⁴, see the
/// next test), sets the error: it is first order, and halves with dt.
/// (Neglected: `O(ωn dt)` = 20 % corrections to the averaging at 8 ms, well
/// inside the slack that the filter's attenuation of the manoeuvre's fast
/// turbulence leaves in B: measured, 0.44 B and 0.59 B; ratios 1.98, 1.96.)
/// The same holds for the rotary and hexaglide hexapods (on the
/// reference, their Coulomb friction taken out: `sign(q̇)` makes the forces
/// jump where an actuator turns back, and the bound is for smooth forces).
#[test]
fn perfect_model_sampled_error_is_the_hold_bounded_and_first_order() {
    sampled_error_is_the_hold_bounded_and_first_order("sample", |config| {
        run("sample", "sample", config)
    });
    for name in LEG_KIND_EXAMPLES {
        let mut geometry = example(name);
        for leg in &mut geometry.legs {
            leg.actuator.coulomb = 0.0;
        }
        let engine = Reference::new(geometry.clone());
        let robot = Robot {
            engine: &engine,
            geometry: &geometry,
        };
        sampled_error_is_the_hold_bounded_and_first_order(name, |config| {
            simulate::simulate(robot, robot, config).unwrap_or_else(|e| panic!("{e}"))
        });
    }
}

/// The check above, on `name`'s example as `run` simulates it (its
/// Coulomb friction zero).
fn sampled_error_is_the_hold_bounded_and_first_order(name: &str, run: impl Fn(&Config) -> Run) {
    let (duration, dt) = (1.0, 8e-3);
    let mut geometry = example(name);
    for leg in &mut geometry.legs {
        leg.actuator.coulomb = 0.0;
    }
    let engine = Reference::new(geometry.clone());
    let response = max_force_rate_response(&engine, &Manoeuvre::new(&geometry, duration));
    let kp = Config::DEFAULT.gains.kp();
    let bound = response.map(|r| r * dt / (2.0 * kp));
    let coarse = max_errors(&run(&config(duration, dt, Control::ZeroOrderHold)));
    let fine = max_errors(&run(&config(duration, dt / 2.0, Control::ZeroOrderHold)));
    eprintln!(
        "{name}: max error {:.3e} m = {:.2} B, {:.3e} rad = {:.2} B; halving dt: /{:.2}, /{:.2}",
        coarse[0],
        coarse[0] / bound[0],
        coarse[1],
        coarse[1] / bound[1],
        coarse[0] / fine[0],
        coarse[1] / fine[1]
    );
    for (k, what) in ["position (m)", "orientation (rad)"].iter().enumerate() {
        assert!(
            coarse[k] <= bound[k],
            "{name}, {what}: max error {:e} above the hold's bound {:e}",
            coarse[k],
            bound[k]
        );
        let ratio = coarse[k] / fine[k];
        assert!(
            (1.8..=2.2).contains(&ratio),
            "{name}, {what}: halving dt divides the error by {ratio} (first order: 2); {:e} -> {:e}",
            coarse[k],
            fine[k]
        );
    }
}

/// Perfect model, controller at every RK4 stage: the closed loop is one
/// smooth ODE whose exact solution is the reference itself (`e ≡ 0` solves
/// `ë + Kd ė + Kp e = 0` from rest), so all the error is the integrator's.
/// RKMK4 is fourth order: the global error is `C dt⁴ + O(dt⁵)`, and halving
/// dt divides it by 16 (measured: 17.4 from 10 to 5 ms, where the `dt⁵` term
/// still shows; 16.7 from 5 to 2.5 ms). A third-order scheme (e.g. a
/// truncated `dexp⁻¹`) would give 8. At the CLI's 1 ms the same law puts
/// the error at `e(5 ms) / 5⁴`: under a nanometre and a nanoradian.
#[test]
fn perfect_model_continuous_error_is_the_integrator_fourth_order() {
    let (duration, dt) = (1.0, 1e-2);
    let coarse = max_errors(&run(
        "sample",
        "sample",
        &config(duration, dt, Control::Continuous),
    ));
    let fine = max_errors(&run(
        "sample",
        "sample",
        &config(duration, dt / 2.0, Control::Continuous),
    ));
    for (k, what) in ["position (m)", "orientation (rad)"].iter().enumerate() {
        let ratio = coarse[k] / fine[k];
        assert!(
            (13.0..=20.0).contains(&ratio),
            "{what}: halving dt divides the error by {ratio} (fourth order: 16); {:e} -> {:e}",
            coarse[k],
            fine[k]
        );
        let at_1ms = fine[k] / 5f64.powi(4);
        assert!(at_1ms < 1e-9, "{what}: {at_1ms:e} expected at 1 ms");
    }
}

/// The controller's model is `sample`, the plant carries 5 kg more
/// (`sample-payload`). Near rest the controller's forces are
/// `τ̂₀(x) + M̂_τ a_cmd` and the plant needs `τ₀(x) = τ̂₀(x) + Δτ(x)` to hold
/// still, so it settles where `M̂_τ (−Kp e) = Δτ`:
/// `e_ss(x) = −a_Δ(x)/Kp` with `a_Δ = M̂⁻¹ Δτ = DDM_model(x, rest, IDM_plant(x, rest, 0))`
/// (the model's DDM at its own static forces is 0, and is affine in `τ`).
/// Vertically `a_Δ,z = Δm g / m_z`, `m_z` the model's effective mass
/// between the platform's (15 kg) and platform + legs (33 kg).
///
/// In z the error obeys `ë + μKd ė + μKp e = (1−μ)(g − a_ref)`, `μ = m̂/m`;
/// integrated over `[0, T]` from rest with `∫a_ref = 0` (the manoeuvre ends
/// at rest), `mean e = e_ss − (ė(T) + μKd e(T)) / (μKp T)`, and with
/// `e(T) ≈ e_ss`, `ė(T) ≈ 0`: `mean e ≈ mean_path(e_ss) (1 − Kd/(Kp T))`.
/// Neglected: `e_ss` taken on the reference path instead of the sagged one
/// (3.6 mm on 0.68 m legs: ~0.5 %), and the second-order products of the
/// zero-mean dynamic mismatch with the pose-dependent coefficients (0.1 %
/// at T = 2 s, 0.3 % at 1 s, measured): a 2 % band. The pitch bias (the
/// raised centre of mass tilting with the pitch cue) is predicted by the same
/// quasi-static formula to 11 %, the inertial moment of the payload under the
/// surge acceleration being left out: a 30 % band.
#[test]
fn unmodelled_payload_makes_the_plant_sag_by_the_predicted_bias() {
    let (duration, dt) = (2.0, 8e-3);
    let model = example("sample");
    let plant = example("sample-payload");
    let (model_engine, plant_engine) =
        (Reference::new(model.clone()), Reference::new(plant.clone()));
    let gains = Config::DEFAULT.gains;
    let manoeuvre = Manoeuvre::new(&model, duration);
    let bias = |t: f64| -> [f64; 6] {
        let mut state = manoeuvre.at(t).state;
        state.velocity = [0.0; 3];
        state.angular_velocity = [0.0; 3];
        let input = IdmInput {
            state,
            accel: AT_REST,
        };
        let forces = plant_engine.idm(&input).expect("computable").forces;
        let a = model_engine
            .ddm(&DdmInput { state, forces })
            .expect("computable");
        components(&a.accel).map(|x| -x / gains.kp())
    };
    let at_home = bias(0.0);
    let (delta_m, g) = (plant.platform.mass - model.platform.mass, 9.81);
    let legs: f64 = model
        .legs
        .iter()
        .map(|l| l.cylinder.mass + l.rod.mass)
        .sum();
    let sag = |mass: f64| -delta_m * g / (mass * gains.kp());
    assert!(
        sag(model.platform.mass) < at_home[2] && at_home[2] < sag(model.platform.mass + legs),
        "e_ss,z = {:e} outside [{:e}, {:e}]",
        at_home[2],
        sag(model.platform.mass),
        sag(model.platform.mass + legs)
    );
    let samples = 100;
    let mut predicted = [0.0; 6];
    for k in 0..=samples {
        let e = bias(duration * k as f64 / samples as f64);
        for (p, x) in predicted.iter_mut().zip(e) {
            *p += x * (1.0 - gains.kd() / (gains.kp() * duration)) / (samples + 1) as f64;
        }
    }

    let result = run(
        "sample",
        "sample-payload",
        &config(duration, dt, Control::ZeroOrderHold),
    );
    let mean = Summary::of(&result).mean_error;
    let max_position = max_errors(&result)[0];
    assert!(
        max_position > 1e-3,
        "max position error {max_position:e} m: no sag"
    );
    assert!(
        mean[2] < 0.0,
        "mean z error {:e}: the heavier plant sags",
        mean[2]
    );
    assert!(
        (mean[2] - predicted[2]).abs() <= 0.02 * predicted[2].abs(),
        "mean z error {:e} m, predicted {:e} m",
        mean[2],
        predicted[2]
    );
    for k in [0, 1] {
        assert!(
            mean[k].abs() <= 0.02 * mean[2].abs(),
            "mean error {k}: {:e} m against {:e} m in z",
            mean[k],
            mean[2]
        );
    }
    assert!(
        mean[4] * predicted[4] > 0.0 && (mean[4] - predicted[4]).abs() <= 0.3 * predicted[4].abs(),
        "mean pitch error {:e} rad, predicted {:e} rad",
        mean[4],
        predicted[4]
    );
    for k in [3, 5] {
        assert!(
            mean[k].abs() <= 0.2 * mean[4].abs(),
            "mean rotation error {k}: {:e} rad against {:e} rad in pitch",
            mean[k],
            mean[4]
        );
    }
}

/// A unique empty directory under the system's temp dir.
fn scratch(name: &str) -> std::path::PathBuf {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    let dir = std::env::temp_dir().join(format!("hexgen-{name}-{}-{nanos}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

#[test]
fn a_run_writes_its_csv() {
    let (duration, dt) = (0.5, 5e-3);
    let result = run(
        "sample",
        "sample",
        &config(duration, dt, Control::ZeroOrderHold),
    );
    let dir = scratch("simulate");
    let csv_path = dir.join("simulation.csv");
    simulate::write_csv(&result, std::fs::File::create(&csv_path).expect("create")).expect("csv");

    let csv = std::fs::read_to_string(&csv_path).expect("read back");
    let mut lines = csv.lines();
    // The columns of a U-P-S robot, as README and scripts read them.
    let header = "time_s,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad,\
                  error_x_m,error_y_m,error_z_m,error_rx_rad,error_ry_rad,error_rz_rad,\
                  force_1_N,force_2_N,force_3_N,force_4_N,force_5_N,force_6_N,\
                  length_1_m,length_2_m,length_3_m,length_4_m,length_5_m,length_6_m";
    assert_eq!(lines.next(), Some(header));
    assert_eq!(simulate::csv_header(&result.actuators), header);
    let columns = header.split(',').count();
    let rows: Vec<Vec<f64>> = lines
        .map(|line| {
            line.split(',')
                .map(|x| x.parse().unwrap_or_else(|_| panic!("not a number: {x}")))
                .collect()
        })
        .collect();
    assert_eq!(rows.len(), 101, "one row per t_k, k = 0..=T/dt");
    assert!(rows.iter().all(|row| row.len() == columns));
    assert_eq!(rows[0][0], 0.0);
    assert!((rows[100][0] - duration).abs() < 1e-12);
    assert!(
        (rows[0][3] - 0.6).abs() < 1e-12,
        "starts at home, z = 0.6 m"
    );
    // Same bytes twice: the formatting is deterministic.
    let mut again = Vec::new();
    simulate::write_csv(&result, &mut again).expect("csv");
    assert_eq!(again, csv.as_bytes());

    std::fs::remove_dir_all(&dir).expect("clean up");
}

/// The reference, refusing every DDM call from the `fail_from`-th on.
struct Failing {
    inner: Reference,
    calls: Cell<usize>,
    fail_from: usize,
}

impl Engine for Failing {
    fn idm(&self, input: &IdmInput) -> Result<IdmOutput, ModelError> {
        self.inner.idm(input)
    }

    fn ddm(&self, input: &DdmInput) -> Result<DdmOutput, ModelError> {
        self.calls.set(self.calls.get() + 1);
        if self.calls.get() >= self.fail_from {
            return Err(ModelError::MassMatrixSingular);
        }
        self.inner.ddm(input)
    }
}

#[test]
fn a_refusal_stops_the_run_at_its_time_and_names_its_side() {
    let geometry = example("sample");
    let model = Reference::new(geometry.clone());
    // Four DDM calls per step: the 10th is step 2's second stage, t = 2.5 dt.
    let plant = Failing {
        inner: model.clone(),
        calls: Cell::new(0),
        fail_from: 10,
    };
    let robot = |engine| Robot {
        engine,
        geometry: &geometry,
    };
    let dt = 1e-2;
    let error = simulate::simulate(
        robot(&model),
        robot(&plant),
        &config(1.0, dt, Control::ZeroOrderHold),
    )
    .expect_err("the plant refuses");
    let SimulationError::Model { failure, run } = &error else {
        panic!("{error:?}");
    };
    // What was computed before the refusal is kept: t_0, t_1, t_2.
    let times: Vec<f64> = run.samples.iter().map(|s| s.time).collect();
    assert_eq!(times, [0.0, dt, 2.0 * dt]);
    assert_eq!(failure.part, Part::Plant);
    assert_eq!(failure.error, ModelError::MassMatrixSingular);
    assert!((failure.time - 2.5 * dt).abs() < 1e-15, "{}", failure.time);
    let message = error.to_string();
    assert!(
        message.contains("t = 0.025000 s") && message.contains("plant's DDM"),
        "{message}"
    );

    for (duration, dt) in [(1.0, 0.3), (0.0, 1e-3), (1.0, f64::NAN), (1e9, 1e-3)] {
        let result = simulate::simulate(
            robot(&model),
            robot(&model),
            &config(duration, dt, Control::ZeroOrderHold),
        );
        assert!(
            matches!(result, Err(SimulationError::Config(_))),
            "{duration} s at {dt} s: {result:?}"
        );
    }
}

/// `max_k |p − p_ref|` over the samples `range` of `run` (m).
fn max_position_error(run: &Run, range: std::ops::Range<usize>) -> f64 {
    run.samples[range]
        .iter()
        .map(|s| norm3(&s.error))
        .fold(0.0, maximum)
}

/// [`hexgen::simulate::Gains::max_stable_dt`] is where the sampled loop
/// turns unstable: tracking the sample with the payload it does not know
/// (a constant disturbance), at 0.8 of the bound the error settles to the
/// bias; at 1.25 times it, it grows until the models refuse.
#[test]
fn the_sampled_loop_is_stable_below_the_bound_and_unstable_above() {
    let (model, payload) = (example("sample"), example("sample-payload"));
    let (model_engine, payload_engine) = (
        Reference::new(model.clone()),
        Reference::new(payload.clone()),
    );
    let robots = (
        Robot {
            engine: &model_engine,
            geometry: &model,
        },
        Robot {
            engine: &payload_engine,
            geometry: &payload,
        },
    );
    for (hz, damping) in [(4.0, 1.0), (4.0, 0.3), (2.0, 3.0)] {
        let gains = Gains {
            natural_frequency: 2.0 * std::f64::consts::PI * hz,
            damping,
        };
        let bound = gains.max_stable_dt();
        for (factor, stable) in [(0.8, true), (1.25, false)] {
            let dt = factor * bound;
            let config = Config {
                duration: 60.0 * dt,
                dt,
                gains,
                control: Control::ZeroOrderHold,
                feedback: Feedback::Pose,
            };
            let result = simulate::simulate(robots.0, robots.1, &config);
            let what = format!("{hz} Hz, zeta {damping}, dt = {factor} x {bound} s");
            match (stable, result) {
                (true, Ok(run)) => {
                    // The payload's sag is 3.7 mm; it does not grow.
                    let (early, late) = (
                        max_position_error(&run, 0..31),
                        max_position_error(&run, 31..61),
                    );
                    assert!(
                        late < 2e-2 && late <= 2.0 * early,
                        "{what}: {early} then {late}"
                    );
                }
                (false, Ok(run)) => {
                    let (early, late) = (
                        max_position_error(&run, 0..31),
                        max_position_error(&run, 31..61),
                    );
                    assert!(late > 1e3 * early, "{what}: {early} then {late}");
                }
                (false, Err(SimulationError::Model { run, .. })) => {
                    let errors: Vec<f64> = run.samples.iter().map(|s| norm3(&s.error)).collect();
                    // Growing from the payload's sag until a leg leaves its stroke.
                    let early = errors.iter().take(5).copied().fold(0.0, maximum);
                    let last = errors.last().copied().unwrap_or(0.0);
                    assert!(errors.len() > 5 && last > 5.0 * early, "{what}: {errors:?}");
                }
                (_, result) => panic!("{what}: {result:?}"),
            }
        }
    }
}
