//! Power balance along a trajectory: what the actuators put in is what the
//! bodies store plus what friction burns.

use hexgen::geometry::LegKind;
use hexgen::{Engine, Geometry};

use super::Worst;
use super::energy::energy;
use crate::trajectory::{Trajectory, derivative};

/// The finite-difference step for `dE/dt` (s). With the 8th-order central
/// difference the truncation error is `h⁸ |E⁽⁹⁾| / 630`: the energy's
/// fastest component (kinetic energy, at twice the trajectory's largest
/// frequency, ≤ 21 rad/s, amplitude ≲ 1 J) gives `|E⁽⁹⁾| ≲ 21⁹ ≈ 8e11` W/s⁸,
/// so ≲ 5e-10 W at this step; rounding is `≈ 2 ε |E| / h ≈ 1e-11` W for
/// `|E| ≈ 100` J. Measured (worst relative residual over both geometries):
/// 7e-7 at h = 2e-2, 3e-9 at 1e-2 (the h⁸ law: ÷256 per halving), then a
/// rounding floor of ≈ 1e-11 from 5e-3 down to 1e-3. This step sits where
/// the two meet, five orders of magnitude inside the 1e-6 tolerance.
pub const STEP: f64 = 5e-3;

/// At `samples` instants over `duration` seconds of the trajectory:
/// `Σ tau_i q̇3_i = dE/dt + Σ (fv q̇3² + fs |q̇3| + f1 q̇1² + f2 q̇2²)` (for a
/// RUS or PUS leg the actuated `q̇1` in place of `q̇3`, `q̇2`, `q̇3` of `q̇1`, `q̇2`), with
/// `E` from [`energy`] (positions and velocities only) and `tau` from the
/// engine's IDM. Each instant's residual is relative to its gross actuator
/// power `Σ |tau_i q̇3_i|`.
pub fn balance(
    engine: &dyn Engine,
    geometry: &Geometry,
    trajectory: &Trajectory,
    duration: f64,
    samples: usize,
    tol: f64,
) -> Worst {
    let mut worst = Worst::default();
    let total = |t: f64| energy(geometry, &trajectory.at(t).state).total();
    for k in 0..samples {
        let t = duration * k as f64 / samples as f64;
        let at = || format!("{} t = {t:.3} s", geometry.name);
        let input = trajectory.at(t);
        let out = engine
            .idm(&input)
            .unwrap_or_else(|e| panic!("{}: {e}", at()));
        let now = energy(geometry, &input.state);
        let mut actuators = 0.0;
        let mut gross = 0.0;
        let mut friction = 0.0;
        for ((tau, rate), leg) in out.forces.iter().zip(&now.rates).zip(&geometry.legs) {
            // `q3` the actuated rate, `q1`, `q2` the U joint's, whatever the kind.
            let [q1, q2, q3] = match leg.kind {
                LegKind::Ups => *rate,
                LegKind::Rus(_) | LegKind::Pus(_) => [rate[1], rate[2], rate[0]],
            };
            actuators += tau * q3;
            gross += (tau * q3).abs();
            let act = &leg.actuator;
            let [f1, f2] = leg.u_joint_viscous;
            friction +=
                act.viscous * q3 * q3 + act.coulomb * q3.abs() + f1 * q1 * q1 + f2 * q2 * q2;
        }
        let stored = derivative(total, t, STEP);
        worst.record(at, (actuators - stored - friction).abs() / gross);
    }
    worst.assert_within(&format!("{} power balance", geometry.name), tol);
    worst
}
