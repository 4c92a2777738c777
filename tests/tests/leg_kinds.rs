//! The physics of the leg kinds of `legs.md` (the rotary 6-RUS, the
//! hexaglide 6-PUS, and both with a U-P-S leg among theirs), on every
//! engine that computes them: round trips, statics by hand and by virtual
//! work, and the power balance along a trajectory with the energy from
//! positions and velocities only.

use hexgen::Geometry;
use hexgen_tests::physics::round_trip::{ddm_then_idm, idm_then_ddm};
use hexgen_tests::physics::{power, statics, virtual_work};
use hexgen_tests::trajectory::Trajectory;
use hexgen_tests::{LEG_KIND_EXAMPLES, engines, example, mixed_examples};

/// The two examples, and each with its first leg made a U-P-S leg.
fn geometries() -> Vec<Geometry> {
    let mut all: Vec<Geometry> = LEG_KIND_EXAMPLES.iter().map(|n| example(n)).collect();
    all.extend(mixed_examples());
    all
}

#[test]
fn ddm_and_idm_undo_each_other() {
    for geometry in geometries() {
        for (engine_name, engine) in engines::all(&geometry) {
            let there = idm_then_ddm(engine.as_ref(), &geometry, 300, 31, 1e-9);
            let back = ddm_then_idm(engine.as_ref(), &geometry, 300, 32, 1e-9);
            eprintln!(
                "{engine_name}, {}: idm->ddm {there}, ddm->idm {back}",
                geometry.name
            );
        }
    }
}

#[test]
fn massless_legs_hold_the_platform_weight() {
    for geometry in geometries() {
        let geometry = statics::massless_legs(&geometry);
        let states = statics::rest_states(&geometry, 40, 3);
        for (engine_name, engine) in engines::all(&geometry) {
            let worst = statics::check(engine.as_ref(), &geometry, &states, 1e-9);
            eprintln!("{engine_name}, {} statics: {worst}", geometry.name);
        }
    }
}

#[test]
fn the_forces_at_rest_do_the_work_of_the_weights() {
    for geometry in geometries() {
        let states = statics::rest_states(&geometry, 20, 4);
        for (engine_name, engine) in engines::all(&geometry) {
            let worst = virtual_work::check(engine.as_ref(), &geometry, &states, 1e-7);
            eprintln!("{engine_name}, {} virtual work: {worst}", geometry.name);
        }
    }
}

#[test]
fn actuator_power_is_stored_or_burnt() {
    for geometry in geometries() {
        let trajectory = Trajectory::through_workspace(&geometry);
        for (engine_name, engine) in engines::all(&geometry) {
            let worst = power::balance(engine.as_ref(), &geometry, &trajectory, 4.0, 400, 1e-6);
            eprintln!("{engine_name}, {} power balance: {worst}", geometry.name);
        }
    }
}
