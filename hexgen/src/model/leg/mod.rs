//! A leg, whatever its kind, as the platform sees it: the [`Leg`] trait,
//! and the kinds that implement it, chosen per leg from the geometry.
//!
//! The method needs only that each leg is a serial chain from the base
//! ending in a spherical joint at the platform, so that only a pure force
//! passes there. What a model asks of a leg follows the stages of the
//! method: where it is ([`Leg::pose`]: joint coordinates, checks, the line
//! along which its actuator pushes), how it moves ([`Leg::rates`],
//! [`Leg::accel`]), what its own motion costs ([`Leg::load`]: the force it
//! puts on the platform normal to that line, and what the actuator adds
//! along it) and its inertia seen at the S joint ([`Leg::inertia_at_tip`]).

mod chain;
mod ups;

pub use chain::Chain;
pub use ups::Ups;

use super::Scalar;
use super::standard::LegStandard;
use super::vector::Vec3;
use crate::geometry;
use crate::limits::Check;

/// The actuator's force from the leg's force on the platform along its
/// line: `τ = offset + gain · along` (no gain: 1).
#[derive(Clone, Copy, Debug)]
pub struct Actuation<S> {
    pub offset: S,
    pub gain: Option<S>,
}

impl<S: Scalar> Actuation<S> {
    /// `τ` for a force `along` the line.
    pub fn force(&self, along: S) -> S {
        match self.gain {
            Some(gain) => self.offset + gain * along,
            None => self.offset + along,
        }
    }

    /// The force along the line for an actuator force `tau`.
    pub fn along(&self, tau: S) -> S {
        match self.gain {
            Some(gain) => (tau - self.offset) / gain,
            None => tau - self.offset,
        }
    }
}

/// One kind of leg, over any [`Scalar`]: the constants of one leg of the
/// geometry, and its equations stage by stage. Vectors are in F0 unless a
/// stage says otherwise; `tip` is the S joint's centre `B = p + r`.
pub trait Leg {
    /// Where the leg is (everything that depends on the pose only).
    type Pose<S: Scalar>: Copy;
    /// How it moves, given its tip's velocity.
    type Rates<S: Scalar>: Copy;
    /// How it accelerates, given its tip's acceleration.
    type Accel<S: Scalar>: Copy;
    /// What its own motion asks of its joints.
    type Load<S: Scalar>: Copy;

    /// The leg when the platform origin is at `position` and its S joint
    /// at `position + r`.
    fn pose<S: Scalar>(&self, position: Vec3<S>, r: Vec3<S>) -> Self::Pose<S>;
    /// `[q1, q2, q3]` (`eval.md`'s `joint_positions`).
    fn joint_positions<S: Scalar>(&self, pose: &Self::Pose<S>) -> [S; 3];
    /// What must hold before its numbers are trusted, with their measures:
    /// its stroke first, then its singularities (leg `leg`, 0-based).
    fn checks<S: Scalar>(&self, leg: usize, pose: &Self::Pose<S>) -> Vec<(Check, S)>;
    /// The unit line along which its actuator's force reaches the
    /// platform: the column `[line; r × line]` of the platform's 6x6.
    fn line<S: Scalar>(&self, pose: &Self::Pose<S>) -> Vec3<S>;

    /// Its joint rates when its tip moves at `tip_velocity`.
    fn rates<S: Scalar>(&self, pose: &Self::Pose<S>, tip_velocity: Vec3<S>) -> Self::Rates<S>;
    /// `[q̇1, q̇2, q̇3]`.
    fn joint_velocities<S: Scalar>(&self, rates: &Self::Rates<S>) -> [S; 3];

    /// Its joint accelerations when its tip accelerates at `tip_acceleration`.
    fn accel<S: Scalar>(
        &self,
        pose: &Self::Pose<S>,
        rates: &Self::Rates<S>,
        tip_acceleration: Vec3<S>,
    ) -> Self::Accel<S>;
    /// `[q̈1, q̈2, q̈3]`.
    fn joint_accelerations<S: Scalar>(&self, accel: &Self::Accel<S>) -> [S; 3];
    /// `[q̈1, q̈2, q̈3]` when the tip's acceleration is larger by `delta`.
    fn shifted<S: Scalar>(
        &self,
        pose: &Self::Pose<S>,
        accel: &Self::Accel<S>,
        delta: Vec3<S>,
    ) -> [S; 3];

