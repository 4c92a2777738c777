//! Unit tests of the reference: the identities and refusals that the golden files do not isolate.

use nalgebra::{Dim, Matrix, Matrix3, Matrix6, RawStorage, Vector3, Vector6};

use super::Reference;
use super::idm::platform_rcond;
use super::leg::{self, LegPose, LegRates};
use super::platform::PlacedPlatform;
use crate::engine::Engine;
use crate::geometry::Geometry;
use crate::limits::{self, ModelError};
use crate::state::{DdmInput, IdmInput, PlatformAcceleration, WorkspaceSampler, rpy_to_rotation};

fn example(name: &str) -> Geometry {
    let path = format!("{}/../geometries/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    Geometry::from_path(path).unwrap_or_else(|e| panic!("{e}"))
}

fn home_input(geometry: &Geometry) -> IdmInput {
    IdmInput {
        state: crate::state::PlatformState {
            position: geometry.home.position,
            rotation: rpy_to_rotation(geometry.home.rpy_deg.map(f64::to_radians)),
            velocity: [0.0; 3],
            angular_velocity: [0.0; 3],
        },
        accel: PlatformAcceleration {
            acceleration: [0.0; 3],
            angular_acceleration: [0.0; 3],
        },
    }
}

fn ddm_input(idm: &IdmInput, forces: [f64; 6]) -> DdmInput {
    DdmInput {
        state: idm.state,
        forces,
    }
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).fold(0.0, |m, (x, y)| m.max((x - y).abs()))
}

/// The leg poses and rates of a sampled state (which is inside the stroke).
fn sampled_legs(geometry: &Geometry, input: &IdmInput) -> Vec<(LegPose, LegRates)> {
    let p = Vector3::from(input.state.position);
    let r = Matrix3::from_fn(|i, j| input.state.rotation[i][j]);
    let v = Vector3::from(input.state.velocity);
    let w = Vector3::from(input.state.angular_velocity);
    geometry
        .legs
        .iter()
        .map(|leg| {
            let pose = LegPose::new(leg, &p, &r);
            let rates = LegRates::new(&pose, &v, &w);
            (pose, rates)
        })
        .collect()
}

/// Every `|x|` of `difference` below `bound`: false for a NaN, which
/// nalgebra's `max`, like `f64::max`, would drop. (A NaN that only a scale
/// `bound` is taken from drops out of the scale, but it is in `difference`
/// too.)
fn within<R: Dim, C: Dim, S: RawStorage<f64, R, C>>(
    difference: &Matrix<f64, R, C, S>,
    bound: f64,
) -> bool {
    difference.iter().all(|x| x.abs() < bound)
}

#[test]
fn leg_dynamics_is_affine_in_the_joint_accelerations_with_a_symmetric_positive_mass_matrix() {
    let geometry = example("asymmetric");
    let gravity = Vector3::from(geometry.gravity);
    let mut sampler = WorkspaceSampler::new(&geometry, 11);
    for _ in 0..20 {
        let input = sampler.idm_input();
        for (leg, (pose, rates)) in geometry.legs.iter().zip(sampled_legs(&geometry, &input)) {
            let a = leg::mass_matrix(leg, &pose);
            assert!(within(&(a - a.transpose()), 1e-15 * a.abs().max()));
            assert!(a.cholesky().is_some(), "A_i is positive definite");
            let h = leg::joint_forces(leg, &pose, &rates, &Vector3::zeros(), &gravity);
            let qdd = Vector3::new(3.0, -2.0, 1.5);
            let direct = leg::joint_forces(leg, &pose, &rates, &qdd, &gravity);
            // Newton-Euler (moments about A) against Σ Jᵀ M J: two derivations.
            let affine = a * qdd + h;
            assert!(within(&(direct - affine), 1e-12 * direct.abs().max()));
        }
    }
}

