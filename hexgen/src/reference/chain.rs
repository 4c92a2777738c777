//! A RUS or PUS leg (`legs.md`): its inverse geometric and kinematic models,
//! and its Newton-Euler dynamics by virtual power over its two bodies.
//!
//! The chain from the base: the actuated joint (a revolute about the motor
//! axis `s` through `A` carrying the crank, or a prismatic along the rail
//! `s` carrying the slider) puts the U joint's centre at `C`; the U joint
//! turns the rod about `a` (`s` for RUS, the slider's `s_u` for PUS), then
//! about `w = normalize(a × n)`; the rod `B − C = ℓ n` ends at the S joint.
//! The tip's Jacobian (`v_B = J q̇`) has the columns `j1` (`s × (B − A)` or
//! `s`), `ℓ |a × n| w` and `−ℓ y` (`y = n × w`), so that its inverse is
//! closed-form: `q̇1 = n·v_B / g` with `g = j1·n`, the actuated joint's
//! transmission, which vanishes at the leg's singularity.

use nalgebra::{Matrix3, Matrix3x6, Vector3};

use super::leg::skew;
use super::{Real, lift, lift3};
use crate::geometry::{Body, Leg, LegKind};
use crate::limits::{Check, Coordinate};

/// `sign(x)` with `sign(0) = 0` (Coulomb friction).
fn sign<T: Real>(x: T) -> T {
    if x > T::zero() {
        T::one()
    } else if x < T::zero() {
        -T::one()
    } else {
        T::zero()
    }
}

fn matrix<T: Real>(rows: [[f64; 3]; 3]) -> Matrix3<T> {
    Matrix3::from_fn(|i, j| lift(rows[i][j]))
}

/// The leg at one platform pose.
#[derive(Clone, Debug)]
pub(super) struct ChainPose<T = f64> {
    /// Whether the actuated joint is the crank's revolute.
    rotary: bool,
    /// `s`: the motor's axis or the rail.
    s: Vector3<T>,
    /// `a`: the U joint's first axis.
    a: Vector3<T>,
    /// `r = R b`.
    pub r: Vector3<T>,
    /// `C − A`: `r e_c` or `q1 s`.
    c: Vector3<T>,
    /// The crank's frame `[e_c, s × e_c, s]` (RUS).
    crank_frame: Matrix3<T>,
    /// `ℓ n = B − C`.
    rod: Vector3<T>,
    /// `ℓ`.
    length: T,
    /// `n`, `w`, `y = n × w`.
    pub n: Vector3<T>,
    w: Vector3<T>,
    y: Vector3<T>,
    /// `|a × n|`.
    pub sine: T,
    /// `j1`, the tip's velocity per unit actuated rate.
    j1: Vector3<T>,
    /// `g = j1·n`.
    gain: T,
    /// `|n·s|` (PUS) or `|n·(s × e_c)|` (RUS), the leg's singularity measure.
    pub cosine: T,
    /// The closure's radicand over `ℓ²`: negative where the rod cannot reach.
    pub reach: T,
    /// `[q1, q2, q3]`.
    pub q: Vector3<T>,
}

