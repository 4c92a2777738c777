//! The RUS and PUS legs of `legs.md` as one [`Leg`]: an actuated joint at
//! the base (a crank's revolute, or a slider's prismatic) carrying a U joint
//! at `C`, and a rod `B − C = ℓ n` of fixed length to the S joint.
//!
//! Written from the closure `|B − C| = ℓ` and its derivatives: the actuated
//! rate is `q̇1 = n·v_B / g` with `g = n·∂B/∂q1` (the transmission); the
//! rod's angular velocity normal to `n` is `n × ṅ`, `ṅ = (v_B − v_C)/ℓ`,
//! split over the U joint's axes `a` and `w` (`a·y = |a × n|`, `w ⊥ a`);
//! the joint forces by Newton-Euler from the rod back to the base (the
//! rod's moment about `C` on `w` and `a`, then the whole leg's on the
//! actuated joint), and the inertia at the tip `Λ = J⁻ᵀ A J⁻¹` from the
//! same equations at rest with unit joint accelerations.

use super::super::standard::{self, LegStandard};
use super::super::vector::{
    Vec3, add, affine, combo, cross, dot, dot_k, k_cross, mat_k, scale, scale_k, sub, zero,
};
use super::{Actuation, Leg, Scalar};
use crate::geometry::{self, Body, LegKind};
use crate::limits::{Check, Coordinate};

/// The actuated joint's constants.
#[derive(Clone, Copy, Debug)]
enum Joint {
    /// The crank: `s`, `e1`, `e2 = s × e1`, `r`, and the centre `m` and
    /// `(cos m, sin m)` of the range's turn `[min, min + 2π)`.
    Crank {
        e1: [f64; 3],
        e2: [f64; 3],
        radius: f64,
        centre: f64,
        turn: [f64; 2],
    },
    /// The slider on its rail `s`.
    Slider,
}

/// The numbers of one RUS or PUS leg the models need, folded once.
#[derive(Clone, Copy, Debug)]
pub struct Chain {
    joint: Joint,
    /// `A`, `s` (motor axis or rail), `a` (the U joint's first axis).
    base: [f64; 3],
    s: [f64; 3],
    a: [f64; 3],
    /// PUS: `n0` and `w0 = a × n0`, the zero of `q2`.
    zero: [f64; 3],
    zero_normal: [f64; 3],
    /// `σ`, `ℓ`.
    branch: f64,
    rod_length: f64,
    first: Body,
    rod: Body,
    actuator_inertia: f64,
    viscous: f64,
    coulomb: f64,
    u_joint_viscous: [f64; 2],
    stroke: [f64; 2],
}

