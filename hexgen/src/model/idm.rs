//! The inverse dynamic model: actuator forces from the platform's motion.

use super::leg::{Actuation, Leg, on_leg};
use super::robot::Robot;
use super::solve::qr_solve;
use super::standard::{LegStandard, StandardParameters};
use super::vector::{Vec3, add, cross, rotate_k, scaled};
use super::{Answer, Model, Scalar};
use crate::engine::Engine;
use crate::geometry::Geometry;
use crate::limits::{self, Check, ModelError};
use crate::numbers::Number;
use crate::state::{IdmInput, IdmOutput, PlatformState};

/// The inverse dynamic model, as [`Model`] describes it.
pub struct Idm;

impl Model for Idm {
    const NAME: &'static str = "idm";
    const TYPES: &'static str = "Idm";
    const SUMMARY: &'static str = "The inverse dynamic model: the actuator forces, joint motion and S-joint forces for a platform motion.";
    type Input<T: Number> = IdmInput<T>;
    type Output<T: Number> = IdmOutput<T>;

    fn on(engine: &dyn Engine, _: &Geometry, input: &IdmInput) -> Result<IdmOutput, ModelError> {
        engine.idm(input)
    }

    fn equations<S: Scalar + Number>(
        geometry: &Geometry,
        input: &IdmInput<S>,
    ) -> Answer<IdmOutput<S>, S> {
        idm(geometry, input)
    }
}

/// One leg, solved but for the force along its line.
struct LegIdm<S> {
    line: Vec3<S>,
    joint_positions: [S; 3],
    joint_velocities: [S; 3],
    joint_accelerations: [S; 3],
    checks: Vec<(Check, S)>,
    /// The force on the platform normal to the line, F0.
    normal: Vec3<S>,
    actuation: Actuation<S>,
}

/// Kinematics and dynamics of one leg at the platform's motion.
fn leg_idm<L: Leg, S: Scalar>(
    leg: &L,
    index: usize,
    state: &PlatformState<S>,
    r: Vec3<S>,
    (a, alpha): (Vec3<S>, Vec3<S>),
    gravity: [f64; 3],
    parameters: Option<&LegStandard<S>>,
) -> LegIdm<S> {
    let pose = leg.pose(state.position, r);
    let omega = state.angular_velocity;
    let omega_r = cross(omega, r);
    let rates = leg.rates(&pose, add(state.velocity, omega_r));
    let centripetal = cross(omega, omega_r);
    let a_b = add(add(a, cross(alpha, r)), centripetal);
    let accel = leg.accel(&pose, &rates, a_b);
    let load = leg.load_given(&pose, &rates, &accel, parameters, gravity);
    LegIdm {
        line: leg.line(&pose),
        joint_positions: leg.joint_positions(&pose),
        joint_velocities: leg.joint_velocities(&rates),
        joint_accelerations: leg.joint_accelerations(&accel),
        checks: leg.checks(index, &pose),
        normal: leg.normal_force(&pose, &load),
        actuation: leg.actuation(&pose, &load),
    }
}

/// The Khalil-Guegan inverse dynamic model of `geometry` at `input`.
///
/// Per leg: its joint coordinates, rates and accelerations, and the load of
/// its own motion, whose components normal to the leg's line its passive
/// joints fix. The six forces along the lines then balance the platform
/// (moments about `p`), and each actuator's force follows from its leg's.
pub fn idm<S: Scalar>(geometry: &Geometry, input: &IdmInput<S>) -> Answer<IdmOutput<S>, S> {
    idm_with(geometry, input, None)
}

/// [`idm`] with the standard parameters `parameters` in place of the
/// file's (`model::standard`): the file's kinematics, these dynamics.
pub fn idm_with<S: Scalar>(
    geometry: &Geometry,
    input: &IdmInput<S>,
    parameters: Option<&StandardParameters<S>>,
) -> Answer<IdmOutput<S>, S> {
    let robot = Robot::new(geometry);
    let state = &input.state;
    let accel = (input.accel.acceleration, input.accel.angular_acceleration);

    let legs: [LegIdm<S>; 6] = std::array::from_fn(|i| {
        let r = rotate_k(&state.rotation, geometry.legs[i].platform);
        on_leg!(&robot.legs[i], leg => {
            let own = parameters.map(|p| &p.legs[i]);
            leg_idm(leg, i, state, r, accel, robot.gravity, own)
        })
    });

    // Platform balance about p: Σ f_line [line; r×line] = wrench − Σ [f⊥; r×f⊥],
    // its moment rows over the platform radius ρ: the matrix whose rcond
    // `limits::PLATFORM_MIN_RCOND` bounds. The moment arms r/ρ = R (b/ρ)
    // are computed from constants folded over ρ, so that no product in the
    // solve carries a factor 1/ρ of its own.
    let per_radius = 1.0 / limits::platform_radius(geometry);
    let arms: [Vec3<S>; 6] = std::array::from_fn(|i| {
        let b = geometry.legs[i].platform.map(|x| x * per_radius);
        rotate_k(&state.rotation, b)
    });
    let wrench = robot.platform_wrench(state, Some(accel), parameters);
    let mut rhs: [S; 6] = std::array::from_fn(|k| {
        if k < 3 {
            wrench[k]
        } else {
            scaled(per_radius, wrench[k])
        }
    });
    for (leg, arm) in legs.iter().zip(&arms) {
        let normal_moment = cross(*arm, leg.normal);
        for k in 0..3 {
            rhs[k] = rhs[k] - leg.normal[k];
            rhs[3 + k] = rhs[3 + k] - normal_moment[k];
        }
    }
    let columns = std::array::from_fn(|i| {
        let [ux, uy, uz] = legs[i].line;
        let [mx, my, mz] = cross(arms[i], legs[i].line);
        [ux, uy, uz, mx, my, mz]
    });
    let (along, conditioning) = qr_solve(columns, rhs);

    let mut checks: Vec<(Check, S)> = legs.iter().flat_map(|leg| leg.checks.clone()).collect();
    checks.push((Check::Platform, conditioning));
    Answer {
        output: IdmOutput {
            forces: std::array::from_fn(|i| legs[i].actuation.force(along[i])),
            joint_positions: legs.each_ref().map(|leg| leg.joint_positions),
            joint_velocities: legs.each_ref().map(|leg| leg.joint_velocities),
            joint_accelerations: legs.each_ref().map(|leg| leg.joint_accelerations),
            spherical_forces: std::array::from_fn(|i| {
                add(legs[i].normal, legs[i].line.map(|x| x * along[i]))
            }),
        },
        checks,
    }
}
