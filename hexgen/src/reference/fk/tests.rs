//! Unit tests of the forward kinematics: the seam's derivatives, the search, every refusal in its order.

use nalgebra::{Matrix3, Rotation3, Vector3, Vector6};

use crate::engine::Engine;
use crate::geometry::Geometry;
use crate::limits::{self, Coordinate, ModelError, StrokeMiss};
use crate::reference::Reference;
use crate::reference::actuation::Actuation;
use crate::reference::leg::{self, LegPose, LegRates};
use crate::state::{FkInput, IdmInput, Pose, WorkspaceSampler, rpy_to_rotation};

fn example(name: &str) -> Geometry {
    let path = format!("{}/../geometries/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    Geometry::from_path(path).unwrap_or_else(|e| panic!("{e}"))
}

fn matrix(rows: &[[f64; 3]; 3]) -> Matrix3<f64> {
    Matrix3::from_fn(|i, j| rows[i][j])
}

/// Each leg's `[q, q̇, q̈]` in the motion of `input`, by the IDM's own leg
/// kinematics (`leg.rs`), a derivation independent of `actuation.rs`.
fn measured(geometry: &Geometry, input: &IdmInput) -> [[f64; 3]; 6] {
    let (state, accel) = (&input.state, &input.accel);
    let p = Vector3::from(state.position);
    let r = matrix(&state.rotation);
    let (v, w) = (
        Vector3::from(state.velocity),
        Vector3::from(state.angular_velocity),
    );
    let (a, alpha) = (
        Vector3::from(accel.acceleration),
        Vector3::from(accel.angular_acceleration),
    );
    std::array::from_fn(|i| {
        let pose = LegPose::new(&geometry.legs[i], &p, &r);
        let rates = LegRates::new(&pose, &v, &w);
        let qdd = leg::joint_accelerations(&pose, &rates, &w, &a, &alpha);
        [pose.length, rates.qd.z, qdd.z]
    })
}

fn fk_input(measured: &[[f64; 3]; 6], guess: Option<Pose>) -> FkInput {
    FkInput {
        actuator_positions: measured.map(|q| q[0]),
        actuator_rates: Some(measured.map(|q| q[1])),
        actuator_accelerations: Some(measured.map(|q| q[2])),
        guess,
    }
}

fn pose_of(input: &IdmInput) -> Pose {
    Pose {
        position: input.state.position,
        rotation: input.state.rotation,
    }
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).fold(0.0, |m, (x, y)| m.max((x - y).abs()))
}

#[test]
fn each_leg_gives_its_coordinate_its_rate_and_its_acceleration_as_the_idm_does() {
    let geometry = example("asymmetric");
    let mut sampler = WorkspaceSampler::new(&geometry, 71);
    for _ in 0..50 {
        let input = sampler.idm_input();
        let expected = measured(&geometry, &input);
        // The coordinates', rates' and accelerations' largest over the legs:
        // each compared in its own units.
        let size: [f64; 3] =
            std::array::from_fn(|k| expected.iter().fold(0.0, |m: f64, q| m.max(q[k].abs())));
        let (state, accel) = (&input.state, &input.accel);
        let p = Vector3::from(state.position);
        let r = matrix(&state.rotation);
        let (v, w) = (
            Vector3::from(state.velocity),
            Vector3::from(state.angular_velocity),
        );
        let twist = Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z);
        let [a, alpha] = [accel.acceleration, accel.angular_acceleration];
        let acceleration = Vector6::new(a[0], a[1], a[2], alpha[0], alpha[1], alpha[2]);
        for (leg, q) in geometry.legs.iter().zip(&expected) {
            let actuation = Actuation::new(leg, &p, &r);
            let qdd = actuation.row().dot(&acceleration) + actuation.drift(&v, &w);
            let got = [actuation.coordinate(), actuation.row().dot(&twist), qdd];
            for k in 0..3 {
                assert!((got[k] - q[k]).abs() < 1e-13 * size[k], "{got:?} vs {q:?}");
            }
        }
    }
}

