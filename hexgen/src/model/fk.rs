//! The forward kinematics over [`Scalar`]: one Newton step towards the pose
//! that gives the measured actuator positions, the rate and acceleration
//! maps at a pose, and the bounded search that repeats the step.
//!
//! Each leg gives, through the [`Leg`] trait, its actuated coordinate `q_i`,
//! its line `l_i` and its actuator's gain `γ_i` (1 for a U-P-S leg, the
//! transmission `j1·n` for a RUS or PUS leg): the coordinate's gradient in
//! the tip's position is `l_i / γ_i`, so the leg's row of the actuator
//! Jacobian is `J_i = [l_iᵀ, (r_i × l_i)ᵀ] / γ_i` (`r_i = R b_i`). Up to
//! those gains and the moment rows' `1/ρ`, `J` is the transpose of the
//! IDM's matrix `M` of columns `[l_i; (r_i / ρ) × l_i]`: `J x = q` is `Mᵀ
//! [x_p; ρ x_θ] = γ ⊙ q`. So every solve here is one with `Mᵀ`, by the
//! Householder QR of `M` itself, whose `min |R_kk| / max |R_kk|` is the
//! IDM's own singularity measure (`limits::PLATFORM_MIN_RCOND`), and each
//! RUS or PUS leg is checked for its own singularity (`γ_i` near 0) as the
//! IDM checks it: where the search stops as singular the IDM would refuse
//! too.

use super::leg::{Leg, on_leg};
use super::robot::Robot;
use super::solve::TransposedQr;
use super::vector::{Vec3, add, cross, dot, rotate_k, scaled, sub};
use super::{Answer, Model, Scalar};
use crate::engine::Engine;
use crate::geometry::Geometry;
use crate::limits::{self, Check, ModelError};
use crate::numbers::Number;
use crate::state::{
    FkInput, FkOutput, FkRatesInput, FkRatesOutput, FkSearchInput, FkStepOutput, IdmInput,
    PlatformAcceleration, PlatformState, Pose, Twist,
};

/// One Newton step of the forward kinematics, as [`Model`] describes it.
/// Its input is the search's (the pose is the one the step starts from):
/// the emitter repeats it in `fk`'s bounded loop (`emit::fk`), the
/// interpreter in [`search`]; engines answer the whole search, not a step.
pub struct FkStep;

impl Model for FkStep {
    const NAME: &'static str = "fk_step";
    const TYPES: &'static str = "Fk";
    const SUMMARY: &'static str = "One Newton step of the forward kinematics: each leg's error at the pose, and the next pose.";
    type Input<T: Number> = FkSearchInput<T>;
    type Output<T: Number> = FkStepOutput<T>;

    fn on(_: &dyn Engine, _: &Geometry, _: &FkSearchInput) -> Result<FkStepOutput, ModelError> {
        Err(ModelError::NotSupported {
            model: "one step of the forward kinematics",
        })
    }

    fn equations<S: Scalar + Number>(
        geometry: &Geometry,
        input: &FkSearchInput<S>,
    ) -> Answer<FkStepOutput<S>, S> {
        fk_step(geometry, input)
    }
}

/// The forward kinematics' rate and acceleration maps, as [`Model`]
/// describes them.
pub struct FkRates;

impl Model for FkRates {
    const NAME: &'static str = "fk_rates";
    const TYPES: &'static str = "FkRates";
    const SUMMARY: &'static str = "The forward kinematics' rate and acceleration maps: the platform's twist and acceleration from the actuators' rates and accelerations at a pose.";
    type Input<T: Number> = FkRatesInput<T>;
    type Output<T: Number> = FkRatesOutput<T>;