#[test]
fn leg_jacobian_inverse_and_second_order_kinematics_agree_with_the_platform() {
    let geometry = example("asymmetric");
    let mut sampler = WorkspaceSampler::new(&geometry, 12);
    for _ in 0..20 {
        let input = sampler.idm_input();
        let omega = Vector3::from(input.state.angular_velocity);
        let a = Vector3::from(input.accel.acceleration);
        let alpha = Vector3::from(input.accel.angular_acceleration);
        let v = Vector3::from(input.state.velocity);
        for (pose, rates) in sampled_legs(&geometry, &input) {
            let j = pose.jacobian();
            let identity = pose.inverse_jacobian() * j;
            assert!(within(&(identity - Matrix3::identity()), 1e-13));
            // v_B two ways: the platform's twist and the joint rates.
            let v_b = v + omega.cross(&pose.r);
            assert!((j * rates.qd - v_b).norm() < 1e-14);
            let twist = Vector6::new(v.x, v.y, v.z, omega.x, omega.y, omega.z);
            assert!((pose.platform_jacobian() * twist - v_b).norm() < 1e-14);
            // a_B two ways: the platform's motion, and the joint accelerations
            // found from it fed back through the leg's forward kinematics.
            let qdd = leg::joint_accelerations(&pose, &rates, &omega, &a, &alpha);
            let a_b = a + alpha.cross(&pose.r) + omega.cross(&omega.cross(&pose.r));
            let back = leg::tip_acceleration(&pose, &rates, &qdd);
            assert!((back - a_b).norm() < 1e-12 * a_b.norm());
        }
    }
}

#[test]
fn joint_rates_are_the_time_derivatives_of_the_joint_positions() {
    // Central differences along p(t) = p + v t, R(t) = exp(ω t) R.
    let geometry = example("asymmetric");
    let mut sampler = WorkspaceSampler::new(&geometry, 13);
    let dt = 1e-6;
    for _ in 0..10 {
        let input = sampler.idm_input();
        let p = Vector3::from(input.state.position);
        let r = Matrix3::from_fn(|i, j| input.state.rotation[i][j]);
        let v = Vector3::from(input.state.velocity);
        let omega = Vector3::from(input.state.angular_velocity);
        let at = |t: f64| {
            let turn = nalgebra::Rotation3::new(omega * t);
            (p + v * t, turn.matrix() * r)
        };
        let (p1, r1) = at(-dt);
        let (p2, r2) = at(dt);
        for leg in &geometry.legs {
            let pose = LegPose::new(leg, &p, &r);
            let rates = LegRates::new(&pose, &v, &omega);
            let q1 = LegPose::new(leg, &p1, &r1).q;
            let q2 = LegPose::new(leg, &p2, &r2).q;
            let numeric = (q2 - q1) / (2.0 * dt);
            assert!(
                (numeric - rates.qd).norm() < 1e-7,
                "{numeric} vs {}",
                rates.qd
            );
        }
    }
}

#[test]
fn platform_wrench_is_affine_in_the_acceleration() {
    let geometry = example("asymmetric");
    let gravity = Vector3::from(geometry.gravity);
    let mut sampler = WorkspaceSampler::new(&geometry, 14);
    let input = sampler.idm_input();
    let rotation = Matrix3::from_fn(|i, j| input.state.rotation[i][j]);
    let platform = PlacedPlatform::new(&geometry.platform, &rotation);
    let omega = Vector3::from(input.state.angular_velocity);
    let a = Vector3::from(input.accel.acceleration);
    let alpha = Vector3::from(input.accel.angular_acceleration);
    let zero = Vector3::zeros();
    let accel = Vector6::new(a.x, a.y, a.z, alpha.x, alpha.y, alpha.z);
    let direct = platform.wrench(&omega, &a, &alpha, &gravity);
    let affine = platform.mass_matrix() * accel + platform.wrench(&omega, &zero, &zero, &gravity);
    assert!(within(&(direct - affine), 1e-13 * direct.abs().max()));
    let m = platform.mass_matrix();
    assert!(within(&(m - m.transpose()), 1e-15));
}

#[test]
fn ddm_inverts_idm_on_random_states() {
    for name in ["sample", "asymmetric"] {
        let geometry = example(name);
        let reference = Reference::new(geometry.clone());
        let mut sampler = WorkspaceSampler::new(&geometry, 15);
        for _ in 0..50 {
            let input = sampler.idm_input();
            let idm = reference.idm(&input).unwrap();
            let ddm = reference.ddm(&ddm_input(&input, idm.forces)).unwrap();
            let accel = [input.accel.acceleration, input.accel.angular_acceleration].concat();
            let found = [ddm.accel.acceleration, ddm.accel.angular_acceleration].concat();
            assert!(
                max_abs_diff(&accel, &found) < 1e-10,
                "{accel:?} vs {found:?}"
            );
            assert!(
                max_abs_diff(
                    idm.joint_accelerations.as_flattened(),
                    ddm.joint_accelerations.as_flattened()
                ) < 1e-9
            );
        }
    }
}

