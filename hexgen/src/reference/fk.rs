//! The forward kinematics: the platform's pose, twist and acceleration from the actuators' positions, rates and accelerations.
//!
//! The pose solves `q(X) = q_measured` by Newton-Raphson from the guess (or
//! home): at each step the six legs give their coordinates and their rows
//! of the actuator Jacobian `J` ([`Actuation`]), `J [δp; δθ] = q_measured −
//! q(X)` is solved, `p` moves by `δp` and `R` turns to `exp([δθ]×) R`, made
//! orthonormal again. It stops when every leg is within
//! [`limits::fk_tolerance`] of its measurement, and gives up after
//! [`limits::FK_MAX_ITERATIONS`] steps. Each `J` it uses is checked for a
//! singularity with the IDM's own measure (the legs' lines, which are
//! `J`'s rows for U-P-S legs: the transpose of the IDM's matrix), and each
//! RUS or PUS leg for its own (rail or crank), so an answer is one the IDM
//! accepts. Full Newton steps, no step
//! control: the basin study in `docs/fk.md` says why, and which assembly the
//! answer is.
//!
//! The rates are then one solve with the answer's `J` (`J [v; ω] = q̇`), the
//! accelerations another (`J [a; α] = q̈ − drift(v, ω)`).

use nalgebra::{Matrix3, Matrix6, Rotation3, Vector3, Vector6};

use super::actuation::Actuation;
use crate::geometry::Geometry;
use crate::limits::{self, Check, Coordinate, ModelError};
use crate::state::{FkInput, FkOutput, PlatformAcceleration, Pose, Twist};

/// The forward kinematics of `input`, after the checks in this order:
/// every number finite, accelerations only with rates, the guess's
/// rotation, each measured position inside its leg's stroke (in leg order);
/// then the search's own refusals (a singular `J`, no convergence).
pub(super) fn fk(geometry: &Geometry, input: &FkInput) -> Result<FkOutput, ModelError> {
    let guess = input.start(geometry)?;
    let strokes: Vec<(Check, f64)> = geometry
        .legs
        .iter()
        .zip(&input.actuator_positions)
        .enumerate()
        .map(|(leg, (spec, &q))| {
            let coordinate = Coordinate::of(&spec.kind);
            let stroke = Check::Stroke {
                leg,
                stroke: spec.actuator.stroke,
                coordinate,
            };
            (stroke, q)
        })
        .collect();
    limits::verdict(&strokes)?;

    let answer = search(geometry, &input.actuator_positions, &guess)?;
    let singular = ModelError::FkSingular {
        iteration: answer.iterations,
        rcond: answer.rcond,
    };
    let lu = answer.jacobian.lu();
    let twist = match input.actuator_rates {
        Some(rates) => Some(
            lu.solve(&Vector6::from(rates))
                .ok_or_else(|| singular.clone())?,
        ),
        None => None,
    };
    let accel = match (input.actuator_accelerations, &twist) {
        (Some(accelerations), Some(twist)) => {
            let velocity = twist.fixed_rows::<3>(0).into_owned();
            let angular_velocity = twist.fixed_rows::<3>(3).into_owned();
            let rhs = Vector6::from_fn(|i, _| {
                accelerations[i] - answer.legs[i].drift(&velocity, &angular_velocity)
            });
            Some(lu.solve(&rhs).ok_or(singular)?)
        }
        _ => None,
    };
    let halves = |x: Vector6<f64>| ([x[0], x[1], x[2]], [x[3], x[4], x[5]]);
    let rotation = answer.rotation.matrix();
    let output = FkOutput {
        pose: Pose {
            position: answer.position.into(),
            rotation: std::array::from_fn(|i| std::array::from_fn(|j| rotation[(i, j)])),
        },
        twist: twist.map(halves).map(|(velocity, angular_velocity)| Twist {
            velocity,
            angular_velocity,
        }),
        accel: accel.map(halves).map(
            |(acceleration, angular_acceleration)| PlatformAcceleration {
                acceleration,
                angular_acceleration,
            },
        ),
        iterations: answer.iterations,
        residual: answer.residual,
    };
    output.check_finite()?;
    Ok(output)
}

/// Where the search ended: the pose, its legs and their Jacobian.
struct Answer {
    position: Vector3<f64>,
    rotation: Rotation3<f64>,
    legs: [Actuation; 6],
    jacobian: Matrix6<f64>,
    /// `limits::platform_rcond` of `jacobian`'s rows.
    rcond: f64,
    iterations: usize,
    residual: f64,
}

/// Newton-Raphson on `q(X) − measured = 0` from `guess`.
fn search(geometry: &Geometry, measured: &[f64; 6], guess: &Pose) -> Result<Answer, ModelError> {
    let tolerances = geometry
        .legs
        .each_ref()
        .map(|leg| limits::fk_tolerance(leg.actuator.stroke));
    let mut position = Vector3::from(guess.position);
    let mut rotation =
        Rotation3::from_matrix_unchecked(Matrix3::from_fn(|i, j| guess.rotation[i][j]));
    rotation.renormalize();
    let mut iterations = 0;
    loop {
        let legs: [Actuation; 6] = std::array::from_fn(|i| {
            Actuation::new(&geometry.legs[i], &position, rotation.matrix())
        });
        let error = Vector6::from_fn(|i, _| legs[i].coordinate() - measured[i]);
        let finite = error.iter().all(|e| e.is_finite());
        let residual = if finite { error.amax() } else { f64::INFINITY };
        // False for a NaN too.
        let converged = error
            .iter()
            .zip(&tolerances)
            .all(|(e, tol)| e.abs() <= *tol);
        if !converged && (iterations == limits::FK_MAX_ITERATIONS || !finite) {
            return Err(ModelError::FkNotConverged {
                iterations,
                residual,
            });
        }
        // A RUS or PUS leg at its own singularity cannot drive the search.
        let singular_legs: Vec<(Check, f64)> =
            (0..6).filter_map(|i| legs[i].singularity(i)).collect();
        limits::verdict(&singular_legs)?;
        let rows = legs.each_ref().map(|leg| leg.row());
        let lines = legs.each_ref().map(|leg| leg.line());
        let rcond =
            limits::platform_rcond(&lines.map(Into::into), limits::platform_radius(geometry));
        let regular = rcond >= limits::PLATFORM_MIN_RCOND; // false for a NaN too
        let singular = ModelError::FkSingular {
            iteration: iterations,
            rcond,
        };
        if !regular {
            return Err(singular);
        }
        let jacobian = Matrix6::from_fn(|i, k| rows[i][k]);
        if converged {
            return Ok(Answer {
                position,
                rotation,
                legs,
                jacobian,
                rcond,
                iterations,
                residual,
            });
        }
        let step = jacobian.lu().solve(&-error).ok_or(singular)?;
        position += step.fixed_rows::<3>(0);
        rotation = Rotation3::new(step.fixed_rows::<3>(3).into_owned()) * rotation;
        rotation.renormalize();
        iterations += 1;
    }
}

#[cfg(test)]
mod tests;
