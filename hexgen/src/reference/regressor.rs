//! The IDM's forces as a linear function of the standard parameters: `Γ = W(X, v, v̇) χ`.
//!
//! The same Khalil-Guegan steps as [`idm`](super::idm), with each body's
//! inertia given by its standard parameters (`J_O`, `MS`, `M` about its
//! frame's origin) instead of its mass, centre of mass and inertia about the
//! centre of mass. A body whose origin `O` accelerates by `a_O` and turns
//! with `ω`, `ω̇` needs
//!
//! ```text
//! F   = M (a_O − g) + ω̇ × MS + ω × (ω × MS)
//! N_O = J_O ω̇ + ω × (J_O ω) + MS × (a_O − g)
//! ```
//!
//! (moment about `O`, every vector in F0), and friction adds
//! `inertia · q̈ + viscous · q̇ + coulomb · sign(q̇)` to the actuated joint
//! and `viscous_k · q̇k` to the U joint's two (`q3`; `q1`, `q2` of a U-P-S
//! leg, `q1`; `q2`, `q3` of a RUS or PUS leg). A U-P-S leg's two bodies
//! turn together about `A`; a RUS or PUS leg's crank or slider and rod
//! give their joint forces `H = Σ J_vOᵀ F + J_ωᵀ N_O` over their origins'
//! partial velocities, and the chain's own equilibrium
//! ([`ChainPose::normal_force`]) turns `H` into the force on the platform
//! normal to the rod and the actuator's offset. Every step after the
//! kinematics is linear in χ, so the kinematics ([`Motion`]) are computed
//! once per state and [`Motion::forces`] is cheap; the regressor's column
//! `j` is the forces of the unit parameter vector `e_j`. Nothing here is
//! shared with the symbolic model; the tests hold `W χ_file` to the
//! reference's own IDM, written in the file's form.

use nalgebra::{DMatrix, LU, Matrix3, U6, Vector3, Vector6};

use super::chain::{BodyMotion, ChainPose};
use super::idm::{axial_wrenches, platform_rcond};
use super::leg::{self, LegRates};
use super::placed::Placed;
use super::{Reference, lift3, lower};
use crate::limits::{self, Check, ModelError};
use crate::parameters::{COUNT, Inertial, LegParameters, Standard};
use crate::state::{self, IdmInput};

/// `sign(x)` with `sign(0) = 0` (`geometry.md`'s Coulomb friction).
fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// `(F, N_O)` of a body with parameters `body` in the axes `frame`
/// (exactly zero for a body with none, whatever the motion).
fn wrench(
    body: &Inertial,
    frame: &Matrix3<f64>,
    origin_acceleration: &Vector3<f64>,
    omega: &Vector3<f64>,
    omega_dot: &Vector3<f64>,
    gravity: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    if body.0 == [0.0; 10] {
        return (Vector3::zeros(), Vector3::zeros());
    }
    let ms = frame * body.first_moment();
    let j = frame * body.tensor() * frame.transpose();
    let a = origin_acceleration - gravity;
    let force = a * body.mass() + omega_dot.cross(&ms) + omega.cross(&omega.cross(&ms));
    let moment = j * omega_dot + omega.cross(&(j * omega)) + ms.cross(&a);
    (force, moment)
}

/// One U-P-S leg's motion at one state.
struct UpsMotion {
    s: Vector3<f64>,
    w: Vector3<f64>,
    y: Vector3<f64>,
    u: Vector3<f64>,
    length: f64,
    sine: f64,
    /// `[w, y, u]`.
    frame: Matrix3<f64>,
    qd: Vector3<f64>,
    qdd: Vector3<f64>,
    /// `ω_c`, `ω̇_c` of cylinder and rod.
    omega: Vector3<f64>,
    omega_dot: Vector3<f64>,
    /// `a_B`.
    tip: Vector3<f64>,
}

/// One RUS or PUS leg's motion at one state: its pose (for the passive
/// joints' equilibrium) and its two bodies' motion.
struct ChainMotion {
    pose: ChainPose<f64>,
    qd: Vector3<f64>,
    qdd: Vector3<f64>,
    bodies: [BodyMotion<f64>; 2],
}

/// One leg's motion, and `r = R b` (a chain leg's pose has its own).
// Six of them per state, made once: a chain leg's size costs nothing.
#[allow(clippy::large_enum_variant)]
enum LegMotion {
    Ups(UpsMotion, Vector3<f64>),
    Chain(ChainMotion),
}

