//! The geometry's numbers that the models use, folded once per robot.

use super::leg::LegConstants;
use super::platform::PlatformConstants;
use crate::geometry::Geometry;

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
}
