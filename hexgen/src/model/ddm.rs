//! The direct dynamic model: the platform's acceleration from the actuator forces.

use super::leg::{Leg, on_leg};
use super::robot::Robot;
use super::solve::ldlt_solve;
use super::standard::{LegStandard, StandardParameters};
use super::vector::{Vec3, add, cross, rotate_k};
use super::{Answer, Model, Scalar};
use crate::engine::Engine;
use crate::geometry::Geometry;
use crate::limits::{Check, ModelError};
use crate::numbers::Number;
use crate::state::{DdmInput, DdmOutput, PlatformAcceleration, PlatformState};

/// The direct dynamic model, as [`Model`] describes it.
pub struct Ddm;

impl Model for Ddm {
    const NAME: &'static str = "ddm";
    const TYPES: &'static str = "Ddm";
    const SUMMARY: &'static str = "The direct dynamic model: the platform's and the joints' accelerations for given actuator forces.";
    type Input<T: Number> = DdmInput<T>;
    type Output<T: Number> = DdmOutput<T>;

    fn on(engine: &dyn Engine, _: &Geometry, input: &DdmInput) -> Result<DdmOutput, ModelError> {
        engine.ddm(input)
    }

    fn equations<S: Scalar + Number>(
        geometry: &Geometry,
        input: &DdmInput<S>,
    ) -> Answer<DdmOutput<S>, S> {
        ddm(geometry, input)
    }
}

/// One leg at zero platform acceleration, and how its joints follow the
/// platform's acceleration once it is known.
struct LegDdm<'a, S> {
    r: Vec3<S>,
    /// Its force on the platform at zero platform acceleration, F0.
    force: Vec3<S>,
    /// `Λ`, F0.
    inertia: [[S; 3]; 3],
    checks: Vec<(Check, S)>,
    /// `q̈` when the tip accelerates by `a + α × r` more.
    joint_accelerations: Box<dyn Fn(Vec3<S>) -> [S; 3] + 'a>,
}

fn leg_ddm<'a, L: Leg, S: Scalar + 'a>(
    leg: &'a L,
    index: usize,
    state: &PlatformState<S>,
    r: Vec3<S>,
    tau: S,
    gravity: [f64; 3],
    parameters: Option<&LegStandard<S>>,
) -> LegDdm<'a, S> {
    let pose = leg.pose(state.position, r);
    let omega = state.angular_velocity;
    let omega_r = cross(omega, r);
    let rates = leg.rates(&pose, add(state.velocity, omega_r));
    let centripetal = cross(omega, omega_r);
    let accel = leg.accel(&pose, &rates, centripetal);
    let load = leg.load_given(&pose, &rates, &accel, parameters, gravity);
    let along = leg.actuation(&pose, &load).along(tau);
    let line = leg.line(&pose);
    let force = add(leg.normal_force(&pose, &load), line.map(|x| x * along));
    LegDdm {
        r,
        force,
        inertia: match parameters {
            None => leg.inertia_at_tip(&pose),
            Some(p) => leg.inertia_at_tip_with(&pose, p),
        },
        checks: leg.checks(index, &pose),
        joint_accelerations: Box::new(move |delta| leg.shifted(&pose, &accel, delta)),
    }
}

/// The Khalil-Guegan direct dynamic model of `geometry` at `input`.
///
/// Each leg's force on the platform is affine in its tip's acceleration,
/// with slope `−Λ` (its inertia at the S joint); at zero platform
/// acceleration it is the force of `a_B = ω × (ω × r)`. So the platform
/// balance about `p` is `(A_p + Σ J_vᵀ Λ J_v) ẍ = Σ J_vᵀ f₀ − h_p`, with
/// `J_v = [1, −r̂]` and `f₀` each leg's force at zero platform acceleration.
pub fn ddm<S: Scalar>(geometry: &Geometry, input: &DdmInput<S>) -> Answer<DdmOutput<S>, S> {
    ddm_with(geometry, input, None)
}