#[test]
fn the_row_is_the_derivative_along_the_exponential_map_in_the_base_frame() {
    let geometry = example("asymmetric");
    let mut sampler = WorkspaceSampler::new(&geometry, 72);
    let h = 1e-6;
    for _ in 0..20 {
        let state = sampler.state();
        let p = Vector3::from(state.position);
        let r = Rotation3::from_matrix_unchecked(matrix(&state.rotation));
        let (v, w) = (
            Vector3::from(state.velocity),
            Vector3::from(state.angular_velocity),
        );
        let at = |t: f64| {
            let rotation = Rotation3::new(w * t) * r;
            (p + v * t, rotation)
        };
        let ((p_plus, r_plus), (p_minus, r_minus)) = (at(h), at(-h));
        for leg in &geometry.legs {
            let row = Actuation::new(leg, &p, r.matrix()).row();
            let plus = Actuation::new(leg, &p_plus, r_plus.matrix()).coordinate();
            let minus = Actuation::new(leg, &p_minus, r_minus.matrix()).coordinate();
            let rate = row.dot(&Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z));
            assert!(((plus - minus) / (2.0 * h) - rate).abs() < 1e-9);
        }
    }
}

#[test]
fn from_home_the_search_finds_the_state_and_from_the_state_it_takes_no_step() {
    let geometry = example("sample");
    let reference = Reference::new(geometry.clone());
    let mut sampler = WorkspaceSampler::new(&geometry, 73);
    for _ in 0..50 {
        let input = sampler.idm_input();
        let q = measured(&geometry, &input);
        let out = reference.fk(&fk_input(&q, None)).unwrap();
        assert!((3..=4).contains(&out.iterations), "{}", out.iterations);
        let tolerance = limits::fk_tolerance(geometry.legs[0].actuator.stroke);
        assert!(out.residual <= tolerance);
        let position_error = max_abs_diff(&out.pose.position, &input.state.position);
        let rotation_error = max_abs_diff(
            out.pose.rotation.as_flattened(),
            input.state.rotation.as_flattened(),
        );
        assert!(position_error < 1e-11 && rotation_error < 1e-11);
        let twist = out.twist.unwrap();
        assert!(max_abs_diff(&twist.velocity, &input.state.velocity) < 1e-11);
        assert!(max_abs_diff(&twist.angular_velocity, &input.state.angular_velocity) < 1e-11);
        let accel = out.accel.unwrap();
        assert!(max_abs_diff(&accel.acceleration, &input.accel.acceleration) < 1e-10);
        assert!(
            max_abs_diff(
                &accel.angular_acceleration,
                &input.accel.angular_acceleration
            ) < 1e-10
        );

        let again = reference.fk(&fk_input(&q, Some(pose_of(&input)))).unwrap();
        assert_eq!(again.iterations, 0);
        assert_eq!(again.pose.position, input.state.position);
    }
}

#[test]
fn only_the_levels_given_are_answered() {
    let geometry = example("sample");
    let reference = Reference::new(geometry.clone());
    let input = WorkspaceSampler::new(&geometry, 74).idm_input();
    let mut fk = fk_input(&measured(&geometry, &input), None);
    let full = reference.fk(&fk).unwrap();
    fk.actuator_accelerations = None;
    let rates = reference.fk(&fk).unwrap();
    assert_eq!((rates.twist, rates.accel), (full.twist, None));
    fk.actuator_rates = None;
    let pose = reference.fk(&fk).unwrap();
    assert_eq!((pose.pose, pose.twist), (full.pose, None));
}

#[test]
fn a_guess_a_rounding_away_from_a_rotation_is_made_one() {
    let geometry = example("sample");
    let reference = Reference::new(geometry.clone());
    let input = WorkspaceSampler::new(&geometry, 75).idm_input();
    let q = measured(&geometry, &input);
    let mut guess = pose_of(&input);
    guess.rotation[0][0] *= 1.0 + 5e-10; // within ROTATION_TOLERANCE
    let out = reference.fk(&fk_input(&q, Some(guess))).unwrap();
    assert!(out.iterations <= 1);
    let r = matrix(&out.pose.rotation);
    assert!((r.transpose() * r - Matrix3::identity()).amax() < 1e-15);
}