    /// The engine's forward kinematics from the pose itself, for the
    /// actuator positions its IDM gives there (each leg's actuated joint,
    /// `LegKind::actuated`).
    fn on(
        engine: &dyn Engine,
        geometry: &Geometry,
        input: &FkRatesInput,
    ) -> Result<FkRatesOutput, ModelError> {
        let pose = Pose {
            position: input.position,
            rotation: input.rotation,
        };
        let idm = engine.idm(&IdmInput {
            state: PlatformState {
                position: pose.position,
                rotation: pose.rotation,
                velocity: [0.0; 3],
                angular_velocity: [0.0; 3],
            },
            accel: PlatformAcceleration {
                acceleration: [0.0; 3],
                angular_acceleration: [0.0; 3],
            },
        })?;
        let out = engine.fk(&FkInput {
            actuator_positions: std::array::from_fn(|i| {
                idm.joint_positions[i][geometry.legs[i].kind.actuated()]
            }),
            actuator_rates: Some(input.actuator_rates),
            actuator_accelerations: Some(input.actuator_accelerations),
            guess: Some(pose),
        })?;
        match (out.twist, out.accel) {
            (Some(twist), Some(accel)) => Ok(FkRatesOutput {
                velocity: twist.velocity,
                angular_velocity: twist.angular_velocity,
                accel,
            }),
            _ => unreachable!("rates and accelerations were given"),
        }
    }

    fn equations<S: Scalar + Number>(
        geometry: &Geometry,
        input: &FkRatesInput<S>,
    ) -> Answer<FkRatesOutput<S>, S> {
        fk_rates(geometry, input)
    }
}

/// One leg at a pose, as the forward kinematics sees it.
struct LegFk<'a, S> {
    /// `r = R b`.
    r: Vec3<S>,
    /// `q`, its actuated coordinate.
    coordinate: S,
    /// Its column of the IDM's `M`: `[line; (r / ρ) × line]`.
    column: [S; 6],
    /// The actuator's gain `γ` (`Leg::actuated_gain`): the Jacobian's row
    /// is the column over it. `None`: 1.
    gain: Option<S>,
    /// Its stroke checks (the measure is the measured position).
    strokes: Vec<Check>,
    /// A RUS or PUS leg's own singularity check (rail or crank) with its
    /// measure at the pose: it cannot drive the search there.
    singular: Vec<(Check, S)>,
    /// `q̈` when its tip moves at `v_B` and accelerates at `a_B`.
    acceleration: Box<dyn Fn(Vec3<S>, Vec3<S>) -> S + 'a>,
}

fn leg_fk<'a, L: Leg, S: Scalar + 'a>(
    leg: &'a L,
    index: usize,
    position: Vec3<S>,
    r: Vec3<S>,
    arm: Vec3<S>,
) -> LegFk<'a, S> {
    let pose = leg.pose(position, r);
    let line = leg.line(&pose);
    let [mx, my, mz] = cross(arm, line);
    let checks = leg.checks(index, &pose);
    let strokes = checks
        .iter()
        .map(|&(check, _)| check)
        .filter(|check| matches!(check, Check::Stroke { .. }))
        .collect();
    let singular = checks
        .into_iter()
        .filter(|(check, _)| matches!(check, Check::Rail { .. } | Check::Crank { .. }))
        .collect();
    LegFk {
        r,
        coordinate: leg.joint_positions(&pose)[L::ACTUATED],
        column: [line[0], line[1], line[2], mx, my, mz],
        gain: leg.actuated_gain(&pose),
        strokes,
        singular,
        acceleration: Box::new(move |v_b, a_b| leg.actuated_acceleration(&pose, v_b, a_b)),
    }
}

/// The six legs at the pose `(position, rotation)`.
fn legs<'a, S: Scalar + 'a>(
    robot: &'a Robot,
    geometry: &Geometry,
    position: Vec3<S>,
    rotation: &[[S; 3]; 3],
) -> [LegFk<'a, S>; 6] {
    // As in the IDM: the moment arms r/ρ from constants folded over ρ.
    let per_radius = 1.0 / limits::platform_radius(geometry);
    std::array::from_fn(|i| {
        let b = geometry.legs[i].platform;
        let r = rotate_k(rotation, b);
        let arm = rotate_k(rotation, b.map(|x| x * per_radius));
        on_leg!(&robot.legs[i], leg => leg_fk(leg, i, position, r, arm))
    })
}