    /// Newton-Euler of its bodies, friction and actuator inertia: what its
    /// own motion asks of its joints, under `gravity`.
    fn load<S: Scalar>(
        &self,
        pose: &Self::Pose<S>,
        rates: &Self::Rates<S>,
        accel: &Self::Accel<S>,
        gravity: [f64; 3],
    ) -> Self::Load<S>;
    /// [`Leg::load`] with the leg's standard parameters `parameters` in
    /// place of its file's numbers (`model::standard`): linear in them.
    fn load_with<S: Scalar>(
        &self,
        pose: &Self::Pose<S>,
        rates: &Self::Rates<S>,
        accel: &Self::Accel<S>,
        parameters: &LegStandard<S>,
        gravity: [f64; 3],
    ) -> Self::Load<S>;
    /// [`Leg::load`] with the file's numbers, or [`Leg::load_with`] with
    /// `parameters` when they are given: what the models call.
    fn load_given<S: Scalar>(
        &self,
        pose: &Self::Pose<S>,
        rates: &Self::Rates<S>,
        accel: &Self::Accel<S>,
        parameters: Option<&LegStandard<S>>,
        gravity: [f64; 3],
    ) -> Self::Load<S> {
        match parameters {
            None => self.load(pose, rates, accel, gravity),
            Some(p) => self.load_with(pose, rates, accel, p, gravity),
        }
    }
    /// The force it puts on the platform normal to its line: fixed by its
    /// passive joints, whatever the actuator does.
    fn normal_force<S: Scalar>(&self, pose: &Self::Pose<S>, load: &Self::Load<S>) -> Vec3<S>;
    /// How the actuator's force follows from the force along the line.
    fn actuation<S: Scalar>(&self, pose: &Self::Pose<S>, load: &Self::Load<S>) -> Actuation<S>;

    /// `Λ`, its inertia seen at the S joint (symmetric, F0): the slope of
    /// its force on the platform in its tip's acceleration.
    fn inertia_at_tip<S: Scalar>(&self, pose: &Self::Pose<S>) -> [[S; 3]; 3];
    /// [`Leg::inertia_at_tip`] with the leg's standard parameters
    /// `parameters`. Its force on the platform is affine in the tip's
    /// acceleration, so column `k` is also minus that force at a unit
    /// acceleration along axis `k`, at rest, without gravity and with no
    /// actuator force: the check each kind's own form is held to (tests).
    fn inertia_at_tip_with<S: Scalar>(
        &self,
        pose: &Self::Pose<S>,
        parameters: &LegStandard<S>,
    ) -> [[S; 3]; 3];

    /// Which of `[q1, q2, q3]` its actuator drives (the forward
    /// kinematics' `actuator_positions`): 2 for a U-P-S leg's length.
    const ACTUATED: usize;
    /// The actuator's gain `γ`: its coordinate's gradient in the tip's
    /// position is the leg's line over it, `∂q/∂B = line / γ`, so `γ q̇ =
    /// line · v_B` and the actuator Jacobian's row is the IDM's column over
    /// `γ` (but for the moment rows' `1/ρ`). `None` for a U-P-S leg, whose
    /// line is the gradient (`γ = 1`); a RUS or PUS leg's transmission
    /// `j1·n`.
    fn actuated_gain<S: Scalar>(&self, pose: &Self::Pose<S>) -> Option<S>;
    /// `q̈` of the actuated coordinate when its tip moves at `tip_velocity`
    /// and accelerates at `tip_acceleration`: `gradient · a_B` and the
    /// drift the forward kinematics' acceleration map needs. Defined
    /// wherever the actuator's is, whatever its passive joints do.
    fn actuated_acceleration<S: Scalar>(
        &self,
        pose: &Self::Pose<S>,
        tip_velocity: Vec3<S>,
        tip_acceleration: Vec3<S>,
    ) -> S;
}

