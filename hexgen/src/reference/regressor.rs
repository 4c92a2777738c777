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
//! `inertia · q̈3 + viscous · q̇3 + coulomb · sign(q̇3)` to the actuator and
//! `viscous_k · q̇k` to the U joint's `q1`, `q2`. Every step after the
//! kinematics is linear in χ, so the kinematics ([`Motion`]) are computed
//! once per state and [`Motion::forces`] is cheap; the regressor's column
//! `j` is the forces of the unit parameter vector `e_j`. Nothing here is
//! shared with the symbolic model; the tests hold `W χ_file` to the
//! reference's own IDM, written in the file's form.

use nalgebra::{DMatrix, LU, Matrix3, U6, Vector3, Vector6};

use super::idm::{axial_wrenches, platform_rcond};
use super::leg::{self, LegRates};
use super::placed::Placed;
use super::{Reference, lift3, lower};
use crate::limits::{self, Check, ModelError};
use crate::parameters::{COUNT, Inertial, Standard};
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

/// One leg's motion at one state.
struct LegMotion {
    s: Vector3<f64>,
    w: Vector3<f64>,
    y: Vector3<f64>,
    u: Vector3<f64>,
    r: Vector3<f64>,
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
        // The regressor knows the U-P-S leg's bodies only (identify.md's
        // standard parameters are theirs).
        let mut ups = Vec::with_capacity(6);
        for leg in &pose.legs {
            match leg {
                Placed::Ups(p) => ups.push(p),
                Placed::Chain(_) => {
                    return Err(ModelError::NotSupported {
                        model: "the regressor of a RUS or PUS leg",
                    });
                }
            }
        }
        let legs = std::array::from_fn(|i| {
            let p = ups[i];
            let rates = LegRates::new(p, &velocity, &omega);
            let qdd = leg::joint_accelerations(p, &rates, &omega, &acceleration, &alpha);
            let tip = leg::tip_acceleration(p, &rates, &qdd);
            // ω̇_c = q̈1 s + q̈2 w + q̇1 q̇2 (s × w): w turns with q̇1 s.
            let omega_dot = p.s * qdd.x + p.w * qdd.y + p.s.cross(&p.w) * (rates.qd.x * rates.qd.y);
            LegMotion {
                s: p.s,
                w: p.w,
                y: p.y,
                u: p.u,
                r: p.r,
                length: p.length,
                sine: p.sine,
                frame: p.frame(),
                qd: rates.qd,
                qdd,
                omega: rates.omega,
                omega_dot,
                tip,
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

impl Motion {
    /// The six actuator forces with `parameters`.
    pub fn forces(&self, parameters: &Standard) -> Result<[f64; 6], ModelError> {
        let mut axial_joint = [0.0; 6];
        let mut normal_wrench = Vector6::zeros();
        for (i, (m, p)) in self.legs.iter().zip(&parameters.legs).enumerate() {
            // A leg without parameters adds nothing (most of W's columns).
            let zero = Vector3::zeros();
            if p.cylinder.0 == [0.0; 10] && p.rod.0 == [0.0; 10] && p.friction == [0.0; 5] {
                continue;
            }
            let (_, n_c) = wrench(
                &p.cylinder,
                &m.frame,
                &zero,
                &m.omega,
                &m.omega_dot,
                &self.gravity,
            );
            let (f_r, n_r) = wrench(
                &p.rod,
                &m.frame,
                &m.tip,
                &m.omega,
                &m.omega_dot,
                &self.gravity,
            );
            // The cylinder's origin is A; the rod's is B = A + ℓ u.
            let moment_about_base = n_c + n_r + (m.u * m.length).cross(&f_r);
            let [inertia, viscous, coulomb, f1, f2] = p.friction;
            let h1 = m.s.dot(&moment_about_base) + f1 * m.qd.x;
            let h2 = m.w.dot(&moment_about_base) + f2 * m.qd.y;
            axial_joint[i] =
                m.u.dot(&f_r) + inertia * m.qdd.z + viscous * m.qd.z + coulomb * sign(m.qd.z);
            // Passive U joint: Γ1 = Γ2 = 0 fixes the force's normal part.
            let normal = m.w * (-h1 / (m.length * m.sine)) + m.y * (h2 / m.length);
            let moment = m.r.cross(&normal);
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
        let forces: [f64; 6] = std::array::from_fn(|i| axial_joint[i] + axial[i]);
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
