//! The platform: its Newton-Euler wrench and its mass matrix, about `p`, in F0.
//!
//! About the body-fixed point `p`, with `m c` the platform's first moment and
//! `I_o` its inertia about `p` (both constant in Fp):
//! `F = m (a − g) + α × (m c) + ω × (ω × m c)` and
//! `M_p = R (I_o α' + ω' × I_o ω') + m c × (a − g)`, primes in Fp.

use super::Scalar;
use super::vector::{Vec3, add, cross, mat_k, rotate, rotate_back, rotate_k, scale_k, sub};
use crate::geometry::Geometry;
use crate::state::PlatformState;

/// The platform's numbers, folded once from the geometry.
#[derive(Clone, Copy, Debug)]
pub struct PlatformConstants {
    mass: f64,
    /// `m c`, Fp.
    moment: [f64; 3],
    /// `I_o = I + m (|c|² − c cᵀ)`: the inertia about `p`, Fp.
    inertia: [[f64; 3]; 3],
    gravity: [f64; 3],
}

impl PlatformConstants {
    pub fn new(geometry: &Geometry) -> Self {
        let body = &geometry.platform;
        let (m, c) = (body.mass, body.com);
        let cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
        PlatformConstants {
            mass: m,
            moment: c.map(|x| m * x),
            inertia: std::array::from_fn(|i| {
                std::array::from_fn(|j| {
                    body.inertia[i][j] + m * (if i == j { cc } else { 0.0 } - c[i] * c[j])
                })
            }),
            gravity: geometry.gravity,
        }
    }

    /// `m R c`, F0.
    pub fn moment<S: Scalar>(&self, motion: &PlatformState<S>) -> Vec3<S> {
        rotate_k(&motion.rotation, self.moment)
    }

    /// `[F; M_p]`, the wrench the legs must apply to the platform at this
    /// acceleration `[a, α]` (none: zero, the bias `h_p` of the direct model).
    pub fn wrench<S: Scalar>(
        &self,
        motion: &PlatformState<S>,
        moment: Vec3<S>,
        acceleration: Option<(Vec3<S>, Vec3<S>)>,
    ) -> [S; 6] {
        let rotation = &motion.rotation;
        let omega = motion.angular_velocity;
        let omega_p = rotate_back(rotation, omega);
        let mut torque = cross(omega_p, mat_k(&self.inertia, omega_p));
        let g = self.gravity.map(S::constant);
        let centripetal = cross(omega, cross(omega, moment));
        let (force, moment_arm_accel) = match acceleration {
            Some((a, alpha)) => {
                torque = add(torque, mat_k(&self.inertia, rotate_back(rotation, alpha)));
                let a_g = sub(a, g);
                let force = add(
                    scale_k(self.mass, a_g),
                    add(cross(alpha, moment), centripetal),
                );
                (force, a_g)
            }
            None => {
                let minus_g = g.map(|x| -x);
                (add(scale_k(self.mass, minus_g), centripetal), minus_g)
            }
        };
        let torque = add(rotate(rotation, torque), cross(moment, moment_arm_accel));
        [
            force[0], force[1], force[2], torque[0], torque[1], torque[2],
        ]
    }

    /// `A_p`, upper triangle (`i ≤ j`; the rest is zero):
    /// `[[m 1, −(m c)^], [(m c)^, R I_o Rᵀ]]`.
    pub fn mass_matrix<S: Scalar>(
        &self,
        motion: &PlatformState<S>,
        moment: Vec3<S>,
    ) -> [[S; 6]; 6] {
        let zero = S::constant(0.0);
        let mut a = [[zero; 6]; 6];
        let m = S::constant(self.mass);
        (a[0][0], a[1][1], a[2][2]) = (m, m, m);
        let [cx, cy, cz] = moment;
        a[0][4] = cz;
        a[0][5] = -cy;
        a[1][3] = -cz;
        a[1][5] = cx;
        a[2][3] = cy;
        a[2][4] = -cx;
        let rotation = &motion.rotation;
        // (R I_o) row by row, then its products with the rows of R.
        let ri = rotation.map(|row| {
            std::array::from_fn(|j| {
                super::vector::combo([
                    (self.inertia[0][j], row[0]),
                    (self.inertia[1][j], row[1]),
                    (self.inertia[2][j], row[2]),
                ])
            })
        });
        for i in 0..3 {
            for j in i..3 {
                a[3 + i][3 + j] = super::vector::dot(ri[i], rotation[j]);
            }
        }
        a
    }
}
