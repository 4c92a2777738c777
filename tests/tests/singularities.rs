//! Walks toward a platform singularity and a U-joint singularity: every
//! engine answers with good numbers while the measure is above its
//! threshold, refuses with the clear status once it crosses it, at the same
//! step as every other engine, and never gives a NaN or an infinity.
//!
//! The engines are those of `hexgen_tests::engines` (second formulation,
//! reference, symbolic interpreter) and the code `hexapod!` generates for
//! the walk's geometry (`tests/geometries/`). "Good" is measured against
//! the exact answer: the symbolic model run in double-double arithmetic
//! (`truth`), good to f64 precision however close the singularity. The
//! tables these tests print (`--nocapture`) are those of docs/guarantees.md.

#[path = "singularities/double_double.rs"]
mod double_double;
#[path = "singularities/subjects.rs"]
mod subjects;
#[path = "singularities/truth.rs"]
mod truth;
#[path = "singularities/walk.rs"]
mod walk;

use hexgen::Geometry;
use hexgen::limits::{self, PLATFORM_MIN_RCOND, U_JOINT_MIN_SINE};
use hexgen::state::{IdmInput, PlatformAcceleration, PlatformState, rpy_to_rotation};
use nalgebra::{Matrix3, Matrix6, Vector3};

use subjects::{GeneratedModule, Status, generated_module};
use walk::{Engine, Exact, Walk};

hexgen_macros::hexapod!("geometries/sample-wide-stroke.toml");
hexgen_macros::hexapod!("geometries/sample-aligned-u-axis.toml");

/// A walk's distances: 1e-1 down to 1e-12, then the singularity itself.
fn distances() -> impl Iterator<Item = f64> {
    (1..=12).map(|k| 10f64.powi(-k)).chain([0.0])
}

fn test_geometry(name: &str) -> Geometry {
    let path = hexgen_tests::workspace_root().join(format!("tests/geometries/{name}.toml"));
    Geometry::from_path(path).unwrap_or_else(|e| panic!("{e}"))
}

/// A moving, accelerating platform at the pose `(position, rotation)`.
fn moving(position: [f64; 3], rotation: [[f64; 3]; 3]) -> IdmInput {
    IdmInput {
        state: PlatformState {
            position,
            rotation,
            velocity: [0.05, -0.04, 0.03],
            angular_velocity: [0.1, -0.2, 0.3],
        },
        accel: PlatformAcceleration {
            acceleration: [0.5, -0.3, 0.2],
            angular_acceleration: [0.4, 0.3, -0.6],
        },
    }
}

/// The matrix `platform_rcond` measures: column i is `[u_i; r_i × u_i]`.
fn leg_matrix(geometry: &Geometry, state: &PlatformState) -> Matrix6<f64> {
    let rotation = Matrix3::from_fn(|i, j| state.rotation[i][j]);
    let mut m = Matrix6::zeros();
    for (i, leg) in geometry.legs.iter().enumerate() {
        let r = rotation * Vector3::from(leg.platform);
        let u = (Vector3::from(state.position) + r - Vector3::from(leg.base)).normalize();
        let moment = r.cross(&u);
        for k in 0..3 {
            m[(k, i)] = u[k];
            m[(3 + k, i)] = moment[k];
        }
    }
    m
}

fn platform_rcond(geometry: &Geometry, state: &PlatformState) -> f64 {
    let m = leg_matrix(geometry, state);
    limits::platform_rcond(&std::array::from_fn(|i| std::array::from_fn(|k| m[(k, i)])))
}

