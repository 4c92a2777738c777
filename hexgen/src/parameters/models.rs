//! The IDM and the DDM with base parameters in place of the file's: `hexgen eval --parameters`.
//!
//! The forces are `W_b(X, v, v̇) χ_b` (an engine's regressor, the reference's or
//! the symbolic graph's, its base columns). They are affine in the acceleration, `τ = A(X, v) v̇ + c(X, v)`,
//! so the DDM is `v̇ = A⁻¹ (τ − c)` with `c` the forces at zero
//! acceleration and `A`'s columns the forces of each unit acceleration
//! less `c`. It is solved as `Jᵀ A v̇ = Jᵀ (τ − c)`, `J` the actuators'
//! rates per unit twist: `Jᵀ A` is the robot's mass matrix in the twist's
//! coordinates (actuator power is `τ·q̇ = (Jᵀ τ)·v`), symmetric, the one
//! `ddm` factors, so it is refused by `ddm`'s own bound
//! ([`limits::DDM_MIN_PIVOT`]) as the generated `ddm_with_parameters`
//! refuses it (positive definite for any physical robot; an estimate may
//! give one that is not, at some states, and is refused there). The joint
//! coordinates and rates are the kinematics', the same for any parameters;
//! the spherical joints' forces are not determined by base parameters
//! (`identify.md`) and are not given.

use nalgebra::{DMatrix, DVector, Matrix6, Vector6};

use super::Base;
use crate::engine::Engine;
use crate::expand::Interpreted;
use crate::geometry::Geometry;
use crate::limits::{self, ModelError};
use crate::reference::Reference;
use crate::state::{
    DdmInput, DdmOutput, FkInput, FkOutput, IdmInput, IdmOutput, PlatformAcceleration,
};

/// An engine that also gives the regressor `W` at a state (6 x
/// [`COUNT`](super::COUNT)): the reference, or the symbolic graph's
/// interpreter.
pub trait Regressor: Engine {
    fn regressor(&self, input: &IdmInput) -> Result<DMatrix<f64>, ModelError>;
}

impl Regressor for Reference {
    fn regressor(&self, input: &IdmInput) -> Result<DMatrix<f64>, ModelError> {
        Reference::regressor(self, input)
    }
}

impl Regressor for Interpreted {
    fn regressor(&self, input: &IdmInput) -> Result<DMatrix<f64>, ModelError> {
        Interpreted::regressor(self, input)
    }
}

/// A robot's kinematics with base parameters of its own.
pub struct WithParameters {
    engine: Box<dyn Regressor>,
    base: Base,
    values: DVector<f64>,
    /// Per leg, which of its joint rates its actuator's is.
    actuated: [usize; 6],
}

impl WithParameters {
    /// `geometry`'s kinematics with the values `values` of its base
    /// parameters `base`, computed by the reference.
    pub fn new(geometry: &Geometry, base: Base, values: &[f64]) -> WithParameters {
        Self::on(
            Box::new(Reference::new(geometry.clone())),
            geometry,
            base,
            values,
        )
    }

    /// The same, computed by `engine` (its regressor and kinematics), an
    /// engine of `geometry`.
    pub fn on(
        engine: Box<dyn Regressor>,
        geometry: &Geometry,
        base: Base,
        values: &[f64],
    ) -> WithParameters {
        WithParameters {
            engine,
            base,
            values: DVector::from_row_slice(values),
            actuated: std::array::from_fn(|i| geometry.legs[i].kind.actuated()),
        }
    }

    /// `W_b χ_b` at `input`.
    pub fn forces(&self, input: &IdmInput) -> Result<[f64; 6], ModelError> {
        let w = self.engine.regressor(input)?;
        let tau = self.base.reduce(&w) * &self.values;
        let forces = [0, 1, 2, 3, 4, 5].map(|i| tau[i]);
        if forces.iter().all(|f| f.is_finite()) {
            Ok(forces)
        } else {
            Err(ModelError::NonFiniteResult)
        }
    }

    /// The IDM's answer with these parameters; its `spherical_forces` are
    /// NaN (not determined by base parameters: leave them out).
    pub fn idm(&self, input: &IdmInput) -> Result<IdmOutput, ModelError> {
        let forces = self.forces(input)?;
        let kinematics = self.engine.idm(input)?;
        Ok(IdmOutput {
            forces,
            spherical_forces: [[f64::NAN; 3]; 6],
            ..kinematics
        })
    }

    /// The DDM with these parameters.
    pub fn ddm(&self, input: &DdmInput) -> Result<DdmOutput, ModelError> {
        let at = |accel: [f64; 6]| IdmInput {
            state: input.state,
            accel: PlatformAcceleration {
                acceleration: [accel[0], accel[1], accel[2]],
                angular_acceleration: [accel[3], accel[4], accel[5]],
            },
        };
        let unit = |k: usize| std::array::from_fn(|i| if i == k { 1.0 } else { 0.0 });
        let rest = Vector6::from(self.forces(&at([0.0; 6]))?);
        let mut slope = Matrix6::zeros();
        let mut rates = Matrix6::zeros();
        for k in 0..6 {
            let column = Vector6::from(self.forces(&at(unit(k)))?) - rest;
            slope.set_column(k, &column);
            // The actuators' rates at the unit twist k, at rest otherwise.
            let twist: [f64; 6] = unit(k);
            let moving = IdmInput {
                state: crate::state::PlatformState {
                    velocity: [twist[0], twist[1], twist[2]],
                    angular_velocity: [twist[3], twist[4], twist[5]],
                    ..input.state
                },
                ..at([0.0; 6])
            };
            let joints = self.engine.idm(&moving)?.joint_velocities;
            for (i, leg) in joints.iter().enumerate() {
                rates[(i, k)] = leg[self.actuated[i]];
            }
        }
        let mass = rates.transpose() * slope;
        let mass = (mass + mass.transpose()) * 0.5;
        let (cholesky, ratio) =
            crate::reference::pivots(mass).ok_or(ModelError::MassMatrixSingular)?;
        if ratio < limits::DDM_MIN_PIVOT {
            return Err(ModelError::MassMatrixSingular);
        }
        let accel = cholesky.solve(&(rates.transpose() * (Vector6::from(input.forces) - rest)));
        let accel: [f64; 6] = accel.into();
        let kinematics = self.engine.idm(&at(accel))?;
        let output = DdmOutput {
            accel: at(accel).accel,
            joint_accelerations: kinematics.joint_accelerations,
        };
        crate::state::check_finite_output(&output)?;
        Ok(output)
    }
}

impl Engine for WithParameters {
    fn idm(&self, input: &IdmInput) -> Result<IdmOutput, ModelError> {
        WithParameters::idm(self, input)
    }

    fn ddm(&self, input: &DdmInput) -> Result<DdmOutput, ModelError> {
        WithParameters::ddm(self, input)
    }

    /// The engine's own: the forward kinematics has no dynamic parameters.
    fn fk(&self, input: &FkInput) -> Result<FkOutput, ModelError> {
        self.engine.fk(input)
    }
}
