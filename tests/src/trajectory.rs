//! A smooth platform motion that moves all six coordinates, with its
//! velocity, angular velocity and accelerations written analytically.

use hexgen::Geometry;
use hexgen::state::{IdmInput, PlatformAcceleration, PlatformState, rpy_to_rotation};

/// `x_k(t) = home_k + Σ_j a_kj sin(f_kj t + φ_kj)` for the three position
/// coordinates and roll, pitch, yaw; two sines each.
#[derive(Clone, Debug)]
pub struct Trajectory {
    home: [f64; 6],
    /// Per coordinate: `(amplitude, angular frequency, phase)` of each sine.
    sines: [[(f64, f64, f64); 2]; 6],
}

impl Trajectory {
    /// Through `geometry`'s workspace: each coordinate sweeps ±60 % of its
    /// half-range (two sines of 30 %), at distinct frequencies between
    /// 0.7 Hz and 1.6 Hz, so that the six never move in lockstep.
    pub fn through_workspace(geometry: &Geometry) -> Self {
        let rpy = geometry.home.rpy_deg.map(f64::to_radians);
        let p = geometry.home.position;
        let half = [
            geometry.workspace.translation[0],
            geometry.workspace.translation[1],
            geometry.workspace.translation[2],
            geometry.workspace.rotation_deg[0].to_radians(),
            geometry.workspace.rotation_deg[1].to_radians(),
            geometry.workspace.rotation_deg[2].to_radians(),
        ];
        let tau = std::f64::consts::TAU;
        Trajectory {
            home: [p[0], p[1], p[2], rpy[0], rpy[1], rpy[2]],
            sines: std::array::from_fn(|k| {
                let k = k as f64;
                let h = half[k as usize];
                [
                    (0.3 * h, tau * (0.7 + 0.11 * k), 0.4 + 0.9 * k),
                    (0.3 * h, tau * (1.6 - 0.13 * k), 1.1 - 0.5 * k),
                ]
            }),
        }
    }

    /// The largest angular frequency of any sine (rad/s).
    pub fn max_frequency(&self) -> f64 {
        self.sines.iter().flatten().map(|s| s.1).fold(0.0, f64::max)
    }

    /// Value, first and second time derivative of coordinate k.
    fn coordinate(&self, k: usize, t: f64) -> [f64; 3] {
        self.sines[k]
            .iter()
            .fold([self.home[k], 0.0, 0.0], |[x, dx, ddx], &(a, f, phi)| {
                let (s, c) = (f * t + phi).sin_cos();
                [x + a * s, dx + a * f * c, ddx - a * f * f * s]
            })
    }

    /// The platform's state and acceleration at time `t`.
    ///
    /// With `R = Rz(yaw) Ry(pitch) Rx(roll)`, `ω = ẏaw e_z + ṗitch Rz e_y +
    /// ṙoll Rz Ry e_x`, written out below, and `α` its derivative.
    pub fn at(&self, t: f64) -> IdmInput {
        let c: [[f64; 3]; 6] = std::array::from_fn(|k| self.coordinate(k, t));
        let [[r, dr, ddr], [p, dp, ddp], [y, dy, ddy]] = [c[3], c[4], c[5]];
        let (sp, cp) = p.sin_cos();
        let (sy, cy) = y.sin_cos();
        let omega = [
            -sy * dp + cy * cp * dr,
            cy * dp + sy * cp * dr,
            dy - sp * dr,
        ];
        let alpha = [
            -cy * dy * dp - sy * ddp - sy * dy * cp * dr - cy * sp * dp * dr + cy * cp * ddr,
            -sy * dy * dp + cy * ddp + cy * dy * cp * dr - sy * sp * dp * dr + sy * cp * ddr,
            ddy - cp * dp * dr - sp * ddr,
        ];
        IdmInput {
            state: PlatformState {
                position: [c[0][0], c[1][0], c[2][0]],
                rotation: rpy_to_rotation([r, p, y]),
                velocity: [c[0][1], c[1][1], c[2][1]],
                angular_velocity: omega,
            },
            accel: PlatformAcceleration {
                acceleration: [c[0][2], c[1][2], c[2][2]],
                angular_acceleration: alpha,
            },
        }
    }
}

/// Central differences of 8th order for a first derivative: offsets −4..=4.
pub const CENTRAL_8: [f64; 9] = [
    1.0 / 280.0,
    -4.0 / 105.0,
    1.0 / 5.0,
    -4.0 / 5.0,
    0.0,
    4.0 / 5.0,
    -1.0 / 5.0,
    4.0 / 105.0,
    -1.0 / 280.0,
];

/// `f'(t)` by [`CENTRAL_8`] with step `h`; error `h⁸ |f⁽⁹⁾| / 630` plus rounding.
pub fn derivative(f: impl Fn(f64) -> f64, t: f64, h: f64) -> f64 {
    CENTRAL_8
        .iter()
        .enumerate()
        .map(|(k, c)| {
            if *c == 0.0 {
                0.0
            } else {
                c * f(t + (k as f64 - 4.0) * h)
            }
        })
        .sum::<f64>()
        / h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eighth_order_difference_is_exact_to_its_truncation_bound() {
        let f = 20.0;
        let h = 5e-3;
        let d = derivative(|t| (f * t).sin(), 0.3, h);
        let bound = h.powi(8) * f.powi(9) / 630.0 + 1e-13;
        assert!((d - f * (f * 0.3).cos()).abs() < bound);
    }

    #[test]
    fn velocities_are_the_derivatives_of_the_pose() {
        let g = crate::example("asymmetric");
        let traj = Trajectory::through_workspace(&g);
        let h = 1e-3;
        for t in [0.0, 0.37, 1.9] {
            let now = traj.at(t);
            for k in 0..3 {
                let dp = derivative(|s| traj.at(s).state.position[k], t, h);
                assert!((dp - now.state.velocity[k]).abs() < 1e-10);
                let dv = derivative(|s| traj.at(s).state.velocity[k], t, h);
                assert!((dv - now.accel.acceleration[k]).abs() < 1e-9);
                let dw = derivative(|s| traj.at(s).state.angular_velocity[k], t, h);
                assert!((dw - now.accel.angular_acceleration[k]).abs() < 1e-9);
            }
            // Ṙ Rᵀ = ω̂: compare its off-diagonal entries.
            let r = now.state.rotation;
            let rd: [[f64; 3]; 3] = std::array::from_fn(|i| {
                std::array::from_fn(|j| derivative(|s| traj.at(s).state.rotation[i][j], t, h))
            });
            let w = |i: usize, j: usize| (0..3).map(|k| rd[i][k] * r[j][k]).sum::<f64>();
            let omega = now.state.angular_velocity;
            for (got, want) in [
                (w(2, 1), omega[0]),
                (w(0, 2), omega[1]),
                (w(1, 0), omega[2]),
            ] {
                assert!((got - want).abs() < 1e-10, "{got} vs {want}");
            }
        }
    }
}
