//! The generic numeric reference: nalgebra, f64, any geometry at run time.
//!
//! [`Reference`] computes both dynamic models of a 6-UPS platform by the
//! Khalil-Guegan method of `method.md` (the platform's balance about its
//! origin `p` rather than its centre of mass `G`), with plain loops
//! over the legs:
//!
//! - per leg ([`leg`]): the inverse geometric and kinematic models (`q`, `q̇`,
//!   `q̈` from the platform's motion) and the leg's Newton-Euler equations
//!   with its tip free, giving `H_i`, the joint forces its own motion needs
//!   (friction and actuator inertia included), and its inertia matrix `A_i`;
//! - the platform's Newton-Euler equations about its origin `p` ([`platform`]);
//! - the IDM ([`idm`]): the U joints are passive, which fixes the normal part
//!   of each leg's force on the platform; the platform's equilibrium gives the
//!   six axial parts, hence the actuator forces;
//! - the DDM ([`ddm`]): the same equations, affine in the platform
//!   acceleration, assembled into a 6x6 SPD system solved by Cholesky;
//! - the forward kinematics ([`fk`]): Newton-Raphson on the actuated
//!   coordinates, which each kind of leg gives through one seam
//!   ([`actuation`]), and the rate and acceleration maps by its Jacobian.
//!
//! It is what everything else is checked against, so it shares nothing with
//! the symbolic model (`crate::model`) but the geometry, the state types and
//! the [`limits`](crate::limits). It is validated against the golden files
//! (Pinocchio's answers, `tests/golden`) to 1e-9 relative on every output,
//! and by unit tests of the identities golden files do not isolate (the leg's
//! and the platform's affine forms, the Jacobians, the IDM-DDM round trip,
//! every refusal).
//!
//! Its arithmetic is generic over the scalar ([`Real`]): [`Reference`]
//! answers over f64, and `crate::ops` runs the very same code over a scalar
//! that counts its operations.

mod actuation;
mod chain;
mod ddm;
mod fk;
mod idm;
mod leg;
mod measures;
mod placed;
mod platform;
mod regressor;

#[cfg(test)]
mod tests;

use nalgebra::{Matrix3, RealField, Vector3};

use crate::engine::Engine;
use crate::geometry::Geometry;
use crate::limits::{self, ModelError};
use crate::state::{
    self, DdmInput, DdmOutput, FkInput, FkOutput, IdmInput, IdmOutput, PlatformState,
};

pub(crate) use ddm::pivots;
pub use measures::Measures;
use placed::Placed;
pub use regressor::Motion;

/// The scalars the reference computes over: f64, or any real field that
/// nalgebra's factorizations accept.
pub trait Real: RealField + Copy {}

impl<T: RealField + Copy> Real for T {}

/// A number of the geometry or the state, as a `T`.
fn lift<T: Real>(x: f64) -> T {
    nalgebra::convert(x)
}

/// `[x, y, z]` as a vector of `T`.
fn lift3<T: Real>(v: [f64; 3]) -> Vector3<T> {
    Vector3::from(v.map(lift))
}

/// A `T` back as the f64 it holds.
fn lower<T: Real>(x: T) -> f64 {
    nalgebra::convert_unchecked(x)
}

/// A vector of `T` back as `[x, y, z]`.
fn lower3<T: Real>(v: &Vector3<T>) -> [f64; 3] {
    [lower(v.x), lower(v.y), lower(v.z)]
}

/// The six actuated coordinates of `geometry`'s legs with the platform at
/// `pose`, in leg order (for a U-P-S leg its length, m): what the actuators'
/// own sensors read, the forward kinematics' input.
pub fn actuator_positions(geometry: &Geometry, pose: &state::Pose) -> [f64; 6] {
    let position = Vector3::from(pose.position);
    let rotation = Matrix3::from_fn(|i, j| pose.rotation[i][j]);
    std::array::from_fn(|i| {
        actuation::Actuation::new(&geometry.legs[i], &position, &rotation).coordinate()
    })
}

/// The numeric reference engine for one geometry.
#[derive(Clone, Debug)]
pub struct Reference {
    geometry: Geometry,
}

impl Reference {
    pub fn new(geometry: Geometry) -> Self {
        Reference { geometry }
    }

    /// The geometry this engine computes for.
    pub fn geometry(&self) -> &Geometry {
        &self.geometry
    }

    /// The six legs at the pose of `state`, after the checks that
    /// [`ModelError`] lists before the model's own: the rotation, then the
    /// legs' (every reach, every stroke, then each leg's U joint and
    /// rail or crank), in [`limits::verdict`]'s order. (The inputs' finiteness is checked by the caller, which knows
    /// every key.)
    fn legs<T: Real>(&self, state: &PlatformState) -> Result<Pose<T>, ModelError> {
        limits::check_rotation(&state.rotation)?;
        let position = lift3(state.position);
        let rotation = Matrix3::from_fn(|i, j| lift(state.rotation[i][j]));
        let legs: [Placed<T>; 6] =
            std::array::from_fn(|i| Placed::new(&self.geometry.legs[i], &position, &rotation));
        let mut checks = Vec::with_capacity(24);
        for (index, (leg, pose)) in self.geometry.legs.iter().zip(&legs).enumerate() {
            let measured = pose.checks(index, leg);
            checks.extend(measured.into_iter().map(|(check, x)| (check, lower(x))));
        }
        limits::verdict(&checks)?;
        Ok(Pose { rotation, legs })
    }

    /// [`Engine::idm`], computed over `T` (the engine is this over f64).
    pub fn idm_over<T: Real>(&self, input: &IdmInput) -> Result<IdmOutput, ModelError> {
        state::check_finite_input(input)?;
        let pose = self.legs::<T>(&input.state)?;
        let output = idm::idm(&self.geometry, &pose, input)?;
        state::check_finite_output(&output)?;
        Ok(output)
    }

    /// [`Engine::ddm`], computed over `T` (the engine is this over f64).
    pub fn ddm_over<T: Real>(&self, input: &DdmInput) -> Result<DdmOutput, ModelError> {
        state::check_finite_input(input)?;
        let pose = self.legs::<T>(&input.state)?;
        let output = ddm::ddm(&self.geometry, &pose, input)?;
        state::check_finite_output(&output)?;
        Ok(output)
    }
}

/// The platform's rotation and its six legs at one checked pose.
struct Pose<T> {
    rotation: Matrix3<T>,
    legs: [Placed<T>; 6],
}

impl Engine for Reference {
    fn idm(&self, input: &IdmInput) -> Result<IdmOutput, ModelError> {
        self.idm_over::<f64>(input)
    }

    fn ddm(&self, input: &DdmInput) -> Result<DdmOutput, ModelError> {
        self.ddm_over::<f64>(input)
    }

    fn fk(&self, input: &FkInput) -> Result<FkOutput, ModelError> {
        fk::fk(&self.geometry, input)
    }
}