#[test]
fn coulomb_friction_vanishes_at_rest_and_opposes_the_leg_speed() {
    let geometry = example("asymmetric");
    let mut frictionless = geometry.clone();
    for leg in &mut frictionless.legs {
        leg.actuator.coulomb = 0.0;
    }
    let (with, without) = (
        Reference::new(geometry.clone()),
        Reference::new(frictionless),
    );
    // At rest sign(q̇3) = 0: Coulomb friction must not show.
    let rest = home_input(&geometry);
    assert_eq!(
        with.idm(&rest).unwrap().forces,
        without.idm(&rest).unwrap().forces
    );
    // Moving, each leg's force differs by exactly coulomb · sign(q̇3).
    let mut moving = rest;
    moving.state.velocity = [0.0, 0.0, 0.1];
    let (a, b) = (with.idm(&moving).unwrap(), without.idm(&moving).unwrap());
    for i in 0..6 {
        let qd3 = a.joint_velocities[i][2];
        assert!(qd3 > 0.0);
        let expected = geometry.legs[i].actuator.coulomb;
        assert!((a.forces[i] - b.forces[i] - expected).abs() < 1e-12);
    }
}

#[test]
fn forces_do_not_depend_on_where_the_passive_joints_are_zero() {
    let geometry = example("asymmetric");
    let mut turned = geometry.clone();
    for leg in &mut turned.legs {
        // Turn u0 about s by 0.3 rad: q1 shifts, the physics does not.
        let s = Vector3::from(leg.u_axis);
        let u0 = Vector3::from(leg.zero_direction);
        let rotated = nalgebra::Rotation3::new(s * 0.3) * u0;
        leg.zero_direction = rotated.into();
    }
    let (a, b) = (Reference::new(geometry.clone()), Reference::new(turned));
    let mut sampler = WorkspaceSampler::new(&geometry, 16);
    let input = sampler.idm_input();
    let (x, y) = (a.idm(&input).unwrap(), b.idm(&input).unwrap());
    assert!(max_abs_diff(&x.forces, &y.forces) < 1e-12);
    for i in 0..6 {
        let dq1 = x.joint_positions[i][0] - y.joint_positions[i][0];
        assert!((dq1 - 0.3).abs() < 1e-12, "q1 shifts by the turn: {dq1}");
    }
}

// Refusals, in the order of `ModelError`'s doc.

#[test]
fn non_finite_inputs_name_the_first_key() {
    let geometry = example("sample");
    let reference = Reference::new(geometry.clone());
    let base = home_input(&geometry);
    let keys = [
        "position",
        "rotation",
        "velocity",
        "angular_velocity",
        "acceleration",
        "angular_acceleration",
    ];
    for (k, key) in keys.iter().enumerate() {
        let mut input = base;
        let bad = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY][k % 3];
        match k {
            0 => input.state.position[1] = bad,
            1 => input.state.rotation[2][2] = bad,
            2 => input.state.velocity[0] = bad,
            3 => input.state.angular_velocity[2] = bad,
            4 => input.accel.acceleration[1] = bad,
            _ => input.accel.angular_acceleration[0] = bad,
        }
        // A later key non-finite too: the first one is reported.
        input.accel.angular_acceleration[2] = f64::NAN;
        assert_eq!(
            reference.idm(&input),
            Err(ModelError::NonFinite { what: key })
        );
    }
    let mut ddm = ddm_input(&base, [0.0; 6]);
    ddm.forces[5] = f64::INFINITY;
    assert_eq!(
        reference.ddm(&ddm),
        Err(ModelError::NonFinite { what: "forces" })
    );
    ddm.state.velocity[0] = f64::NAN;
    assert_eq!(
        reference.ddm(&ddm),
        Err(ModelError::NonFinite { what: "velocity" })
    );
}

#[test]
fn a_rotation_that_is_not_one_is_refused_before_the_stroke() {
    let geometry = example("sample");
    let reference = Reference::new(geometry.clone());
    let mut input = home_input(&geometry);
    input.state.rotation[2][2] = -1.0; // a reflection
    input.state.position = [5.0, 0.0, 0.0]; // and far out of stroke
    assert!(matches!(
        reference.idm(&input),
        Err(ModelError::NotARotation { .. })
    ));
    assert!(matches!(
        reference.ddm(&ddm_input(&input, [0.0; 6])),
        Err(ModelError::NotARotation { .. })
    ));
}

