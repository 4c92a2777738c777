//! The U-P-S leg of the Gough-Stewart platform, in its own frame `(w, y, u)`:
//! kinematics, Newton-Euler dynamics, and its inertia seen at the S joint.
//!
//! In the leg frame `s = |n| y + σ u` (σ = u·s), so the leg Jacobian
//! `J = [ℓ s×u, ℓ w×u, u] = Q diag(ℓ|n|, −ℓ, 1)` with `Q = [w y u]`, and
//! `J⁻¹ = diag(1/(ℓ|n|), −1/ℓ, 1) Qᵀ`: every leg quantity below is a few
//! products of its components along `w, y, u`.

use super::super::standard::{LegStandard, wrench_local};
use super::super::vector::{
    Vec3, add, affine, combo, cross, cross_k, dot, dot_k, k_cross, mat_k, scale, scale_k, sub,
};
use super::{Actuation, Leg, Scalar};
use crate::geometry;
use crate::limits::{Check, Coordinate};

/// The numbers of one U-P-S leg that the models need, folded once from its
/// geometry.
#[derive(Clone, Copy, Debug)]
pub struct Ups {
    /// `A`, in F0.
    base: [f64; 3],
    /// `s`, in F0.
    u_axis: [f64; 3],
    /// `u0` and `w0 = s × u0`, in F0: the zero of `q1`.
    zero_direction: [f64; 3],
    zero_normal: [f64; 3],
    /// `m_c c`: the cylinder's first moment about `A`, leg frame.
    cylinder_moment: [f64; 3],
    /// The cylinder's inertia about `A` plus the rod's about its centre of
    /// mass, leg frame: both bodies turn with the same `ω_c`.
    inertia: [[f64; 3]; 3],
    rod_mass: f64,
    /// `d`: the rod's centre of mass from `B`, leg frame.
    rod_com: [f64; 3],
    actuator_inertia: f64,
    viscous: f64,
    coulomb: f64,
    u_joint_viscous: [f64; 2],
    stroke: [f64; 2],
}

impl Ups {
    pub fn new(leg: &geometry::Leg) -> Self {
        let s = leg.u_axis;
        let u0 = leg.zero_direction;
        let zero_normal = [
            s[1] * u0[2] - s[2] * u0[1],
            s[2] * u0[0] - s[0] * u0[2],
            s[0] * u0[1] - s[1] * u0[0],
        ];
        let (mc, c) = (leg.cylinder.mass, leg.cylinder.com);
        let cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
        let inertia = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                let steiner = mc * (if i == j { cc } else { 0.0 } - c[i] * c[j]);
                leg.cylinder.inertia[i][j] + steiner + leg.rod.inertia[i][j]
            })
        });
        Ups {
            base: leg.base,
            u_axis: s,
            zero_direction: u0,
            zero_normal,
            cylinder_moment: c.map(|x| mc * x),
            inertia,
            rod_mass: leg.rod.mass,
            rod_com: leg.rod.com,
            actuator_inertia: leg.actuator.inertia,
            viscous: leg.actuator.viscous,
            coulomb: leg.actuator.coulomb,
            u_joint_viscous: leg.u_joint_viscous,
            stroke: leg.actuator.stroke,
        }
    }
}

/// Where the leg is: its length, its frame, and the U joint's sine.
#[derive(Clone, Copy, Debug)]
pub struct LegPose<S> {
    /// `r = R b`: the S joint from the platform origin `p`, F0.
    pub r: Vec3<S>,
    /// `ℓ = q3` and `1/ℓ`.
    pub length: S,
    pub inv_length: S,
    /// `|n| = |s × u|` (the cosine of `q2`) and `1/|n|`.
    pub sine: S,
    pub inv_sine: S,
    /// `σ = u · s` and `κ = σ / |n|`: the spin about `u` that the U joint
    /// ties to `q1`.
    sigma: S,
    kappa: S,
    /// The leg frame, in F0.
    pub w: Vec3<S>,
    pub y: Vec3<S>,
    pub u: Vec3<S>,
}

impl<S: Scalar> LegPose<S> {
    fn new(leg: &Ups, position: Vec3<S>, r: Vec3<S>) -> Self {
        let l = std::array::from_fn(|k| affine(-leg.base[k], 1.0, position[k] + r[k]));
        let length = dot(l, l).sqrt();
        let inv_length = S::constant(1.0) / length;
        let u = scale(inv_length, l);
        let n = k_cross(leg.u_axis, u);
        let sine = dot(n, n).sqrt();
        let inv_sine = S::constant(1.0) / sine;
        let sigma = dot_k(leg.u_axis, u);
        let w = scale(inv_sine, n);
        LegPose {
            r,
            length,
            inv_length,
            sine,
            inv_sine,
            sigma,
            kappa: sigma * inv_sine,
            w,
            y: cross(u, w),
            u,
        }
    }

