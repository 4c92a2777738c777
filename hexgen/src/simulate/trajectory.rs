//! The reference motion: a smooth six-axis manoeuvre inside the geometry's workspace.
//!
//! Each axis (x, y, z, roll, pitch, yaw) is the home value plus a sum of two
//! kinds of terms over the normalized time `s = t / T`, `n ≥ 1`:
//!
//! - a *bump* `(1 − cos 2πns)/n² − (1 − cos 2π(n+1)s)/(n+1)²`,
//! - a *swing* `sin 2πns / n − sin 2π(n+1)s / (n+1)`.
//!
//! Both vanish at `s = 0` and `s = 1` with their first and second
//! derivatives, so the platform starts and ends at rest at home with zero
//! acceleration. Each term is scaled so that its amplitude bounds its
//! magnitude, and the amplitudes of an axis add up to at most
//! [`WORKSPACE_FRACTION`] of the workspace's half-range: the whole motion
//! stays inside the `[workspace]` box. Velocities and accelerations are
//! analytic; `ω` and `α` follow exactly from the roll-pitch-yaw rates for
//! `R = Rz(yaw) · Ry(pitch) · Rx(roll)`.

use std::f64::consts::PI;

use nalgebra::Vector3;

use crate::geometry::Geometry;
use crate::state::{PlatformAcceleration, PlatformState, rpy_to_rotation};

/// The largest share of the workspace half-range one axis uses.
pub const WORKSPACE_FRACTION: f64 = 0.8;

/// `amplitude · cos(frequency · t + phase)`.
#[derive(Clone, Copy, Debug)]
struct Wave {
    amplitude: f64,
    frequency: f64,
    phase: f64,
}

/// One coordinate: `offset + Σ waves`, with its first two derivatives.
#[derive(Clone, Debug, Default)]
struct Axis {
    offset: f64,
    waves: Vec<Wave>,
    /// Σ of the terms' amplitudes: a bound on `|value − home|`.
    bound: f64,
}

impl Axis {
    /// Adds `amplitude` times a bump (`swing = false`) or a swing of order
    /// `n` over the duration `period`, normalized so that `amplitude`
    /// bounds its magnitude.
    fn add(&mut self, swing: bool, n: u32, amplitude: f64, period: f64) {
        let (a, b) = (f64::from(n), f64::from(n + 1));
        let frequency = |k: f64| 2.0 * PI * k / period;
        if swing {
            // sin x = cos(x − π/2); |term| ≤ 1/n + 1/(n+1).
            let scale = amplitude / (1.0 / a + 1.0 / b);
            let phase = -PI / 2.0;
            self.wave(scale / a, frequency(a), phase);
            self.wave(-scale / b, frequency(b), phase);
        } else {
            // (1 − cos x)/k²; |term| ≤ 2/n² + 2/(n+1)².
            let scale = amplitude / (2.0 / (a * a) + 2.0 / (b * b));
            self.offset += scale * (1.0 / (a * a) - 1.0 / (b * b));
            self.wave(-scale / (a * a), frequency(a), 0.0);
            self.wave(scale / (b * b), frequency(b), 0.0);
        }
        self.bound += amplitude.abs();
    }

    fn wave(&mut self, amplitude: f64, frequency: f64, phase: f64) {
        self.waves.push(Wave {
            amplitude,
            frequency,
            phase,
        });
    }

    /// Value, rate and second rate at `t`.
    fn at(&self, t: f64) -> [f64; 3] {
        self.waves
            .iter()
            .fold([self.offset, 0.0, 0.0], |[x, dx, ddx], w| {
                let (sin, cos) = (w.frequency * t + w.phase).sin_cos();
                [
                    x + w.amplitude * cos,
                    dx - w.amplitude * w.frequency * sin,
                    ddx - w.amplitude * w.frequency * w.frequency * cos,
                ]
            })
    }
}

/// Where the platform should be at a time, and how it should move.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Target {
    pub state: PlatformState,
    pub accel: PlatformAcceleration,
}

/// A flight-simulator manoeuvre of a given duration around a geometry's home:
/// a braking surge with the pitch that cues it, a coordinated turn (sway,
/// bank and heading), a heave dip and some turbulence on top.
#[derive(Clone, Debug)]
pub struct Manoeuvre {
    duration: f64,
    home_position: [f64; 3],
    home_rpy: [f64; 3],
    /// x, y, z (m) then roll, pitch, yaw (rad), relative to home.
    axes: [Axis; 6],
}

