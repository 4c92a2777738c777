//! The symbolic model's forward kinematics over f64 against the reference,
//! and the pieces it is made of.

use super::*;
use crate::reference::Reference;
use crate::state::{FkOutput, WorkspaceSampler, rpy_to_rotation};

fn example(name: &str) -> Geometry {
    let path = format!("{}/../geometries/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    Geometry::from_path(path).expect("bundled geometry")
}

/// The model's search over f64 (its equations run directly), then its rates.
fn model_fk(geometry: &Geometry, input: &FkInput) -> Result<FkOutput, ModelError> {
    let start = search_input(geometry, input)?;
    let found = search(&start, |x| fk_step(geometry, x))?;
    let rates = fk_rates(
        geometry,
        &FkRatesInput {
            position: found.position,
            rotation: found.rotation,
            actuator_rates: input.actuator_rates.unwrap_or([0.0; 6]),
            actuator_accelerations: input.actuator_accelerations.unwrap_or([0.0; 6]),
        },
    )
    .output;
    Ok(FkOutput {
        pose: Pose {
            position: found.position,
            rotation: found.rotation,
        },
        twist: input.actuator_rates.map(|_| crate::state::Twist {
            velocity: rates.velocity,
            angular_velocity: rates.angular_velocity,
        }),
        accel: input.actuator_accelerations.map(|_| rates.accel),
        iterations: found.iterations,
        residual: found.residual,
    })
}

fn deviation(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, |m, d| if d.is_nan() || d > m { d } else { m })
}

#[test]
fn the_model_answers_as_the_reference_on_workspace_states() {
    for name in ["sample", "asymmetric"] {
        let geometry = example(name);
        let reference = Reference::new(geometry.clone());
        let mut sampler = WorkspaceSampler::new(&geometry, 7);
        for k in 0..200 {
            let truth = sampler.idm_input();
            let idm = reference.idm(&truth).expect("a workspace state");
            let input = FkInput {
                actuator_positions: idm.joint_positions.map(|q| q[2]),
                actuator_rates: Some(idm.joint_velocities.map(|q| q[2])),
                actuator_accelerations: Some(idm.joint_accelerations.map(|q| q[2])),
                guess: None,
            };
            let want = reference.fk(&input).expect("the reference answers");
            let got = model_fk(&geometry, &input).expect("the model answers");
            assert_eq!(got.iterations, want.iterations, "{name} #{k}");
            let pose = |o: &FkOutput| {
                [
                    o.pose.position.to_vec(),
                    o.pose.rotation.as_flattened().to_vec(),
                ]
                .concat()
            };
            assert!(deviation(&pose(&got), &pose(&want)) < 1e-12, "{name} #{k}");
            let (a, b) = (got.accel.unwrap(), want.accel.unwrap());
            assert!(
                deviation(&a.angular_acceleration, &b.angular_acceleration) < 1e-9,
                "{name} #{k}"
            );
            assert!(
                deviation(&a.acceleration, &b.acceleration) < 1e-10,
                "{name} #{k}"
            );
            let (v, w) = (got.twist.unwrap(), want.twist.unwrap());
            assert!(deviation(&v.velocity, &w.velocity) < 1e-12, "{name} #{k}");
            assert!(
                deviation(&v.angular_velocity, &w.angular_velocity) < 1e-12,
                "{name} #{k}"
            );
            assert!(
                got.residual <= limits::fk_tolerance([0.0, 1.0]),
                "{}",
                got.residual
            );
        }
    }
}

#[test]
fn the_exponential_map_is_a_rotation_about_its_vector_by_its_length() {
    for w in [
        [0.3, -0.2, 0.9],
        [1e-9, 0.0, -2e-9],
        [0.0; 3],
        [2.5, 1.0, -0.5],
    ] {
        let e = exp_so3(w);
        // Orthonormal, and it leaves w fixed.
        for i in 0..3 {
            for j in 0..3 {
                let d: f64 = (0..3).map(|k| e[k][i] * e[k][j]).sum();
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((d - want).abs() < 1e-15, "{w:?}");
            }
            let turned: f64 = (0..3).map(|k| e[i][k] * w[k]).sum();
            assert!((turned - w[i]).abs() < 1e-15, "{w:?}");
        }
        // The angle: trace = 1 + 2 cos θ.
        let theta = dot(w, w).sqrt();
        let trace = e[0][0] + e[1][1] + e[2][2];
        assert!((trace - (1.0 + 2.0 * theta.cos())).abs() < 1e-15, "{w:?}");
    }
    // About z by a quarter turn: x goes to y.
    let e = exp_so3([0.0, 0.0, std::f64::consts::FRAC_PI_2]);
    assert!((e[1][0] - 1.0).abs() < 1e-15 && e[0][0].abs() < 1e-15);
}