#[test]
fn the_refusals_come_in_order_finite_rates_guess_stroke() {
    let geometry = example("sample");
    let reference = Reference::new(geometry.clone());
    let input = WorkspaceSampler::new(&geometry, 76).idm_input();
    let good = fk_input(&measured(&geometry, &input), None);
    let reflection = Pose {
        position: [0.0, 0.0, 0.6],
        rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]],
    };
    // Every fault at once, then mended one by one: each refusal in turn.
    let mut input = good;
    input.actuator_positions[1] = 2.0;
    input.actuator_positions[4] = 0.1;
    input.guess = Some(reflection);
    input.actuator_rates = None;
    input.actuator_accelerations.as_mut().unwrap()[5] = f64::INFINITY;
    assert_eq!(
        reference.fk(&input),
        Err(ModelError::NonFinite {
            what: "actuator_accelerations"
        })
    );
    input.actuator_accelerations = good.actuator_accelerations;
    assert_eq!(
        reference.fk(&input),
        Err(ModelError::AccelerationsWithoutRates)
    );
    input.actuator_rates = good.actuator_rates;
    assert_eq!(
        reference.fk(&input),
        Err(ModelError::NotARotation {
            deviation: 0.0,
            determinant: -1.0
        })
    );
    input.guess = None;
    assert_eq!(
        reference.fk(&input),
        Err(ModelError::OutOfStroke {
            legs: vec![
                StrokeMiss {
                    leg: 1,
                    value: 2.0,
                    stroke: geometry.legs[1].actuator.stroke,
                    coordinate: Coordinate::Length,
                },
                StrokeMiss {
                    leg: 4,
                    value: 0.1,
                    stroke: geometry.legs[4].actuator.stroke,
                    coordinate: Coordinate::Length,
                }
            ]
        })
    );
    let mut nan = good;
    nan.guess = Some(Pose {
        position: [0.0, f64::NAN, 0.6],
        rotation: reflection.rotation,
    });
    assert_eq!(
        reference.fk(&nan),
        Err(ModelError::NonFinite {
            what: "guess_position"
        })
    );
}

/// The sample with a stroke of [0.1, 3] m on every leg.
fn wide_stroke() -> Geometry {
    let mut geometry = example("sample");
    for leg in &mut geometry.legs {
        leg.actuator.stroke = [0.1, 3.0];
    }
    geometry
}

#[test]
fn positions_no_pose_has_are_refused_after_the_bound() {
    let reference = Reference::new(wide_stroke());
    // |q1 − q2| ≤ |A1 A2| + |B1 B2| = 0.63 m for every pose.
    let input = FkInput {
        actuator_positions: [0.5, 1.5, 0.6, 0.6, 0.6, 0.6],
        actuator_rates: None,
        actuator_accelerations: None,
        guess: None,
    };
    match reference.fk(&input) {
        Err(ModelError::FkNotConverged {
            iterations,
            residual,
        }) => {
            assert_eq!(iterations, limits::FK_MAX_ITERATIONS);
            assert!(residual > 1e-3, "{residual}");
        }
        other => panic!("{other:?}"),
    }
}

/// The platform of the sample at `p = [0, 0, 0.6]` turned by `yaw` about
/// the vertical: at 90° the torsion singularity of a semi-regular hexapod.
fn turned(yaw: f64) -> IdmInput {
    let mut input = WorkspaceSampler::new(&example("sample"), 77).idm_input();
    input.state.position = [0.0, 0.0, 0.6];
    input.state.rotation = rpy_to_rotation([0.0, 0.0, yaw]);
    input
}

