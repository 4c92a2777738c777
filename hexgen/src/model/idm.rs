//! The inverse dynamic model: actuator forces from the platform's motion.

use super::leg::{LegAccel, LegLoad, LegPose, LegRates};
use super::robot::Robot;
use super::solve::qr_solve;
use super::vector::{Vec3, add, cross, rotate_k, scaled};
use super::{Checks, IdmIn, IdmOut, Scalar};
use crate::geometry::Geometry;
use crate::limits;

/// One leg, solved but for its axial force.
struct LegIdm<S> {
    pose: LegPose<S>,
    rates: LegRates<S>,
    accel: LegAccel<S>,
    load: LegLoad<S>,
    /// `f_w w + f_y y`, F0.
    normal: Vec3<S>,
}

/// The Khalil-Guegan inverse dynamic model of `geometry` at `input`.
///
/// Per leg: its joint coordinates, rates and accelerations, and the load of
/// its own motion, whose components normal to the leg the U joint fixes. The
/// six axial forces `f_u` then balance the platform (moments about `p`);
/// `tau = H3 + f_u`.
pub fn idm<S: Scalar>(geometry: &Geometry, input: &IdmIn<S>) -> IdmOut<S> {
    let robot = Robot::new(geometry);
    let motion = &input.motion;
    let (a, alpha) = (input.acceleration, input.angular_acceleration);

    let legs: [LegIdm<S>; 6] = std::array::from_fn(|i| {
        let leg = &robot.legs[i];
        let pose = LegPose::new(leg, motion.position, &motion.rotation);
        let rates = LegRates::new(&pose, motion.velocity, motion.angular_velocity);
        let a_b = add(add(a, cross(alpha, pose.r)), rates.centripetal);
        let accel = LegAccel::new(&pose, &rates, a_b);
        let load = LegLoad::new(leg, &pose, &rates, &accel, robot.gravity);
        let normal = load.normal_force(&pose);
        LegIdm {
            pose,
            rates,
            accel,
            load,
            normal,
        }
    });

    // Platform balance about p: Σ f_u [u; r×u] = wrench − Σ [f⊥; r×f⊥],
    // its moment rows over the platform radius ρ: the matrix whose rcond
    // `limits::PLATFORM_MIN_RCOND` bounds. The moment arms r/ρ = R (b/ρ)
    // are computed from constants folded over ρ, so that no product in the
    // solve carries a factor 1/ρ of its own.
    let per_radius = 1.0 / limits::platform_radius(geometry);
    let arms: [Vec3<S>; 6] = std::array::from_fn(|i| {
        let b = geometry.legs[i].platform.map(|x| x * per_radius);
        rotate_k(&motion.rotation, b)
    });
    let moment = robot.platform.moment(motion);
    let wrench = robot.platform.wrench(motion, moment, Some((a, alpha)));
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
        let [ux, uy, uz] = legs[i].pose.u;
        let [mx, my, mz] = cross(arms[i], legs[i].pose.u);
        [ux, uy, uz, mx, my, mz]
    });
    let (axial, conditioning) = qr_solve(columns, rhs);

    IdmOut {
        forces: std::array::from_fn(|i| legs[i].load.axial + axial[i]),
        joint_positions: std::array::from_fn(|i| legs[i].pose.joint_positions(&robot.legs[i])),
        joint_velocities: legs.each_ref().map(|leg| leg.rates.qd),
        joint_accelerations: legs.each_ref().map(|leg| leg.accel.qdd),
        spherical_forces: std::array::from_fn(|i| {
            add(legs[i].normal, legs[i].pose.u.map(|x| x * axial[i]))
        }),
        checks: Checks {
            leg_lengths: legs.each_ref().map(|leg| leg.pose.length),
            u_joint_sines: legs.each_ref().map(|leg| leg.pose.sine),
            conditioning,
        },
    }
}
