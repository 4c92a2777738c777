//! Round trips: the DDM undoes the IDM and the IDM undoes the DDM.

use hexgen::state::{DdmInput, IdmInput, WorkspaceSampler};
use hexgen::{Engine, Geometry};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::Worst;
use crate::flat;

/// IDM then DDM on `count` random workspace states: the DDM gives back the
/// linear and angular accelerations (each relative to its own scale) and
/// the IDM's joint accelerations.
pub fn idm_then_ddm(
    engine: &dyn Engine,
    geometry: &Geometry,
    count: usize,
    seed: u64,
    tol: f64,
) -> Worst {
    let mut worst = Worst::default();
    let mut sampler = WorkspaceSampler::new(geometry, seed);
    for k in 0..count {
        let at = |what: &'static str| move || format!("{} idm->ddm #{k} {what}", geometry.name);
        let input = sampler.idm_input();
        let idm = engine
            .idm(&input)
            .unwrap_or_else(|e| panic!("{}: {e}", at("idm")()));
        let ddm = engine
            .ddm(&DdmInput {
                state: input.state,
                forces: idm.forces,
            })
            .unwrap_or_else(|e| panic!("{}: {e}", at("ddm")()));
        worst.compare(
            at("acceleration"),
            &ddm.accel.acceleration,
            &input.accel.acceleration,
        );
        worst.compare(
            at("angular_acceleration"),
            &ddm.accel.angular_acceleration,
            &input.accel.angular_acceleration,
        );
        worst.compare(
            at("joint_accelerations"),
            &flat(&ddm.joint_accelerations),
            &flat(&idm.joint_accelerations),
        );
    }
    worst.assert_within(&format!("{} idm then ddm", geometry.name), tol);
    worst
}

/// DDM then IDM on `count` random workspace states, with forces that are
/// an IDM's answer for a random acceleration plus noise of ±20 % of their
/// largest (so not only forces the IDM produced): the IDM gives them back.
pub fn ddm_then_idm(
    engine: &dyn Engine,
    geometry: &Geometry,
    count: usize,
    seed: u64,
    tol: f64,
) -> Worst {
    let mut worst = Worst::default();
    let mut sampler = WorkspaceSampler::new(geometry, seed);
    let mut noise = ChaCha8Rng::seed_from_u64(seed ^ 0x5eed);
    for k in 0..count {
        let at = |what: &'static str| move || format!("{} ddm->idm #{k} {what}", geometry.name);
        let seed_input = sampler.idm_input();
        let seed_forces = engine
            .idm(&seed_input)
            .unwrap_or_else(|e| panic!("{}: {e}", at("seed idm")()))
            .forces;
        let size = seed_forces.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let forces = seed_forces.map(|f| f + 0.2 * size * (2.0 * noise.random::<f64>() - 1.0));
        let ddm = engine
            .ddm(&DdmInput {
                state: seed_input.state,
                forces,
            })
            .unwrap_or_else(|e| panic!("{}: {e}", at("ddm")()));
        let idm = engine
            .idm(&IdmInput {
                state: seed_input.state,
                accel: ddm.accel,
            })
            .unwrap_or_else(|e| panic!("{}: {e}", at("idm")()));
        worst.compare(at("forces"), &idm.forces, &forces);
        worst.compare(
            at("joint_accelerations"),
            &flat(&idm.joint_accelerations),
            &flat(&ddm.joint_accelerations),
        );
    }
    worst.assert_within(&format!("{} ddm then idm", geometry.name), tol);
    worst
}
