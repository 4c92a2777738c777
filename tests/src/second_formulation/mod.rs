//! A second, independent formulation of the IDM and DDM: virtual work with
//! exact accelerations by forward-mode automatic differentiation.
//!
//! # How it works
//!
//! - [`velocity`]: one map from the platform's pose and twist to the velocity
//!   of every body (platform, and each leg's base body and rod) and to the
//!   leg joint rates. For a U-P-S leg the cylinder's angular velocity is
//!   taken from the U joint's constraint itself: `ω_c × u = u̇` has the
//!   solutions `u × u̇ + λ u`, and the U joint picks the one in the plane of
//!   its axes `s` and `w`.
//! - [`chain_leg`]: a RUS or PUS leg (legs.md) in the same map. Its actuated
//!   `q1` is legs.md's root of the closure `|B − C(q1)| = ℓ` on the leg's
//!   branch; `q̇1` comes from that closure differentiated,
//!   `n·(v_B − q̇1 ∂C/∂q1) = 0`; the rod's angular velocity from `ω_r × n = ṅ`
//!   with, relative to the crank (turning about `s`) or the slider (only
//!   translating), no component off the plane of the U joint's axes `a`, `w`.
//!   The crank's and the slider's velocities follow from `q̇1`.
//! - Accelerations (of the centres of mass, angular, and of the joints) are
//!   that same map differentiated in time along the motion by dual numbers
//!   ([`crate::dual`]): pose flowing with the twist, twist with the
//!   acceleration. No acceleration formula is written anywhere.
//! - [`dynamics`]: each body's wrench `(m (a_G − g), I ω̇ + ω × I ω)` and each
//!   joint's friction and rotor effort (the actuator's on the actuated
//!   joint, the U joint's viscous friction on the two passive ones); their
//!   virtual power for the six unit virtual twists is the generalized force
//!   `Q` conjugate to the twist. The actuators' power on a virtual twist is
//!   `τ · (J ẋ)`, with `J` the map of the twist to the six actuated rates
//!   (the same velocity map at the unit twists), so the IDM is the one solve
//!   `Jᵀ τ = Q`.
//! - The DDM: `Q` is affine in the platform acceleration `ẍ`, so seven
//!   evaluations give its matrix `M` and offset `Q(0)`, and `M ẍ = Jᵀ τ − Q(0)`.
//! - Spherical forces: each leg's own equilibrium as a serial chain
//!   ([`leg_chain`]: U-P, R-U or P-U), `J_Bᵀ f = τ e_act − H`, where the
//!   leg's partial velocities come from its forward kinematics in its joint
//!   coordinates (differentiated by duals), not from the twist map.
//! - Refusals: the checks of [`hexgen::limits`] with the measures each leg
//!   kind defines (a U-P-S leg's length and U-joint sine; a RUS or PUS leg's
//!   reach, `q1`, U-joint sine and `|n·(s × e_c)|` or `|n·s|`), then the
//!   platform's rows `[l, (R b) × l]` or the mass matrix's pivots.
//!
//! # Why it is independent of `method.md`
//!
//! It shares the conventions of `geometry.md` and `legs.md` and nothing of
//! the method's organisation: no leg joint-rate or acceleration formulas
//! (`q̇1 = u̇·w/|n|`, a chain leg's inverse Jacobian, `X`, `ω̇_c`, ...), no
//! per-leg `H`, `f_w`, `f_y` followed by a 6x6 solve for the axial forces, no
//! Newton-Euler recursion, no assembly of `A_R` from the legs' 3x3 inertia
//! matrices. A mistake in those formulas, or in an implementation of them,
//! does not reappear here.

mod chain_leg;
mod dynamics;
mod leg_chain;
mod velocity;

pub use leg_chain::{partials, placement};
pub use velocity::{BodyVelocity, LegVelocity, Pose, Twist, Velocities, along_curve, velocities};

use hexgen::geometry::LegKind;
use hexgen::limits::{Check, Coordinate};
use hexgen::state::{
    DdmInput, DdmOutput, IdmInput, IdmOutput, PlatformAcceleration, PlatformState,
};
use hexgen::{Engine, Geometry, ModelError, limits};
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

use crate::vector::{cross, mat_vec};
use dynamics::{Efforts, Motion, efforts, motion};

/// The second formulation, for one geometry.
pub struct SecondFormulation {
    geometry: Geometry,
}

/// What one pose and twist give before any acceleration is known.
struct Configuration {
    pose: Pose<f64>,
    twist: Twist<f64>,
    /// The velocity map at each unit virtual twist `e_k`.
    basis: [Velocities<f64>; 6],
    /// `J`: row i maps the twist to leg i's actuated rate.
    jacobian: Matrix6<f64>,
}

impl SecondFormulation {
    pub fn new(geometry: Geometry) -> Self {
        SecondFormulation { geometry }
    }

