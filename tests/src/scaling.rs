//! The same robot in other units: a geometry, its states and its answers
//! with every length multiplied by `s`, masses by `s³` and inertias by `s⁵`
//! (a body of the same density), time unchanged; so accelerations (gravity
//! too) scale as `s`, forces as `s⁴`, torques and moments of inertia about
//! a joint as `s⁵`, and angles, angular rates and directions not at all.

use hexgen::Geometry;
use hexgen::geometry::{Actuator, Body, LegKind};
use hexgen::state::{DdmInput, DdmOutput, IdmInput, IdmOutput, PlatformState};

fn times<const N: usize>(k: f64, v: [f64; N]) -> [f64; N] {
    v.map(|x| k * x)
}

/// `[q1, q2, q3]` (or a rate of them) per leg: the angles stay, `q3` scales.
fn joints(s: f64, q: [[f64; 3]; 6]) -> [[f64; 3]; 6] {
    q.map(|[q1, q2, q3]| [q1, q2, s * q3])
}

fn body(s: f64, b: &Body) -> Body {
    Body {
        mass: s.powi(3) * b.mass,
        com: times(s, b.com),
        inertia: b.inertia.map(|row| times(s.powi(5), row)),
    }
}

/// `geometry` in units where its lengths are `s` times larger (a RUS leg's
/// motor as a torque, its range an angle; its states and answers are not
/// scaled by the functions below, which are the U-P-S leg's).
pub fn geometry(g: &Geometry, s: f64) -> Geometry {
    let mut scaled = g.clone();
    scaled.gravity = times(s, g.gravity);
    scaled.platform = body(s, &g.platform);
    for (leg, of) in scaled.legs.iter_mut().zip(&g.legs) {
        leg.base = times(s, of.base);
        leg.platform = times(s, of.platform);
        leg.cylinder = body(s, &of.cylinder);
        leg.rod = body(s, &of.rod);
        let a = &of.actuator;
        leg.actuator = Actuator {
            // kg, N·s/m, N, m.
            inertia: s.powi(3) * a.inertia,
            viscous: s.powi(3) * a.viscous,
            coulomb: s.powi(4) * a.coulomb,
            stroke: times(s, a.stroke),
        };
        match &mut leg.kind {
            LegKind::Ups => {}
            LegKind::Pus(pus) => {
                pus.rod_length *= s;
                pus.slider = body(s, &pus.slider);
            }
            LegKind::Rus(rus) => {
                rus.rod_length *= s;
                rus.crank_length *= s;
                rus.crank = body(s, &rus.crank);
                // A motor: kg·m², N·m·s/rad, N·m; its range is an angle.
                leg.actuator = Actuator {
                    inertia: s.powi(5) * a.inertia,
                    viscous: s.powi(5) * a.viscous,
                    coulomb: s.powi(5) * a.coulomb,
                    stroke: a.stroke,
                };
            }
        }
        // N·m·s/rad.
        leg.u_joint_viscous = times(s.powi(5), of.u_joint_viscous);
    }
    scaled.home.position = times(s, g.home.position);
    scaled.workspace.translation = times(s, g.workspace.translation);
    scaled
}

pub fn state(x: &PlatformState, s: f64) -> PlatformState {
    PlatformState {
        position: times(s, x.position),
        rotation: x.rotation,
        velocity: times(s, x.velocity),
        angular_velocity: x.angular_velocity,
    }
}

pub fn idm_input(x: &IdmInput, s: f64) -> IdmInput {
    let mut scaled = *x;
    scaled.state = state(&x.state, s);
    scaled.accel.acceleration = times(s, x.accel.acceleration);
    scaled
}

pub fn ddm_input(x: &DdmInput, s: f64) -> DdmInput {
    DdmInput {
        state: state(&x.state, s),
        forces: times(s.powi(4), x.forces),
    }
}

pub fn idm_output(y: &IdmOutput, s: f64) -> IdmOutput {
    IdmOutput {
        forces: times(s.powi(4), y.forces),
        joint_positions: joints(s, y.joint_positions),
        joint_velocities: joints(s, y.joint_velocities),
        joint_accelerations: joints(s, y.joint_accelerations),
        spherical_forces: y.spherical_forces.map(|f| times(s.powi(4), f)),
    }
}

pub fn ddm_output(y: &DdmOutput, s: f64) -> DdmOutput {
    let mut scaled = *y;
    scaled.accel.acceleration = times(s, y.accel.acceleration);
    scaled.joint_accelerations = joints(s, y.joint_accelerations);
    scaled
}