#[test]
fn orthonormalising_squares_the_deviation() {
    let deviation = |r: &[[f64; 3]; 3]| {
        let mut worst: f64 = 0.0;
        for i in 0..3 {
            for j in 0..3 {
                let d: f64 = (0..3).map(|k| r[k][i] * r[k][j]).sum();
                worst = worst.max((d - if i == j { 1.0 } else { 0.0 }).abs());
            }
        }
        worst
    };
    let mut r = rpy_to_rotation([0.2, -0.4, 1.1]);
    r[0][1] += 1e-6;
    r[2][2] -= 2e-6;
    let before = deviation(&r);
    let after = deviation(&orthonormalised(&r));
    assert!(
        before > 1e-6 && after < 2.0 * before * before,
        "{before} → {after}"
    );
}

#[test]
fn refusals_come_in_the_references_order_at_the_same_step() {
    let geometry = example("sample");
    let mut wide = geometry.clone();
    for leg in &mut wide.legs {
        leg.actuator.stroke = [0.1, 3.0];
    }
    let home = FkInput {
        actuator_positions: [0.7; 6],
        actuator_rates: None,
        actuator_accelerations: None,
        guess: None,
    };
    let mut out = home;
    out.actuator_positions[3] = 0.95;
    out.actuator_positions[1] = 0.3;
    let mut apart = home;
    // |q1 − q2| ≤ |A1 A2| + |B1 B2| = 0.63 m for every pose.
    apart.actuator_positions = [0.5, 1.5, 0.6, 0.6, 0.6, 0.6];
    let mut nan = home;
    nan.actuator_positions[2] = f64::NAN;
    let mut alone = home;
    alone.actuator_accelerations = Some([0.0; 6]);
    // The torsion singularity: the sample turned by 90° about the vertical,
    // from itself and from home.
    let turned = Pose {
        position: [0.0, 0.0, 0.6],
        rotation: rpy_to_rotation([0.0, 0.0, std::f64::consts::FRAC_PI_2]),
    };
    let lengths = fk_step(
        &wide,
        &FkSearchInput {
            actuator_positions: [0.0; 6],
            guess_position: turned.position,
            guess_rotation: turned.rotation,
        },
    )
    .output
    .errors;
    let mut singular = home;
    singular.actuator_positions = lengths;
    let mut from_itself = singular;
    from_itself.guess = Some(turned);
    let mut kinds = Vec::new();
    for (g, input) in [
        (&geometry, home),
        (&geometry, out),
        (&wide, apart),
        (&geometry, nan),
        (&geometry, alone),
        (&wide, singular),
        (&wide, from_itself),
    ] {
        let want = Reference::new(g.clone()).fk(&input);
        let got = model_fk(g, &input);
        match (&got, &want) {
            (Ok(a), Ok(b)) => assert_eq!(a.iterations, b.iterations),
            (
                Err(ModelError::FkSingular { iteration: a, .. }),
                Err(ModelError::FkSingular { iteration: b, .. }),
            )
            | (
                Err(ModelError::FkNotConverged { iterations: a, .. }),
                Err(ModelError::FkNotConverged { iterations: b, .. }),
            ) => assert_eq!(a, b, "{input:?}: {got:?} vs {want:?}"),
            (Err(a), Err(b)) => assert_eq!(a, b),
            _ => panic!("{input:?}: {got:?} vs {want:?}"),
        }
        kinds.push(match got {
            Ok(_) => "answer",
            Err(ModelError::OutOfStroke { .. }) => "out of stroke",
            Err(ModelError::FkNotConverged { .. }) => "not converged",
            Err(ModelError::NonFinite { .. }) => "non-finite",
            Err(ModelError::AccelerationsWithoutRates) => "accelerations alone",
            Err(ModelError::FkSingular { .. }) => "singular",
            Err(_) => "other",
        });
    }
    // From home the singular positions lead nowhere; from the pose itself
    // the Jacobian is singular at once.
    let want = [
        "answer",
        "out of stroke",
        "not converged",
        "non-finite",
        "accelerations alone",
        "not converged",
        "singular",
    ];
    assert_eq!(kinds, want);
}
