//! The emitted code computes exactly its graph: compiled here by the
//! `hexapod!` macro with `math = std` (the interpreter's `sqrt`, `atan2`,
//! `asin`), it gives the graph interpreter's results bit for bit, so no
//! parenthesis, literal or operand order is off; and it refuses states in
//! the order of `Checks::verdict` applied to the graph's own checks.

use hexgen::model::{DdmIn, DdmOut, IdmIn, IdmOut, Kind, Motion, Numbers};
use hexgen::state::{PlatformState, WorkspaceSampler};
use hexgen::symbolic::{Program, Rules};
use hexgen::{ModelError, expand};
use hexgen_tests::{example, flat};

hexgen_macros::hexapod!("../geometries/sample.toml", math = std);
hexgen_macros::hexapod!("../geometries/asymmetric.toml", math = std);

const STATES: usize = 2000;

fn motion(s: &PlatformState) -> Motion<f64> {
    Motion {
        position: s.position,
        rotation: s.rotation,
        velocity: s.velocity,
        angular_velocity: s.angular_velocity,
    }
}

fn bits(x: &[f64]) -> Vec<u64> {
    x.iter().map(|v| v.to_bits()).collect()
}

/// Which refusal, as the generated `Error` names it.
fn kind(error: &ModelError) -> String {
    match error {
        ModelError::OutOfStroke { leg, .. } => format!("OutOfStroke {{ leg: {leg} }}"),
        ModelError::UJointSingular { leg, .. } => format!("UJointSingular {{ leg: {leg} }}"),
        ModelError::PlatformSingular { .. } => "PlatformSingular".into(),
        ModelError::MassMatrixSingular => "MassMatrixSingular".into(),
        other => format!("{other:?}"),
    }
}

/// Runs the bit-for-bit and verdict checks for one generated module.
macro_rules! same_as_graph {
    ($test:ident, $module:ident) => {
        #[test]
        fn $test() {
            let name = stringify!($module);
            let geometry = example(name);
            let idm_graph = expand::idm(&geometry, Rules::all());
            let ddm_graph = expand::ddm(&geometry, Rules::all());
            let (mut idm_program, mut ddm_program) =
                (Program::new(&idm_graph.dag), Program::new(&ddm_graph.dag));
            let mut wide = geometry.clone();
            wide.workspace.translation = wide.workspace.translation.map(|x| 3.0 * x);
            wide.workspace.rotation_deg = wide.workspace.rotation_deg.map(|x| 3.0 * x);
            let (mut inside, mut outside) = (
                WorkspaceSampler::new(&geometry, 3),
                WorkspaceSampler::new(&wide, 4),
            );
            let (mut compared, mut refused) = (0, 0);
            for k in 0..2 * STATES {
                let sampler = if k % 2 == 0 {
                    &mut inside
                } else {
                    &mut outside
                };
                let input = sampler.idm_input();
                let s = &input.state;
                let graph_in = IdmIn {
                    motion: motion(s),
                    acceleration: input.accel.acceleration,
                    angular_acceleration: input.accel.angular_acceleration,
                };
                let values: Vec<f64> = graph_in.numbers().into_iter().map(|(_, x)| x).collect();
                let want = IdmOut::<f64>::from_numbers(&mut idm_program.eval(&values).into_iter())
                    .expect("one value per output");
                let got = $module::idm(&$module::IdmInput {
                    position: s.position,
                    rotation: s.rotation,
                    velocity: s.velocity,
                    angular_velocity: s.angular_velocity,
                    acceleration: input.accel.acceleration,
                    angular_acceleration: input.accel.angular_acceleration,
                });
                let verdict = want.checks.verdict(&geometry, Kind::Idm);
                match (&got, &verdict) {
                    (Ok(got), Ok(())) => {
                        compared += 1;
                        let pairs = [
                            (&got.forces[..], &want.forces[..]),
                            (&flat(&got.joint_positions), &flat(&want.joint_positions)),
                            (&flat(&got.joint_velocities), &flat(&want.joint_velocities)),
                            (
                                &flat(&got.joint_accelerations),
                                &flat(&want.joint_accelerations),
                            ),
                            (&flat(&got.spherical_forces), &flat(&want.spherical_forces)),
                        ];
                        for (got, want) in pairs {
                            assert_eq!(
                                bits(got),
                                bits(want),
                                "{name} #{k} idm: {got:?} vs {want:?}"
                            );
                        }
                    }
                    (Err(got), Err(want)) => {
                        refused += 1;
                        assert_eq!(format!("{got:?}"), kind(want), "{name} #{k} idm");
                    }
                    _ => panic!("{name} #{k} idm: generated {got:?}, graph verdict {verdict:?}"),
                }
                // The DDM, fed the graph's IDM forces when it had them.
                let forces = if verdict.is_ok() {
                    want.forces
                } else {
                    [10.0; 6]
                };
                let graph_in = DdmIn {
                    motion: motion(s),
                    forces,
                };
                let values: Vec<f64> = graph_in.numbers().into_iter().map(|(_, x)| x).collect();
                let want = DdmOut::<f64>::from_numbers(&mut ddm_program.eval(&values).into_iter())
                    .expect("one value per output");
                let got = $module::ddm(&$module::DdmInput {
                    position: s.position,
                    rotation: s.rotation,
                    velocity: s.velocity,
                    angular_velocity: s.angular_velocity,
                    forces,
                });
                let verdict = want.checks.verdict(&geometry, Kind::Ddm);
                match (&got, &verdict) {
                    (Ok(got), Ok(())) => {
                        let pairs = [
                            (&got.acceleration[..], &want.acceleration[..]),
                            (
                                &got.angular_acceleration[..],
                                &want.angular_acceleration[..],
                            ),
                            (
                                &flat(&got.joint_accelerations),
                                &flat(&want.joint_accelerations),
                            ),
                        ];
                        for (got, want) in pairs {
                            assert_eq!(
                                bits(got),
                                bits(want),
                                "{name} #{k} ddm: {got:?} vs {want:?}"
                            );
                        }
                    }
                    (Err(got), Err(want)) => {
                        assert_eq!(format!("{got:?}"), kind(want), "{name} #{k} ddm");
                    }
                    _ => panic!("{name} #{k} ddm: generated {got:?}, graph verdict {verdict:?}"),
                }
            }
            eprintln!("{name}: {compared} states bit for bit, {refused} refused alike");
            assert!(compared >= STATES && refused > STATES / 10);
        }
    };
}

same_as_graph!(sample_computes_its_graph_bit_for_bit, sample);
same_as_graph!(asymmetric_computes_its_graph_bit_for_bit, asymmetric);