#[test]
fn out_of_stroke_names_the_first_leg_and_its_length() {
    let geometry = example("sample");
    let reference = Reference::new(geometry.clone());
    let mut input = home_input(&geometry);
    input.state.position[2] = 0.95; // every leg too long
    match reference.idm(&input) {
        Err(ModelError::OutOfStroke {
            leg: 0,
            length,
            stroke,
        }) => {
            assert!(length > stroke[1]);
            assert_eq!(stroke, geometry.legs[0].actuator.stroke);
        }
        other => panic!("{other:?}"),
    }
    input.state.position[2] = 0.3; // every leg too short
    assert!(matches!(
        reference.ddm(&ddm_input(&input, [0.0; 6])),
        Err(ModelError::OutOfStroke { leg: 0, .. })
    ));
    // Only leg 4 too short: its own stroke raised above its home length.
    let mut narrow = geometry.clone();
    narrow.legs[3].actuator.stroke = [0.8, 0.9];
    let home = home_input(&geometry);
    assert!(matches!(
        Reference::new(narrow).idm(&home),
        Err(ModelError::OutOfStroke { leg: 3, .. })
    ));
}

/// The sample geometry with leg `index`'s first U-joint axis along that
/// leg's direction at home (the validator would refuse this file; the
/// engine must still refuse the state).
fn singular_u_joint(index: usize) -> Geometry {
    let mut geometry = example("sample");
    let home = home_input(&geometry);
    let p = Vector3::from(home.state.position);
    let r = Matrix3::from_fn(|i, j| home.state.rotation[i][j]);
    let u = LegPose::new(&geometry.legs[index], &p, &r).u;
    let zero = u.cross(&Vector3::z()).cross(&u).normalize();
    geometry.legs[index].u_axis = u.into();
    geometry.legs[index].zero_direction = zero.into();
    geometry
}

#[test]
fn a_singular_u_joint_is_refused_in_leg_order_after_that_legs_stroke() {
    let home = home_input(&example("sample"));
    let geometry = singular_u_joint(1);
    match Reference::new(geometry.clone()).idm(&home) {
        Err(ModelError::UJointSingular { leg: 1, sine }) => assert!(sine < 1e-12),
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        Reference::new(geometry.clone()).ddm(&ddm_input(&home, [0.0; 6])),
        Err(ModelError::UJointSingular { leg: 1, .. })
    ));
    // Leg 1's stroke is checked before leg 2's U joint ...
    let mut stroke_first = geometry.clone();
    stroke_first.legs[0].actuator.stroke = [0.8, 0.9];
    assert!(matches!(
        Reference::new(stroke_first).idm(&home),
        Err(ModelError::OutOfStroke { leg: 0, .. })
    ));
    // ... and leg 2's U joint before leg 3's stroke.
    let mut joint_first = geometry;
    joint_first.legs[2].actuator.stroke = [0.8, 0.9];
    assert!(matches!(
        Reference::new(joint_first).idm(&home),
        Err(ModelError::UJointSingular { leg: 1, .. })
    ));
}

#[test]
fn a_singular_platform_is_refused_by_the_idm_but_not_by_the_ddm() {
    // All six legs meet at p: no moment about p can be balanced.
    let mut geometry = example("sample");
    for leg in &mut geometry.legs {
        leg.platform = [0.0; 3];
    }
    let reference = Reference::new(geometry.clone());
    let home = home_input(&geometry);
    match reference.idm(&home) {
        Err(ModelError::PlatformSingular { rcond }) => assert!(rcond < 1e-12),
        other => panic!("{other:?}"),
    }
    // The direct model stays well posed there: A_R is the mass matrix of
    // the whole robot in the platform's coordinates.
    let ddm = reference.ddm(&ddm_input(&home, [10.0; 6])).unwrap();
    assert!(ddm.accel.acceleration.iter().all(|x| x.is_finite()));
}

#[test]
fn a_massless_robot_has_no_direct_model() {
    let mut geometry = example("sample");
    let nothing = crate::geometry::Body {
        mass: 0.0,
        com: [0.0; 3],
        inertia: [[0.0; 3]; 3],
    };
    geometry.platform = nothing;
    for leg in &mut geometry.legs {
        leg.cylinder = nothing;
        leg.rod = nothing;
    }
    let reference = Reference::new(geometry.clone());
    let home = home_input(&geometry);
    assert_eq!(
        reference.ddm(&ddm_input(&home, [1.0; 6])),
        Err(ModelError::MassMatrixSingular)
    );
    // A platform whose inertia is all in a point off p, on massless legs:
    // A_R has rank 3.
    let mut point = geometry.clone();
    point.platform = crate::geometry::Body {
        mass: 10.0,
        com: [0.01, 0.02, 0.05],
        inertia: [[0.0; 3]; 3],
    };
    assert_eq!(
        Reference::new(point).ddm(&ddm_input(&home, [1.0; 6])),
        Err(ModelError::MassMatrixSingular)
    );
    // Positive definite, but with pivots 10 and `moment`: refused below the
    // pivot ratio, answered above it.
    let with_moment = |moment: f64| {
        let mut g = geometry.clone();
        g.platform = crate::geometry::Body {
            mass: 10.0,
            com: [0.0; 3],
            inertia: [[moment, 0.0, 0.0], [0.0, moment, 0.0], [0.0, 0.0, moment]],
        };
        Reference::new(g).ddm(&ddm_input(&home, [1.0; 6]))
    };
    let at_threshold = 10.0 * crate::limits::DDM_MIN_PIVOT;
    assert_eq!(
        with_moment(0.1 * at_threshold),
        Err(ModelError::MassMatrixSingular)
    );
    assert!(with_moment(10.0 * at_threshold).is_ok());
    // The IDM of a massless robot is fine: all forces zero.
    let idm = reference.idm(&home).unwrap();
    assert!(idm.forces.iter().all(|f| f.abs() < 1e-12));
}

