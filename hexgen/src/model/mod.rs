//! The Khalil-Guegan equations of one geometry, written once over [`Scalar`].
//!
//! Run with `S = f64` they are a direct numeric model; run with
//! `S = symbolic::Expr` they build the expression graph that the generator
//! emits. The geometry's numbers enter as constants, so every term that is
//! zero for this robot vanishes as the graph is built.
//!
//! [`idm`] and [`ddm`] are built from `leg` (each leg in its own frame:
//! kinematics, Newton-Euler, inertia at the S joint), `platform` (its wrench
//! and mass matrix about `p`) and `solve` (straight-line 6x6 Householder QR and LDLᵀ),
//! over the tiny fixed-size helpers of `vector`.

mod ddm;
mod idm;
mod leg;
mod numbers;
mod platform;
mod robot;
mod scalar;
mod solve;
mod vector;

pub use ddm::ddm;
pub use idm::idm;
pub use numbers::{Numbers, layout};
pub use scalar::Scalar;

use crate::geometry::Geometry;
use crate::limits::{self, ModelError};

/// The platform's pose and twist, over `S` (meanings of `state::PlatformState`).
#[derive(Clone, Copy, Debug)]
pub struct Motion<S> {
    pub position: [S; 3],
    /// `R`, row by row.
    pub rotation: [[S; 3]; 3],
    pub velocity: [S; 3],
    pub angular_velocity: [S; 3],
}

/// What the inverse dynamic model takes, over `S`.
#[derive(Clone, Copy, Debug)]
pub struct IdmIn<S> {
    pub motion: Motion<S>,
    pub acceleration: [S; 3],
    pub angular_acceleration: [S; 3],
}

/// What the direct dynamic model takes, over `S`.
#[derive(Clone, Copy, Debug)]
pub struct DdmIn<S> {
    pub motion: Motion<S>,
    pub forces: [S; 6],
}

/// What the inverse dynamic model gives (meanings of `state::IdmOutput`),
/// and the quantities that decide whether it may be trusted.
#[derive(Clone, Copy, Debug)]
pub struct IdmOut<S> {
    pub forces: [S; 6],
    pub joint_positions: [[S; 3]; 6],
    pub joint_velocities: [[S; 3]; 6],
    pub joint_accelerations: [[S; 3]; 6],
    pub spherical_forces: [[S; 3]; 6],
    pub checks: Checks<S>,
}

/// What the direct dynamic model gives (meanings of `state::DdmOutput`).
#[derive(Clone, Copy, Debug)]
pub struct DdmOut<S> {
    pub acceleration: [S; 3],
    pub angular_acceleration: [S; 3],
    pub joint_accelerations: [[S; 3]; 6],
    pub checks: Checks<S>,
}

/// The numbers an engine compares with [`limits`] before it answers. Every
/// engine (this model over f64, the graph interpreter, generated code) turns
/// them into a verdict in the order of [`Checks::verdict`].
#[derive(Clone, Copy, Debug)]
pub struct Checks<S> {
    /// `q3 = |B − A|` per leg, to compare with its stroke.
    pub leg_lengths: [S; 6],
    /// `|s × u|` per leg, to compare with [`limits::U_JOINT_MIN_SINE`].
    pub u_joint_sines: [S; 6],
    /// IDM: `min |R_kk| / max |R_kk|` of the 6x6 leg matrix (its moment
    /// rows over the platform radius), to compare with
    /// [`limits::PLATFORM_MIN_RCOND`]. DDM: the smallest ratio of a
    /// Cholesky pivot of `A_R` (the `d_k` of `A_R = L D Lᵀ`, i.e. the value
    /// under the Cholesky square root) to its own diagonal entry `|A_kk|`,
    /// to compare with [`limits::DDM_MIN_PIVOT`].
    pub conditioning: S,
}

/// Which model a set of checks belongs to: it decides what `conditioning`
/// measures and which error a failure is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Idm,
    Ddm,
}

impl Checks<f64> {
    /// The first failed check, in the order every engine uses: for each leg
    /// its stroke then its U joint, then the conditioning. A NaN fails.
    pub fn verdict(&self, geometry: &Geometry, kind: Kind) -> Result<(), ModelError> {
        for (leg, spec) in geometry.legs.iter().enumerate() {
            let length = self.leg_lengths[leg];
            let [min, max] = spec.actuator.stroke;
            let in_stroke = min <= length && length <= max; // false for a NaN too
            if !in_stroke {
                return Err(ModelError::OutOfStroke {
                    leg,
                    length,
                    stroke: spec.actuator.stroke,
                });
            }
            let sine = self.u_joint_sines[leg];
            let regular = sine >= limits::U_JOINT_MIN_SINE;
            if !regular {
                return Err(ModelError::UJointSingular { leg, sine });
            }
        }
        let limit = match kind {
            Kind::Idm => limits::PLATFORM_MIN_RCOND,
            Kind::Ddm => limits::DDM_MIN_PIVOT,
        };
        let conditioned = self.conditioning >= limit;
        match kind {
            _ if conditioned => Ok(()),
            Kind::Idm => Err(ModelError::PlatformSingular {
                rcond: self.conditioning,
            }),
            Kind::Ddm => Err(ModelError::MassMatrixSingular),
        }
    }
}
