//! The direct dynamic model: the platform's acceleration from the actuator forces.

use super::leg::{LegAccel, LegLoad, LegPose, LegRates, inertia_at_joint, to_base};
use super::robot::Robot;
use super::solve::ldlt_solve;
use super::vector::{Vec3, add, cross};
use super::{Checks, DdmIn, DdmOut, Scalar};
use crate::geometry::Geometry;

/// The Khalil-Guegan direct dynamic model of `geometry` at `input`.
///
/// Each leg's load is affine in `J q̈ = Qᵀ a_B − J̇ q̇`, with slope its inertia
/// `Λ` at the S joint; at zero platform acceleration it is the load of
/// `a_B = ω × (ω × r)`. So the force of leg i on the platform is
/// `tau u − Q (Λ Qᵀ J_v ẍ + load₀)` and the platform balance about `p` is
/// `(A_p + Σ J_vᵀ Q Λ Qᵀ J_v) ẍ = Σ J_vᵀ (tau u − Q load₀) − h_p`, with
/// `J_v = [1, −r̂]`.
pub fn ddm<S: Scalar>(geometry: &Geometry, input: &DdmIn<S>) -> DdmOut<S> {
    let robot = Robot::new(geometry);
    let motion = &input.motion;

    let moment = robot.platform.moment(motion);
    let mut mass = robot.platform.mass_matrix(motion, moment);
    let mut rhs = [S::constant(0.0); 6];

    let legs: [(LegPose<S>, LegAccel<S>); 6] = std::array::from_fn(|i| {
        let leg = &robot.legs[i];
        let pose = LegPose::new(leg, motion.position, &motion.rotation);
        let rates = LegRates::new(&pose, motion.velocity, motion.angular_velocity);

        // The leg's force on the platform at zero platform acceleration.
        let accel = LegAccel::new(&pose, &rates, rates.centripetal);
        let load = LegLoad::new(leg, &pose, &rates, &accel, robot.gravity);
        let axial = input.forces[i] - load.axial;
        let force = add(load.normal_force(&pose), pose.u.map(|x| x * axial));
        let torque = cross(pose.r, force);
        for k in 0..3 {
            rhs[k] = rhs[k] + force[k];
            rhs[3 + k] = rhs[3 + k] + torque[k];
        }

        add_leg_inertia(
            &mut mass,
            pose.r,
            &to_base(&pose, &inertia_at_joint(leg, &pose)),
        );
        (pose, accel)
    });

    let bias = robot.platform.wrench(motion, moment, None);
    let rhs = std::array::from_fn(|k| rhs[k] - bias[k]);
    let (x, conditioning) = ldlt_solve(&mass, rhs);
    let a = [x[0], x[1], x[2]];
    let alpha = [x[3], x[4], x[5]];
    DdmOut {
        acceleration: a,
        angular_acceleration: alpha,
        // a_B = ω×(ω×r) + (a + α×r): shift the zero-acceleration leg motion.
        joint_accelerations: legs
            .each_ref()
            .map(|(pose, accel)| accel.shifted(pose, add(a, cross(alpha, pose.r)))),
        checks: Checks {
            leg_lengths: legs.each_ref().map(|(pose, _)| pose.length),
            u_joint_sines: legs.each_ref().map(|(pose, _)| pose.sine),
            conditioning,
        },
    }
}

/// `A += J_vᵀ Λ J_v` (upper triangle) for `J_v = [1, −r̂]`:
/// `[[Λ, −Λ r̂], [r̂ Λ, −r̂ Λ r̂]]`, where `−Λ r̂ = (r̂ Λ)ᵀ`.
fn add_leg_inertia<S: Scalar>(a: &mut [[S; 6]; 6], r: Vec3<S>, lambda: &[[S; 3]; 3]) {
    // c[i] = r × (column i of Λ) = column i of r̂ Λ.
    let c: [Vec3<S>; 3] = std::array::from_fn(|i| cross(r, lambda[i]));
    for i in 0..3 {
        for j in i..3 {
            a[i][j] = a[i][j] + lambda[i][j];
        }
        for j in 0..3 {
            a[i][3 + j] = a[i][3 + j] + c[i][j];
        }
    }
    // −r̂ Λ r̂ = (r̂ Λ) r̂ᵀ: row j of r̂ Λ, crossed with r from the left.
    // Only the components k ≥ j of each cross product are needed.
    for j in 0..3 {
        let row = [c[0][j], c[1][j], c[2][j]];
        for k in j..3 {
            let (k1, k2) = ((k + 1) % 3, (k + 2) % 3);
            a[3 + j][3 + k] = a[3 + j][3 + k] + (r[k1] * row[k2] - r[k2] * row[k1]);
        }
    }
}
