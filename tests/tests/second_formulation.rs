//! The second formulation's kinematics against geometry.md's and legs.md's
//! definitions of the joint angles, on every example and leg kind, and
//! every engine against it (its golden-file agreement is in `golden.rs`).

use hexgen::Engine;
use hexgen::geometry::{Leg, LegKind};
use hexgen::state::WorkspaceSampler;
use hexgen_tests::dual::Dual;
use hexgen_tests::physics::{Worst, agreement};
use hexgen_tests::second_formulation::{
    Pose, SecondFormulation, Twist, along_curve, partials, placement, velocities,
};
use hexgen_tests::vector::{add, cross, dot, scale, sub};
use hexgen_tests::{EXAMPLES, LEG_KIND_EXAMPLES, engines, example, flat, mixed_examples};

/// Every example: U-P-S legs, the rotary's RUS, the hexaglide's PUS.
fn every_example() -> impl Iterator<Item = &'static str> {
    EXAMPLES.into_iter().chain(LEG_KIND_EXAMPLES)
}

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

/// The rates from the U joint's constraint (and a RUS or PUS leg's closure)
/// are the time derivatives of geometry.md's `q1 = atan2(u·w0, u·u0)`,
/// `q2 = −asin(u·s)`, `q3 = |L|`, and of legs.md's root of the closure for
/// `q1` and its `q2 = atan2(..)`, `q3 = −asin(n·a)` (differentiated by
/// duals), and the IDM's joint accelerations are their
/// second derivatives (nested duals along the second-order curve
/// `p̈ = a`, `R̈ = (α̂ + ω̂²) R`).
#[test]
fn joint_rates_and_accelerations_are_derivatives_of_the_joint_angles() {
    for geometry in every_geometry() {
        let name = &geometry.name;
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
/// `p + R b` with the bodies' axes of the velocity map, and its partial
/// angular velocities are the joints' axes: the U joint's `s`, `w` for the
/// cylinder and the rod (none for the slide); the motor's `s` for the
/// crank, `s`, `s`, `w` for the rod; none for the slider, the U joint's
/// `s_u`, `w` for the rod. A RUS or PUS leg's `q1` is on its branch.
#[test]
fn leg_chain_inverts_the_joint_angles() {
    for geometry in every_geometry() {
        let name = &geometry.name;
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
                worst.compare(
                    || format!("{name} #{k} leg {i} base body's frame"),
                    &flat(&placed.base_frame),
                    &flat(&lv.base_frame),
                );
                let p = partials(leg, lv.positions);
                let (s, w, none) = (
                    leg.u_axis,
                    [lv.frame[0][0], lv.frame[1][0], lv.frame[2][0]],
                    [0.0; 3],
                );
                let (base_axes, rod_axes) = match leg.kind {
                    LegKind::Ups => ([s, w, none], [s, w, none]),
                    LegKind::Rus(_) => ([s, none, none], [s, s, w]),
                    LegKind::Pus(_) => ([none; 3], [none, s, w]),
                };
                let got: Vec<f64> = p
                    .base_body
                    .iter()
                    .chain(&p.rod)
                    .flat_map(|b| b.angular)
                    .collect();
                let want: Vec<f64> = base_axes
                    .iter()
                    .chain(&rod_axes)
                    .flatten()
                    .copied()
                    .collect();
                worst.compare(|| format!("{name} #{k} leg {i} axes"), &got, &want);
                let q1 = lv.positions[0];
                assert!(
                    on_its_branch(leg, q1, tip),
                    "{name} #{k} leg {i}: q1 = {q1} off its branch or its range's turn"
                );
            }
        }
        eprintln!("second formulation, {name} leg chain vs joint angles: worst {worst}");
        worst.assert_within("leg chain", 1e-12);
    }
}

/// Whether a RUS or PUS leg's `q1` is on the leg's branch by legs.md's
/// definition of `σ` (`sign(s · (e_c × D))`, `sign((B − C)·s)`), and a RUS
/// leg's in the turn of its range, `[min, min + 2π)`.
fn on_its_branch(leg: &Leg, q1: f64, tip: [f64; 3]) -> bool {
    let d = sub(tip, leg.base);
    match leg.kind {
        LegKind::Ups => true,
        LegKind::Rus(rus) => {
            let e2 = cross(rus.crank_axis, rus.crank_zero);
            let e_c = add(scale(q1.cos(), rus.crank_zero), scale(q1.sin(), e2));
            let min = leg.actuator.stroke[0];
            dot(rus.crank_axis, cross(e_c, d)).signum() == rus.branch
                && (min..min + std::f64::consts::TAU).contains(&q1)
        }
        LegKind::Pus(pus) => {
            let rod = sub(d, scale(q1, pus.slide_axis));
            dot(rod, pus.slide_axis).signum() == pus.branch
        }
    }
}

/// Every example, and the two that mix kinds.
fn every_geometry() -> impl Iterator<Item = hexgen::Geometry> {
    every_example().map(example).chain(mixed_examples())
}

/// Every other engine agrees with the second formulation on random states
/// beyond the golden files' 200.
#[test]
fn every_engine_agrees_with_the_second_formulation() {
    for geometry in every_geometry() {
        let name = &geometry.name;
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
    for geometry in every_geometry() {
        let name = &geometry.name;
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
