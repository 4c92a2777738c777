//! Statics: with massless legs and the platform at rest, each leg is a
//! two-force member, and the forces are those that hold the platform's
//! weight, computed here by hand.

use hexgen::geometry::{Leg, LegKind};
use hexgen::state::{
    DdmInput, IdmInput, PlatformAcceleration, PlatformState, WorkspaceSampler, rpy_to_rotation,
};
use hexgen::{Engine, Geometry};
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

use super::{Worst, chain};
use crate::{flat, maximum};

/// `geometry` with weightless, inertia-free cylinders and rods and every
/// friction and rotor inertia off: only the platform has mass.
pub fn massless_legs(geometry: &Geometry) -> Geometry {
    let mut g = geometry.clone();
    for leg in &mut g.legs {
        let first = match &mut leg.kind {
            LegKind::Ups => &mut leg.cylinder,
            LegKind::Rus(rus) => &mut rus.crank,
            LegKind::Pus(pus) => &mut pus.slider,
        };
        for body in [first, &mut leg.rod] {
            body.mass = 0.0;
            body.inertia = [[0.0; 3]; 3];
        }
        leg.actuator.inertia = 0.0;
        leg.actuator.viscous = 0.0;
        leg.actuator.coulomb = 0.0;
        leg.u_joint_viscous = [0.0; 2];
    }
    g
}

/// Poses at rest: home, the 64 corners of the workspace box (every
/// coordinate at its bound), and `random` poses from the sampler.
pub fn rest_states(geometry: &Geometry, random: usize, seed: u64) -> Vec<PlatformState> {
    let at_rest = |position, rotation| PlatformState {
        position,
        rotation,
        velocity: [0.0; 3],
        angular_velocity: [0.0; 3],
    };
    let home = geometry.home.position;
    let home_rpy = geometry.home.rpy_deg.map(f64::to_radians);
    let (dp, dr) = (
        geometry.workspace.translation,
        geometry.workspace.rotation_deg.map(f64::to_radians),
    );
    let mut states = vec![at_rest(home, rpy_to_rotation(home_rpy))];
    for corner in 0..64u32 {
        let side = |bit: u32| if corner >> bit & 1 == 1 { 1.0 } else { -1.0 };
        let position = std::array::from_fn(|k| home[k] + side(k as u32) * dp[k]);
        let rpy = std::array::from_fn(|k| home_rpy[k] + side(k as u32 + 3) * dr[k]);
        states.push(at_rest(position, rpy_to_rotation(rpy)));
    }
    let mut sampler = WorkspaceSampler::new(geometry, seed);
    for _ in 0..random {
        let s = sampler.state();
        states.push(at_rest(s.position, s.rotation));
    }
    states
}

/// The hand computation. Leg i pushes the platform with `tau_i u_i` at
/// `B_i = p + r_i`; the platform's weight `m g` acts at `G = p + R c`.
/// Balance of forces, and of moments about the platform origin `p`:
///
/// ```text
/// Σ tau_i u_i          + m g           = 0
/// Σ tau_i (r_i × u_i)  + (R c) × m g   = 0
/// ```
///
/// i.e. `Jᵀ tau = −(m g, (R c) × m g)` with `Jᵀ`'s column i `[u_i; r_i × u_i]`.
pub fn holding_forces(geometry: &Geometry, state: &PlatformState) -> [f64; 6] {
    let rot = Matrix3::from_fn(|i, j| state.rotation[i][j]);
    let p = Vector3::from(state.position);
    let mut jt = Matrix6::zeros();
    for (i, leg) in geometry.legs.iter().enumerate() {
        let r = rot * Vector3::from(leg.platform);
        let u = push_line(leg, &(p + r));
        jt.fixed_view_mut::<3, 1>(0, i).copy_from(&u);
        jt.fixed_view_mut::<3, 1>(3, i).copy_from(&r.cross(&u));
    }
    let weight = geometry.platform.mass * Vector3::from(geometry.gravity);
    let arm = rot * Vector3::from(geometry.platform.com);
    let mut rhs = Vector6::zeros();
    rhs.fixed_rows_mut::<3>(0).copy_from(&-weight);
    rhs.fixed_rows_mut::<3>(3).copy_from(&-arm.cross(&weight));
    let push = jt
        .lu()
        .solve(&rhs)
        .expect("the poses tested are not singular");
    // The actuator's share of the push by virtual work: `tau δq_a = λ n·δB`
    // for the motions of the (massless, frictionless) leg.
    std::array::from_fn(|i| {
        push[i]
            * transmission(
                &geometry.legs[i],
                &(p + rot * Vector3::from(geometry.legs[i].platform)),
            )
    })
}

