//! Closed-loop simulation on encoder feedback: the pose and twist the
//! controller gets through the forward kinematics err by what the
//! resolution and the rate's difference allow, the tracking moves by no
//! more than that error through the loop, a coarse encoder shows, and a
//! refusal of the forward kinematics is a fault the controller rides out
//! until it trips.

use std::cell::Cell;

use hexgen::reference::{self, Reference};
use hexgen::simulate::{
    self, Config, Feedback, MAX_CONSECUTIVE_FK_FAULTS, Part, Robot, Run, SimulationError,
};
use hexgen::state::{DdmInput, DdmOutput, FkInput, FkOutput, IdmInput, IdmOutput, Pose};
use hexgen::{Engine, Geometry, ModelError, limits};
use hexgen_tests::{example, maximum};
use nalgebra::{Matrix3x6, Matrix6};

const DURATION: f64 = 4.0;
const DT: f64 = 1e-3;

fn config(feedback: Feedback) -> Config {
    Config {
        duration: DURATION,
        dt: DT,
        feedback,
        ..Config::DEFAULT
    }
}

/// The sample tracking the built-in manoeuvre, both sides on the reference.
fn run(geometry: &Geometry, feedback: Feedback) -> Run {
    let engine = Reference::new(geometry.clone());
    let robot = Robot {
        engine: &engine,
        geometry,
    };
    simulate::simulate(robot, robot, &config(feedback)).unwrap_or_else(|e| panic!("{e}"))
}

fn pose(state: &hexgen::state::PlatformState) -> Pose {
    Pose {
        position: state.position,
        rotation: state.rotation,
    }
}