/// The platform-singularity walk: the sample geometry (stroke widened)
/// turned about z toward its torsion singularity near 90°.
fn platform_walk(geometry: &Geometry) -> Walk<'_> {
    let turned = |yaw: f64| moving([0.0, 0.0, 0.6], rpy_to_rotation([0.0, 0.0, yaw]));
    // rcond ≥ 0 has no sign to bisect on; the determinant of the very
    // matrix it measures changes sign where rcond vanishes.
    let det = |yaw: f64| leg_matrix(geometry, &turned(yaw).state).determinant();
    let quarter = std::f64::consts::FRAC_PI_2;
    let (mut regular, mut beyond) = (quarter - 0.1, quarter + 0.1);
    assert_ne!(
        det(regular).signum(),
        det(beyond).signum(),
        "one sign change"
    );
    loop {
        let mid = 0.5 * (regular + beyond);
        if mid == regular || mid == beyond {
            break;
        }
        if det(mid).signum() == det(regular).signum() {
            regular = mid;
        } else {
            beyond = mid;
        }
    }
    let singular = regular;
    let rcond = platform_rcond(geometry, &turned(singular).state);
    assert!(
        rcond < 1e-14,
        "rcond {rcond:e} at the bisected yaw {singular}"
    );
    let steps: Vec<_> = distances().map(|d| (d, turned(singular - d))).collect();
    let forces = Exact::at(geometry, &steps[0].1, [0.0; 6]).idm.forces;
    Walk {
        geometry,
        steps,
        forces,
    }
}

/// The U-joint walk: leg 1's first U axis `s` lies along leg 1 at a pose
/// 2 cm from home (`sample-aligned-u-axis.toml`); the platform moves to
/// that pose across `s`, so that `|s × u|` falls as the distance (m).
fn u_joint_walk(geometry: &Geometry) -> Walk<'_> {
    let leg = &geometry.legs[0];
    let (s, base, tip) = (
        Vector3::from(leg.u_axis),
        Vector3::from(leg.base),
        Vector3::from(leg.platform),
    );
    let length = (Vector3::new(0.02, 0.0, 0.6) + tip - base).norm();
    let aligned = base + length * s - tip;
    let across = s.cross(&Vector3::z()).normalize();
    let at = |d: f64| {
        let p = aligned + d * across;
        moving([p.x, p.y, p.z], rpy_to_rotation([0.0; 3]))
    };
    let steps: Vec<_> = distances().map(|d| (d, at(d))).collect();
    let forces = Exact::at(geometry, &steps[0].1, [0.0; 6]).idm.forces;
    Walk {
        geometry,
        steps,
        forces,
    }
}

/// The f64 engines of a walk's geometry, `generated` its `hexapod!` code.
fn f64_engines(geometry: &Geometry, generated: GeneratedModule) -> Vec<Engine> {
    let mut engines: Vec<Engine> = hexgen_tests::engines::all(geometry)
        .into_iter()
        .map(|(name, engine)| Engine {
            name,
            u_joint_power: if name == "second formulation" { 2 } else { 1 },
            subject: Box::new(engine),
        })
        .collect();
    engines.push(Engine {
        name: "generated (macro)",
        subject: Box::new(generated),
        u_joint_power: 1,
    });
    engines
}

/// The exact measure at every step, which must cross `threshold` once and
/// stay clear of it (so that no last-bit difference between engines
/// decides a step), with regular steps before and refused steps after.
fn assert_crosses_once(walk: &Walk<'_>, threshold: f64, measure: impl Fn(&Exact) -> f64) {
    let measures: Vec<f64> = walk
        .steps
        .iter()
        .map(|(_, input)| measure(&Exact::at(walk.geometry, input, walk.forces)))
        .collect();
    assert!(
        measures.windows(2).all(|w| w[1] < w[0]),
        "the measure falls along the walk: {measures:?}"
    );
    assert!(
        measures.iter().all(|m| (m / threshold).log10().abs() > 0.1),
        "no step within 26 % of the threshold {threshold:e}: {measures:?}"
    );
    let above = measures.iter().filter(|&&m| m >= threshold).count();
    assert!(
        above >= 3 && measures.len() - above >= 3,
        "steps on both sides: {measures:?}"
    );
}