/// `θ²` is floored at this, so that a zero step's `sin θ / θ` is not `0/0`
/// (its rotation is then the identity to far below a rounding). A normal
/// `f32`, so that the f32 functions keep it.
const MIN_ANGLE_SQUARED: f64 = 1e-36;

/// `exp([w]×) = cos θ I + (sin θ / θ) [w]× + ((1 − cos θ) / θ²) w wᵀ`,
/// from the half angle (`1 − cos θ = 2 sin²(θ/2)`: no cancellation for a
/// small step), row by row.
pub(crate) fn exp_so3<S: Scalar>(w: Vec3<S>) -> [[S; 3]; 3] {
    let theta_squared = dot(w, w) + S::constant(MIN_ANGLE_SQUARED);
    let theta = theta_squared.sqrt();
    let half = scaled(0.5, theta);
    let (s, c) = (half.sin(), half.cos());
    let two_s = scaled(2.0, s);
    let sine = two_s * c / theta; // sin θ / θ
    let versine = two_s * s / theta_squared; // (1 − cos θ) / θ²
    let cosine = S::constant(1.0) - two_s * s;
    let k = [
        [S::constant(0.0), -w[2], w[1]],
        [w[2], S::constant(0.0), -w[0]],
        [-w[1], w[0], S::constant(0.0)],
    ];
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let outer = versine * (w[i] * w[j]);
            let along = if i == j { cosine + outer } else { outer };
            if i == j {
                along
            } else {
                along + sine * k[i][j]
            }
        })
    })
}

/// `A B` (row by row).
fn product<S: Scalar>(a: &[[S; 3]; 3], b: &[[S; 3]; 3]) -> [[S; 3]; 3] {
    std::array::from_fn(|i| {
        std::array::from_fn(|j| a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j])
    })
}

/// `R (3 I − RᵀR) / 2`: one Newton step of the polar decomposition, the
/// nearest rotation to first order, so a deviation `d` from orthonormality
/// leaves `O(d²)`: the rounding of a step does not pile up along a search
/// or from one tracking call to the next.
fn orthonormalised<S: Scalar>(r: &[[S; 3]; 3]) -> [[S; 3]; 3] {
    let gram = |i: usize, j: usize| r[0][i] * r[0][j] + r[1][i] * r[1][j] + r[2][i] * r[2][j];
    let g = [
        [gram(0, 0), gram(0, 1), gram(0, 2)],
        [gram(0, 1), gram(1, 1), gram(1, 2)],
        [gram(0, 2), gram(1, 2), gram(2, 2)],
    ];
    let h: [[S; 3]; 3] = std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let half = scaled(-0.5, g[i][j]);
            if i == j {
                S::constant(1.5) + half
            } else {
                half
            }
        })
    });
    product(r, &h)
}

