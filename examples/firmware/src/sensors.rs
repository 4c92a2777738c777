//! What the controller reads each tick: the legs' encoders, simulated here.

use crate::sample::{IdmInput, idm_f32};

/// One reading of the six legs' encoders: each leg's length (m) and its
/// rate (m/s), in leg order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Encoders {
    pub positions: [f32; 6],
    pub rates: [f32; 6],
}

impl Encoders {
    /// What encoders on a robot moving as `state` read: the legs' lengths
    /// and rates there (the IDM's joint coordinates `q3`, `q̇3`), standing
    /// in for the hardware. A state the IDM refuses reads as NaN, as a
    /// failed sensor would.
    pub fn simulated(state: &IdmInput<f32>) -> Self {
        match idm_f32(state) {
            Ok(out) => Encoders {
                positions: out.joint_positions.map(|q| q[2]),
                rates: out.joint_velocities.map(|q| q[2]),
            },
            Err(_) => Encoders {
                positions: [f32::NAN; 6],
                rates: [f32::NAN; 6],
            },
        }
    }
}