    /// A vector of F0 in the leg frame.
    fn in_leg(&self, v: Vec3<S>) -> Vec3<S> {
        [dot(self.w, v), dot(self.y, v), dot(self.u, v)]
    }

    /// A constant vector of F0 (gravity) in the leg frame.
    fn in_leg_frame(&self, v: [f64; 3]) -> Vec3<S> {
        [dot_k(v, self.w), dot_k(v, self.y), dot_k(v, self.u)]
    }

    /// `[q1, q2, q3]`: `q1 = atan2(u·w0, u·u0)`, `q2 = −asin(u·s)`, `q3 = ℓ`.
    fn joint_positions(&self, leg: &Ups) -> [S; 3] {
        let q1 = dot_k(leg.zero_normal, self.u).atan2(dot_k(leg.zero_direction, self.u));
        [q1, -self.sigma.asin(), self.length]
    }
}

/// How the leg moves, given the platform's twist.
#[derive(Clone, Copy, Debug)]
pub struct LegRates<S> {
    /// `[q̇1, q̇2, q̇3]`.
    pub qd: [S; 3],
    /// `ρ = q̇1 |n| = u̇ · w`.
    rho: S,
    /// `ω_c = q̇1 s + q̇2 w = (q̇2, ρ, κρ)`, leg frame.
    omega: Vec3<S>,
    /// `J̇ q̇`, leg frame: `a_B = J q̈ + J̇ q̇`.
    coriolis: Vec3<S>,
}

impl<S: Scalar> LegRates<S> {
    fn new(pose: &LegPose<S>, tip_velocity: Vec3<S>) -> Self {
        let [vw, vy, vu] = pose.in_leg(tip_velocity);
        // q̇ = J⁻¹ v_B.
        let rho = vw * pose.inv_length;
        let qd2 = -(vy * pose.inv_length);
        let qd = [rho * pose.inv_sine, qd2, vu];
        let spin = pose.kappa * rho;
        let l_spin = pose.length * spin;
        // J̇ q̇ = ℓ q̇1 q̇2 (s×w)×u + ℓ ω_c×(ω_c×u) + 2 q̇3 ω_c×u, with
        // (s×w)×u = σ w and ω_c×u = u̇ = (ρ, −q̇2, 0).
        let coriolis = [
            S::constant(2.0) * (l_spin * qd2 + vu * rho),
            l_spin * rho - S::constant(2.0) * vu * qd2,
            -(pose.length * (rho * rho + qd2 * qd2)),
        ];
        LegRates {
            qd,
            rho,
            omega: [qd2, rho, spin],
            coriolis,
        }
    }
}

/// How the leg accelerates, given `a_B`.
#[derive(Clone, Copy, Debug)]
pub struct LegAccel<S> {
    /// `a_B`, leg frame.
    a_b: Vec3<S>,
    /// `J q̈ = a_B − J̇ q̇`, leg frame.
    x: Vec3<S>,
    /// `[q̈1, q̈2, q̈3] = J⁻¹ (a_B − J̇ q̇)`.
    pub qdd: [S; 3],
    /// `ω̇_c = q̈1 s + q̈2 w + q̇1 q̇2 s×w`, leg frame.
    omega_dot: Vec3<S>,
}

impl<S: Scalar> LegAccel<S> {
    fn new(pose: &LegPose<S>, rates: &LegRates<S>, a_b: Vec3<S>) -> Self {
        let a_b = pose.in_leg(a_b);
        let x = sub(a_b, rates.coriolis);
        let (qdd, along_w) = joint_accelerations(pose, x);
        let qd2 = rates.qd[1];
        // s×w = σ y − |n| u.
        let omega_dot = [
            qdd[1],
            along_w + rates.omega[2] * qd2,
            pose.kappa * along_w - rates.rho * qd2,
        ];
        LegAccel {
            a_b,
            x,
            qdd,
            omega_dot,
        }
    }

