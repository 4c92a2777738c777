//! A RUS or PUS leg's measures, computed afresh, and the status they call for.
//!
//! What every walk of `leg_singularities` checks the engines against.

use hexgen::Geometry;
use hexgen::geometry::LegKind;
use hexgen::limits;
use hexgen::state::{IdmInput, PlatformAcceleration, PlatformState, rpy_to_rotation};
use hexgen_tests::generated::Refusal;
use hexgen_tests::physics::chain::actuated;
use nalgebra::{Matrix3, Vector3};

/// The robot at `position` with the home rotation, moving (so that every
/// term of the models is there), at 0.37 m/s and 2.3 rad/s.
pub fn moving(geometry: &Geometry, position: [f64; 3]) -> IdmInput {
    IdmInput {
        state: PlatformState {
            position,
            rotation: rpy_to_rotation(geometry.home.rpy_deg.map(f64::to_radians)),
            velocity: [0.2, -0.3, 0.1],
            angular_velocity: [1.0, 0.5, -2.0],
        },
        accel: PlatformAcceleration {
            acceleration: [0.3, -0.2, 0.5],
            angular_acceleration: [0.4, 0.3, -0.6],
        },
    }
}

/// [`moving`] at home.
pub fn state(geometry: &Geometry) -> IdmInput {
    moving(geometry, geometry.home.position)
}

/// Leg `i`'s S joint at `input`'s pose.
pub fn tip(geometry: &Geometry, input: &IdmInput, i: usize) -> Vector3<f64> {
    let rotation = Matrix3::from_fn(|r, c| input.state.rotation[r][c]);
    Vector3::from(input.state.position) + rotation * Vector3::from(geometry.legs[i].platform)
}

/// Leg `i`'s closure radicand over `ℓ²` at `tip` (negative: out of reach;
/// where it reaches, the square of its rail or crank cosine).
pub fn reach(geometry: &Geometry, i: usize, tip: &Vector3<f64>) -> f64 {
    let leg = &geometry.legs[i];
    let d = tip - Vector3::from(leg.base);
    match leg.kind {
        LegKind::Pus(pus) => {
            let along = d.dot(&Vector3::from(pus.slide_axis));
            let l = pus.rod_length;
            (along * along - d.norm_squared() + l * l) / (l * l)
        }
        LegKind::Rus(rus) => {
            let s = Vector3::from(rus.crank_axis);
            let across = d - s * d.dot(&s);
            let (r, l) = (rus.crank_length, rus.rod_length);
            let k = (d.norm_squared() + r * r - l * l) / (2.0 * r);
            (across.norm_squared() - k * k) / (l * l)
        }
        LegKind::Ups => panic!("a U-P-S leg"),
    }
}

/// The thresholds of one precision's code.
#[derive(Clone, Copy)]
pub struct Limits {
    pub u_joint: f64,
    pub rail: f64,
    pub crank: f64,
}

/// The f64 engines' ([`limits`]).
pub const F64: Limits = Limits {
    u_joint: limits::U_JOINT_MIN_SINE,
    rail: limits::RAIL_MIN_COSINE,
    crank: limits::CRANK_MIN_COSINE,
};

/// The f32 functions' ([`limits::f32`]).
pub const F32: Limits = Limits {
    u_joint: limits::f32::U_JOINT_MIN_SINE,
    rail: limits::f32::RAIL_MIN_COSINE,
    crank: limits::f32::CRANK_MIN_COSINE,
};

/// Leg `i`'s rail or crank cosine at `input`, its threshold in `limits`
/// and the refusal below it.
pub fn cosine(
    geometry: &Geometry,
    input: &IdmInput,
    i: usize,
    limits: Limits,
) -> (f64, f64, Refusal) {
    let leg = &geometry.legs[i];
    let tip = tip(geometry, input, i);
    let (_, c) = actuated(leg, &tip);
    let n = (tip - c).normalize();
    match leg.kind {
        LegKind::Pus(pus) => (
            n.dot(&Vector3::from(pus.slide_axis)).abs(),
            limits.rail,
            Refusal::RailSingular(i),
        ),
        LegKind::Rus(rus) => {
            let s = Vector3::from(rus.crank_axis);
            let e_c = (c - Vector3::from(leg.base)) / rus.crank_length;
            (
                n.dot(&s.cross(&e_c)).abs(),
                limits.crank,
                Refusal::CrankSingular(i),
            )
        }
        LegKind::Ups => panic!("a U-P-S leg"),
    }
}

/// The status the legs' measures call for at `input` under `limits`, in
/// the models' order.
pub fn expected(geometry: &Geometry, input: &IdmInput, limits: Limits) -> Option<Refusal> {
    let tips: Vec<Vector3<f64>> = (0..6).map(|i| tip(geometry, input, i)).collect();
    if let Some(i) = (0..6).find(|&i| reach(geometry, i, &tips[i]) < 0.0) {
        return Some(Refusal::Unreachable(i));
    }
    let mut out = [false; 6];
    let mut singular = None;
    for (i, leg) in geometry.legs.iter().enumerate() {
        let (q1, c) = actuated(leg, &tips[i]);
        let [min, max] = leg.actuator.stroke;
        out[i] = !(min..=max).contains(&q1);
        let sine = Vector3::from(leg.u_axis)
            .cross(&(tips[i] - c).normalize())
            .norm();
        let (cosine, limit, refusal) = cosine(geometry, input, i, limits);
        if singular.is_none() && sine < limits.u_joint {
            singular = Some(Refusal::UJointSingular(i));
        }
        if singular.is_none() && cosine < limit {
            singular = Some(refusal);
        }
    }
    if out.iter().any(|&o| o) {
        return Some(Refusal::OutOfStroke(out));
    }
    singular
}
