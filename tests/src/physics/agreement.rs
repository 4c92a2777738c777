//! Two engines agree on random workspace states, every output of both models.

use hexgen::state::{DdmInput, WorkspaceSampler};
use hexgen::{Engine, Geometry, ModelError};

use super::Worst;
use crate::flat;
use crate::generated::Refusal;

/// `engine` against `oracle` on `count` random states: the IDM's forces,
/// spherical forces and joint positions, velocities and accelerations, then
/// the DDM (fed the oracle's forces) linear and angular accelerations and
/// joint accelerations, each array relative to its own scale.
pub fn agree(
    engine: &dyn Engine,
    oracle: &dyn Engine,
    geometry: &Geometry,
    count: usize,
    seed: u64,
    tol: f64,
) -> Worst {
    let mut worst = Worst::default();
    let mut sampler = WorkspaceSampler::new(geometry, seed);
    for k in 0..count {
        let at = |what: &'static str| move || format!("{} #{k} {what}", geometry.name);
        let input = sampler.idm_input();
        let (got, want) = match (engine.idm(&input), oracle.idm(&input)) {
            (Ok(got), Ok(want)) => (got, want),
            (got, want) => panic!("{}: {got:?} vs {want:?}", at("idm")()),
        };
        worst.compare(at("forces"), &got.forces, &want.forces);
        let pairs = [
            (
                "spherical_forces",
                &got.spherical_forces,
                &want.spherical_forces,
            ),
            (
                "joint_positions",
                &got.joint_positions,
                &want.joint_positions,
            ),
            (
                "joint_velocities",
                &got.joint_velocities,
                &want.joint_velocities,
            ),
            (
                "joint_accelerations",
                &got.joint_accelerations,
                &want.joint_accelerations,
            ),
        ];
        for (what, got, want) in pairs {
            worst.compare(at(what), &flat(got), &flat(want));
        }
        let ddm_input = DdmInput {
            state: input.state,
            forces: want.forces,
        };
        let (got, want) = match (engine.ddm(&ddm_input), oracle.ddm(&ddm_input)) {
            (Ok(got), Ok(want)) => (got, want),
            (got, want) => panic!("{}: {got:?} vs {want:?}", at("ddm")()),
        };
        worst.compare(
            at("acceleration"),
            &got.accel.acceleration,
            &want.accel.acceleration,
        );
        worst.compare(
            at("angular_acceleration"),
            &got.accel.angular_acceleration,
            &want.accel.angular_acceleration,
        );
        worst.compare(
            at("ddm joint_accelerations"),
            &flat(&got.joint_accelerations),
            &flat(&want.joint_accelerations),
        );
    }
    worst.assert_within(&format!("{} agreement", geometry.name), tol);
    worst
}

/// Which refusal, without its measured numbers (they may differ in the last
/// bits).
fn refusal(result: Result<(), ModelError>) -> Option<Refusal> {
    result.err().map(|e| Refusal::of(&e))
}

/// On `count` states from `geometry`'s workspace box blown up `scale` times
/// (so that many legs leave their stroke), both engines refuse the same
/// states with the same error (same kind, same leg), in both models.
/// Returns how many were refused.
pub fn refusals_agree(
    engine: &dyn Engine,
    oracle: &dyn Engine,
    geometry: &Geometry,
    scale: f64,
    count: usize,
    seed: u64,
) -> usize {
    let mut wide = geometry.clone();
    wide.workspace.translation = wide.workspace.translation.map(|x| x * scale);
    wide.workspace.rotation_deg = wide.workspace.rotation_deg.map(|x| x * scale);
    let mut sampler = WorkspaceSampler::new(&wide, seed);
    let mut refused = 0;
    for k in 0..count {
        let input = sampler.idm_input();
        let idm = |e: &dyn Engine| refusal(e.idm(&input).map(|_| ()));
        let (got, want) = (idm(engine), idm(oracle));
        assert_eq!(
            got,
            want,
            "{} wide #{k} idm: {:?} vs {:?}",
            geometry.name,
            engine.idm(&input).err(),
            oracle.idm(&input).err()
        );
        let ddm_input = DdmInput {
            state: input.state,
            forces: [0.0; 6],
        };
        let ddm = |e: &dyn Engine| refusal(e.ddm(&ddm_input).map(|_| ()));
        assert_eq!(ddm(engine), ddm(oracle), "{} wide #{k} ddm", geometry.name);
        refused += usize::from(want.is_some());
    }
    refused
}