/// [`ddm`] with the standard parameters `parameters` in place of the
/// file's (`model::standard`): the file's kinematics, these dynamics. Its
/// mass matrix is linear in them and the same for every set with the same
/// base parameters (it is the slope of the IDM's forces, mapped through
/// the kinematics). It is positive definite for any physical robot; an
/// estimate whose matrix is not, at a state, is refused there by `ddm`'s
/// own check (an estimate can be unphysical and still pass it: friction
/// never enters the matrix).
pub fn ddm_with<S: Scalar>(
    geometry: &Geometry,
    input: &DdmInput<S>,
    parameters: Option<&StandardParameters<S>>,
) -> Answer<DdmOutput<S>, S> {
    let robot = Robot::new(geometry);
    let state = &input.state;

    let mut mass = robot.platform_mass_matrix(state, parameters);
    let bias = robot.platform_wrench(state, None, parameters);
    let mut rhs = [S::constant(0.0); 6];

    let legs: [LegDdm<'_, S>; 6] = std::array::from_fn(|i| {
        let r = rotate_k(&state.rotation, geometry.legs[i].platform);
        let tau = input.forces[i];
        let own = parameters.map(|p| &p.legs[i]);
        let leg =
            on_leg!(&robot.legs[i], leg => leg_ddm(leg, i, state, r, tau, robot.gravity, own));
        let torque = cross(r, leg.force);
        for k in 0..3 {
            rhs[k] = rhs[k] + leg.force[k];
            rhs[3 + k] = rhs[3 + k] + torque[k];
        }
        add_leg_inertia(&mut mass, r, &leg.inertia);
        leg
    });

    let rhs = std::array::from_fn(|k| rhs[k] - bias[k]);
    let (x, conditioning) = ldlt_solve(&mass, rhs);
    let a = [x[0], x[1], x[2]];
    let alpha = [x[3], x[4], x[5]];
    let mut checks: Vec<(Check, S)> = legs.iter().flat_map(|leg| leg.checks.clone()).collect();
    checks.push((Check::MassMatrix, conditioning));
    Answer {
        output: DdmOutput {
            accel: PlatformAcceleration {
                acceleration: a,
                angular_acceleration: alpha,
            },
            // a_B = ω×(ω×r) + (a + α×r): shift the zero-acceleration leg motion.
            joint_accelerations: legs
                .each_ref()
                .map(|leg| (leg.joint_accelerations)(add(a, cross(alpha, leg.r)))),
        },
        checks,
    }
}
/// `A += J_vᵀ Λ J_v` (upper triangle) for `J_v = [1, −r̂]`:
/// `[[Λ, −Λ r̂], [r̂ Λ, −r̂ Λ r̂]]`, where `−Λ r̂ = (r̂ Λ)ᵀ`.
fn add_leg_inertia<S: Scalar>(a: &mut [[S; 6]; 6], r: Vec3<S>, lambda: &[[S; 3]; 3]) {
    // c[i] = r × (column i of Λ) = column i of r̂ Λ.
    let c: [Vec3<S>; 3] = std::array::from_fn(|i| cross(r, lambda[i]));
    for i in 0..3 {
        for j in i..3 {
            a[i][j] = a[i][j] + lambda[i][j];
        }
        for j in 0..3 {
            a[i][3 + j] = a[i][3 + j] + c[i][j];
        }
    }
    // −r̂ Λ r̂ = (r̂ Λ) r̂ᵀ: row j of r̂ Λ, crossed with r from the left.
    // Only the components k ≥ j of each cross product are needed.
    for j in 0..3 {
        let row = [c[0][j], c[1][j], c[2][j]];
        for k in j..3 {
            let (k1, k2) = ((k + 1) % 3, (k + 2) % 3);
            a[3 + j][3 + k] = a[3 + j][3 + k] + (r[k1] * row[k2] - r[k2] * row[k1]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parameters::Standard;
    use crate::state::WorkspaceSampler;

    /// With the file's own standard parameters, `ddm_with` (every body's
    /// ten as a value) is `ddm` (the folded constants), on every leg kind.
    #[test]
    fn the_file_s_parameters_give_the_folded_ddm() {
        for name in ["sample", "asymmetric", "rotary", "hexaglide"] {
            let path = format!("{}/../geometries/{name}.toml", env!("CARGO_MANIFEST_DIR"));
            let geometry = Geometry::from_path(&path).expect("bundled geometry");
            let values = Standard::of(&geometry).values();
            let parameters = StandardParameters::from_values(&values);
            let mut sampler = WorkspaceSampler::new(&geometry, 3);
            for _ in 0..50 {
                let input = DdmInput {
                    state: sampler.state(),
                    forces: [40.0, -25.0, 60.0, 10.0, -5.0, 30.0],
                };
                let folded = ddm(&geometry, &input);
                let with = ddm_with(&geometry, &input, Some(&parameters));
                // Each quantity against its own largest: one unit each (the
                // examples have one leg kind each, so one unit per joint).
                let close = |a: &[f64], b: &[f64], what: &str| {
                    let scale = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                    for (x, y) in a.iter().zip(b) {
                        assert!((x - y).abs() <= 1e-10 * scale, "{name} {what}: {x} vs {y}");
                    }
                };
                let (f, w) = (&folded.output, &with.output);
                close(&f.accel.acceleration, &w.accel.acceleration, "a");
                close(
                    &f.accel.angular_acceleration,
                    &w.accel.angular_acceleration,
                    "α",
                );
                for k in 0..3 {
                    let joint = |o: &DdmOutput<f64>| o.joint_accelerations.map(|q| q[k]);
                    close(&joint(f), &joint(w), "joint accelerations");
                }
                assert_eq!(folded.checks.len(), with.checks.len());
            }
        }
    }
}