#[test]
fn overflowing_results_are_refused_not_returned() {
    let geometry = example("sample");
    let reference = Reference::new(geometry.clone());
    let mut input = home_input(&geometry);
    input.state.angular_velocity = [1e200, 0.0, 0.0];
    assert_eq!(reference.idm(&input), Err(ModelError::NonFiniteResult));
    assert_eq!(
        reference.ddm(&ddm_input(&input, [0.0; 6])),
        Err(ModelError::NonFiniteResult)
    );
}

#[test]
fn the_generic_rcond_is_the_limits_one_bit_for_bit() {
    let mut singular = [[0.0; 6]; 6];
    for (i, column) in singular.iter_mut().enumerate() {
        column[i] = 1.0 + i as f64;
    }
    singular[5] = singular[4];
    let mut cases = vec![singular];
    for name in ["sample", "asymmetric"] {
        let geometry = example(name);
        let mut sampler = WorkspaceSampler::new(&geometry, 5);
        for _ in 0..50 {
            let input = sampler.idm_input();
            let columns = sampled_legs(&geometry, &input)
                .into_iter()
                .map(|(pose, _)| {
                    let moment = pose.r.cross(&pose.u);
                    [pose.u.x, pose.u.y, pose.u.z, moment.x, moment.y, moment.z]
                });
            cases.push(columns.collect::<Vec<_>>().try_into().expect("six legs"));
        }
    }
    for columns in &cases {
        let matrix = Matrix6::from_fn(|row, col| columns[col][row]);
        let generic = platform_rcond(&matrix);
        assert_eq!(generic.to_bits(), limits::platform_rcond(columns).to_bits());
    }
    assert!(platform_rcond(&Matrix6::from_fn(|r, c| cases[0][c][r])) < 1e-15);
}

#[test]
fn the_reference_over_the_counting_scalar_counts_the_leg_rates_as_written() {
    use crate::ops::{Counted, Tally, count};
    let geometry = example("sample");
    let input = WorkspaceSampler::new(&geometry, 2).idm_input();
    let lift = |v: [f64; 3]| Vector3::from(v.map(Counted::new));
    let position = lift(input.state.position);
    let rotation = Matrix3::from_fn(|i, j| Counted::new(input.state.rotation[i][j]));
    let pose = LegPose::new(&geometry.legs[0], &position, &rotation);
    let (velocity, omega) = (
        lift(input.state.velocity),
        lift(input.state.angular_velocity),
    );
    let (rates, tally) = count(|| LegRates::new(&pose, &velocity, &omega));
    // v_B = v + ω × r (6 mul, 6 add); q̇3 = u·v_B (3, 2); u̇ = (v_B − q̇3 u)/ℓ
    // (3, 3, 3 div); q̇1 = u̇·w/|n| (3, 2, 1 div); q̇2 = −u̇·y (3, 2, 1 neg);
    // ω_c = q̇1 s + q̇2 w (6, 3).
    let expected = Tally {
        multiplications: 24,
        additions: 18,
        divisions: 4,
        negations: 1,
        ..Tally::default()
    };
    assert_eq!(tally, expected);
    let f64_pose = LegPose::new(
        &geometry.legs[0],
        &Vector3::from(input.state.position),
        &Matrix3::from_fn(|i, j| input.state.rotation[i][j]),
    );
    let f64_rates = LegRates::new(
        &f64_pose,
        &Vector3::from(input.state.velocity),
        &Vector3::from(input.state.angular_velocity),
    );
    assert_eq!(rates.qd.map(Counted::value), f64_rates.qd);
}
