//! Computed-torque control: the IDM of the controller's model, fed the
//! reference acceleration plus PD feedback on the pose error.
//!
//! With the pose error `e = (p − p_ref, log(R R_refᵀ))` (position in m, the
//! rotation vector of the platform relative to its reference in F0, rad) and
//! the twist error `ė ≈ (v − v_ref, ω − ω_ref)`, the commanded acceleration is
//!
//! ```text
//! a_cmd = a_ref − Kd (v − v_ref) − Kp (p − p_ref)
//! α_cmd = α_ref − Kd (ω − ω_ref) − Kp log(R R_refᵀ)
//! τ     = IDM_model(state, a_cmd, α_cmd)
//! ```
//!
//! When the model is the plant, the plant's acceleration is the commanded
//! one and the error obeys `ë + Kd ė + Kp e = 0` (to first order for the
//! rotation): a critically damped second-order system, `Kp = ωn²`,
//! `Kd = 2 ζ ωn`, the same on all six axes, which starts at `e = 0` and so
//! stays there. A model that is off by a wrench `ΔG` (a payload) leaves the
//! steady error `e = −M⁻¹ ΔG / Kp`: stiffer gains, smaller bias.

use nalgebra::Vector3;

use super::rotation;
use super::trajectory::Target;
use crate::engine::Engine;
use crate::limits::ModelError;
use crate::state::{IdmInput, PlatformAcceleration, PlatformState};

/// The PD gains, as the natural frequency and damping ratio of the error
/// dynamics `ë + 2ζωn ė + ωn² e = 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gains {
    /// `ωn` (rad/s).
    pub natural_frequency: f64,
    /// `ζ` (1 = critically damped).
    pub damping: f64,
}

impl Gains {
    /// `ωn = 2π · 4 Hz`, `ζ = 1`: a bandwidth above the manoeuvre's content
    /// (at most 5 cycles over its duration: 1.25 Hz over 4 s) and far below
    /// the sample rate (1 kHz: `ωn · dt = 0.025`, so sampling barely shifts
    /// the closed-loop poles).
    pub const DEFAULT: Gains = Gains {
        natural_frequency: 2.0 * std::f64::consts::PI * 4.0,
        damping: 1.0,
    };

    /// `Kp = ωn²` (1/s²).
    pub fn kp(&self) -> f64 {
        self.natural_frequency * self.natural_frequency
    }

    /// `Kd = 2 ζ ωn` (1/s).
    pub fn kd(&self) -> f64 {
        2.0 * self.damping * self.natural_frequency
    }

    /// The longest sample period at which the sampled loop (zero-order
    /// hold, a perfect model) is stable: `min(1/ζ, 4ζ) / ωn`.
    ///
    /// Per axis the error is a double integrator driven by the held command
    /// `u_k = −Kp e_k − Kd ė_k`, so over one step `h`
    ///
    /// ```text
    /// [e; ė]_{k+1} = [1 − Kp h²/2, h − Kd h²/2; −Kp h, 1 − Kd h] [e; ė]_k
    /// ```
    ///
    /// whose characteristic polynomial is `z² − T z + D` with
    /// `T = 2 − Kd h − Kp h²/2` and `D = 1 − Kd h + Kp h²/2`. Jury's
    /// conditions for both roots inside the unit circle: `1 − T + D = Kp h²
    /// > 0` (always), `1 + T + D = 4 − 2 Kd h > 0` and `|D| < 1`, which is
    /// `Kp h < 2 Kd` (the lower side follows from the previous one). With
    /// `Kp = ωn²`, `Kd = 2ζωn`: `ζ ωn h < 1` and `ωn h < 4ζ`.
    pub fn max_stable_dt(&self) -> f64 {
        let zeta = self.damping;
        (1.0 / zeta).min(4.0 * zeta) / self.natural_frequency
    }
}

impl Default for Gains {
    fn default() -> Self {
        Gains::DEFAULT
    }
}

/// The pose error of `state` relative to `target`: `p − p_ref` (m) and
/// `log(R R_refᵀ)` (rad), both in F0.
pub fn pose_error(state: &PlatformState, target: &PlatformState) -> [f64; 6] {
    let dp = Vector3::from(state.position) - Vector3::from(target.position);
    let r = rotation::matrix(&state.rotation);
    let r_ref = rotation::matrix(&target.rotation);
    let dr = rotation::log(&(r * r_ref.transpose()));
    [dp.x, dp.y, dp.z, dr.x, dr.y, dr.z]
}

/// A computed-torque controller over the IDM of one engine.
pub struct ComputedTorque<'a> {
    model: &'a dyn Engine,
    gains: Gains,
}

impl<'a> ComputedTorque<'a> {
    pub fn new(model: &'a dyn Engine, gains: Gains) -> Self {
        ComputedTorque { model, gains }
    }

    /// The commanded acceleration at `state` for `target`.
    pub fn command(&self, state: &PlatformState, target: &Target) -> PlatformAcceleration {
        let (kp, kd) = (self.gains.kp(), self.gains.kd());
        let e = pose_error(state, &target.state);
        let law = |a_ref: [f64; 3], x: [f64; 3], x_ref: [f64; 3], e: &[f64]| -> [f64; 3] {
            std::array::from_fn(|k| a_ref[k] - kd * (x[k] - x_ref[k]) - kp * e[k])
        };
        PlatformAcceleration {
            acceleration: law(
                target.accel.acceleration,
                state.velocity,
                target.state.velocity,
                &e[..3],
            ),
            angular_acceleration: law(
                target.accel.angular_acceleration,
                state.angular_velocity,
                target.state.angular_velocity,
                &e[3..],
            ),
        }
    }

    /// The six actuator forces `τ = IDM(state, a_cmd)` (N).
    pub fn forces(&self, state: &PlatformState, target: &Target) -> Result<[f64; 6], ModelError> {
        let input = IdmInput {
            state: *state,
            accel: self.command(state, target),
        };
        Ok(self.model.idm(&input)?.forces)
    }
}