#[test]
fn near_the_torsion_singularity_the_fk_refuses_where_the_idm_does() {
    let geometry = wide_stroke();
    let reference = Reference::new(geometry.clone());
    let mut refused = 0;
    for exponent in 1..=12 {
        let input = turned(std::f64::consts::FRAC_PI_2 - 10f64.powi(-exponent));
        let q = measured(&geometry, &input);
        let fk = reference.fk(&fk_input(&q, Some(pose_of(&input))));
        match (reference.idm(&input), fk) {
            (Ok(_), Ok(out)) => assert_eq!(out.iterations, 0),
            (
                Err(ModelError::PlatformSingular { rcond }),
                Err(ModelError::FkSingular {
                    iteration: 0,
                    rcond: fk_rcond,
                }),
            ) => {
                // The same measure up to rounding (the search renormalizes its guess first).
                assert!((rcond - fk_rcond).abs() < 1e-14, "{rcond} vs {fk_rcond}");
                refused += 1;
            }
            other => panic!("1e-{exponent} rad before it: {other:?}"),
        }
    }
    assert!((3..12).contains(&refused), "{refused} of 12 refused");
    let singular = turned(std::f64::consts::FRAC_PI_2);
    let q = measured(&geometry, &singular);
    assert!(matches!(
        reference.fk(&fk_input(&q, Some(pose_of(&singular)))),
        Err(ModelError::FkSingular { iteration: 0, .. })
    ));
    assert!(reference.fk(&fk_input(&q, None)).is_err(), "from home too");
}

/// `geometry` with every length multiplied by `scale`.
fn scaled(geometry: &Geometry, scale: f64) -> Geometry {
    let mut scaled = geometry.clone();
    for leg in &mut scaled.legs {
        leg.base = leg.base.map(|x| x * scale);
        leg.platform = leg.platform.map(|x| x * scale);
        leg.actuator.stroke = leg.actuator.stroke.map(|x| x * scale);
    }
    scaled.home.position = scaled.home.position.map(|x| x * scale);
    scaled.workspace.translation = scaled.workspace.translation.map(|x| x * scale);
    scaled
}

#[test]
fn the_search_is_the_same_in_millimetres_and_in_kilometres() {
    let geometry = example("asymmetric");
    let reference = Reference::new(geometry.clone());
    let mut sampler = WorkspaceSampler::new(&geometry, 78);
    let inputs: Vec<FkInput> = (0..50)
        .map(|_| {
            let mut input = fk_input(&measured(&geometry, &sampler.idm_input()), None);
            input.actuator_rates = None;
            input.actuator_accelerations = None;
            input
        })
        .collect();
    for scale in [1e-3, 1e3] {
        let other = Reference::new(scaled(&geometry, scale));
        for input in &inputs {
            let out = reference.fk(input).unwrap();
            let mut scaled_input = *input;
            scaled_input.actuator_positions = input.actuator_positions.map(|q| q * scale);
            let scaled_out = other.fk(&scaled_input).unwrap();
            assert_eq!(scaled_out.iterations, out.iterations, "scale {scale}");
            let position = scaled_out.pose.position.map(|x| x / scale);
            assert!(max_abs_diff(&position, &out.pose.position) < 1e-12);
            assert!(
                max_abs_diff(
                    scaled_out.pose.rotation.as_flattened(),
                    out.pose.rotation.as_flattened()
                ) < 1e-12
            );
        }
    }
}

#[test]
fn the_input_reads_and_writes_eval_md_keys_with_the_guess_as_a_pair() {
    let line = r#"{"actuator_positions": [0.6, 0.6, 0.6, 0.6, 0.6, 0.6],
        "guess_position": [0, 0, 0.6], "guess_rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}"#;
    let input: FkInput = serde_json::from_str(line).unwrap();
    assert_eq!(input.guess.unwrap().position, [0.0, 0.0, 0.6]);
    assert_eq!(input.actuator_rates, None);
    let written = serde_json::to_value(input).unwrap();
    assert_eq!(written.as_object().unwrap().len(), 3);
    assert_eq!(serde_json::from_value::<FkInput>(written).unwrap(), input);
    let half =
        r#"{"actuator_positions": [0.6, 0.6, 0.6, 0.6, 0.6, 0.6], "guess_position": [0, 0, 0.6]}"#;
    let error = serde_json::from_str::<FkInput>(half).unwrap_err();
    assert!(error.to_string().contains("go together"), "{error}");
}
