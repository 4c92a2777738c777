//! Statics by virtual work, with the legs' own weight: at rest, the IDM's
//! forces do the work that raises the robot's potential energy,
//! `Σ τ_i δq_i = δV` for every virtual motion of the platform, i.e.
//! `J_qᵀ τ = ∇V` with `J_q = ∂q/∂X` and `∇V` both by central differences
//! of positions only (the actuated coordinates and [`energy`]'s potential).

use hexgen::geometry::LegKind;
use hexgen::state::{IdmInput, PlatformAcceleration, PlatformState};
use hexgen::{Engine, Geometry};
use nalgebra::{Matrix3, Matrix6, Rotation3, Vector3, Vector6};

use super::Worst;
use super::chain::actuated;
use super::energy::energy;

/// The central-difference step, in m and rad: truncation `h² |V'''| / 6`
/// against rounding `ε |V| / h` (≈ 1e-11 of `∇V` for a robot of about a
/// metre). Measured worst residual over the rotary and hexaglide examples
/// and their mixed variants (`tests/tests/leg_kinds.rs`): 4.1e-9.
const STEP: f64 = 1e-5;

/// The pose moved by `[δp; δθ]`, the rotation turned as `exp([δθ]×) R`.
fn moved(state: &PlatformState, delta: &Vector6<f64>) -> PlatformState {
    let rotation = Matrix3::from_fn(|i, j| state.rotation[i][j]);
    let turn = Rotation3::new(Vector3::new(delta[3], delta[4], delta[5]));
    let turned = turn.matrix() * rotation;
    PlatformState {
        position: std::array::from_fn(|k| state.position[k] + delta[k]),
        rotation: std::array::from_fn(|i| std::array::from_fn(|j| turned[(i, j)])),
        ..*state
    }
}

/// Every leg's actuated coordinate at a pose: a U-P-S leg's length, a RUS
/// or PUS leg's `q1`.
pub fn coordinates(geometry: &Geometry, state: &PlatformState) -> Vector6<f64> {
    let rotation = Matrix3::from_fn(|i, j| state.rotation[i][j]);
    let p = Vector3::from(state.position);
    Vector6::from_fn(|i, _| {
        let leg = &geometry.legs[i];
        let tip = p + rotation * Vector3::from(leg.platform);
        match leg.kind {
            LegKind::Ups => (tip - Vector3::from(leg.base)).norm(),
            LegKind::Rus(_) | LegKind::Pus(_) => actuated(leg, &tip).0,
        }
    })
}

/// At each state at rest: the IDM's forces against `J_q⁻ᵀ ∇V`, relative.
pub fn check(
    engine: &dyn Engine,
    geometry: &Geometry,
    states: &[PlatformState],
    tol: f64,
) -> Worst {
    let mut worst = Worst::default();
    for (k, state) in states.iter().enumerate() {
        let at = || format!("{} rest state #{k} virtual work", geometry.name);
        let input = IdmInput {
            state: *state,
            accel: PlatformAcceleration {
                acceleration: [0.0; 3],
                angular_acceleration: [0.0; 3],
            },
        };
        let out = engine
            .idm(&input)
            .unwrap_or_else(|e| panic!("{}: {e}", at()));
        let mut jacobian = Matrix6::zeros();
        let mut gradient = Vector6::zeros();
        for d in 0..6 {
            let mut delta = Vector6::zeros();
            delta[d] = STEP;
            let (ahead, behind) = (moved(state, &delta), moved(state, &-delta));
            let dq =
                (coordinates(geometry, &ahead) - coordinates(geometry, &behind)) / (2.0 * STEP);
            jacobian.set_column(d, &dq);
            gradient[d] = (energy(geometry, &ahead).potential
                - energy(geometry, &behind).potential)
                / (2.0 * STEP);
        }
        let work = jacobian.transpose() * Vector6::from(out.forces);
        worst.compare(at, work.as_slice(), gradient.as_slice());
    }
    worst.assert_within(&format!("{} virtual work", geometry.name), tol);
    worst
}