    /// `q̈` when `a_B` is larger by `delta` (F0): `J q̈` grows by `Qᵀ delta`.
    fn shifted(&self, pose: &LegPose<S>, delta: Vec3<S>) -> [S; 3] {
        joint_accelerations(pose, add(self.x, pose.in_leg(delta))).0
    }
}

/// `q̈ = J⁻¹` of `x = J q̈` (leg frame), and `|n| q̈1`.
fn joint_accelerations<S: Scalar>(pose: &LegPose<S>, x: Vec3<S>) -> ([S; 3], S) {
    let along_w = x[0] * pose.inv_length;
    let qdd = [along_w * pose.inv_sine, -(x[1] * pose.inv_length), x[2]];
    (qdd, along_w)
}

/// What the leg's own motion asks of its joints, seen from the platform.
#[derive(Clone, Copy, Debug)]
pub struct LegLoad<S> {
    /// `[f_w, f_y]`: the leg's force on the platform normal to the leg,
    /// fixed by the passive U joint (`Γ1 = Γ2 = 0`).
    pub normal: [S; 2],
    /// `H3`: the axial force the leg's own motion takes (`tau = H3 + f_u`).
    pub axial: S,
}

impl<S: Scalar> LegLoad<S> {
    /// Newton-Euler of cylinder and rod in the leg frame, plus friction and
    /// actuator inertia.
    fn new(
        leg: &Ups,
        pose: &LegPose<S>,
        rates: &LegRates<S>,
        accel: &LegAccel<S>,
        gravity: [f64; 3],
    ) -> Self {
        let (omega, omega_dot) = (rates.omega, accel.omega_dot);
        let g = pose.in_leg_frame(gravity);
        // The rod's force: m_r (a_B + ω̇×d + ω×(ω×d) − g).
        let d = leg.rod_com;
        let a_rod = add(
            accel.a_b,
            add(cross_k(omega_dot, d), cross(omega, cross_k(omega, d))),
        );
        let f_rod = scale_k(leg.rod_mass, sub(a_rod, g));
        // Both bodies' moment about A: K ω̇ + ω×(K ω) + e×F_r − m_c c×g,
        // e = d + ℓ u the rod's centre of mass from A.
        let e_u = affine(d[2], 1.0, pose.length);
        let e_cross_f = [
            combo([(d[1], f_rod[2])]) - e_u * f_rod[1],
            e_u * f_rod[0] - combo([(d[0], f_rod[2])]),
            combo([(d[0], f_rod[1]), (-d[1], f_rod[0])]),
        ];
        let spin = add(
            mat_k(&leg.inertia, omega_dot),
            cross(omega, mat_k(&leg.inertia, omega)),
        );
        let m = add(add(spin, e_cross_f), cross_k(g, leg.cylinder_moment));
        // H1 = s·M + f1 q̇1 and H2 = w·M + f2 q̇2; f_w = −H1/(ℓ|n|), f_y = H2/ℓ.
        let [f1, f2] = leg.u_joint_viscous;
        let mut h1 = m[1] + pose.kappa * m[2];
        if f1 != 0.0 {
            h1 = h1 + combo([(f1, rates.qd[0])]) * pose.inv_sine;
        }
        let h2 = m[0] + combo([(f2, rates.qd[1])]);
        let qd3 = rates.qd[2];
        let mut axial =
            f_rod[2] + combo([(leg.actuator_inertia, accel.qdd[2]), (leg.viscous, qd3)]);
        if leg.coulomb != 0.0 {
            axial = axial + combo([(leg.coulomb, qd3.sign())]);
        }
        LegLoad {
            normal: [-(h1 * pose.inv_length), h2 * pose.inv_length],
            axial,
        }
    }

    /// [`LegLoad::new`] with standard parameters: the cylinder's ten about
    /// `A` and the rod's about `B`, both in the leg frame, which turns
    /// with them.
    fn with(
        pose: &LegPose<S>,
        rates: &LegRates<S>,
        accel: &LegAccel<S>,
        p: &LegStandard<S>,
        gravity: [f64; 3],
    ) -> Self {
        let (omega, omega_dot) = (rates.omega, accel.omega_dot);
        let g = pose.in_leg_frame(gravity);
        let (_, at_a) = wrench_local(&p.first, g.map(|x| -x), omega, omega_dot);
        let (f_rod, at_b) = wrench_local(&p.rod, sub(accel.a_b, g), omega, omega_dot);
        // About A: both moments and ℓ u × F_rod, u = (0, 0, 1).
        let l = pose.length;
        let m = [
            at_a[0] + at_b[0] - l * f_rod[1],
            at_a[1] + at_b[1] + l * f_rod[0],
            at_a[2] + at_b[2],
        ];
        let [inertia, viscous, coulomb, f1, f2] = p.friction;
        let [qd1, qd2, qd3] = rates.qd;
        // (s·M + f1 q̇1)/|n| and w·M + f2 q̇2, as in `new`.
        let h1 = m[1] + pose.kappa * m[2] + f1 * qd1 * pose.inv_sine;
        let h2 = m[0] + f2 * qd2;
        let axial = f_rod[2] + inertia * accel.qdd[2] + viscous * qd3 + coulomb * qd3.sign();
        LegLoad {
            normal: [-(h1 * pose.inv_length), h2 * pose.inv_length],
            axial,
        }
    }