fn norm3(x: &[f64]) -> f64 {
    (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt()
}

/// `J⁻¹` at `pose`, column by column: the forward kinematics' twist for a
/// unit rate of each leg (from the pose itself, so no search).
fn inverse_jacobian(engine: &Reference, geometry: &Geometry, pose: &Pose) -> Matrix6<f64> {
    let positions = reference::actuator_positions(geometry, pose);
    let mut inverse = Matrix6::zeros();
    for leg in 0..6 {
        let mut rates = [0.0; 6];
        rates[leg] = 1.0;
        let out = engine
            .fk(&FkInput {
                actuator_positions: positions,
                actuator_rates: Some(rates),
                actuator_accelerations: None,
                guess: Some(*pose),
            })
            .expect("the plant's pose is regular");
        let twist = out.twist.expect("rates given");
        for k in 0..3 {
            inverse[(k, leg)] = twist.velocity[k];
            inverse[(k + 3, leg)] = twist.angular_velocity[k];
        }
    }
    inverse
}

/// The operator 2-norm of a 3x6 block.
fn norm2(block: Matrix3x6<f64>) -> f64 {
    block.singular_values().iter().copied().fold(0.0, maximum)
}

/// What the encoders of `resolution` can do to the controller's view of
/// the plant along `run` (a run on the true pose, which the encoder run
/// follows to micrometres), per position (m) and orientation (rad):
///
/// - the pose: each reading is off by at most `r/2` (and the search's
///   tolerance), so `|δp| ≤ ‖J⁻¹_p‖₂ √6 (r/2 + tol)`, `|δθ|` likewise;
/// - the twist: the second-order backward difference of three readings is
///   off by at most `2 r/dt` from rounding and `dt²/3 · max|q⃛|` from the
///   formula (`q⃛` the plant's sampled third difference), so `|δv| ≤
///   ‖J⁻¹_p‖₂ √6 (2 r/dt + dt²/3 max|q⃛|)`.
struct Bounds {
    pose: [f64; 2],
    twist: [f64; 2],
}

fn bounds(geometry: &Geometry, run: &Run, resolution: f64) -> Bounds {
    let engine = Reference::new(geometry.clone());
    let tolerance = geometry
        .legs
        .iter()
        .map(|leg| limits::fk_tolerance(leg.actuator.stroke))
        .fold(0.0, maximum);
    let positions: Vec<[f64; 6]> = run
        .samples
        .iter()
        .map(|s| reference::actuator_positions(geometry, &pose(&s.state)))
        .collect();
    let mut jerk: f64 = 0.0;
    for w in positions.windows(4) {
        let third: [f64; 6] = std::array::from_fn(|leg| {
            (w[3][leg] - 3.0 * w[2][leg] + 3.0 * w[1][leg] - w[0][leg]) / DT.powi(3)
        });
        jerk = third.iter().fold(jerk, |max, x| maximum(max, x.abs()));
    }
    let mut gains = [0.0f64; 2];
    for sample in &run.samples {
        let inverse = inverse_jacobian(&engine, geometry, &pose(&sample.state));
        gains[0] = maximum(gains[0], norm2(inverse.fixed_rows::<3>(0).into_owned()));
        gains[1] = maximum(gains[1], norm2(inverse.fixed_rows::<3>(3).into_owned()));
    }
    let spread = 6f64.sqrt();
    let reading = resolution / 2.0 + tolerance;
    let rate = 2.0 * resolution / DT + DT * DT / 3.0 * jerk;
    Bounds {
        pose: gains.map(|g| g * spread * reading),
        twist: gains.map(|g| g * spread * rate),
    }
}

/// `max_k |e_k − e'_k|` of the tracking errors of two runs, position (m)
/// and orientation (rad).
fn deviation(a: &Run, b: &Run) -> [f64; 2] {
    assert_eq!(a.samples.len(), b.samples.len());
    let mut max = [0.0f64; 2];
    for (x, y) in a.samples.iter().zip(&b.samples) {
        let d: Vec<f64> = x.error.iter().zip(&y.error).map(|(p, q)| p - q).collect();
        max[0] = maximum(max[0], norm3(&d[..3]));
        max[1] = maximum(max[1], norm3(&d[3..]));
    }
    max
}

/// The pose the forward kinematics gives is within the reading's bound of
/// the plant's at every sample.
fn assert_estimates_within(run: &Run, bound: [f64; 2]) {
    for sample in &run.samples {
        let fk = sample.fk.expect("a run on encoders records its fk");
        assert!(!fk.fault, "t = {}: a fault", sample.time);
        let e = fk.estimate_error;
        for (k, what) in ["position", "orientation"].iter().enumerate() {
            let error = norm3(&e[3 * k..3 * k + 3]);
            assert!(
                error <= bound[k],
                "t = {}: the {what} estimate is off by {error:e}, above {:e}",
                sample.time,
                bound[k]
            );
        }
    }
}

/// With a perfect model the loop is `ë + Kd ė + Kp e = d`; measuring the
/// plant with an error `(δX, δV)` adds `−Kp δX − Kd δV` to `d`, and the
/// critically damped impulse response (non-negative, integral `1/Kp`)
/// bounds what that moves the tracking error by: `|δX| + (Kd/Kp) |δV|`.
/// At 1 nm the encoders track like the true pose: on the sample's 4 s
/// manoeuvre the bound is 1.05 µm (mostly the difference's `dt²` term and
/// the rounding's `2 r/dt`), against a tracking error of 4.76 µm on the
/// true pose; measured, the error moves by 0.10 µm and 0.09 µrad. The pose
/// the controller gets is within 1.6 nm of the plant's.
#[test]
fn fine_encoders_track_like_the_true_pose() {
    let geometry = example("sample");
    let truth = run(&geometry, Feedback::Pose);
    let resolution = 1e-9;
    let encoders = run(&geometry, Feedback::Encoders { resolution });
    let b = bounds(&geometry, &truth, resolution);
    assert_estimates_within(&encoders, b.pose);
    let gains = Config::DEFAULT.gains;
    let ratio = gains.kd() / gains.kp();
    let moved = deviation(&encoders, &truth);
    for (k, what) in ["position (m)", "orientation (rad)"].iter().enumerate() {
        let bound = b.pose[k] + ratio * b.twist[k];
        assert!(
            moved[k] <= bound,
            "{what}: the encoders move the tracking error by {:e}, above the bound {bound:e}",
            moved[k]
        );
    }
    let most = encoders
        .samples
        .iter()
        .map(|s| s.fk.map_or(usize::MAX, |f| f.iterations))
        .max();
    assert!(
        most <= Some(3),
        "from the previous sample's pose, at most 3 Newton steps: {most:?}"
    );
}

/// At 100 µm the readings' rounding is the controller's largest error: the
/// pose it gets is still within its bound, but the tracking error moves by
/// far more than fine encoders could move it (and within its own bound).
#[test]
fn coarse_encoders_show_in_the_tracking_error() {
    let geometry = example("sample");
    let truth = run(&geometry, Feedback::Pose);
    let gains = Config::DEFAULT.gains;
    let ratio = gains.kd() / gains.kp();
    let fine = bounds(&geometry, &truth, 1e-9);
    let resolution = 1e-4;
    let coarse = bounds(&geometry, &truth, resolution);
    let encoders = run(&geometry, Feedback::Encoders { resolution });
    assert_estimates_within(&encoders, coarse.pose);
    let moved = deviation(&encoders, &truth);
    for (k, what) in ["position (m)", "orientation (rad)"].iter().enumerate() {
        let (fine, coarse) = (
            fine.pose[k] + ratio * fine.twist[k],
            coarse.pose[k] + ratio * coarse.twist[k],
        );
        assert!(
            moved[k] > 10.0 * fine && moved[k] <= coarse,
            "{what}: moved by {:e}; fine encoders' bound {fine:e}, this one's {coarse:e}",
            moved[k]
        );
    }
}

/// The reference, whose forward kinematics refuses at the listed calls.
struct FailingFk {
    inner: Reference,
    calls: Cell<usize>,
    fail_at: Vec<usize>,
}

impl Engine for FailingFk {
    fn idm(&self, input: &IdmInput) -> Result<IdmOutput, ModelError> {
        self.inner.idm(input)
    }

    fn ddm(&self, input: &DdmInput) -> Result<DdmOutput, ModelError> {
        self.inner.ddm(input)
    }

    fn fk(&self, input: &FkInput) -> Result<FkOutput, ModelError> {
        let call = self.calls.get();
        self.calls.set(call + 1);
        if self.fail_at.contains(&call) {
            return Err(ModelError::FkNotConverged {
                iterations: 16,
                residual: 1.0,
            });
        }
        self.inner.fk(input)
    }
}

fn with_faults(geometry: &Geometry, fail_at: Vec<usize>) -> Result<Run, SimulationError> {
    let plant = Reference::new(geometry.clone());
    let controller = FailingFk {
        inner: plant.clone(),
        calls: Cell::new(0),
        fail_at,
    };
    simulate::simulate(
        Robot {
            engine: &controller,
            geometry,
        },
        Robot {
            engine: &plant,
            geometry,
        },
        &Config {
            duration: 0.1,
            ..config(Feedback::Encoders { resolution: 1e-6 })
        },
    )
}

/// One call per sample: a refusal at sample k is a fault there, the
/// controller holding the pose and twist of sample k − 1; a run of
/// [`MAX_CONSECUTIVE_FK_FAULTS`] stops the run at the last, as does a
/// refusal before any good answer.
#[test]
fn a_refused_fk_is_a_fault_held_until_the_controller_trips() {
    let geometry = example("sample");
    let held: Vec<usize> = (0..MAX_CONSECUTIVE_FK_FAULTS - 1).map(|i| 20 + i).collect();
    let run = with_faults(&geometry, [vec![10], held.clone()].concat()).expect("rides it out");
    let faults: Vec<usize> = run
        .samples
        .iter()
        .enumerate()
        .filter(|(_, s)| s.fk.expect("recorded").fault)
        .map(|(k, _)| k)
        .collect();
    assert_eq!(faults, [vec![10], held.clone()].concat());
    for &k in &faults {
        let (before, at) = (&run.samples[k - 1], &run.samples[k]);
        let error = |s: &simulate::Sample| s.fk.expect("recorded").estimate_error;
        // The held estimate is sample k−1's: its position error against
        // the plant at k is that error less how far the plant moved.
        let (e_at, e_before) = (error(at), error(before));
        for i in 0..3 {
            let moved = at.state.position[i] - before.state.position[i];
            let expected = e_before[i] - moved;
            assert!(
                (e_at[i] - expected).abs() <= 1e-15 + 1e-9 * moved.abs(),
                "t = {}: {} against {expected}",
                at.time,
                e_at[i]
            );
        }
        assert!(at.fk.expect("recorded").residual.is_nan());
    }
    let summary = simulate::Summary::of(&run);
    assert_eq!(summary.fk.expect("on encoders").faults, faults.len());

    let trip: Vec<usize> = (0..MAX_CONSECUTIVE_FK_FAULTS).map(|i| 30 + i).collect();
    let last = trip[trip.len() - 1];
    for (fail_at, stop) in [(trip, last), (vec![0], 0)] {
        let error = with_faults(&geometry, fail_at).expect_err("trips");
        let SimulationError::Model { failure, run } = &error else {
            panic!("{error:?}");
        };
        assert_eq!(failure.part, Part::Kinematics);
        assert_eq!(run.samples.len(), stop, "the samples before the trip");
        assert!((failure.time - stop as f64 * DT).abs() < 1e-12);
        assert!(error.to_string().contains("forward kinematics"), "{error}");
    }
}

/// A resolution that is not a positive number, or that cannot tell a
/// leg's stroke ends apart, and encoders under continuous control, are
/// configuration errors that name the problem.
#[test]
fn bad_encoder_settings_are_refused() {
    let geometry = example("sample");
    let engine = Reference::new(geometry.clone());
    let robot = Robot {
        engine: &engine,
        geometry: &geometry,
    };
    let cases = [
        (config(Feedback::Encoders { resolution: 0.0 }), "positive"),
        (config(Feedback::Encoders { resolution: -1e-6 }), "positive"),
        (
            config(Feedback::Encoders {
                resolution: f64::NAN,
            }),
            "positive",
        ),
        (config(Feedback::Encoders { resolution: 0.5 }), "leg 1"),
        (
            Config {
                control: simulate::Control::Continuous,
                ..config(Feedback::Encoders { resolution: 1e-6 })
            },
            "zero-order hold",
        ),
    ];
    for (config, says) in cases {
        match simulate::simulate(robot, robot, &config) {
            Err(SimulationError::Config(message)) => {
                assert!(message.contains(says), "{message}")
            }
            other => panic!("{config:?}: {other:?}"),
        }
    }
}