/// The line along which a massless leg pushes the platform: the leg (UPS)
/// or its rod (RUS, PUS: a two-force member between its U and S joints).
pub fn push_line(leg: &Leg, tip: &Vector3<f64>) -> Vector3<f64> {
    match leg.kind {
        LegKind::Ups => (tip - Vector3::from(leg.base)).normalize(),
        LegKind::Rus(_) | LegKind::Pus(_) => (tip - chain::actuated(leg, tip).1).normalize(),
    }
}

/// `n·∂B/∂q_a`, the push along the line per unit actuator force: 1 (UPS),
/// `n·s` (PUS), `n·(s × (B − A))` (RUS, the crank carrying the whole leg).
fn transmission(leg: &Leg, tip: &Vector3<f64>) -> f64 {
    let n = push_line(leg, tip);
    match leg.kind {
        LegKind::Ups => 1.0,
        LegKind::Pus(pus) => n.dot(&Vector3::from(pus.slide_axis)),
        LegKind::Rus(rus) => {
            let arm = tip - Vector3::from(leg.base);
            n.dot(&Vector3::from(rus.crank_axis).cross(&arm))
        }
    }
}

/// For `geometry` (already massless-legged, see [`massless_legs`]) at each
/// state at rest: the IDM's forces are [`holding_forces`], the spherical
/// forces are `tau_i u_i` (a massless leg only pushes along itself), the
/// joints neither move nor accelerate, and the DDM with these forces leaves
/// the platform at rest (its acceleration measured against `|g|`, the angular
/// one times the platform's radius).
pub fn check(
    engine: &dyn Engine,
    geometry: &Geometry,
    states: &[PlatformState],
    tol: f64,
) -> Worst {
    let mut worst = Worst::default();
    let g = Vector3::from(geometry.gravity).norm();
    let radius = geometry
        .legs
        .iter()
        .map(|l| Vector3::from(l.platform).norm())
        .fold(0.0, f64::max);
    for (k, state) in states.iter().enumerate() {
        let at = |what: &'static str| move || format!("{} rest state #{k} {what}", geometry.name);
        let input = IdmInput {
            state: *state,
            accel: PlatformAcceleration {
                acceleration: [0.0; 3],
                angular_acceleration: [0.0; 3],
            },
        };
        let out = engine
            .idm(&input)
            .unwrap_or_else(|e| panic!("{}: {e}", at("idm")()));
        let expected = holding_forces(geometry, state);
        worst.compare(at("forces"), &out.forces, &expected);

        let rot = Matrix3::from_fn(|i, j| state.rotation[i][j]);
        let along: Vec<f64> = geometry
            .legs
            .iter()
            .zip(expected)
            .flat_map(|(leg, tau)| {
                let b = Vector3::from(state.position) + rot * Vector3::from(leg.platform);
                let push = tau / transmission(leg, &b);
                (push * push_line(leg, &b))
                    .iter()
                    .copied()
                    .collect::<Vec<_>>()
            })
            .collect();
        worst.compare(at("spherical_forces"), &flat(&out.spherical_forces), &along);
        let still = flat(&out.joint_velocities)
            .into_iter()
            .chain(flat(&out.joint_accelerations))
            .fold(0.0, |m, x| maximum(m, x.abs()));
        worst.record(at("joint rates (absolute)"), still);

        let ddm = engine
            .ddm(&DdmInput {
                state: *state,
                forces: expected,
            })
            .unwrap_or_else(|e| panic!("{}: {e}", at("ddm")()));
        let a = Vector3::from(ddm.accel.acceleration).norm();
        let alpha = Vector3::from(ddm.accel.angular_acceleration).norm();
        worst.record(at("ddm acceleration / |g|"), maximum(a, alpha * radius) / g);
    }
    worst.assert_within(&format!("{} statics", geometry.name), tol);
    worst
}
