//! The generated joint-space IDM (`joint_idm`, opt-in) against the
//! reference: the actuators' motion of a random workspace state, read off
//! the reference IDM, gives back that state's twist and acceleration and
//! the reference IDM's whole answer there; and the reference's own
//! composition (`JointIdm::on`: its forward kinematics' rate maps, then its
//! IDM) gives the same.

use hexgen::model::{JointIdm, Model};
use hexgen::reference::Reference;
use hexgen::state::{IdmInput, IdmOutput, JointIdmInput, WorkspaceSampler};
use hexgen::{Engine, Geometry};
use hexgen_tests::generated::{self, Precision, Refusal};
use hexgen_tests::{EXAMPLES, LEG_KIND_EXAMPLES, assert_close, example, flat};

const STATES: usize = 2000;
/// Two f64 computations of the same model by different formulas: they
/// differ by rounding only (as in `generated_vs_reference.rs`).
const TOL: f64 = 1e-10;

/// What the actuators do when the platform moves as `input` says: each
/// leg's actuated joint (`LegKind::actuated`) in the reference's answer.
fn joint_input(geometry: &Geometry, input: &IdmInput, idm: &IdmOutput) -> JointIdmInput {
    let actuated =
        |q: &[[f64; 3]; 6]| std::array::from_fn(|i| q[i][geometry.legs[i].kind.actuated()]);
    JointIdmInput {
        position: input.state.position,
        rotation: input.state.rotation,
        actuator_rates: actuated(&idm.joint_velocities),
        actuator_accelerations: actuated(&idm.joint_accelerations),
    }
}

fn generated_joint_idm(
    name: &str,
    geometry: &Geometry,
    input: &JointIdmInput,
) -> Result<hexgen::state::JointIdmOutput, Refusal> {
    let module = generated::example(name, geometry).expect("an example's module");
    generated::answer::<JointIdm, _>(module.as_ref(), Precision::F64, input)
}

#[test]
fn the_joint_idm_gives_back_the_motion_and_the_idm() {
    for name in EXAMPLES.into_iter().chain(LEG_KIND_EXAMPLES) {
        let geometry = example(name);
        let reference = Reference::new(geometry.clone());
        let module = generated::example(name, &geometry).expect("an example's module");
        let mut sampler = WorkspaceSampler::new(&geometry, 71);
        for k in 0..STATES {
            let input = sampler.idm_input();
            let want = reference.idm(&input).expect("a workspace state");
            let joint = joint_input(&geometry, &input, &want);
            let got = generated::answer::<JointIdm, _>(module.as_ref(), Precision::F64, &joint)
                .unwrap_or_else(|e| panic!("{name} #{k}: {e:?}"));
            let what = |array: &str| format!("{name} #{k} {array}");
            let (state, accel) = (&input.state, &input.accel);
            assert_close(&what("velocity"), &got.velocity, &state.velocity, TOL);
            assert_close(
                &what("angular velocity"),
                &got.angular_velocity,
                &state.angular_velocity,
                TOL,
            );
            assert_close(
                &what("acceleration"),
                &got.accel.acceleration,
                &accel.acceleration,
                TOL,
            );
            assert_close(
                &what("angular acceleration"),
                &got.accel.angular_acceleration,
                &accel.angular_acceleration,
                TOL,
            );
            assert_close(&what("forces"), &got.forces, &want.forces, TOL);
            for (array, actual, expected) in [
                ("q", &got.joint_positions, &want.joint_positions),
                ("qd", &got.joint_velocities, &want.joint_velocities),
                ("qdd", &got.joint_accelerations, &want.joint_accelerations),
                ("f", &got.spherical_forces, &want.spherical_forces),
            ] {
                assert_close(&what(array), &flat(actual), &flat(expected), TOL);
            }
        }
    }
}

/// The reference's composition (its FK from the pose, with rates, then its
/// IDM) is the generated function's, on fewer states: each runs a search.
#[test]
fn the_reference_s_composition_is_the_generated_function() {
    for name in EXAMPLES.into_iter().chain(LEG_KIND_EXAMPLES) {
        let geometry = example(name);
        let reference = Reference::new(geometry.clone());
        let mut sampler = WorkspaceSampler::new(&geometry, 72);
        for k in 0..200 {
            let input = sampler.idm_input();
            let want = reference.idm(&input).expect("a workspace state");
            let joint = joint_input(&geometry, &input, &want);
            let composed = JointIdm::on(&reference, &geometry, &joint)
                .unwrap_or_else(|e| panic!("{name} #{k}: {e}"));
            let got = generated_joint_idm(name, &geometry, &joint)
                .unwrap_or_else(|e| panic!("{name} #{k}: {e:?}"));
            assert_close(
                &format!("{name} #{k} forces"),
                &got.forces,
                &composed.forces,
                TOL,
            );
            assert_close(
                &format!("{name} #{k} velocity"),
                &got.velocity,
                &composed.velocity,
                TOL,
            );
        }
    }
}

/// Far outside the strokes the generated function refuses as the
/// reference's composition does.
#[test]
fn a_pose_out_of_stroke_is_refused_alike() {
    for name in EXAMPLES.into_iter().chain(LEG_KIND_EXAMPLES) {
        let geometry = example(name);
        let reference = Reference::new(geometry.clone());
        let mut sampler = WorkspaceSampler::new(&geometry, 73);
        let input = sampler.idm_input();
        let want = reference.idm(&input).expect("a workspace state");
        let mut joint = joint_input(&geometry, &input, &want);
        joint.position[2] += 10.0 * hexgen::limits::platform_radius(&geometry);
        let composed = JointIdm::on(&reference, &geometry, &joint).map_err(|e| Refusal::of(&e));
        let got = generated_joint_idm(name, &geometry, &joint).map(|out| out.forces);
        assert!(composed.is_err(), "{name}: {composed:?}");
        assert_eq!(got.err(), composed.err(), "{name}");
    }
}