    /// `f_w w + f_y y`, F0.
    fn normal_force(&self, pose: &LegPose<S>) -> Vec3<S> {
        let [fw, fy] = self.normal;
        std::array::from_fn(|k| fw * pose.w[k] + fy * pose.y[k])
    }
}

/// What `Λ` needs of a leg's bodies, in the leg frame: the whole leg's
/// inertia about `A` (`J_A = K + m_r(|e|² − e eᵀ)`, its entries `ww`, `yy`,
/// `uu`, `wy`, `wu`, `yu`), the rod's first moment about `A` across the
/// leg (`m_r e_w`, `m_r e_y`), and the mass the actuator moves along it
/// (the rod's and the actuator's inertia).
struct AboutA<S> {
    j: [S; 6],
    across: [S; 2],
    along: S,
}

impl<S: Scalar> AboutA<S> {
    /// The file's bodies, folded.
    fn folded(leg: &Ups, pose: &LegPose<S>) -> Self {
        let (k, m, d) = (&leg.inertia, leg.rod_mass, leg.rod_com);
        let e_u = affine(d[2], 1.0, pose.length);
        let e_uu = combo([(m, e_u * e_u)]);
        AboutA {
            j: [
                affine(k[0][0] + m * d[1] * d[1], 1.0, e_uu),
                affine(k[1][1] + m * d[0] * d[0], 1.0, e_uu),
                S::constant(k[2][2] + m * (d[0] * d[0] + d[1] * d[1])),
                S::constant(k[0][1] - m * d[0] * d[1]),
                affine(k[0][2], -m * d[0], e_u),
                affine(k[1][2], -m * d[1], e_u),
            ],
            across: [S::constant(m * d[0]), S::constant(m * d[1])],
            along: S::constant(m + leg.actuator_inertia),
        }
    }

    /// Standard parameters: the cylinder's ten about `A`, the rod's about
    /// `B = A + ℓu`, moved to `A` (`2(MS·c) 1 − MS cᵀ − c MSᵀ + M(|c|² − c cᵀ)`
    /// for `c = ℓu`).
    fn with(p: &LegStandard<S>, pose: &LegPose<S>) -> Self {
        let (c, r, l) = (&p.first, &p.rod, pose.length);
        let [sx, sy, sz, m] = [r[6], r[7], r[8], r[9]];
        let across_axis = l * (S::constant(2.0) * sz + m * l);
        AboutA {
            j: [
                c[0] + r[0] + across_axis,
                c[3] + r[3] + across_axis,
                c[5] + r[5],
                c[1] + r[1],
                c[2] + r[2] - l * sx,
                c[4] + r[4] - l * sy,
            ],
            across: [sx, sy],
            along: m + p.friction[0],
        }
    }

    /// `Λ = J⁻ᵀ A J⁻¹`, the leg's inertia seen at its S joint, leg frame
    /// (symmetric): the map from `J q̈` to `(−f_w, −f_y, H3)`.
    ///
    /// With `ω̇ = (−η, ε, κε)/ℓ` and `a_B = ω̇ × ℓu + ζ u` for `J q̈ = (ε, η,
    /// ζ)`, the moment about `A` is `J_A ω̇ + m_r ζ e×u` and the rod's axial
    /// force `m_r ζ + m_r (e×u)·ω̇`.
    fn at_joint(&self, pose: &LegPose<S>) -> [[S; 3]; 3] {
        let [j_ww, j_yy, j_uu, j_wy, j_wu, j_yu] = self.j;
        let kappa = pose.kappa;
        let il = pose.inv_length;
        let il2 = il * il;
        let ee = (j_yy + kappa * (S::constant(2.0) * j_yu + j_uu * kappa)) * il2;
        let eh = -((j_wy + kappa * j_wu) * il2);
        let hh = j_ww * il2;
        let ez = -(self.across[0] * il);
        let hz = -(self.across[1] * il);
        [[ee, eh, ez], [eh, hh, hz], [ez, hz, self.along]]
    }
}

