//! The simulated robot: its DDM integrated by RK4 on SO(3) (Runge-Kutta-Munthe-Kaas).
//!
//! The state is `(p, R, v, ω)`. Over one step from `t` the rotation is
//! written `R(t + h) = exp([θ(h)]×) R(t)`, and the classical RK4 tableau
//! (stages at `0, dt/2, dt/2, dt`, weights `1/6, 1/3, 1/3, 1/6`) integrates
//! the vector ODE
//!
//! ```text
//! θ̇ = dexp⁻¹_θ(ω),  ṗ = v,  v̇ = a,  ω̇ = α,  with (a, α) = DDM(p, exp([θ]×) R(t), v, ω, τ)
//! ```
//!
//! from `θ = 0`. This is RKMK4: fourth order like RK4 in a vector space
//! (global error `O(dt⁴)`, local `O(dt⁵)`, Munthe-Kaas 1998), and every
//! stage hands the DDM an exact rotation (a product of two rotations), which
//! the engines demand to 1e-9 — integrating `R`'s nine entries with RK4
//! would give stage matrices off by `(ω dt / 2)²`, 2.5e-7 at 1 rad/s and
//! 1 ms. The only drift is roundoff in the product of exponentials, removed
//! each step by one Newton step of the polar decomposition (an `O(ε²)` change
//! for an `ε ≈ 1e-16` deviation: it does not affect the order).
//!
//! The forces come from a callback, asked at every stage: a constant for a
//! zero-order hold, the control law for a continuous-time controller.

use nalgebra::{SVector, Vector3};

use super::{Failure, Part, rotation};
use crate::engine::Engine;
use crate::state::{DdmInput, PlatformState};

/// `[θ, p, v, ω]` of one step.
type Local = SVector<f64, 12>;

/// The forces applied to the plant at a time and state.
pub type ForceLaw<'f> = dyn FnMut(f64, &PlatformState) -> Result<[f64; 6], Failure> + 'f;

/// The simulated robot over the DDM of one engine.
pub struct Plant<'a> {
    model: &'a dyn Engine,
}

impl<'a> Plant<'a> {
    pub fn new(model: &'a dyn Engine) -> Self {
        Plant { model }
    }

    /// The state at `t + dt` from `state` at `t`, under `forces`.
    pub fn step(
        &self,
        t: f64,
        state: &PlatformState,
        dt: f64,
        forces: &mut ForceLaw<'_>,
    ) -> Result<PlatformState, Failure> {
        let start = rotation::matrix(&state.rotation);
        let at = |y: &Local| PlatformState {
            position: [y[3], y[4], y[5]],
            rotation: rotation::rows(&(rotation::exp(&y.fixed_rows::<3>(0).into()) * start)),
            velocity: [y[6], y[7], y[8]],
            angular_velocity: [y[9], y[10], y[11]],
        };
        let mut rate = |time: f64, y: &Local| -> Result<Local, Failure> {
            let stage = at(y);
            let tau = forces(time, &stage)?;
            let input = DdmInput {
                state: stage,
                forces: tau,
            };
            let output = self.model.ddm(&input).map_err(|error| Failure {
                time,
                part: Part::Plant,
                error,
            })?;
            let theta = Vector3::new(y[0], y[1], y[2]);
            let omega = Vector3::from(stage.angular_velocity);
            let theta_rate = rotation::dexp_inv(&theta, &omega);
            let mut dy = Local::zeros();
            dy.fixed_rows_mut::<3>(0).copy_from(&theta_rate);
            dy.fixed_rows_mut::<3>(3)
                .copy_from(&Vector3::from(stage.velocity));
            dy.fixed_rows_mut::<3>(6)
                .copy_from(&Vector3::from(output.accel.acceleration));
            dy.fixed_rows_mut::<3>(9)
                .copy_from(&Vector3::from(output.accel.angular_acceleration));
            Ok(dy)
        };
        let mut y = Local::zeros();
        y.fixed_rows_mut::<3>(3)
            .copy_from(&Vector3::from(state.position));
        y.fixed_rows_mut::<3>(6)
            .copy_from(&Vector3::from(state.velocity));
        y.fixed_rows_mut::<3>(9)
            .copy_from(&Vector3::from(state.angular_velocity));
        let half = dt / 2.0;
        let k1 = rate(t, &y)?;
        let k2 = rate(t + half, &(y + k1 * half))?;
        let k3 = rate(t + half, &(y + k2 * half))?;
        let k4 = rate(t + dt, &(y + k3 * dt))?;
        let end = y + (k1 + (k2 + k3) * 2.0 + k4) * (dt / 6.0);
        let mut next = at(&end);
        next.rotation = rotation::rows(&rotation::reorthonormalize(&rotation::matrix(
            &next.rotation,
        )));
        Ok(next)
    }
}
