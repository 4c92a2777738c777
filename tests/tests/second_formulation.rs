//! The second formulation's kinematics against geometry.md's definitions of
//! the joint angles (its golden-file agreement is in `golden.rs`).

use hexgen::Engine;
use hexgen::state::WorkspaceSampler;
use hexgen_tests::dual::Dual;
use hexgen_tests::physics::{Worst, agreement};
use hexgen_tests::second_formulation::{
    Pose, SecondFormulation, Twist, along_curve, partials, placement, velocities,
};
use hexgen_tests::vector::cross;
use hexgen_tests::{EXAMPLES, engines, example, flat};

/// The name of the second formulation in [`engines::all`].
const ORACLE: &str = "second formulation";

fn pose_twist(state: &hexgen::state::PlatformState) -> (Pose<f64>, Twist<f64>) {
    (
        Pose {
            position: state.position,
            rotation: state.rotation,
        },
        Twist {
            linear: state.velocity,
            angular: state.angular_velocity,
        },
    )
}

/// The rates from the U joint's constraint are the time derivatives of
/// geometry.md's `q1 = atan2(u·w0, u·u0)`, `q2 = −asin(u·s)`, `q3 = |L|`
/// (differentiated by duals), and the IDM's joint accelerations are their
/// second derivatives (nested duals along the second-order curve
/// `p̈ = a`, `R̈ = (α̂ + ω̂²) R`).
#[test]
fn joint_rates_and_accelerations_are_derivatives_of_the_joint_angles() {
    for name in EXAMPLES {
        let geometry = example(name);
        let engine = SecondFormulation::new(geometry.clone());
        let mut sampler = WorkspaceSampler::new(&geometry, 7);
        let mut worst = Worst::default();
        for k in 0..200 {
            let input = sampler.idm_input();
            let (pose, twist) = pose_twist(&input.state);
            let a = input.accel;
            let accel = Twist {
                linear: a.acceleration,
                angular: a.angular_acceleration,
            };
            let (curve, curve_twist) = along_curve(&pose, &twist, &accel);
            let first = velocities(&geometry, &curve, &curve_twist);
            let out = engine.idm(&input).unwrap();
            let angle_rates: [[f64; 3]; 6] = first.legs.map(|l| l.positions.map(|q| q.eps));
            worst.compare(
                || format!("{name} #{k} rates"),
                &flat(&out.joint_velocities),
                &flat(&angle_rates),
            );

            // Second order: x = x0 + x' (ε1 + ε2) + x'' ε1 ε2.
            let second = |x: f64, d: f64, dd: f64| Dual::new(Dual::new(x, d), Dual::new(d, dd));
            let r = input.state.rotation;
            let w = input.state.angular_velocity;
            let col = |m: [[f64; 3]; 3], j: usize| [m[0][j], m[1][j], m[2][j]];
            let r_dot: [[f64; 3]; 3] = {
                let c: [[f64; 3]; 3] = std::array::from_fn(|j| cross(w, col(r, j)));
                std::array::from_fn(|i| std::array::from_fn(|j| c[j][i]))
            };
            let r_ddot: [[f64; 3]; 3] = {
                let c: [[f64; 3]; 3] = std::array::from_fn(|j| {
                    let alpha_r = cross(a.angular_acceleration, col(r, j));
                    let ww_r = cross(w, col(r_dot, j));
                    std::array::from_fn(|i| alpha_r[i] + ww_r[i])
                });
                std::array::from_fn(|i| std::array::from_fn(|j| c[j][i]))
            };
            let pose2 = Pose {
                position: std::array::from_fn(|i| {
                    second(
                        input.state.position[i],
                        input.state.velocity[i],
                        a.acceleration[i],
                    )
                }),
                rotation: std::array::from_fn(|i| {
                    std::array::from_fn(|j| second(r[i][j], r_dot[i][j], r_ddot[i][j]))
                }),
            };
            let zero = Dual::new(Dual::new(0.0, 0.0), Dual::new(0.0, 0.0));
            let still = Twist {
                linear: [zero; 3],
                angular: [zero; 3],
            };
            let angles = velocities(&geometry, &pose2, &still);
            let angle_accels: [[f64; 3]; 6] = angles.legs.map(|l| l.positions.map(|q| q.eps.eps));
            worst.compare(
                || format!("{name} #{k} accelerations"),
                &flat(&out.joint_accelerations),
                &flat(&angle_accels),
            );
        }
        eprintln!(
            "second formulation, {name} joint rates/accelerations vs angle derivatives: worst {worst}"
        );
        worst.assert_within("joint kinematics", 1e-12);
    }
}

