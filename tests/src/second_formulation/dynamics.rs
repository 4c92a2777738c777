//! Virtual work: each body's inertial wrench, the joints' friction and rotor
//! efforts, and their virtual power for any virtual motion.

use hexgen::Geometry;

use crate::vector::{V3, add, cross, dot, lift_matrix, mat_vec, rotate_inertia, scale, sub};

use super::chain_leg::base_body;
use super::velocity::{BodyVelocity, Pose, Twist, Velocities, along_curve, velocities};

/// The velocities of everything, and their exact time derivatives.
#[derive(Clone, Copy, Debug)]
pub struct Motion {
    pub velocities: Velocities<f64>,
    /// The same quantities differentiated in time: centre-of-mass
    /// accelerations, angular accelerations, joint accelerations.
    pub accelerations: Velocities<f64>,
}

/// Evaluates the velocity map on the duals of [`along_curve`].
pub fn motion(
    geometry: &Geometry,
    pose: &Pose<f64>,
    twist: &Twist<f64>,
    accel: &Twist<f64>,
) -> Motion {
    let (pose, twist) = along_curve(pose, twist, accel);
    let both = velocities(geometry, &pose, &twist);
    Motion {
        velocities: both.map(|x| x.re),
        accelerations: both.map(|x| x.eps),
    }
}

/// `(m (a_G − g), I ω̇ + ω × (I ω))`: what the body needs to move as it does
/// under gravity, as a force at its centre of mass and a moment about it.
#[derive(Clone, Copy, Debug)]
pub struct Wrench {
    pub force: V3<f64>,
    pub moment: V3<f64>,
}

impl Wrench {
    /// Its power on a body velocity.
    pub fn power(&self, velocity: &BodyVelocity<f64>) -> f64 {
        dot(self.force, velocity.com) + dot(self.moment, velocity.angular)
    }
}

/// One leg's needs: its two bodies' wrenches and the efforts its joints
/// spend on friction and on the actuator's rotor, per joint coordinate.
#[derive(Clone, Copy, Debug)]
pub struct LegEfforts {
    /// The cylinder's, the crank's or the slider's.
    pub base_body: Wrench,
    pub rod: Wrench,
    /// Per joint coordinate: `ia q̈ + fv q̇ + fs sign(q̇)` on the actuated
    /// one (q3 of a U-P-S leg, q1 of the others), the U joint's viscous
    /// friction on the two passive ones in order.
    pub joints: V3<f64>,
}

/// Everything the actuators must supply, body by body and joint by joint.
#[derive(Clone, Copy, Debug)]
pub struct Efforts {
    pub platform: Wrench,
    pub legs: [LegEfforts; 6],
}

fn wrench(
    mass: f64,
    inertia: &[[f64; 3]; 3],
    gravity: V3<f64>,
    velocity: &BodyVelocity<f64>,
    accel: &BodyVelocity<f64>,
) -> Wrench {
    let w = velocity.angular;
    Wrench {
        force: scale(mass, sub(accel.com, gravity)),
        moment: add(
            mat_vec(inertia, accel.angular),
            cross(w, mat_vec(inertia, w)),
        ),
    }
}

/// `sign` with `sign(0) = 0` (geometry.md's Coulomb friction).
pub fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

pub fn efforts(geometry: &Geometry, pose: &Pose<f64>, motion: &Motion) -> Efforts {
    let g = geometry.gravity;
    let (v, a) = (&motion.velocities, &motion.accelerations);
    let platform_inertia = rotate_inertia(&pose.rotation, &lift_matrix(geometry.platform.inertia));
    let legs = std::array::from_fn(|i| {
        let (spec, lv, la) = (&geometry.legs[i], &v.legs[i], &a.legs[i]);
        let body = |b: &hexgen::geometry::Body, axes, vel, acc| {
            wrench(b.mass, &rotate_inertia(axes, &b.inertia), g, vel, acc)
        };
        let act = &spec.actuator;
        let actuated = spec.kind.actuated();
        let mut passive = spec.u_joint_viscous.into_iter();
        let joints = std::array::from_fn(|j| {
            let rate = lv.rates[j];
            if j == actuated {
                act.inertia * la.rates[j] + act.viscous * rate + act.coulomb * sign(rate)
            } else {
                passive.next().expect("two passive joints") * rate
            }
        });
        LegEfforts {
            base_body: body(
                base_body(spec),
                &lv.base_frame,
                &lv.base_body,
                &la.base_body,
            ),
            rod: body(&spec.rod, &lv.frame, &lv.rod, &la.rod),
            joints,
        }
    });
    Efforts {
        platform: wrench(
            geometry.platform.mass,
            &platform_inertia,
            g,
            &v.platform,
            &a.platform,
        ),
        legs,
    }
}

impl Efforts {
    /// Their total power on a virtual motion (the velocity map at a virtual
    /// twist): the generalized force conjugate to that twist.
    pub fn virtual_power(&self, virtual_motion: &Velocities<f64>) -> f64 {
        let legs: f64 = self
            .legs
            .iter()
            .zip(&virtual_motion.legs)
            .map(|(e, m)| {
                e.base_body.power(&m.base_body) + e.rod.power(&m.rod) + dot(e.joints, m.rates)
            })
            .sum();
        self.platform.power(&virtual_motion.platform) + legs
    }
}