impl<T: Real> ChainPose<T> {
    /// The leg when the platform is at `(p, R)`; no check (NaNs where the
    /// rod cannot reach or a joint is exactly singular).
    pub fn new(leg: &Leg, position: &Vector3<T>, rotation: &Matrix3<T>) -> ChainPose<T> {
        let base = lift3(leg.base);
        let r = rotation * lift3(leg.platform);
        let d = position + r - base;
        let a = lift3(leg.u_axis);
        let (rotary, s, c, q1, length, reach, crank_frame) = match &leg.kind {
            LegKind::Rus(rus) => {
                let s = lift3(rus.crank_axis);
                let e1 = lift3(rus.crank_zero);
                let e2 = s.cross(&e1);
                let (radius, length) = (lift::<T>(rus.crank_length), lift::<T>(rus.rod_length));
                let (da, db) = (d.dot(&e1), d.dot(&e2));
                let two: T = lift(2.0);
                let k = (d.norm_squared() + radius * radius - length * length) / (two * radius);
                let rho2 = da * da + db * db;
                let reach = (rho2 - k * k) / (length * length);
                let sigma: T = lift(rus.branch);
                let raw = db.atan2(da) - sigma * (k / rho2.sqrt()).acos();
                // In the turn of the range, `[min, min + 2π)`.
                let min: T = lift(leg.actuator.stroke[0]);
                let turn = T::two_pi();
                let q1 = min + (raw - min) - ((raw - min) / turn).floor() * turn;
                let e_c = e1 * q1.cos() + e2 * q1.sin();
                let frame = Matrix3::from_columns(&[e_c, s.cross(&e_c), s]);
                (true, s, e_c * radius, q1, length, reach, frame)
            }
            LegKind::Pus(pus) => {
                let s = lift3(pus.slide_axis);
                let length = lift::<T>(pus.rod_length);
                let along = d.dot(&s);
                let radicand = along * along - d.norm_squared() + length * length;
                let sigma: T = lift(pus.branch);
                let q1 = along - sigma * radicand.sqrt();
                let reach = radicand / (length * length);
                (false, s, s * q1, q1, length, reach, Matrix3::identity())
            }
            LegKind::Ups => unreachable!("a U-P-S leg is a LegPose"),
        };
        let rod = d - c;
        let n = rod / rod.norm();
        let cross = a.cross(&n);
        let sine = cross.norm();
        let w = cross / sine;
        let y = n.cross(&w);
        let j1 = if rotary { s.cross(&d) } else { s };
        let gain = j1.dot(&n);
        let (cosine, q2, q3) = if rotary {
            let (e_c, t) = (
                crank_frame.column(0).into_owned(),
                crank_frame.column(1).into_owned(),
            );
            let q2 = n.dot(&t).atan2(n.dot(&e_c));
            (
                n.dot(&t).abs(),
                q2,
                -n.dot(&s).clamp(-T::one(), T::one()).asin(),
            )
        } else {
            let n0 = lift3(leg.zero_direction);
            let w0 = a.cross(&n0);
            let q2 = n.dot(&w0).atan2(n.dot(&n0));
            (
                n.dot(&s).abs(),
                q2,
                -n.dot(&a).clamp(-T::one(), T::one()).asin(),
            )
        };
        ChainPose {
            rotary,
            s,
            a,
            r,
            c,
            crank_frame,
            rod,
            length,
            n,
            w,
            y,
            sine,
            j1,
            gain,
            cosine,
            reach,
            q: Vector3::new(q1, q2, q3),
        }
    }

    /// The checks of leg `index` with their measures, in order: reach,
    /// stroke (range), U joint, then the rail or the crank.
    pub fn checks(&self, index: usize, leg: &Leg) -> [(Check, T); 4] {
        let stroke = Check::Stroke {
            leg: index,
            stroke: leg.actuator.stroke,
            coordinate: Coordinate::of(&leg.kind),
        };
        [
            (Check::Reach { leg: index }, self.reach),
            (stroke, self.q.x),
            (Check::UJoint { leg: index }, self.sine),
            self.singularity(index),
        ]
    }

    /// The leg's own singularity check (leg `index`): the crank's or the
    /// rail's, with its measure.
    pub fn singularity(&self, index: usize) -> (Check, T) {
        let check = if self.rotary {
            Check::Crank { leg: index }
        } else {
            Check::Rail { leg: index }
        };
        (check, self.cosine)
    }

    /// `g = j1·n`: the actuator's force per unit force along the rod.
    pub fn gain(&self) -> T {
        self.gain
    }

    /// `J⁻¹`, row by row from the columns' structure (module doc).
    pub fn inverse_jacobian(&self) -> Matrix3<T> {
        let (n, w, y, l) = (&self.n, &self.w, &self.y, self.length);
        let row1 = n / self.gain;
        let row2 = (w - row1 * self.j1.dot(w)) / (l * self.sine);
        let row3 = (row1 * self.j1.dot(y) - y) / l;
        Matrix3::from_rows(&[row1.transpose(), row2.transpose(), row3.transpose()])
    }