impl Manoeuvre {
    /// The manoeuvre over `[0, duration]` (s) for `geometry`'s home and workspace.
    pub fn new(geometry: &Geometry, duration: f64) -> Self {
        let translation = geometry.workspace.translation;
        let rotation = geometry.workspace.rotation_deg.map(f64::to_radians);
        let half = [
            translation[0],
            translation[1],
            translation[2],
            rotation[0],
            rotation[1],
            rotation[2],
        ];
        // (axis, swing?, order, share of the half-range), the shares of an
        // axis adding up to at most WORKSPACE_FRACTION.
        const TERMS: [(usize, bool, u32, f64); 12] = [
            (0, false, 1, 0.6), // surge: forward and back
            (0, true, 3, 0.2),  //   with a shudder
            (1, true, 1, 0.6),  // sway: into the turn and out
            (1, true, 2, 0.2),
            (2, false, 1, -0.5), // heave: a dip
            (2, true, 4, 0.3),   //   and turbulence
            (3, true, 1, 0.6),   // roll: the bank of the turn
            (3, true, 3, 0.2),
            (4, false, 1, -0.6), // pitch: tilt cueing the surge
            (4, true, 2, 0.2),
            (5, true, 1, 0.5), // yaw: heading into the turn and back
            (5, false, 2, 0.3),
        ];
        let mut axes: [Axis; 6] = Default::default();
        for (axis, swing, order, share) in TERMS {
            axes[axis].add(swing, order, share * half[axis], duration);
        }
        Manoeuvre {
            duration,
            home_position: geometry.home.position,
            home_rpy: geometry.home.rpy_deg.map(f64::to_radians),
            axes,
        }
    }

    /// The duration (s).
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// The largest excursion from home of each axis (m, m, m, rad, rad, rad).
    pub fn excursion_bounds(&self) -> [f64; 6] {
        std::array::from_fn(|k| self.axes[k].bound)
    }

    /// The target at time `t`; outside `[0, duration]`, home at rest (the
    /// value at the nearer end, so a stage time a rounding past the end is
    /// harmless).
    pub fn at(&self, t: f64) -> Target {
        let t = t.clamp(0.0, self.duration);
        let axes: [[f64; 3]; 6] = std::array::from_fn(|k| self.axes[k].at(t));
        target(self.home_position, self.home_rpy, &axes)
    }
}

/// The target whose six axes (x, y, z in m, roll, pitch, yaw in rad, each
/// `[value, rate, second rate]`) are offsets from the home pose
/// `(position, rpy)`.
pub(super) fn target(position: [f64; 3], rpy: [f64; 3], axes: &[[f64; 3]; 6]) -> Target {
    let [x, dx, ddx] = transpose3(&axes[..3]);
    let [angle, rate, second] = transpose3(&axes[3..]);
    let rpy: [f64; 3] = std::array::from_fn(|k| rpy[k] + angle[k]);
    let (omega, alpha) = angular_rates(rpy, rate, second);
    Target {
        state: PlatformState {
            position: std::array::from_fn(|k| position[k] + x[k]),
            rotation: rpy_to_rotation(rpy),
            velocity: dx,
            angular_velocity: omega.into(),
        },
        accel: PlatformAcceleration {
            acceleration: ddx,
            angular_acceleration: alpha.into(),
        },
    }
}

/// `[value, rate, second rate]` of three axes, as three vectors.
fn transpose3(axes: &[[f64; 3]]) -> [[f64; 3]; 3] {
    std::array::from_fn(|d| std::array::from_fn(|k| axes[k][d]))
}