/// The kinematics of one checked state: everything of the IDM that does not
/// depend on the parameters.
pub struct Motion {
    legs: [LegMotion; 6],
    rotation: Matrix3<f64>,
    omega: Vector3<f64>,
    acceleration: Vector3<f64>,
    alpha: Vector3<f64>,
    gravity: Vector3<f64>,
    radius: f64,
    lu: LU<f64, U6, U6>,
    rcond: f64,
}

impl Reference {
    /// The kinematics of `input`, after the IDM's own checks in its order
    /// (finite input, rotation, strokes and U joints, the platform).
    pub fn motion(&self, input: &IdmInput) -> Result<Motion, ModelError> {
        state::check_finite_input(input)?;
        let pose = self.legs::<f64>(&input.state)?;
        let geometry = &self.geometry;
        let radius = limits::platform_radius(geometry);
        let matrix = axial_wrenches(&pose.legs, radius);
        let rcond = lower(platform_rcond(&matrix));
        limits::verdict(&[(Check::Platform, rcond)])?;
        let velocity = lift3(input.state.velocity);
        let omega = lift3(input.state.angular_velocity);
        let acceleration = lift3(input.accel.acceleration);
        let alpha = lift3(input.accel.angular_acceleration);
        let legs = pose.legs.each_ref().map(|placed| match placed {
            Placed::Ups(p) => {
                let rates = LegRates::new(p, &velocity, &omega);
                let qdd = leg::joint_accelerations(p, &rates, &omega, &acceleration, &alpha);
                let tip = leg::tip_acceleration(p, &rates, &qdd);
                // ω̇_c = q̈1 s + q̈2 w + q̇1 q̇2 (s × w): w turns with q̇1 s.
                let omega_dot =
                    p.s * qdd.x + p.w * qdd.y + p.s.cross(&p.w) * (rates.qd.x * rates.qd.y);
                let motion = UpsMotion {
                    s: p.s,
                    w: p.w,
                    y: p.y,
                    u: p.u,
                    length: p.length,
                    sine: p.sine,
                    frame: p.frame(),
                    qd: rates.qd,
                    qdd,
                    omega: rates.omega,
                    omega_dot,
                    tip,
                };
                LegMotion::Ups(motion, p.r)
            }
            Placed::Chain(p) => {
                let r = &p.r;
                let tip_velocity = velocity + omega.cross(r);
                let tip = acceleration + alpha.cross(r) + omega.cross(&omega.cross(r));
                let qd = p.rates(&tip_velocity);
                let qdd = p.accelerations(&qd, &tip);
                LegMotion::Chain(ChainMotion {
                    bodies: p.body_motions(&qd, &qdd),
                    pose: p.clone(),
                    qd,
                    qdd,
                })
            }
        });
        Ok(Motion {
            legs,
            rotation: pose.rotation,
            omega,
            acceleration,
            alpha,
            gravity: lift3(geometry.gravity),
            radius,
            lu: matrix.lu(),
            rcond,
        })
    }

    /// The IDM's actuator forces with the standard parameters `parameters`
    /// in place of the file's.
    pub fn idm_forces_with(
        &self,
        input: &IdmInput,
        parameters: &Standard,
    ) -> Result<[f64; 6], ModelError> {
        self.motion(input)?.forces(parameters)
    }

    /// `W(X, v, v̇)`, 6 x [`COUNT`]: column `j` holds the forces that
    /// standard parameter `j` (in `parameters::names`'s order) contributes
    /// per unit.
    pub fn regressor(&self, input: &IdmInput) -> Result<DMatrix<f64>, ModelError> {
        self.motion(input)?.regressor()
    }
}

impl UpsMotion {
    /// The leg's force on the platform normal to `u`, fixed by its passive
    /// U joint, and the actuator's force but for the force along `u`.
    fn terms(&self, p: &LegParameters, gravity: &Vector3<f64>) -> (Vector3<f64>, f64) {
        let zero = Vector3::zeros();
        let (_, n_c) = wrench(
            &p.first,
            &self.frame,
            &zero,
            &self.omega,
            &self.omega_dot,
            gravity,
        );
        let (f_r, n_r) = wrench(
            &p.rod,
            &self.frame,
            &self.tip,
            &self.omega,
            &self.omega_dot,
            gravity,
        );
        // The cylinder's origin is A; the rod's is B = A + ℓ u.
        let moment_about_base = n_c + n_r + (self.u * self.length).cross(&f_r);
        let [inertia, viscous, coulomb, f1, f2] = p.friction;
        let h1 = self.s.dot(&moment_about_base) + f1 * self.qd.x;
        let h2 = self.w.dot(&moment_about_base) + f2 * self.qd.y;
        let axial_joint = self.u.dot(&f_r)
            + inertia * self.qdd.z
            + viscous * self.qd.z
            + coulomb * sign(self.qd.z);
        // Passive U joint: Γ1 = Γ2 = 0 fixes the force's normal part.
        let normal = self.w * (-h1 / (self.length * self.sine)) + self.y * (h2 / self.length);
        (normal, axial_joint)
    }
}