/// `γ_i x_i`: a right-hand side in the actuators' coordinates for `Mᵀ`.
fn geared<S: Scalar>(legs: &[LegFk<'_, S>; 6], x: [S; 6]) -> [S; 6] {
    std::array::from_fn(|i| match legs[i].gain {
        Some(gain) => gain * x[i],
        None => x[i],
    })
}

/// One Newton step on `q(X) − q_measured = 0` from `X = (p, R)`: the
/// errors at `X`, then `Mᵀ y = γ (q(X) − q_measured)` solved (each leg's
/// row of `J` is its column of `M` over its gain `γ`), `p ← p − y_p`,
/// `R ← exp([δθ]×) R` with `δθ = −y_θ / ρ`, made orthonormal again.
/// Checked: each measured position within its leg's stroke, then each RUS
/// or PUS leg's own singularity, then `M`'s conditioning (the IDM's).
pub fn fk_step<S: Scalar>(
    geometry: &Geometry,
    input: &FkSearchInput<S>,
) -> Answer<FkStepOutput<S>, S> {
    let robot = Robot::new(geometry);
    let (position, rotation) = (input.guess_position, &input.guess_rotation);
    let legs = legs(&robot, geometry, position, rotation);
    let errors: [S; 6] = std::array::from_fn(|i| legs[i].coordinate - input.actuator_positions[i]);
    let qr = TransposedQr::new(legs.each_ref().map(|leg| leg.column));
    let y = qr.solve(geared(&legs, errors));
    let per_radius = 1.0 / limits::platform_radius(geometry);
    let turn = exp_so3(std::array::from_fn(|k| scaled(-per_radius, y[3 + k])));
    let mut checks: Vec<(Check, S)> = legs
        .iter()
        .zip(input.actuator_positions)
        .flat_map(|(leg, q)| leg.strokes.iter().map(move |&check| (check, q)))
        .collect();
    checks.extend(legs.iter().flat_map(|leg| leg.singular.iter().copied()));
    checks.push((Check::Platform, qr.conditioning()));
    Answer {
        output: FkStepOutput {
            errors,
            position: sub(position, [y[0], y[1], y[2]]),
            rotation: orthonormalised(&product(&turn, rotation)),
        },
        checks,
    }
}

/// The twist solves `J [v; ω] = q̇`; the acceleration `J [a; α] = q̈ −
/// drift`, each leg's drift being its `q̈` at the twist with `a = α = 0`
/// (its tip accelerating at `ω × (ω × r)`). Checked: each RUS or PUS leg's
/// own singularity, then `M`'s conditioning.
pub fn fk_rates<S: Scalar>(
    geometry: &Geometry,
    input: &FkRatesInput<S>,
) -> Answer<FkRatesOutput<S>, S> {
    let robot = Robot::new(geometry);
    let legs = legs(&robot, geometry, input.position, &input.rotation);
    let qr = TransposedQr::new(legs.each_ref().map(|leg| leg.column));
    let per_radius = 1.0 / limits::platform_radius(geometry);
    let halves = |y: [S; 6]| {
        let linear = [y[0], y[1], y[2]];
        let angular = std::array::from_fn(|k| scaled(per_radius, y[3 + k]));
        (linear, angular)
    };
    let (velocity, omega) = halves(qr.solve(geared(&legs, input.actuator_rates)));
    let rhs = std::array::from_fn(|i| {
        let omega_r = cross(omega, legs[i].r);
        let drift = (legs[i].acceleration)(add(velocity, omega_r), cross(omega, omega_r));
        input.actuator_accelerations[i] - drift
    });
    let (acceleration, angular_acceleration) = halves(qr.solve(geared(&legs, rhs)));
    Answer {
        output: FkRatesOutput {
            velocity,
            angular_velocity: omega,
            accel: PlatformAcceleration {
                acceleration,
                angular_acceleration,
            },
        },
        checks: legs
            .iter()
            .flat_map(|leg| leg.singular.iter().copied())
            .chain([(Check::Platform, qr.conditioning())])
            .collect(),
    }
}

/// Where the search ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Search {
    pub position: [f64; 3],
    pub rotation: [[f64; 3]; 3],
    /// Newton steps taken (0 when the guess already fits).
    pub iterations: usize,
    /// `max_i |q_i(X) − q_i|` at the answer.
    pub residual: f64,
}

