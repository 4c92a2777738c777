//! The geometry's numbers that the models use, folded once per robot.

use super::Scalar;
use super::leg::LegConstants;
use super::platform::PlatformConstants;
use super::standard::{self, StandardParameters};
use super::vector::Vec3;
use crate::geometry::Geometry;
use crate::state::PlatformState;

/// The platform's and the six legs' constants, and gravity.
#[derive(Clone, Copy, Debug)]
pub struct Robot {
    pub platform: PlatformConstants,
    pub legs: [LegConstants; 6],
    pub gravity: [f64; 3],
}

impl Robot {
    pub fn new(geometry: &Geometry) -> Self {
        Robot {
            platform: PlatformConstants::new(geometry),
            legs: geometry.legs.each_ref().map(LegConstants::new),
            gravity: geometry.gravity,
        }
    }

    /// `[F; M_p]`, the wrench the legs must apply to the platform at the
    /// acceleration `accel` (none: zero, the DDM's bias), with the file's
    /// numbers or with the standard `parameters`: the one place the IDM
    /// and the DDM choose.
    pub fn platform_wrench<S: Scalar>(
        &self,
        state: &PlatformState<S>,
        accel: Option<(Vec3<S>, Vec3<S>)>,
        parameters: Option<&StandardParameters<S>>,
    ) -> [S; 6] {
        match parameters {
            None => {
                let moment = self.platform.moment(state);
                self.platform.wrench(state, moment, accel)
            }
            Some(p) => {
                let rest = ([S::constant(0.0); 3], [S::constant(0.0); 3]);
                let accel = accel.unwrap_or(rest);
                standard::platform_wrench(&p.platform, state, accel, self.gravity)
            }
        }
    }

    /// `A_p`, the platform's mass matrix (upper triangle), with the file's
    /// numbers or with the standard `parameters`.
    pub fn platform_mass_matrix<S: Scalar>(
        &self,
        state: &PlatformState<S>,
        parameters: Option<&StandardParameters<S>>,
    ) -> [[S; 6]; 6] {
        match parameters {
            None => self
                .platform
                .mass_matrix(state, self.platform.moment(state)),
            Some(p) => standard::platform_mass_matrix(&p.platform, state),
        }
    }
}