/// `Q Λ Qᵀ`: a leg-frame symmetric matrix in F0.
fn to_base<S: Scalar>(pose: &LegPose<S>, lambda: &[[S; 3]; 3]) -> [[S; 3]; 3] {
    let q = [pose.w, pose.y, pose.u];
    // p[b] = Σ_a q_a Λ_ab: the columns of Q Λ.
    let p: [Vec3<S>; 3] = std::array::from_fn(|b| {
        std::array::from_fn(|i| {
            lambda[0][b] * q[0][i] + lambda[1][b] * q[1][i] + lambda[2][b] * q[2][i]
        })
    });
    let entry = |i: usize, j: usize| p[0][i] * q[0][j] + p[1][i] * q[1][j] + p[2][i] * q[2][j];
    let (xx, xy, xz, yy, yz, zz) = (
        entry(0, 0),
        entry(0, 1),
        entry(0, 2),
        entry(1, 1),
        entry(1, 2),
        entry(2, 2),
    );
    [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]]
}

impl Leg for Ups {
    type Pose<S: Scalar> = LegPose<S>;
    type Rates<S: Scalar> = LegRates<S>;
    type Accel<S: Scalar> = LegAccel<S>;
    type Load<S: Scalar> = LegLoad<S>;

    fn pose<S: Scalar>(&self, position: Vec3<S>, r: Vec3<S>) -> LegPose<S> {
        LegPose::new(self, position, r)
    }

    fn joint_positions<S: Scalar>(&self, pose: &LegPose<S>) -> [S; 3] {
        pose.joint_positions(self)
    }

    /// The length `q3` within the stroke, then the U joint's `|s × u|`.
    fn checks<S: Scalar>(&self, leg: usize, pose: &LegPose<S>) -> Vec<(Check, S)> {
        let stroke = Check::Stroke {
            leg,
            stroke: self.stroke,
            coordinate: Coordinate::Length,
        };
        vec![(stroke, pose.length), (Check::UJoint { leg }, pose.sine)]
    }

    fn line<S: Scalar>(&self, pose: &LegPose<S>) -> Vec3<S> {
        pose.u
    }

    fn rates<S: Scalar>(&self, pose: &LegPose<S>, tip_velocity: Vec3<S>) -> LegRates<S> {
        LegRates::new(pose, tip_velocity)
    }

    fn joint_velocities<S: Scalar>(&self, rates: &LegRates<S>) -> [S; 3] {
        rates.qd
    }

    fn accel<S: Scalar>(
        &self,
        pose: &LegPose<S>,
        rates: &LegRates<S>,
        tip_acceleration: Vec3<S>,
    ) -> LegAccel<S> {
        LegAccel::new(pose, rates, tip_acceleration)
    }

    fn joint_accelerations<S: Scalar>(&self, accel: &LegAccel<S>) -> [S; 3] {
        accel.qdd
    }

    fn shifted<S: Scalar>(&self, pose: &LegPose<S>, accel: &LegAccel<S>, delta: Vec3<S>) -> [S; 3] {
        accel.shifted(pose, delta)
    }

    fn load<S: Scalar>(
        &self,
        pose: &LegPose<S>,
        rates: &LegRates<S>,
        accel: &LegAccel<S>,
        gravity: [f64; 3],
    ) -> LegLoad<S> {
        LegLoad::new(self, pose, rates, accel, gravity)
    }

    fn load_with<S: Scalar>(
        &self,
        pose: &LegPose<S>,
        rates: &LegRates<S>,
        accel: &LegAccel<S>,
        parameters: &LegStandard<S>,
        gravity: [f64; 3],
    ) -> LegLoad<S> {
        LegLoad::with(pose, rates, accel, parameters, gravity)
    }

    fn normal_force<S: Scalar>(&self, pose: &LegPose<S>, load: &LegLoad<S>) -> Vec3<S> {
        load.normal_force(pose)
    }

    /// The line is the leg itself: `τ = H3 + f_u`.
    fn actuation<S: Scalar>(&self, _: &LegPose<S>, load: &LegLoad<S>) -> Actuation<S> {
        Actuation {
            offset: load.axial,
            gain: None,
        }
    }

