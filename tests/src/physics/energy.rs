//! The robot's mechanical energy, from the platform's pose and twist only.
//!
//! Written afresh with nalgebra (not with the second formulation's code):
//! the legs' rates by geometry.md and method.md's first-order kinematics,
//! a RUS or PUS leg's by [`super::chain`].

use hexgen::Geometry;
use hexgen::geometry::{Body, LegKind};
use hexgen::state::PlatformState;
use nalgebra::{Matrix3, Vector3};

/// Kinetic plus potential energy, and the leg joint rates they imply.
#[derive(Clone, Copy, Debug)]
pub struct Energy {
    /// Every body's `½ m v_G² + ½ ωᵀ I ω`, plus each rotor's `½ ia q̇a²`
    /// (`q̇a` the actuated rate).
    pub kinetic: f64,
    /// Every body's `−m g · G`.
    pub potential: f64,
    /// Per leg `[q̇1, q̇2, q̇3]` (the actuated one `q̇3` for a U-P-S leg,
    /// `q̇1` for a RUS or PUS leg).
    pub rates: [[f64; 3]; 6],
}

impl Energy {
    pub fn total(&self) -> f64 {
        self.kinetic + self.potential
    }
}

fn matrix(m: &[[f64; 3]; 3]) -> Matrix3<f64> {
    Matrix3::from_fn(|i, j| m[i][j])
}

/// One body with axes `frame` (columns in F0): its centre of mass at
/// `origin + frame c`, moving with the origin's velocity and turning at `omega`.
fn body(
    spec: &Body,
    gravity: &Vector3<f64>,
    origin: Vector3<f64>,
    origin_velocity: Vector3<f64>,
    frame: &Matrix3<f64>,
    omega: Vector3<f64>,
) -> (f64, f64) {
    let arm = frame * Vector3::from(spec.com);
    let com = origin + arm;
    let com_velocity = origin_velocity + omega.cross(&arm);
    let inertia = frame * matrix(&spec.inertia) * frame.transpose();
    let kinetic =
        0.5 * spec.mass * com_velocity.norm_squared() + 0.5 * omega.dot(&(inertia * omega));
    (kinetic, -spec.mass * gravity.dot(&com))
}

pub fn energy(geometry: &Geometry, state: &PlatformState) -> Energy {
    let g = Vector3::from(geometry.gravity);
    let rot = matrix(&state.rotation);
    let p = Vector3::from(state.position);
    let v = Vector3::from(state.velocity);
    let omega = Vector3::from(state.angular_velocity);
    let (mut kinetic, mut potential) = body(&geometry.platform, &g, p, v, &rot, omega);
    let mut rates = [[0.0; 3]; 6];
    for (leg, rate) in geometry.legs.iter().zip(&mut rates) {
        if !matches!(leg.kind, LegKind::Ups) {
            let r = rot * Vector3::from(leg.platform);
            let chain = super::chain::motion(leg, &(p + r), &(v + omega.cross(&r)));
            for m in &chain.bodies {
                let (k, u) = body(&m.body, &g, m.origin, m.origin_velocity, &m.frame, m.omega);
                kinetic += k;
                potential += u;
            }
            let qd1 = chain.rates[0];
            kinetic += 0.5 * leg.actuator.inertia * qd1 * qd1;
            *rate = chain.rates;
            continue;
        }
        let a = Vector3::from(leg.base);
        let s = Vector3::from(leg.u_axis);
        let r = rot * Vector3::from(leg.platform);
        let tip = p + r;
        let l = tip - a;
        let length = l.norm();
        let u = l / length;
        let n = s.cross(&u);
        let w = n / n.norm();
        let y = u.cross(&w);
        let tip_velocity = v + omega.cross(&r);
        let q3 = u.dot(&tip_velocity);
        let u_dot = (tip_velocity - q3 * u) / length;
        let q1 = u_dot.dot(&w) / n.norm();
        let q2 = -u_dot.dot(&y);
        let leg_omega = q1 * s + q2 * w;
        let frame = Matrix3::from_columns(&[w, y, u]);
        let (kc, pc) = body(&leg.cylinder, &g, a, Vector3::zeros(), &frame, leg_omega);
        let (kr, pr) = body(&leg.rod, &g, tip, tip_velocity, &frame, leg_omega);
        kinetic += kc + kr + 0.5 * leg.actuator.inertia * q3 * q3;
        potential += pc + pr;
        *rate = [q1, q2, q3];
    }
    Energy {
        kinetic,
        potential,
        rates,
    }
}