fn cross_f(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

impl Chain {
    /// The constants of a RUS or PUS leg (`None` for a U-P-S leg).
    pub fn new(leg: &geometry::Leg) -> Option<Self> {
        let (joint, s, branch, rod_length, first) = match &leg.kind {
            LegKind::Rus(rus) => {
                let centre = leg.actuator.stroke[0] + std::f64::consts::PI;
                let joint = Joint::Crank {
                    e1: rus.crank_zero,
                    e2: cross_f(rus.crank_axis, rus.crank_zero),
                    radius: rus.crank_length,
                    centre,
                    turn: [centre.cos(), centre.sin()],
                };
                (joint, rus.crank_axis, rus.branch, rus.rod_length, rus.crank)
            }
            LegKind::Pus(pus) => (
                Joint::Slider,
                pus.slide_axis,
                pus.branch,
                pus.rod_length,
                pus.slider,
            ),
            LegKind::Ups => return None,
        };
        Some(Chain {
            joint,
            base: leg.base,
            s,
            a: leg.u_axis,
            zero: leg.zero_direction,
            zero_normal: cross_f(leg.u_axis, leg.zero_direction),
            branch,
            rod_length,
            first,
            rod: leg.rod,
            actuator_inertia: leg.actuator.inertia,
            viscous: leg.actuator.viscous,
            coulomb: leg.actuator.coulomb,
            u_joint_viscous: leg.u_joint_viscous,
            stroke: leg.actuator.stroke,
        })
    }

    fn rotary(&self) -> bool {
        matches!(self.joint, Joint::Crank { .. })
    }
}

/// Where the leg is.
#[derive(Clone, Copy, Debug)]
pub struct ChainPose<S> {
    q: [S; 3],
    /// The closure's radicand over `ℓ²`.
    reach: S,
    /// `e_c` and `t = s × e_c` (RUS; PUS: unused zeros).
    e_c: Vec3<S>,
    t: Vec3<S>,
    /// `C − A`.
    c: Vec3<S>,
    n: Vec3<S>,
    w: Vec3<S>,
    y: Vec3<S>,
    sine: S,
    /// `j1 = ∂B/∂q1` and `g = j1·n`.
    j1: Vec3<S>,
    gain: S,
}

/// How it moves.
#[derive(Clone, Copy, Debug)]
pub struct ChainRates<S> {
    qd: [S; 3],
    /// `v_B − v_C`.
    relative: Vec3<S>,
    /// The first body's, the cross's and the rod's angular velocities.
    omega_first: Vec3<S>,
    omega_cross: Vec3<S>,
    omega_rod: Vec3<S>,
}

/// How it accelerates.
#[derive(Clone, Copy, Debug)]
pub struct ChainAccel<S> {
    qdd: [S; 3],
    kinematics: Kinematics<S>,
}

/// The joint and body motion the Newton-Euler equations take.
#[derive(Clone, Copy, Debug)]
struct Kinematics<S> {
    qd: [S; 3],
    qdd: [S; 3],
    omega_first: Vec3<S>,
    omega_first_dot: Vec3<S>,
    a_c: Vec3<S>,
    omega_rod: Vec3<S>,
    omega_rod_dot: Vec3<S>,
}

/// What the leg's motion asks of its joints: `[H1, H2, H3]`.
#[derive(Clone, Copy, Debug)]
pub struct ChainLoad<S> {
    h: [S; 3],
}

fn vec_k<S: Scalar>(k: [f64; 3], x: S) -> Vec3<S> {
    k.map(|c| combo([(c, x)]))
}

/// `x` (given in the frame `[e0, e1, e2]`) in F0.
fn from_frame<S: Scalar>(frame: [Vec3<S>; 3], x: [S; 3]) -> Vec3<S> {
    std::array::from_fn(|i| x[0] * frame[0][i] + x[1] * frame[1][i] + x[2] * frame[2][i])
}

/// A frame's axes as constants where they are (the slider's, F0's).
fn constant_frame<S: Scalar>() -> [Vec3<S>; 3] {
    let one = S::constant(1.0);
    [
        [one, zero(), zero()],
        [zero(), one, zero()],
        [zero(), zero(), one],
    ]
}

impl Chain {
    fn pose<S: Scalar>(&self, position: Vec3<S>, r: Vec3<S>) -> ChainPose<S> {
        let d: Vec3<S> = std::array::from_fn(|k| affine(-self.base[k], 1.0, position[k] + r[k]));
        let l = self.rod_length;
        let dd = dot(d, d);
        let (q1, reach, e_c, t, c, j1) = match self.joint {
            Joint::Crank {
                e1,
                e2,
                radius,
                centre,
                turn,
            } => {
                let (x, y) = (dot_k(e1, d), dot_k(e2, d));
                let k = affine((radius * radius - l * l) / (2.0 * radius), 0.5 / radius, dd);
                let rho2 = x * x + y * y;
                let h2 = rho2 - k * k;
                let h = h2.sqrt();
                let sigma_h = combo([(self.branch, h)]);
                // D·e_c = k and D·t = σ h, in the plane of e1, e2.
                let cos = (x * k + y * sigma_h) / rho2;
                let sin = (y * k - x * sigma_h) / rho2;
                // The angle in the turn centred on `centre`.
                let [cm, sm] = turn;
                let along = combo([(cm, cos), (sm, sin)]);
                let across = combo([(cm, sin), (-sm, cos)]);
                let q1 = affine(centre, 1.0, across.atan2(along));
                let e_c: Vec3<S> = std::array::from_fn(|i| combo([(e1[i], cos), (e2[i], sin)]));
                let t: Vec3<S> = std::array::from_fn(|i| combo([(e2[i], cos), (-e1[i], sin)]));
                let c = scale_k(radius, e_c);
                (
                    q1,
                    h2 * S::constant(1.0 / (l * l)),
                    e_c,
                    t,
                    c,
                    k_cross(self.s, d),
                )
            }
            Joint::Slider => {
                let along = dot_k(self.s, d);
                let radicand = affine(l * l, 1.0, along * along - dd);
                let q1 = along - combo([(self.branch, radicand.sqrt())]);
                let z = [zero(); 3];
                let j1 = vec_k(self.s, S::constant(1.0));
                (
                    q1,
                    radicand * S::constant(1.0 / (l * l)),
                    z,
                    z,
                    vec_k(self.s, q1),
                    j1,
                )
            }
        };
        let n = scale_k(1.0 / l, sub(d, c));
        let across = k_cross(self.a, n);
        let sine = dot(across, across).sqrt();
        let w = scale(S::constant(1.0) / sine, across);
        let y = cross(n, w);
        let (q2, q3) = if self.rotary() {
            (dot(n, t).atan2(dot(n, e_c)), -dot_k(self.s, n).asin())
        } else {
            (
                dot_k(self.zero_normal, n).atan2(dot_k(self.zero, n)),
                -dot_k(self.a, n).asin(),
            )
        };
        ChainPose {
            q: [q1, q2, q3],
            reach,
            e_c,
            t,
            c,
            n,
            w,
            y,
            sine,
            j1,
            gain: dot(j1, n),
        }
    }

    /// `J⁻¹ v`: the joint rates for a tip velocity `v` (linear in it).
    fn inverse<S: Scalar>(&self, pose: &ChainPose<S>, v: Vec3<S>) -> ([S; 3], Vec3<S>) {
        let (qd1, relative) = self.actuated_rate(pose, v);
        // n × ṅ: the rod's angular velocity normal to n.
        let normal = scale_k(1.0 / self.rod_length, cross(pose.n, relative));
        let qd3 = dot(normal, pose.w);
        let turn = dot(normal, pose.y) / pose.sine;
        let qd2 = if self.rotary() { turn - qd1 } else { turn };
        ([qd1, qd2, qd3], relative)
    }

    /// `q̇1` for a tip velocity `v`, and `v_B − v_C`: the actuator's rate
    /// needs only the rod's line, not the U joint's angles.
    fn actuated_rate<S: Scalar>(&self, pose: &ChainPose<S>, v: Vec3<S>) -> (S, Vec3<S>) {
        let qd1 = dot(pose.n, v) / pose.gain;
        let v_c = match self.joint {
            Joint::Crank { radius, .. } => scale(combo([(radius, qd1)]), pose.t),
            Joint::Slider => vec_k(self.s, qd1),
        };
        (qd1, sub(v, v_c))
    }

    /// `q̈1` and `a_C` for a tip acceleration `a_b`, from the rod's fixed
    /// length: `d²/dt² |B − C|² = 0`, `ℓ n·(a_B − a_C) + |v_B − v_C|² = 0`.
    fn actuated_accel<S: Scalar>(
        &self,
        pose: &ChainPose<S>,
        qd1: S,
        relative: Vec3<S>,
        a_b: Vec3<S>,
    ) -> (S, Vec3<S>) {
        let l = self.rod_length;
        let spread = dot(relative, relative);
        match self.joint {
            Joint::Crank { radius, .. } => {
                // a_C = r (q̈1 t − q̇1² e_c).
                let centripetal = combo([(radius, qd1 * qd1)]);
                let qdd1 = (dot(pose.n, a_b)
                    + combo([(1.0 / l, spread)])
                    + centripetal * dot(pose.n, pose.e_c))
                    / pose.gain;
                let a_c = sub(
                    scale(combo([(radius, qdd1)]), pose.t),
                    scale(centripetal, pose.e_c),
                );
                (qdd1, a_c)
            }
            Joint::Slider => {
                let qdd1 = (dot(pose.n, a_b) + combo([(1.0 / l, spread)])) / pose.gain;
                (qdd1, vec_k(self.s, qdd1))
            }
        }
    }

    fn rates<S: Scalar>(&self, pose: &ChainPose<S>, v_b: Vec3<S>) -> ChainRates<S> {
        let (qd, relative) = self.inverse(pose, v_b);
        let omega_first = if self.rotary() {
            vec_k(self.s, qd[0])
        } else {
            [zero(); 3]
        };
        let omega_cross = add(omega_first, vec_k(self.a, qd[1]));
        ChainRates {
            qd,
            relative,
            omega_first,
            omega_cross,
            omega_rod: add(omega_cross, scale(qd[2], pose.w)),
        }
    }

    fn accel<S: Scalar>(
        &self,
        pose: &ChainPose<S>,
        rates: &ChainRates<S>,
        a_b: Vec3<S>,
    ) -> ChainAccel<S> {
        let [qd1, _, qd3] = rates.qd;
        let l = self.rod_length;
        let (qdd1, a_c) = self.actuated_accel(pose, qd1, rates.relative, a_b);
        // ω̇_rod normal to n: n × ((a_B − a_C)/ℓ − ω × (ω × n)).
        let omega = rates.omega_rod;
        let bend = sub(
            scale_k(1.0 / l, sub(a_b, a_c)),
            cross(omega, cross(omega, pose.n)),
        );
        let normal = cross(pose.n, bend);
        let qdd3 = dot(normal, pose.w);
        // ω̇_rod·y = (q̈ about a) |a × n| + q̇3 (ω_cross × w)·y, (ω_cross × w)·y = ω_cross·n.
        let turn = (dot(normal, pose.y) - qd3 * dot(rates.omega_cross, pose.n)) / pose.sine;
        let qdd2 = if self.rotary() { turn - qdd1 } else { turn };
        let qdd = [qdd1, qdd2, qdd3];
        ChainAccel {
            qdd,
            kinematics: self.kinematics(pose, rates, qdd, a_c),
        }
    }

    /// The bodies' motion at joint accelerations `qdd` (`a_c` the U joint
    /// centre's acceleration they give).
    fn kinematics<S: Scalar>(
        &self,
        pose: &ChainPose<S>,
        rates: &ChainRates<S>,
        qdd: [S; 3],
        a_c: Vec3<S>,
    ) -> Kinematics<S> {
        let omega_first_dot = if self.rotary() {
            vec_k(self.s, qdd[0])
        } else {
            [zero(); 3]
        };
        let omega_cross_dot = add(omega_first_dot, vec_k(self.a, qdd[1]));
        let omega_rod_dot = add(
            add(omega_cross_dot, scale(qdd[2], pose.w)),
            scale(rates.qd[2], cross(rates.omega_cross, pose.w)),
        );
        Kinematics {
            qd: rates.qd,
            qdd,
            omega_first: rates.omega_first,
            omega_first_dot,
            a_c,
            omega_rod: rates.omega_rod,
            omega_rod_dot,
        }
    }

    /// Newton-Euler from the rod back to the base: `[H1, H2, H3]`; friction
    /// only where `friction`, the actuator's inertia always.
    fn newton_euler<S: Scalar>(
        &self,
        pose: &ChainPose<S>,
        k: &Kinematics<S>,
        gravity: [f64; 3],
        friction: bool,
    ) -> [S; 3] {
        let rod_frame = [pose.w, pose.y, pose.n];
        let (f_rod, m_rod) = wrench(
            &self.rod,
            rod_frame,
            k.a_c,
            k.omega_rod,
            k.omega_rod_dot,
            gravity,
        );
        let arm = from_frame(rod_frame, self.rod.com.map(S::constant));
        // The rod's inertial wrench about C.
        let about_c = add(m_rod, cross(arm, f_rod));
        let mut h3 = dot(pose.w, about_c);
        let mut h2 = dot_k(self.a, about_c);
        let mut h1 = match self.joint {
            Joint::Crank { .. } => {
                let frame = [pose.e_c, pose.t, self.s.map(S::constant)];
                let (f, m) = wrench(
                    &self.first,
                    frame,
                    [zero(); 3],
                    k.omega_first,
                    k.omega_first_dot,
                    gravity,
                );
                let arm_first = from_frame(frame, self.first.com.map(S::constant));
                // Both bodies' moment about A, on the motor's axis.
                let about_a = add(
                    add(m, cross(arm_first, f)),
                    add(about_c, cross(pose.c, f_rod)),
                );
                dot_k(self.s, about_a)
            }
            Joint::Slider => {
                let (f, _) = wrench(
                    &self.first,
                    constant_frame(),
                    k.a_c,
                    [zero(); 3],
                    [zero(); 3],
                    gravity,
                );
                dot_k(self.s, add(f, f_rod))
            }
        };
        let [qd1, qd2, qd3] = k.qd;
        h1 = h1 + combo([(self.actuator_inertia, k.qdd[0])]);
        if friction {
            h1 = h1 + combo([(self.viscous, qd1)]);
            if self.coulomb != 0.0 {
                h1 = h1 + combo([(self.coulomb, qd1.sign())]);
            }
            let [f2, f3] = self.u_joint_viscous;
            h2 = h2 + combo([(f2, qd2)]);
            h3 = h3 + combo([(f3, qd3)]);
        }
        [h1, h2, h3]
    }

    /// [`Chain::newton_euler`] with standard parameters: the crank's ten
    /// about `A` in its axes `(e_c, t, s)`, the slider's about `C` in F0's,
    /// the rod's about `C` in `(w, y, n)`.
    fn newton_euler_with<S: Scalar>(
        &self,
        pose: &ChainPose<S>,
        k: &Kinematics<S>,
        p: &LegStandard<S>,
        gravity: [f64; 3],
    ) -> [S; 3] {
        let rod_frame = [pose.w, pose.y, pose.n];
        let (f_rod, about_c) = standard::wrench(
            &p.rod,
            rod_frame,
            k.a_c,
            k.omega_rod,
            k.omega_rod_dot,
            gravity,
        );
        let h3 = dot(pose.w, about_c);
        let h2 = dot_k(self.a, about_c);
        let h1 = match self.joint {
            Joint::Crank { .. } => {
                let frame = [pose.e_c, pose.t, self.s.map(S::constant)];
                let (_, about_a) = standard::wrench(
                    &p.first,
                    frame,
                    [zero(); 3],
                    k.omega_first,
                    k.omega_first_dot,
                    gravity,
                );
                dot_k(self.s, add(about_a, add(about_c, cross(pose.c, f_rod))))
            }
            Joint::Slider => {
                let (f, _) = standard::wrench(
                    &p.first,
                    standard::base_axes(),
                    k.a_c,
                    [zero(); 3],
                    [zero(); 3],
                    gravity,
                );
                dot_k(self.s, add(f, f_rod))
            }
        };
        let [inertia, viscous, coulomb, f2, f3] = p.friction;
        let [qd1, qd2, qd3] = k.qd;
        [
            h1 + inertia * k.qdd[0] + viscous * qd1 + coulomb * qd1.sign(),
            h2 + f2 * qd2,
            h3 + f3 * qd3,
        ]
    }

    /// `Λ = J⁻ᵀ A J⁻¹`, `A`'s column `k` the joint forces `joint_forces`
    /// gives at rest for a unit `q̈_k` (without gravity or friction).
    fn tip_inertia<S: Scalar>(
        &self,
        pose: &ChainPose<S>,
        joint_forces: impl Fn(&Kinematics<S>) -> [S; 3],
    ) -> [[S; 3]; 3] {
        let still = ChainRates {
            qd: [zero(); 3],
            relative: [zero(); 3],
            omega_first: [zero(); 3],
            omega_cross: [zero(); 3],
            omega_rod: [zero(); 3],
        };
        let columns: [[S; 3]; 3] = std::array::from_fn(|k| {
            let qdd: [S; 3] = std::array::from_fn(|i| S::constant(if i == k { 1.0 } else { 0.0 }));
            let a_c = match self.joint {
                Joint::Crank { radius, .. } => scale_k(radius, scale(qdd[0], pose.t)),
                Joint::Slider => vec_k(self.s, qdd[0]),
            };
            joint_forces(&self.kinematics(pose, &still, qdd, a_c))
        });
        // A[r][c] = columns[c][r]; M = A J⁻¹, Λ = J⁻ᵀ M.
        let inv = self.inverse_matrix(pose);
        let m: [[S; 3]; 3] = std::array::from_fn(|r| {
            std::array::from_fn(|c| {
                columns[0][r] * inv[0][c] + columns[1][r] * inv[1][c] + columns[2][r] * inv[2][c]
            })
        });
        std::array::from_fn(|r| {
            std::array::from_fn(|c| inv[0][r] * m[0][c] + inv[1][r] * m[1][c] + inv[2][r] * m[2][c])
        })
    }

    /// `J⁻¹` as rows: column `i` is `J⁻¹ e_i`.
    fn inverse_matrix<S: Scalar>(&self, pose: &ChainPose<S>) -> [[S; 3]; 3] {
        let unit = |i: usize| std::array::from_fn(|k| S::constant(if k == i { 1.0 } else { 0.0 }));
        let columns: [[S; 3]; 3] = std::array::from_fn(|i| self.inverse(pose, unit(i)).0);
        std::array::from_fn(|r| std::array::from_fn(|c| columns[c][r]))
    }
}

/// A body's inertial-minus-gravity wrench `(F, N)`, `N` about its centre of
/// mass, for its frame's origin accelerating at `a_o` and turning at `ω`.
fn wrench<S: Scalar>(
    body: &Body,
    frame: [Vec3<S>; 3],
    a_o: Vec3<S>,
    omega: Vec3<S>,
    omega_dot: Vec3<S>,
    gravity: [f64; 3],
) -> (Vec3<S>, Vec3<S>) {
    let arm = from_frame(frame, body.com.map(S::constant));
    let a_g = add(
        add(a_o, cross(omega_dot, arm)),
        cross(omega, cross(omega, arm)),
    );
    let force: Vec3<S> =
        std::array::from_fn(|i| combo([(body.mass, a_g[i] - S::constant(gravity[i]))]));
    // In the body's frame, where the inertia is the file's numbers.
    let local = |v: Vec3<S>| [dot(frame[0], v), dot(frame[1], v), dot(frame[2], v)];
    let (w, wd) = (local(omega), local(omega_dot));
    let moment = add(mat_k(&body.inertia, wd), cross(w, mat_k(&body.inertia, w)));
    (force, from_frame(frame, moment))
}

impl Leg for Chain {
    type Pose<S: Scalar> = ChainPose<S>;
    type Rates<S: Scalar> = ChainRates<S>;
    type Accel<S: Scalar> = ChainAccel<S>;
    type Load<S: Scalar> = ChainLoad<S>;

    fn pose<S: Scalar>(&self, position: Vec3<S>, r: Vec3<S>) -> ChainPose<S> {
        Chain::pose(self, position, r)
    }

    fn joint_positions<S: Scalar>(&self, pose: &ChainPose<S>) -> [S; 3] {
        pose.q
    }

    /// The reach, `q1` within its stroke (range), the U joint's `|a × n|`,
    /// then the rail's `|n·s|` or the crank's `|n·t|`.
    fn checks<S: Scalar>(&self, leg: usize, pose: &ChainPose<S>) -> Vec<(Check, S)> {
        let (coordinate, own, cosine) = if self.rotary() {
            (
                Coordinate::Angle,
                Check::Crank { leg },
                dot(pose.n, pose.t).abs(),
            )
        } else {
            (Coordinate::Length, Check::Rail { leg }, pose.gain.abs())
        };
        let stroke = Check::Stroke {
            leg,
            stroke: self.stroke,
            coordinate,
        };
        vec![
            (Check::Reach { leg }, pose.reach),
            (stroke, pose.q[0]),
            (Check::UJoint { leg }, pose.sine),
            (own, cosine),
        ]
    }

    fn line<S: Scalar>(&self, pose: &ChainPose<S>) -> Vec3<S> {
        pose.n
    }

    fn rates<S: Scalar>(&self, pose: &ChainPose<S>, tip_velocity: Vec3<S>) -> ChainRates<S> {
        Chain::rates(self, pose, tip_velocity)
    }

    fn joint_velocities<S: Scalar>(&self, rates: &ChainRates<S>) -> [S; 3] {
        rates.qd
    }

    fn accel<S: Scalar>(
        &self,
        pose: &ChainPose<S>,
        rates: &ChainRates<S>,
        tip_acceleration: Vec3<S>,
    ) -> ChainAccel<S> {
        Chain::accel(self, pose, rates, tip_acceleration)
    }

    fn joint_accelerations<S: Scalar>(&self, accel: &ChainAccel<S>) -> [S; 3] {
        accel.qdd
    }

    /// `q̈` is affine in `a_B`, with slope `J⁻¹`.
    fn shifted<S: Scalar>(
        &self,
        pose: &ChainPose<S>,
        accel: &ChainAccel<S>,
        delta: Vec3<S>,
    ) -> [S; 3] {
        let (more, _) = self.inverse(pose, delta);
        std::array::from_fn(|k| accel.qdd[k] + more[k])
    }

    fn load<S: Scalar>(
        &self,
        pose: &ChainPose<S>,
        _rates: &ChainRates<S>,
        accel: &ChainAccel<S>,
        gravity: [f64; 3],
    ) -> ChainLoad<S> {
        ChainLoad {
            h: self.newton_euler(pose, &accel.kinematics, gravity, true),
        }
    }

    fn load_with<S: Scalar>(
        &self,
        pose: &ChainPose<S>,
        _rates: &ChainRates<S>,
        accel: &ChainAccel<S>,
        parameters: &LegStandard<S>,
        gravity: [f64; 3],
    ) -> ChainLoad<S> {
        ChainLoad {
            h: self.newton_euler_with(pose, &accel.kinematics, parameters, gravity),
        }
    }

    /// `Γ2 = Γ3 = 0` in `Γ = H + Jᵀ f`, with `J`'s columns `ℓ|a × n| w`, `−ℓ y`
    /// for `q2`, `q3`.
    fn normal_force<S: Scalar>(&self, pose: &ChainPose<S>, load: &ChainLoad<S>) -> Vec3<S> {
        let l = self.rod_length;
        let f_w = -(load.h[1] / (pose.sine * S::constant(l)));
        let f_y = load.h[2] * S::constant(1.0 / l);
        add(scale(f_w, pose.w), scale(f_y, pose.y))
    }

    /// `τ = H1 + j1·f = H1 + j1·f⊥ + g λ`.
    fn actuation<S: Scalar>(&self, pose: &ChainPose<S>, load: &ChainLoad<S>) -> Actuation<S> {
        let normal = self.normal_force(pose, load);
        Actuation {
            offset: load.h[0] + dot(pose.j1, normal),
            gain: Some(pose.gain),
        }
    }

    /// `Λ = J⁻ᵀ A J⁻¹`, `A`'s column `k` the joint forces at rest, without
    /// gravity or friction, for `q̈ = e_k`.
    fn inertia_at_tip<S: Scalar>(&self, pose: &ChainPose<S>) -> [[S; 3]; 3] {
        self.tip_inertia(pose, |kinematics| {
            self.newton_euler(pose, kinematics, [0.0; 3], false)
        })
    }

    /// The same `J⁻ᵀ A J⁻¹`, `A`'s columns from the bodies' standard
    /// parameters (cheaper than reading `Λ` off three loads at unit tip
    /// accelerations, each through `J⁻¹` again: the test's check).
    fn inertia_at_tip_with<S: Scalar>(
        &self,
        pose: &ChainPose<S>,
        parameters: &LegStandard<S>,
    ) -> [[S; 3]; 3] {
        self.tip_inertia(pose, |kinematics| {
            self.newton_euler_with(pose, kinematics, parameters, [0.0; 3])
        })
    }

    /// The crank's angle or the slider's position, `q1`.
    const ACTUATED: usize = 0;

    /// `j1·n`: `q̇1 = n·v_B / (j1·n)`.
    fn actuated_gain<S: Scalar>(&self, pose: &ChainPose<S>) -> Option<S> {
        Some(pose.gain)
    }

    /// `q̈1` from the rod's fixed length (`Chain::actuated_accel`), with
    /// `q̇1` from the same line: neither needs the U joint's angles.
    fn actuated_acceleration<S: Scalar>(
        &self,
        pose: &ChainPose<S>,
        tip_velocity: Vec3<S>,
        tip_acceleration: Vec3<S>,
    ) -> S {
        let (qd1, relative) = self.actuated_rate(pose, tip_velocity);
        self.actuated_accel(pose, qd1, relative, tip_acceleration).0
    }
}