    fn inertia_at_tip<S: Scalar>(&self, pose: &LegPose<S>) -> [[S; 3]; 3] {
        to_base(pose, &AboutA::folded(self, pose).at_joint(pose))
    }

    /// In closed form, as [`Leg::inertia_at_tip`].
    fn inertia_at_tip_with<S: Scalar>(
        &self,
        pose: &LegPose<S>,
        parameters: &LegStandard<S>,
    ) -> [[S; 3]; 3] {
        to_base(pose, &AboutA::with(parameters, pose).at_joint(pose))
    }

    /// The length `q3 = ℓ`.
    const ACTUATED: usize = 2;

    /// `∂ℓ/∂B = u`.
    fn actuated_gain<S: Scalar>(&self, _: &LegPose<S>) -> Option<S> {
        None
    }

    /// `ℓ̈ = u · a_B + u̇ · v_B` with `u̇ = (v_B − ℓ̇ u) / ℓ`: `u · a_B +
    /// (|v_B|² − ℓ̇²) / ℓ` (the U joint's angles need not be defined).
    fn actuated_acceleration<S: Scalar>(
        &self,
        pose: &LegPose<S>,
        tip_velocity: Vec3<S>,
        tip_acceleration: Vec3<S>,
    ) -> S {
        let along = dot(pose.u, tip_velocity);
        let across = dot(tip_velocity, tip_velocity) - along * along;
        dot(pose.u, tip_acceleration) + across * pose.inv_length
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Geometry;

    /// `Λ` is the linear part of the load: loads at two accelerations of `B`
    /// differ by `Λ` times the difference of `J q̈`.
    #[test]
    fn inertia_at_joint_is_the_linear_part_of_the_load() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../geometries/asymmetric.toml");
        let geometry = Geometry::from_path(path).expect("bundled geometry");
        let rotation = crate::state::rpy_to_rotation([0.05, -0.08, 0.1]);
        let position = [0.02, -0.01, 0.63];
        for spec in &geometry.legs {
            let leg = Ups::new(spec);
            let r = crate::model::vector::rotate_k(&rotation, spec.platform);
            let pose = LegPose::new(&leg, position, r);
            let rates = LegRates::new(&pose, [0.1, -0.2, 0.3]);
            let a0 = [0.3, -1.0, 2.0];
            let a1 = [-1.5, 0.7, 1.1];
            let load = |a| {
                let accel = LegAccel::new(&pose, &rates, a);
                let load = LegLoad::new(&leg, &pose, &rates, &accel, geometry.gravity);
                [-load.normal[0], -load.normal[1], load.axial]
            };
            let (h0, h1) = (load(a0), load(a1));
            let lambda = to_base(&pose, &AboutA::folded(&leg, &pose).at_joint(&pose));
            let da = sub(a1, a0);
            let predicted = pose.in_leg(std::array::from_fn(|i| dot(lambda[i], da)));
            // One scale for the three forces: the largest change.
            let scale = (0..3).fold(0.0f64, |m, k| m.max((h1[k] - h0[k]).abs()));
            for k in 0..3 {
                let dh = h1[k] - h0[k];
                assert!(
                    (predicted[k] - dh).abs() < 1e-12 * scale,
                    "component {k}: {} vs {dh}",
                    predicted[k]
                );
            }
        }
    }

    /// The forward kinematics' `ℓ̈` is the leg's own `q̈3`, from the leg frame.
    #[test]
    fn the_actuated_acceleration_is_the_joints_q3dd() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../geometries/asymmetric.toml");
        let geometry = Geometry::from_path(path).expect("bundled geometry");
        let rotation = crate::state::rpy_to_rotation([-0.1, 0.07, 0.2]);
        for spec in &geometry.legs {
            let leg = Ups::new(spec);
            let r = crate::model::vector::rotate_k(&rotation, spec.platform);
            let pose = LegPose::new(&leg, [0.01, 0.03, 0.6], r);
            let (v, a) = ([0.2, -0.1, 0.35], [1.5, 0.4, -2.0]);
            let rates = LegRates::new(&pose, v);
            let want = LegAccel::new(&pose, &rates, a).qdd[2];
            let got = leg.actuated_acceleration(&pose, v, a);
            // The size of its terms, `u · a_B` and `|v_B|² / ℓ`.
            let scale = dot(a, a).sqrt() + dot(v, v) / pose.length;
            assert!((got - want).abs() < 1e-13 * scale, "{got} vs {want}");
        }
    }
}