/// `ω` and `α` (F0) from roll-pitch-yaw, their rates and second rates, for
/// `R = Rz(ψ) Ry(θ) Rx(φ)`: `ω = φ̇ c₁ + θ̇ c₂ + ψ̇ ez` with
/// `c₁ = Rz Ry ex = [cψ cθ, sψ cθ, −sθ]`, `c₂ = Rz ey = [−sψ, cψ, 0]`, and
/// `α = φ̈ c₁ + θ̈ c₂ + ψ̈ ez + φ̇ ċ₁ + θ̇ ċ₂`.
fn angular_rates(
    [_, pitch, yaw]: [f64; 3],
    [roll_rate, pitch_rate, yaw_rate]: [f64; 3],
    [roll_acc, pitch_acc, yaw_acc]: [f64; 3],
) -> (Vector3<f64>, Vector3<f64>) {
    let (sp, cp) = pitch.sin_cos();
    let (sy, cy) = yaw.sin_cos();
    let c1 = Vector3::new(cy * cp, sy * cp, -sp);
    let c2 = Vector3::new(-sy, cy, 0.0);
    let ez = Vector3::z();
    let c1_rate = Vector3::new(
        -sy * cp * yaw_rate - cy * sp * pitch_rate,
        cy * cp * yaw_rate - sy * sp * pitch_rate,
        -cp * pitch_rate,
    );
    let c2_rate = Vector3::new(-cy * yaw_rate, -sy * yaw_rate, 0.0);
    let omega = c1 * roll_rate + c2 * pitch_rate + ez * yaw_rate;
    let alpha =
        c1 * roll_acc + c2 * pitch_acc + ez * yaw_acc + c1_rate * roll_rate + c2_rate * pitch_rate;
    (omega, alpha)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simulate::rotation;

    fn sample() -> Geometry {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../geometries/sample.toml");
        Geometry::from_path(path).expect("the sample geometry is valid")
    }

    #[test]
    fn starts_and_ends_at_rest_at_home() {
        let geometry = sample();
        let manoeuvre = Manoeuvre::new(&geometry, 3.0);
        let home = rpy_to_rotation(geometry.home.rpy_deg.map(f64::to_radians));
        for t in [0.0, 3.0] {
            let target = manoeuvre.at(t);
            let s = target.state;
            let numbers = [
                &s.velocity[..],
                &s.angular_velocity,
                &target.accel.acceleration,
                &target.accel.angular_acceleration,
            ]
            .concat();
            assert!(numbers.iter().all(|x| x.abs() < 1e-12), "{t}: {numbers:?}");
            let pose = s.position.iter().zip(&geometry.home.position);
            let rotation = s.rotation.as_flattened().iter().zip(home.as_flattened());
            for (actual, expected) in pose.chain(rotation) {
                assert!(
                    (actual - expected).abs() < 1e-15,
                    "{t}: {actual} vs {expected}"
                );
            }
        }
    }

    #[test]
    fn stays_inside_the_workspace_and_moves_every_axis() {
        let geometry = sample();
        let manoeuvre = Manoeuvre::new(&geometry, 2.0);
        let translation = geometry.workspace.translation;
        let rotation = geometry.workspace.rotation_deg.map(f64::to_radians);
        let home_rpy = geometry.home.rpy_deg.map(f64::to_radians);
        let mut reach = [0.0f64; 6];
        for i in 0..=2000 {
            let s = manoeuvre.at(f64::from(i) * 1e-3).state;
            let rpy = rotation::rpy(&rotation::matrix(&s.rotation));
            for k in 0..3 {
                let dx = (s.position[k] - geometry.home.position[k]).abs();
                assert!(dx <= WORKSPACE_FRACTION * translation[k] + 1e-15);
                let angle = (rpy[k] - home_rpy[k]).abs();
                assert!(angle <= WORKSPACE_FRACTION * rotation[k] + 1e-15);
                reach[k] = reach[k].max(dx / translation[k]);
                reach[k + 3] = reach[k + 3].max(angle / rotation[k]);
            }
        }
        // Every axis uses a good part of its range.
        assert!(reach.iter().all(|&r| r > 0.2), "{reach:?}");
    }

    /// Central differences of the pose against the analytic rates.
    #[test]
    fn rates_are_the_derivatives_of_the_pose() {
        let manoeuvre = Manoeuvre::new(&sample(), 2.0);
        // Each rate's largest size over the manoeuvre, in its own units:
        // what its errors are measured against.
        let peak = |f: &dyn Fn(&Target) -> [f64; 3]| -> f64 {
            (0..=2000)
                .map(|i| Vector3::from(f(&manoeuvre.at(f64::from(i) * 1e-3))).norm())
                .fold(0.0, f64::max)
        };
        let velocity = peak(&|x| x.state.velocity);
        let acceleration = peak(&|x| x.accel.acceleration);
        let angular_velocity = peak(&|x| x.state.angular_velocity);
        let angular_acceleration = peak(&|x| x.accel.angular_acceleration);
        let h = 1e-5;
        for t in [0.13, 0.71, 1.38] {
            let (before, now, after) = (manoeuvre.at(t - h), manoeuvre.at(t), manoeuvre.at(t + h));
            let near = |what: &str, numeric: Vector3<f64>, analytic: [f64; 3], size: f64| {
                let analytic = Vector3::from(analytic);
                assert!(
                    (numeric - analytic).norm() <= 1e-6 * size,
                    "{what} at {t}: {numeric:?} vs {analytic:?}"
                );
            };
            let p = |x: &Target| Vector3::from(x.state.position);
            let v = |x: &Target| Vector3::from(x.state.velocity);
            let w = |x: &Target| Vector3::from(x.state.angular_velocity);
            near(
                "velocity",
                (p(&after) - p(&before)) / (2.0 * h),
                now.state.velocity,
                velocity,
            );
            near(
                "acceleration",
                (v(&after) - v(&before)) / (2.0 * h),
                now.accel.acceleration,
                acceleration,
            );
            // ω = vee(Ṙ Rᵀ).
            let r = |x: &Target| rotation::matrix(&x.state.rotation);
            let wr = (r(&after) - r(&before)) / (2.0 * h) * r(&now).transpose();
            let omega = Vector3::new(wr[(2, 1)], wr[(0, 2)], wr[(1, 0)]);
            near(
                "angular velocity",
                omega,
                now.state.angular_velocity,
                angular_velocity,
            );
            near(
                "angular acceleration",
                (w(&after) - w(&before)) / (2.0 * h),
                now.accel.angular_acceleration,
                angular_acceleration,
            );
        }
    }
}