/// The leg's forward kinematics from its joint angles puts `B` at
/// `p + R b` with geometry.md's leg frame, and its partial angular
/// velocities are the U joint's axes `s`, `w` (and none for the slide).
#[test]
fn leg_chain_inverts_the_joint_angles() {
    for name in EXAMPLES {
        let geometry = example(name);
        let mut sampler = WorkspaceSampler::new(&geometry, 11);
        let mut worst = Worst::default();
        for k in 0..200 {
            let state = sampler.state();
            let (pose, twist) = pose_twist(&state);
            let v = velocities(&geometry, &pose, &twist);
            for (i, (leg, lv)) in geometry.legs.iter().zip(&v.legs).enumerate() {
                let placed = placement(leg, lv.positions);
                let arm: [f64; 3] = std::array::from_fn(|j| {
                    (0..3).map(|m| state.rotation[j][m] * leg.platform[m]).sum()
                });
                let tip: [f64; 3] = std::array::from_fn(|j| state.position[j] + arm[j]);
                worst.compare(|| format!("{name} #{k} leg {i} tip"), &placed.tip, &tip);
                worst.compare(
                    || format!("{name} #{k} leg {i} frame"),
                    &flat(&placed.frame),
                    &flat(&lv.frame),
                );
                let p = partials(leg, lv.positions);
                let w = [lv.frame[0][0], lv.frame[1][0], lv.frame[2][0]];
                let axes = [leg.u_axis, w, [0.0; 3]];
                let got: Vec<f64> = p
                    .cylinder
                    .iter()
                    .chain(&p.rod)
                    .flat_map(|b| b.angular)
                    .collect();
                let want: Vec<f64> = axes.iter().chain(&axes).flatten().copied().collect();
                worst.compare(|| format!("{name} #{k} leg {i} axes"), &got, &want);
            }
        }
        eprintln!("second formulation, {name} leg chain vs joint angles: worst {worst}");
        worst.assert_within("leg chain", 1e-12);
    }
}

/// Every other engine agrees with the second formulation on random states
/// beyond the golden files' 200.
#[test]
fn every_engine_agrees_with_the_second_formulation() {
    for name in EXAMPLES {
        let geometry = example(name);
        let oracle = SecondFormulation::new(geometry.clone());
        for (engine_name, engine) in engines::all(&geometry) {
            if engine_name == ORACLE {
                continue;
            }
            let worst = agreement::agree(engine.as_ref(), &oracle, &geometry, 1000, 31, 1e-9);
            eprintln!("{engine_name} vs second formulation, {name} (1000 states): worst {worst}");
        }
    }
}

/// Every other engine refuses the same states as the second formulation, with
/// the same error, on states from a workspace box three times too large.
#[test]
fn every_engine_refuses_what_the_second_formulation_refuses() {
    for name in EXAMPLES {
        let geometry = example(name);
        let oracle = SecondFormulation::new(geometry.clone());
        for (engine_name, engine) in engines::all(&geometry) {
            if engine_name == ORACLE {
                continue;
            }
            let refused =
                agreement::refusals_agree(engine.as_ref(), &oracle, &geometry, 3.0, 1000, 41);
            eprintln!(
                "{engine_name} vs second formulation, {name}: same verdict on 1000 wide states ({refused} refused)"
            );
            assert!(refused > 100, "the wide box should leave the stroke often");
        }
    }
}