/// The legs a geometry can hold, each with its folded constants.
// Six of them, built once per robot: their size does not matter, and a box
// would cost the `Copy` the models rely on.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Copy, Debug)]
pub enum LegConstants {
    Ups(Ups),
    /// A RUS or PUS leg (`legs.md`).
    Chain(Chain),
}

impl LegConstants {
    /// The constants of `leg`, whatever its kind.
    pub fn new(leg: &geometry::Leg) -> Self {
        match Chain::new(leg) {
            Some(chain) => LegConstants::Chain(chain),
            None => LegConstants::Ups(Ups::new(leg)),
        }
    }
}

/// Runs `$body` with `$leg` bound to the concrete leg of `$constants`: the
/// one place a model picks a leg's kind.
macro_rules! on_leg {
    ($constants:expr, $leg:ident => $body:expr) => {
        match $constants {
            $crate::model::leg::LegConstants::Ups($leg) => $body,
            $crate::model::leg::LegConstants::Chain($leg) => $body,
        }
    };
}
pub(crate) use on_leg;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Geometry;
    use crate::model::robot::Robot;
    use crate::model::standard::StandardParameters;
    use crate::model::vector::rotate_k;
    use crate::parameters::Standard;
    use crate::state::WorkspaceSampler;

    /// `Λ` read off the loads (see [`Leg::inertia_at_tip_with`]).
    fn from_loads<L: Leg>(leg: &L, pose: &L::Pose<f64>, p: &LegStandard<f64>) -> [[f64; 3]; 3] {
        let rest = leg.rates(pose, [0.0; 3]);
        let line = leg.line(pose);
        std::array::from_fn(|k| {
            let unit = std::array::from_fn(|i| if i == k { 1.0 } else { 0.0 });
            let accel = leg.accel(pose, &rest, unit);
            let load = leg.load_with(pose, &rest, &accel, p, [0.0; 3]);
            let along = leg.actuation(pose, &load).along(0.0);
            let normal = leg.normal_force(pose, &load);
            std::array::from_fn(|i| -(normal[i] + line[i] * along))
        })
    }

    /// Each kind's `Λ` with parameters (U-P-S in closed form, chains as
    /// `J⁻ᵀ A J⁻¹`) is the one its loads give, with parameters unlike the
    /// file's (each value scaled by its own factor).
    #[test]
    fn each_kind_s_inertia_with_parameters_is_its_loads_slope() {
        for name in ["sample", "asymmetric", "rotary", "hexaglide"] {
            let path = format!("{}/../geometries/{name}.toml", env!("CARGO_MANIFEST_DIR"));
            let geometry = Geometry::from_path(&path).expect("bundled geometry");
            let mut values = Standard::of(&geometry).values();
            for (k, v) in values.iter_mut().enumerate() {
                *v *= 1.0 + 0.3 * (k as f64).sin();
            }
            let parameters = StandardParameters::from_values(&values);
            let robot = Robot::new(&geometry);
            let mut sampler = WorkspaceSampler::new(&geometry, 5);
            for _ in 0..20 {
                let state = sampler.state();
                for (i, constants) in robot.legs.iter().enumerate() {
                    let r = rotate_k(&state.rotation, geometry.legs[i].platform);
                    let own = &parameters.legs[i];
                    let (form, loads) = on_leg!(constants, leg => {
                        let pose = leg.pose(state.position, r);
                        (leg.inertia_at_tip_with(&pose, own), from_loads(leg, &pose, own))
                    });
                    let size = loads.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
                    for (a, b) in form.iter().flatten().zip(loads.iter().flatten()) {
                        assert!(
                            (a - b).abs() <= 1e-12 * size,
                            "{name} leg {i}: {form:?} vs {loads:?}"
                        );
                    }
                }
            }
        }
    }
}