    /// Checks every input number (the state's, then `rest`'s) and the
    /// rotation, then evaluates what the pose and twist alone decide.
    fn configure(
        &self,
        state: &PlatformState,
        rest: &[(&'static str, &[f64])],
    ) -> Result<Configuration, ModelError> {
        finite("position", &state.position)?;
        finite("rotation", state.rotation.as_flattened())?;
        finite("velocity", &state.velocity)?;
        finite("angular_velocity", &state.angular_velocity)?;
        for (what, values) in rest {
            finite(what, values)?;
        }
        limits::check_rotation(&state.rotation)?;
        let pose = Pose {
            position: state.position,
            rotation: state.rotation,
        };
        let twist = Twist {
            linear: state.velocity,
            angular: state.angular_velocity,
        };
        let basis = std::array::from_fn(|k| {
            let unit =
                |offset: usize| std::array::from_fn(|j| if j + offset == k { 1.0 } else { 0.0 });
            velocities(
                &self.geometry,
                &pose,
                &Twist {
                    linear: unit(0),
                    angular: unit(3),
                },
            )
        });
        let jacobian =
            Matrix6::from_fn(|i, k| basis[k].legs[i].rates[self.geometry.legs[i].kind.actuated()]);
        Ok(Configuration {
            pose,
            twist,
            basis,
            jacobian,
        })
    }

    /// Every engine's checks, in [`limits::verdict`]'s terms: each leg's
    /// (a U-P-S leg's length and U-joint sine; a RUS or PUS leg's reach,
    /// actuated coordinate, U-joint sine and transmission), then the
    /// model's `conditioning`.
    fn verdict(
        &self,
        config: &Configuration,
        conditioning: (Check, f64),
    ) -> Result<(), ModelError> {
        let at_pose = velocities(&self.geometry, &config.pose, &config.twist);
        let mut checks = Vec::new();
        for (leg, (spec, at)) in self.geometry.legs.iter().zip(&at_pose.legs).enumerate() {
            let (coordinate, own) = match spec.kind {
                LegKind::Ups => (Coordinate::Length, None),
                LegKind::Rus(_) => (Coordinate::Angle, Some(Check::Crank { leg })),
                LegKind::Pus(_) => (Coordinate::Length, Some(Check::Rail { leg })),
            };
            let stroke = Check::Stroke {
                leg,
                stroke: spec.actuator.stroke,
                coordinate,
            };
            if own.is_some() {
                checks.push((Check::Reach { leg }, at.reach));
            }
            checks.push((stroke, at.positions[spec.kind.actuated()]));
            checks.push((Check::UJoint { leg }, at.u_joint_sine));
            if let Some(own) = own {
                checks.push((own, at.transmission.abs()));
            }
        }
        checks.push(conditioning);
        limits::verdict(&checks)
    }

    /// The platform's 6x6 check: leg i's column `[l_i, (R b_i) × l_i]` with
    /// `l_i` the line of its actuator's force (`u`, or the rod's `n`).
    fn platform_rcond(&self, config: &Configuration) -> f64 {
        let at_pose = velocities(&self.geometry, &config.pose, &config.twist);
        let columns = std::array::from_fn(|i| {
            let line = at_pose.legs[i].line;
            let arm = mat_vec(&config.pose.rotation, self.geometry.legs[i].platform);
            let moment = cross(arm, line);
            std::array::from_fn(|k| if k < 3 { line[k] } else { moment[k - 3] })
        });
        limits::platform_rcond(&columns, limits::platform_radius(&self.geometry))
    }

    /// The motion at acceleration `ẍ = [a; α]`, its efforts, and `Q`.
    fn generalized_force(
        &self,
        config: &Configuration,
        accel: &[f64; 6],
    ) -> (Motion, Efforts, Vector6<f64>) {
        let accel = Twist {
            linear: [accel[0], accel[1], accel[2]],
            angular: [accel[3], accel[4], accel[5]],
        };
        let motion = motion(&self.geometry, &config.pose, &config.twist, &accel);
        let efforts = efforts(&self.geometry, &config.pose, &motion);
        let force = Vector6::from_fn(|k, _| efforts.virtual_power(&config.basis[k]));
        (motion, efforts, force)
    }

    /// Leg `i`'s force on the platform at `B`, from the leg's own equilibrium.
    fn spherical_force(
        &self,
        leg: usize,
        motion: &Motion,
        efforts: &Efforts,
        tau: f64,
    ) -> [f64; 3] {
        let spec = &self.geometry.legs[leg];
        let partials = partials(spec, motion.velocities.legs[leg].positions);
        let e = &efforts.legs[leg];
        let needed = Vector3::from_fn(|j, _| {
            e.base_body.power(&partials.base_body[j]) + e.rod.power(&partials.rod[j]) + e.joints[j]
        });
        // The platform pushes the rod with −f at B: Σ_j q̇_j (Γ_j − ∂B/∂q_j · f) = Σ_j q̇_j H_j,
        // with Γ the actuator's τ on its joint and nothing on the passive ones.
        let tip_t = Matrix3::from_fn(|j, k| partials.tip[j][k]);
        let actuated = Vector3::from_fn(|j, _| if j == spec.kind.actuated() { tau } else { 0.0 });
        let rhs = actuated - needed;
        let f = tip_t
            .lu()
            .solve(&rhs)
            .unwrap_or(Vector3::from_element(f64::NAN));
        [f[0], f[1], f[2]]
    }
}

fn finite(what: &'static str, values: &[f64]) -> Result<(), ModelError> {
    if values.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(ModelError::NonFinite { what })
    }
}

fn finite_result(values: &[f64]) -> Result<(), ModelError> {
    if values.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(ModelError::NonFiniteResult)
    }
}