impl ChainMotion {
    /// The leg's force on the platform normal to `n` and the offset of
    /// `τ = offset + g λ` for the force `λ` along `n`. Each body's
    /// wrench about its origin, by virtual power over its origin's partial
    /// velocities, gives the joint forces `H` that the leg's equilibrium
    /// turns into these.
    fn terms(&self, p: &LegParameters, gravity: &Vector3<f64>) -> (Vector3<f64>, f64) {
        let mut h = Vector3::zeros();
        for (body, m) in [&p.first, &p.rod].into_iter().zip(&self.bodies) {
            let (force, moment) = wrench(
                body,
                &m.frame,
                &m.origin_acceleration,
                &m.omega,
                &m.omega_dot,
                gravity,
            );
            h += m.jv.transpose() * force + m.jw.transpose() * moment;
        }
        let [inertia, viscous, coulomb, f2, f3] = p.friction;
        let (qd, qdd) = (&self.qd, &self.qdd);
        h.x += inertia * qdd.x + viscous * qd.x + coulomb * sign(qd.x);
        h.y += f2 * qd.y;
        h.z += f3 * qd.z;
        let (normal, offset, _) = self.pose.normal_force(&h);
        (normal, offset)
    }
}

impl Motion {
    /// The six actuator forces with `parameters`.
    pub fn forces(&self, parameters: &Standard) -> Result<[f64; 6], ModelError> {
        // Per leg `τ_i = offset_i + g_i λ_i`, `λ_i` its force along its line.
        let mut offset = [0.0; 6];
        let mut normal_wrench = Vector6::zeros();
        for (i, (m, p)) in self.legs.iter().zip(&parameters.legs).enumerate() {
            // A leg without parameters adds nothing (most of W's columns).
            if p.first.0 == [0.0; 10] && p.rod.0 == [0.0; 10] && p.friction == [0.0; 5] {
                continue;
            }
            let (normal, r) = match m {
                LegMotion::Ups(ups, r) => {
                    let (normal, axial_joint) = ups.terms(p, &self.gravity);
                    offset[i] = axial_joint;
                    (normal, r)
                }
                LegMotion::Chain(chain) => {
                    let (normal, own) = chain.terms(p, &self.gravity);
                    offset[i] = own;
                    (normal, &chain.pose.r)
                }
            };
            let moment = r.cross(&normal);
            normal_wrench +=
                Vector6::new(normal.x, normal.y, normal.z, moment.x, moment.y, moment.z);
        }
        let (force, moment) = wrench(
            &parameters.platform,
            &self.rotation,
            &self.acceleration,
            &self.omega,
            &self.alpha,
            &self.gravity,
        );
        let platform = Vector6::new(force.x, force.y, force.z, moment.x, moment.y, moment.z);
        let rhs = Vector6::from_fn(|row, _| {
            let x = platform[row] - normal_wrench[row];
            if row < 3 { x } else { x / self.radius }
        });
        let axial = self
            .lu
            .solve(&rhs)
            .ok_or(ModelError::PlatformSingular { rcond: self.rcond })?;
        let forces: [f64; 6] = std::array::from_fn(|i| match &self.legs[i] {
            LegMotion::Ups(..) => offset[i] + axial[i],
            LegMotion::Chain(chain) => offset[i] + chain.pose.gain() * axial[i],
        });
        if forces.iter().all(|f| f.is_finite()) {
            Ok(forces)
        } else {
            Err(ModelError::NonFiniteResult)
        }
    }

    /// `W` at this state: the forces of each unit parameter.
    pub fn regressor(&self) -> Result<DMatrix<f64>, ModelError> {
        let mut w = DMatrix::zeros(6, COUNT);
        for j in 0..COUNT {
            let column = self.forces(&Standard::unit(j))?;
            for (i, x) in column.iter().enumerate() {
                w[(i, j)] = *x;
            }
        }
        Ok(w)
    }
}