    /// `J_v = [I, −[r]×]`: the platform twist to `v_B`.
    pub fn platform_jacobian(&self) -> Matrix3x6<T> {
        let mut jv = Matrix3x6::zeros();
        jv.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&Matrix3::identity());
        jv.fixed_view_mut::<3, 3>(0, 3).copy_from(&-skew(&self.r));
        jv
    }

    /// `q̇` when the tip moves at `v_B`.
    pub fn rates(&self, tip_velocity: &Vector3<T>) -> Vector3<T> {
        self.inverse_jacobian() * tip_velocity
    }

    /// The bodies' motion for joint rates `qd` and accelerations `qdd`.
    fn motion(&self, qd: &Vector3<T>, qdd: &Vector3<T>) -> Motion<T> {
        let zero = Vector3::zeros();
        let (omega1, omega1_dot, a_c) = if self.rotary {
            let (omega, omega_dot) = (self.s * qd.x, self.s * qdd.x);
            let a_c = omega_dot.cross(&self.c) + omega.cross(&omega.cross(&self.c));
            (omega, omega_dot, a_c)
        } else {
            (zero, zero, self.s * qdd.x)
        };
        // `a` is fixed in the crank (parallel to its axis) or the slider.
        let omega_cross = omega1 + self.a * qd.y;
        let omega_cross_dot = omega1_dot + self.a * qdd.y;
        let omega_rod = omega_cross + self.w * qd.z;
        // `w` is fixed in the cross.
        let omega_rod_dot = omega_cross_dot + self.w * qdd.z + omega_cross.cross(&self.w) * qd.z;
        let a_b =
            a_c + omega_rod_dot.cross(&self.rod) + omega_rod.cross(&omega_rod.cross(&self.rod));
        Motion {
            omega1,
            omega1_dot,
            a_c,
            omega_rod,
            omega_rod_dot,
            a_b,
        }
    }

    /// `q̈` when the tip accelerates at `a_B`: `J⁻¹ (a_B − J̇ q̇)`, `J̇ q̇` the
    /// tip's acceleration at `q̈ = 0`.
    pub fn accelerations(&self, qd: &Vector3<T>, tip_acceleration: &Vector3<T>) -> Vector3<T> {
        let drift = self.motion(qd, &Vector3::zeros()).a_b;
        self.inverse_jacobian() * (tip_acceleration - drift)
    }

    /// Each body placed in F0: `(mass, com from its origin, inertia)` for
    /// the crank (origin `A`) or the slider (origin `C`), then the rod
    /// (origin `C`).
    fn bodies(&self, leg: &Leg) -> [(T, Vector3<T>, Matrix3<T>); 2] {
        let first = leg.first_body();
        let rod_frame = Matrix3::from_columns(&[self.w, self.y, self.n]);
        let place = |body: &Body, frame: &Matrix3<T>| {
            (
                lift::<T>(body.mass),
                frame * lift3(body.com),
                frame * matrix(body.inertia) * frame.transpose(),
            )
        };
        [place(first, &self.crank_frame), place(&leg.rod, &rod_frame)]
    }

    /// The bodies' partial velocities `(∂v_G/∂q̇, ∂ω/∂q̇)`, in the order of
    /// [`ChainPose::bodies`]: each body's centre of mass `com` from its origin.
    fn partials(&self, coms: [&Vector3<T>; 2]) -> [(Matrix3<T>, Matrix3<T>); 2] {
        let zero = Vector3::zeros();
        let [first, rod] = coms;
        let (first_v, first_omega, rod_v1, rod_omega1) = if self.rotary {
            let rod_v1 = self.s.cross(&(self.c + rod));
            (self.s.cross(first), self.s, rod_v1, self.s)
        } else {
            (self.s, zero, self.s, zero)
        };
        [
            (
                Matrix3::from_columns(&[first_v, zero, zero]),
                Matrix3::from_columns(&[first_omega, zero, zero]),
            ),
            (
                Matrix3::from_columns(&[rod_v1, self.a.cross(rod), self.w.cross(rod)]),
                Matrix3::from_columns(&[rod_omega1, self.a, self.w]),
            ),
        ]
    }

    /// Each body's frame and motion, in the order of [`ChainPose::bodies`],
    /// for joint rates `qd` and accelerations `qdd`: what the regressor
    /// needs to apply a body's standard parameters about its frame's origin.
    pub fn body_motions(&self, qd: &Vector3<T>, qdd: &Vector3<T>) -> [BodyMotion<T>; 2] {
        let motion = self.motion(qd, qdd);
        let zero = Vector3::zeros();
        // The partial velocities of a point at no offset: the origin's.
        let [(first_v, first_w), (rod_v, rod_w)] = self.partials([&zero, &zero]);
        let first_origin = if self.rotary { zero } else { motion.a_c };
        [
            BodyMotion {
                frame: self.crank_frame,
                origin_acceleration: first_origin,
                omega: motion.omega1,
                omega_dot: motion.omega1_dot,
                jv: first_v,
                jw: first_w,
            },
            BodyMotion {
                frame: Matrix3::from_columns(&[self.w, self.y, self.n]),
                origin_acceleration: motion.a_c,
                omega: motion.omega_rod,
                omega_dot: motion.omega_rod_dot,
                jv: rod_v,
                jw: rod_w,
            },
        ]
    }

    /// `H`: the joint forces `[Γ1, Γ2, Γ3]` its own motion needs, tip free,
    /// friction and actuator inertia included: `Σ_b F_b·∂v_Gb/∂q̇ + N_b·∂ω_b/∂q̇`
    /// with `F = m (a_G − g)`, `N = I ω̇ + ω × I ω`.
    pub fn joint_forces(
        &self,
        leg: &Leg,
        qd: &Vector3<T>,
        qdd: &Vector3<T>,
        gravity: &Vector3<T>,
    ) -> Vector3<T> {
        let motion = self.motion(qd, qdd);
        let bodies = self.bodies(leg);
        let partials = self.partials([&bodies[0].1, &bodies[1].1]);
        let origins = [
            (
                if self.rotary {
                    Vector3::zeros()
                } else {
                    motion.a_c
                },
                motion.omega1,
                motion.omega1_dot,
            ),
            (motion.a_c, motion.omega_rod, motion.omega_rod_dot),
        ];
        let mut h = Vector3::zeros();
        for ((body, (jv, jw)), (a_o, omega, omega_dot)) in
            bodies.iter().zip(&partials).zip(&origins)
        {
            let (mass, com, inertia) = body;
            let a_g = a_o + omega_dot.cross(com) + omega.cross(&omega.cross(com));
            let force = (a_g - gravity) * *mass;
            let moment = inertia * omega_dot + omega.cross(&(inertia * omega));
            h += jv.transpose() * force + jw.transpose() * moment;
        }
        let actuator = &leg.actuator;
        let [f2, f3] = leg.u_joint_viscous.map(lift::<T>);
        h.x += lift::<T>(actuator.inertia) * qdd.x
            + lift::<T>(actuator.viscous) * qd.x
            + lift::<T>(actuator.coulomb) * sign(qd.x);
        h.y += f2 * qd.y;
        h.z += f3 * qd.z;
        h
    }

    /// `A`, with `H = A q̈ + h`: `Σ_b m J_vᵀ J_v + J_ωᵀ I J_ω`, plus the
    /// actuator's inertia on `q1`.
    pub fn mass_matrix(&self, leg: &Leg) -> Matrix3<T> {
        let bodies = self.bodies(leg);
        let partials = self.partials([&bodies[0].1, &bodies[1].1]);
        let mut a = Matrix3::zeros();
        for ((mass, _, inertia), (jv, jw)) in bodies.iter().zip(&partials) {
            a += jv.transpose() * jv * *mass + jw.transpose() * inertia * jw;
        }
        a[(0, 0)] += lift::<T>(leg.actuator.inertia);
        a
    }

    /// The force the leg puts on the platform normal to `n`, fixed by its
    /// passive joints (`Γ2 = Γ3 = 0` in `Γ = H + Jᵀ f`), and the actuator's
    /// force `τ = offset + g λ` for the force `λ` along `n`.
    pub fn normal_force(&self, h: &Vector3<T>) -> (Vector3<T>, T, T) {
        let f_w = -h.y / (self.length * self.sine);
        let f_y = h.z / self.length;
        let normal = self.w * f_w + self.y * f_y;
        (normal, h.x + self.j1.dot(&normal), self.gain)
    }
}

/// One body of the leg at one motion, in F0: its axes (crank `[e_c, s ×
/// e_c, s]`, slider F0's, rod `[w, y, n]`), its origin's acceleration (`A`
/// fixed, or `C`), `ω`, `ω̇`, and its origin's partial velocities
/// `∂v_O/∂q̇`, `∂ω/∂q̇` (columns `q1, q2, q3`).
pub(super) struct BodyMotion<T> {
    pub frame: Matrix3<T>,
    pub origin_acceleration: Vector3<T>,
    pub omega: Vector3<T>,
    pub omega_dot: Vector3<T>,
    pub jv: Matrix3<T>,
    pub jw: Matrix3<T>,
}

/// The bodies' motion for given joint rates and accelerations.
struct Motion<T> {
    omega1: Vector3<T>,
    omega1_dot: Vector3<T>,
    a_c: Vector3<T>,
    omega_rod: Vector3<T>,
    omega_rod_dot: Vector3<T>,
    a_b: Vector3<T>,
}