impl Search {
    /// Every engine's answer from the pose found: with rates given, `rates`
    /// (the rate maps at that pose; its refusal is the answer's), then the
    /// twist, and the acceleration when accelerations were given.
    ///
    /// # Errors
    ///
    /// What `rates` refuses.
    pub fn answer(
        &self,
        input: &FkInput,
        rates: impl FnOnce(&FkRatesInput) -> Result<FkRatesOutput, ModelError>,
    ) -> Result<FkOutput, ModelError> {
        let rates = match input.actuator_rates {
            Some(actuator_rates) => Some(rates(&FkRatesInput {
                position: self.position,
                rotation: self.rotation,
                actuator_rates,
                actuator_accelerations: input.actuator_accelerations.unwrap_or([0.0; 6]),
            })?),
            None => None,
        };
        Ok(FkOutput {
            pose: Pose {
                position: self.position,
                rotation: self.rotation,
            },
            twist: rates.map(|r| Twist {
                velocity: r.velocity,
                angular_velocity: r.angular_velocity,
            }),
            accel: rates.and_then(|r| input.actuator_accelerations.map(|_| r.accel)),
            iterations: self.iterations,
            residual: self.residual,
        })
    }
}

/// The search, over f64, with `step` one [`FkStep`] of the geometry (its
/// equations, or their graph interpreted): what the generated `fk` does, in
/// the same order. Each measured position within its stroke (the step's
/// stroke checks), then at each pose `X_k` from the guess (`k = 0`): not
/// converged at the bound (or a non-finite error) is
/// [`ModelError::FkNotConverged`]; a RUS or PUS leg at its own singularity
/// is its [`ModelError::RailSingular`] or [`ModelError::CrankSingular`];
/// `M` singular is [`ModelError::FkSingular`]; every leg within [`limits::fk_tolerance`] of
/// its stroke is the answer; else the step to `X_{k+1}`.
///
/// # Errors
///
/// As above.
pub fn search(
    input: &FkSearchInput,
    mut step: impl FnMut(&FkSearchInput) -> Answer<FkStepOutput, f64>,
) -> Result<Search, ModelError> {
    let mut at = *input;
    for iterations in 0..=limits::FK_MAX_ITERATIONS {
        let Answer { output, checks } = step(&at);
        let (strokes, others) = limits::in_order(&checks);
        let mut tolerances = [0.0; 6];
        for &&(check, _) in &strokes {
            if let Check::Stroke { leg, stroke, .. } = check {
                tolerances[leg] = limits::fk_tolerance(stroke);
            }
        }
        if iterations == 0 {
            let strokes: Vec<(Check, f64)> = strokes.into_iter().copied().collect();
            limits::verdict(&strokes)?;
        }
        let errors = output.errors;
        let finite = errors.iter().all(|e| e.is_finite());
        // False for a NaN too.
        let converged = errors.iter().zip(&tolerances).all(|(e, t)| e.abs() <= *t);
        let residual = if finite {
            errors.iter().fold(0.0, |m: f64, e| m.max(e.abs()))
        } else {
            f64::INFINITY
        };
        if !converged && (iterations == limits::FK_MAX_ITERATIONS || !finite) {
            return Err(ModelError::FkNotConverged {
                iterations,
                residual,
            });
        }
        for &&(check, value) in &others {
            if !check.passes(value) {
                return Err(match check {
                    Check::Platform => ModelError::FkSingular {
                        iteration: iterations,
                        rcond: value,
                    },
                    // A RUS or PUS leg's own singularity, as the reference's.
                    _ => check.error(value),
                });
            }
        }
        if converged {
            return Ok(Search {
                position: at.guess_position,
                rotation: at.guess_rotation,
                iterations,
                residual,
            });
        }
        at.guess_position = output.position;
        at.guess_rotation = output.rotation;
    }
    unreachable!("the last iteration returns")
}

/// The checks before the search ([`FkInput::start`]) and the search's
/// input (from home when there is no guess).
///
/// # Errors
///
/// The first failed check.
pub fn search_input(geometry: &Geometry, input: &FkInput) -> Result<FkSearchInput, ModelError> {
    let guess = input.start(geometry)?;
    Ok(FkSearchInput {
        actuator_positions: input.actuator_positions,
        guess_position: guess.position,
        guess_rotation: guess.rotation,
    })
}

#[cfg(test)]
mod tests;