fn joint(motion: &Velocities<f64>, pick: impl Fn(&LegVelocity<f64>) -> [f64; 3]) -> [[f64; 3]; 6] {
    motion.legs.each_ref().map(pick)
}

impl Engine for SecondFormulation {
    fn idm(&self, input: &IdmInput) -> Result<IdmOutput, ModelError> {
        let config = self.configure(
            &input.state,
            &[
                ("acceleration", &input.accel.acceleration),
                ("angular_acceleration", &input.accel.angular_acceleration),
            ],
        )?;
        let rcond = self.platform_rcond(&config);
        self.verdict(&config, (Check::Platform, rcond))?;

        let a = &input.accel;
        let accel = [
            a.acceleration[0],
            a.acceleration[1],
            a.acceleration[2],
            a.angular_acceleration[0],
            a.angular_acceleration[1],
            a.angular_acceleration[2],
        ];
        let (motion, efforts, force) = self.generalized_force(&config, &accel);
        let tau = config
            .jacobian
            .transpose()
            .lu()
            .solve(&force)
            .ok_or(ModelError::PlatformSingular { rcond })?;
        let forces: [f64; 6] = std::array::from_fn(|i| tau[i]);
        let spherical_forces =
            std::array::from_fn(|i| self.spherical_force(i, &motion, &efforts, forces[i]));
        let output = IdmOutput {
            forces,
            joint_positions: joint(&motion.velocities, |l| l.positions),
            joint_velocities: joint(&motion.velocities, |l| l.rates),
            joint_accelerations: joint(&motion.accelerations, |l| l.rates),
            spherical_forces,
        };
        finite_result(&output.forces)?;
        finite_result(output.joint_accelerations.as_flattened())?;
        finite_result(output.spherical_forces.as_flattened())?;
        Ok(output)
    }

    fn ddm(&self, input: &DdmInput) -> Result<DdmOutput, ModelError> {
        let config = self.configure(&input.state, &[("forces", &input.forces)])?;
        let (_, _, offset) = self.generalized_force(&config, &[0.0; 6]);
        // Column k is the response to a unit acceleration: ρ (the robot's
        // own length) per s² along a translation, 1 rad/s² about an axis, so
        // that the difference loses the same digits in any units.
        let radius = limits::platform_radius(&self.geometry);
        let mut mass = Matrix6::zeros();
        for k in 0..6 {
            let size = if k < 3 { radius } else { 1.0 };
            let unit = std::array::from_fn(|j| if j == k { size } else { 0.0 });
            let response = self.generalized_force(&config, &unit).2 - offset;
            mass.set_column(k, &(response / size));
        }
        // M is the mass matrix in twist coordinates: symmetric positive definite.
        let symmetric = (mass + mass.transpose()) * 0.5;
        // Each pivot over its own diagonal entry (limits::DDM_MIN_PIVOT).
        let diagonal = symmetric.diagonal();
        let pivot = symmetric
            .cholesky()
            .map(|c| {
                let l = c.l().diagonal();
                (0..6).fold(f64::INFINITY, |m, k| m.min(l[k] * l[k] / diagonal[k]))
            })
            .unwrap_or(0.0);
        self.verdict(&config, (Check::MassMatrix, pivot))?;

        let tau = Vector6::from_column_slice(&input.forces);
        let rhs = config.jacobian.transpose() * tau - offset;
        let x = mass
            .lu()
            .solve(&rhs)
            .ok_or(ModelError::MassMatrixSingular)?;
        let accel: [f64; 6] = std::array::from_fn(|k| x[k]);
        finite_result(&accel)?;
        let (motion, _, _) = self.generalized_force(&config, &accel);
        let output = DdmOutput {
            accel: PlatformAcceleration {
                acceleration: [accel[0], accel[1], accel[2]],
                angular_acceleration: [accel[3], accel[4], accel[5]],
            },
            joint_accelerations: joint(&motion.accelerations, |l| l.rates),
        };
        finite_result(output.joint_accelerations.as_flattened())?;
        Ok(output)
    }
}
