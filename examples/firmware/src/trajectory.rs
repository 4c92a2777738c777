//! The setpoints: one period of a circle with a yaw wobble, computed at compile time.
//!
//! In a real controller the setpoints stream in from a planner; here a
//! table in flash stands in for them. The platform circles its home
//! (0.6 m up) with radius [`RADIUS`] at [`FREQUENCY`] while yawing
//! ±[`YAW`], sampled [`STATES`]`.len()` times per period; velocities and
//! accelerations are the exact derivatives, so the table is a consistent
//! motion.

use crate::sample::IdmInput;

/// Setpoints per period of the motion.
pub const SAMPLES: usize = 16;

/// The circle's radius (m).
pub const RADIUS: f64 = 0.02;

/// The height of the circle's centre, the home of `sample.toml` (m).
pub const HEIGHT: f64 = 0.6;

/// The yaw amplitude (rad): 5°.
pub const YAW: f64 = 5.0 * core::f64::consts::PI / 180.0;

/// Periods per second of the motion (Hz); the control rate that walks the
/// table once per period is `SAMPLES × FREQUENCY`.
pub const FREQUENCY: f64 = 1.0;

/// One period of the motion, in `f32` as the controller uses it.
pub static STATES: [IdmInput<f32>; SAMPLES] = states();

const fn states() -> [IdmInput<f32>; SAMPLES] {
    let zero = [0.0; 3];
    let mut table = [IdmInput {
        position: zero,
        rotation: [zero; 3],
        velocity: zero,
        angular_velocity: zero,
        acceleration: zero,
        angular_acceleration: zero,
    }; SAMPLES];
    let mut k = 0;
    while k < SAMPLES {
        table[k] = state(k);
        k += 1;
    }
    table
}

/// The motion at phase `2π k / SAMPLES`.
#[allow(clippy::cast_precision_loss)] // k < SAMPLES: exact
const fn state(k: usize) -> IdmInput<f32> {
    let w = 2.0 * core::f64::consts::PI * FREQUENCY;
    let theta = 2.0 * core::f64::consts::PI * k as f64 / SAMPLES as f64;
    let (s, c) = (sin(theta), cos(theta));
    // The yaw ψ = YAW sin θ, about z: R = Rz(ψ), ω = (0, 0, ψ̇), α = (0, 0, ψ̈).
    let psi = YAW * s;
    let (sp, cp) = (sin(psi), cos(psi));
    IdmInput {
        position: f32s([RADIUS * c, RADIUS * s, HEIGHT]),
        rotation: [
            f32s([cp, -sp, 0.0]),
            f32s([sp, cp, 0.0]),
            f32s([0.0, 0.0, 1.0]),
        ],
        velocity: f32s([-RADIUS * w * s, RADIUS * w * c, 0.0]),
        angular_velocity: f32s([0.0, 0.0, YAW * w * c]),
        acceleration: f32s([-RADIUS * w * w * c, -RADIUS * w * w * s, 0.0]),
        angular_acceleration: f32s([0.0, 0.0, -YAW * w * w * s]),
    }
}

#[allow(clippy::cast_possible_truncation)] // rounding to f32 is the point
const fn f32s(v: [f64; 3]) -> [f32; 3] {
    [v[0] as f32, v[1] as f32, v[2] as f32]
}

/// `sin x` for `|x| ≤ 2π` in a `const fn` (`libm` is not `const`): reduced
/// to `[-π, π]`, then the Taylor series to `x^27`, whose first dropped term
/// is below `π^29 / 29! < 1e-16`.
const fn sin(x: f64) -> f64 {
    let pi = core::f64::consts::PI;
    let x = if x > pi {
        x - 2.0 * pi
    } else if x < -pi {
        x + 2.0 * pi
    } else {
        x
    };
    let mut term = x;
    let mut sum = x;
    let mut n = 1.0;
    while n < 27.0 {
        term *= -x * x / ((n + 1.0) * (n + 2.0));
        sum += term;
        n += 2.0;
    }
    sum
}

const fn cos(x: f64) -> f64 {
    sin(x + core::f64::consts::FRAC_PI_2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_const_sine_is_libm_s() {
        for i in -100..=100 {
            let x = f64::from(i) * core::f64::consts::TAU / 100.0;
            assert!((sin(x) - libm::sin(x)).abs() < 1e-14, "sin({x})");
            assert!((cos(x) - libm::cos(x)).abs() < 1e-14, "cos({x})");
        }
    }

    #[test]
    fn the_rates_are_the_derivatives() {
        // Every coordinate is a sinusoid of w t, whose central difference
        // over a step h is its derivative times sin(w h) / (w h).
        let h = 1.0 / (FREQUENCY * SAMPLES as f64);
        let wh = 2.0 * core::f64::consts::PI * FREQUENCY * h;
        let factor = libm::sin(wh) / wh;
        let yaw = |s: &IdmInput<f32>| {
            libm::atan2(f64::from(s.rotation[1][0]), f64::from(s.rotation[0][0]))
        };
        let diff = |a: f64, b: f64| (b - a) / (2.0 * h);
        for k in 0..SAMPLES {
            let before = &STATES[(k + SAMPLES - 1) % SAMPLES];
            let now = &STATES[k];
            let after = &STATES[(k + 1) % SAMPLES];
            let close = |difference: f64, rate: f32, what: &str| {
                let want = factor * f64::from(rate);
                assert!(
                    (difference - want).abs() < 1e-5,
                    "{what} at {k}: {difference} vs {want}"
                );
            };
            for i in 0..3 {
                let p = diff(f64::from(before.position[i]), f64::from(after.position[i]));
                close(p, now.velocity[i], "velocity");
                let v = diff(f64::from(before.velocity[i]), f64::from(after.velocity[i]));
                close(v, now.acceleration[i], "acceleration");
                let w = diff(
                    f64::from(before.angular_velocity[i]),
                    f64::from(after.angular_velocity[i]),
                );
                close(w, now.angular_acceleration[i], "angular acceleration");
            }
            close(
                diff(yaw(before), yaw(after)),
                now.angular_velocity[2],
                "yaw rate",
            );
        }
    }

    #[test]
    fn the_rotations_are_rotations() {
        for (k, state) in STATES.iter().enumerate() {
            let r = state.rotation;
            for i in 0..3 {
                for j in 0..3 {
                    let dot: f32 = (0..3).map(|m| r[i][m] * r[j][m]).sum();
                    let want = if i == j { 1.0 } else { 0.0 };
                    assert!((dot - want).abs() < 1e-6, "R Rᵀ[{i}][{j}] at {k}");
                }
            }
        }
    }
}
