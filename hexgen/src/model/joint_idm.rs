//! The joint-space IDM: the forward kinematics' rate maps at a pose, then the IDM there, as one graph.
//!
//! A controller on actuator sensors runs `fk` to the pose, then needs the
//! platform's twist and acceleration ([`FkRates`]) and the IDM at them. As
//! one model the two are expanded into one graph, so what they compute
//! alike is computed once: the legs' geometry at the pose, the moment arms,
//! and the QR of the IDM's matrix of lines, which the rate maps solve with
//! too (`model::fk`).

use super::fk::fk_rates;
use super::idm::idm;
use super::{Answer, FkRates, Model, Scalar};
use crate::engine::Engine;
use crate::geometry::Geometry;
use crate::limits::ModelError;
use crate::numbers::Number;
use crate::state::{FkRatesInput, IdmInput, JointIdmInput, JointIdmOutput, PlatformState};

/// The joint-space IDM, as [`Model`] describes it.
pub struct JointIdm;

impl Model for JointIdm {
    const NAME: &'static str = "joint_idm";
    const TYPES: &'static str = "JointIdm";
    const SUMMARY: &'static str = "The joint-space inverse dynamic model: the platform's twist and acceleration from the actuators' rates and accelerations at the pose `fk` found, and the IDM there.";
    type Input<T: Number> = JointIdmInput<T>;
    type Output<T: Number> = JointIdmOutput<T>;

    /// The engine's rate maps, then its IDM.
    fn on(
        engine: &dyn Engine,
        geometry: &Geometry,
        input: &JointIdmInput,
    ) -> Result<JointIdmOutput, ModelError> {
        let rates = FkRates::on(engine, geometry, &rates_input(input))?;
        let idm = engine.idm(&IdmInput {
            state: PlatformState {
                position: input.position,
                rotation: input.rotation,
                velocity: rates.velocity,
                angular_velocity: rates.angular_velocity,
            },
            accel: rates.accel,
        })?;
        Ok(JointIdmOutput {
            velocity: rates.velocity,
            angular_velocity: rates.angular_velocity,
            accel: rates.accel,
            forces: idm.forces,
            joint_positions: idm.joint_positions,
            joint_velocities: idm.joint_velocities,
            joint_accelerations: idm.joint_accelerations,
            spherical_forces: idm.spherical_forces,
        })
    }

    fn equations<S: Scalar + Number>(
        geometry: &Geometry,
        input: &JointIdmInput<S>,
    ) -> Answer<JointIdmOutput<S>, S> {
        joint_idm(geometry, input)
    }
}

fn rates_input<S: Copy>(input: &JointIdmInput<S>) -> FkRatesInput<S> {
    FkRatesInput {
        position: input.position,
        rotation: input.rotation,
        actuator_rates: input.actuator_rates,
        actuator_accelerations: input.actuator_accelerations,
    }
}

/// [`fk_rates`] at the pose, then [`idm`] at the motion it gives. Checked:
/// the IDM's checks in its order (the legs, then the platform), which hold
/// the rate maps' (each RUS or PUS leg's own singularity, the conditioning
/// of the same matrix of lines).
pub fn joint_idm<S: Scalar>(
    geometry: &Geometry,
    input: &JointIdmInput<S>,
) -> Answer<JointIdmOutput<S>, S> {
    let rates = fk_rates(geometry, &rates_input(input));
    let motion = rates.output;
    let dynamics = idm(
        geometry,
        &IdmInput {
            state: PlatformState {
                position: input.position,
                rotation: input.rotation,
                velocity: motion.velocity,
                angular_velocity: motion.angular_velocity,
            },
            accel: motion.accel,
        },
    );
    let out = dynamics.output;
    // The rate maps' checks are the IDM's own measures (the same nodes).
    let checks = dynamics.checks;
    Answer {
        output: JointIdmOutput {
            velocity: motion.velocity,
            angular_velocity: motion.angular_velocity,
            accel: motion.accel,
            forces: out.forces,
            joint_positions: out.joint_positions,
            joint_velocities: out.joint_velocities,
            joint_accelerations: out.joint_accelerations,
            spherical_forces: out.spherical_forces,
        },
        checks,
    }
}