#[test]
fn toward_the_platform_torsion_singularity() {
    let geometry = test_geometry("sample-wide-stroke");
    let walk = platform_walk(&geometry);
    assert_crosses_once(&walk, PLATFORM_MIN_RCOND, |e| e.idm_checks.conditioning);
    let (generated, _) = generated_module!(sample_wide_stroke);
    let table = walk.check(&f64_engines(&geometry, generated));
    println!("platform walk (distance: yaw to the singular yaw, rad)\n{table}");
    // The DDM has no platform singularity: it answers at every step.
    let last = &walk.steps.last().expect("steps").1;
    let exact = Exact::at(&geometry, last, walk.forces);
    assert_eq!(exact.expected(&geometry).1, Status::Answered);
}

#[test]
fn toward_a_u_joint_singularity() {
    let geometry = test_geometry("sample-aligned-u-axis");
    let walk = u_joint_walk(&geometry);
    assert_crosses_once(&walk, U_JOINT_MIN_SINE, Exact::sine);
    let (generated, _) = generated_module!(sample_aligned_u_axis);
    let table = walk.check(&f64_engines(&geometry, generated));
    println!("U-joint walk (distance: platform offset across s, m)\n{table}");
}

/// Runs `check` on what the f32 functions say along both walks, after
/// printing their table.
fn on_f32_walks(check: impl Fn(&Walk<'_>, &[Exact], &[walk::Seen])) {
    let wide = test_geometry("sample-wide-stroke");
    let aligned = test_geometry("sample-aligned-u-axis");
    let (_, wide_f32) = generated_module!(sample_wide_stroke);
    let (_, aligned_f32) = generated_module!(sample_aligned_u_axis);
    for (walk, code) in [
        (platform_walk(&wide), wide_f32),
        (u_joint_walk(&aligned), aligned_f32),
    ] {
        let exact = walk.exact();
        let seen = walk.observe(&code, &exact);
        let table = walk.table(&exact, &["generated f32"], std::slice::from_ref(&seen));
        println!("{} in f32\n{table}\n", walk.geometry.name);
        check(&walk, &exact, &seen);
    }
}

#[test]
fn the_f32_code_never_answers_a_non_finite_number() {
    on_f32_walks(|walk, _, seen| {
        for ((distance, _), seen) in walk.steps.iter().zip(seen) {
            assert!(seen.finite, "{}: f32 at {distance:e}", walk.geometry.name);
        }
    });
}

// The f32 functions compare their f32 measures with the f64 thresholds,
// which f32 cannot resolve (docs/guarantees.md). The two tests below state
// what they should do; they fail today.

/// `idm_f32` never refuses the platform singularity: its rounding keeps the
/// measured rcond above 1e-9, and it answers noise, even at the singular pose.
#[test]
#[ignore = "known bug: the f32 functions use the f64 thresholds (docs/guarantees.md)"]
fn the_f32_code_refuses_a_singular_platform() {
    on_f32_walks(|walk, exact, seen| {
        for (((distance, _), exact), seen) in walk.steps.iter().zip(exact).zip(seen) {
            if exact.expected(walk.geometry).0 == Status::PlatformSingular {
                assert_eq!(
                    seen.idm,
                    Status::PlatformSingular,
                    "{} at distance {distance:e}: idm_f32 answered, relative error {:?}",
                    walk.geometry.name,
                    seen.idm_error
                );
            }
        }
    });
}

/// Where the f32 functions answer, their numbers are good to 1e-3: they
/// refuse before f32's 7 digits are gone.
#[test]
#[ignore = "known bug: the f32 functions use the f64 thresholds (docs/guarantees.md)"]
fn the_f32_code_answers_only_with_good_numbers() {
    on_f32_walks(|walk, _, seen| {
        for ((distance, _), seen) in walk.steps.iter().zip(seen) {
            for (what, error) in [("idm", seen.idm_error), ("ddm", seen.ddm_error)] {
                assert!(
                    error.is_none_or(|e| e <= 1e-3),
                    "{} at distance {distance:e}: {what}_f32 relative error {error:?}",
                    walk.geometry.name
                );
            }
        }
    });
}
