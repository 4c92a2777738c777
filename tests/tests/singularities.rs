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
use hexgen::limits::{self, DDM_MIN_PIVOT, PLATFORM_MIN_RCOND, U_JOINT_MIN_SINE};
use hexgen::state::{IdmInput, PlatformAcceleration, PlatformState, rpy_to_rotation};
use nalgebra::{Matrix3, Matrix6, Vector3};

use hexgen_tests::generated::{Generated, Precision, Refusal};
use subjects::{GeneratedModule, Status};
use walk::{Engine, Exact, Walk};

hexgen_macros::hexapod!("geometries/sample-wide-stroke.toml");
hexgen_macros::hexapod!("geometries/sample-aligned-u-axis.toml");
hexgen_tests::adapter!(WideStroke, sample_wide_stroke);
hexgen_tests::adapter!(AlignedUAxis, sample_aligned_u_axis);

/// The `hexapod!` code of a walk's geometry, in `precision`.
fn generated(name: &str, precision: Precision) -> GeneratedModule {
    let geometry = test_geometry(name);
    let module: Box<dyn Generated> = match name {
        "sample-wide-stroke" => Box::new(WideStroke(geometry)),
        "sample-aligned-u-axis" => Box::new(AlignedUAxis(geometry)),
        _ => panic!("no generated module for {name}"),
    };
    GeneratedModule { module, precision }
}

/// A walk's distances: 1e-1 down to 1e-12, then the singularity itself.
fn distances() -> impl Iterator<Item = f64> {
    (1..=12).map(|k| 10f64.powi(-k)).chain([0.0])
}

/// The relative error below which numbers are good (docs/guarantees.md):
/// six digits, where an f64 engine gives fifteen at a regular pose.
const GOOD: f64 = 1e-6;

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

/// The matrix `platform_rcond` measures, before its moment rows are divided
/// by the platform radius: column i is `[u_i; r_i × u_i]`.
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
    let columns = std::array::from_fn(|i| std::array::from_fn(|k| m[(k, i)]));
    limits::platform_rcond(&columns, limits::platform_radius(geometry))
}

/// The platform-singularity walk: the sample geometry (stroke widened,
/// `sample-wide-stroke.toml`) turned about z toward its torsion singularity
/// near 90°; the distance is the yaw still to go (rad), 5e-2 down to 5e-13.
fn platform_walk() -> Walk {
    let geometry = test_geometry("sample-wide-stroke");
    let turned = |yaw: f64| moving([0.0, 0.0, 0.6], rpy_to_rotation([0.0, 0.0, yaw]));
    // rcond ≥ 0 has no sign to bisect on; the determinant of the very
    // matrix it measures changes sign where rcond vanishes.
    let det = |yaw: f64| leg_matrix(&geometry, &turned(yaw).state).determinant();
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
    let rcond = platform_rcond(&geometry, &turned(singular).state);
    assert!(
        rcond < 1e-14,
        "rcond {rcond:e} at the bisected yaw {singular}"
    );
    // rcond ≈ 1.2 × the yaw to go: half decades keep every step clear of
    // the thresholds (f64 1e-9, f32 1e-4).
    let distances = distances().map(|d| d / 2.0);
    Walk::new(&geometry, distances.map(|d| (d, turned(singular - d))))
}

/// The U-joint walk: leg 1's first U axis `s` lies along leg 1 at a pose
/// 2 cm from home (`sample-aligned-u-axis.toml`); the platform moves to
/// that pose across `s`, so that `|s × u|` falls with the distance (m).
fn u_joint_walk() -> Walk {
    let geometry = test_geometry("sample-aligned-u-axis");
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
    Walk::new(&geometry, distances().map(|d| (d, at(d))))
}

/// The mass-matrix walk: `sample-massless.toml` (massless legs) with a
/// platform whose centre of mass is at `p` and whose smallest principal
/// moment, about a tilted axis, falls as the distance times 0.35 kg·m², so
/// that the DDM's `A_R` tends to singular in a direction no axis isolates.
/// The geometry changes at every step: no generated code, only the engines
/// built at run time.
fn mass_matrix_walk() -> Walk {
    let massless = test_geometry("sample-massless");
    let axis = Vector3::new(1.0, 2.0, 3.0).normalize();
    let input = moving([0.01, -0.02, 0.6], rpy_to_rotation([0.05, -0.03, 0.1]));
    let distances = (0..=10)
        .map(|k| 10f64.powi(-k))
        .chain([10f64.powf(-10.4)])
        .chain((11..=16).map(|k| 10f64.powi(-k)));
    let steps: Vec<_> = distances
        .map(|d| {
            let moment = 0.35;
            let inertia =
                Matrix3::identity() * moment - axis * axis.transpose() * (moment * (1.0 - d));
            let mut geometry = massless.clone();
            geometry.platform.com = [0.0; 3];
            geometry.platform.inertia =
                std::array::from_fn(|i| std::array::from_fn(|j| inertia[(i, j)]));
            walk::Step {
                distance: d,
                geometry,
                input,
            }
        })
        .collect();
    Walk {
        steps,
        forces: [100.0, 120.0, 90.0, 110.0, 95.0, 105.0],
    }
}

/// The f64 engines of `geometry`: those of `hexgen_tests::engines` and,
/// if given, its `hexapod!` code.
fn f64_engines(geometry: &Geometry, generated: Option<GeneratedModule>) -> Vec<Engine> {
    let mut engines: Vec<Engine> = hexgen_tests::engines::all(geometry)
        .into_iter()
        .map(|(name, engine)| Engine {
            name,
            u_joint_power: if name == "second formulation" { 2 } else { 1 },
            subject: Box::new(engine),
        })
        .collect();
    engines.extend(generated.map(|code| Engine {
        name: "generated (macro)",
        subject: Box::new(code),
        u_joint_power: 1,
    }));
    engines
}

/// The walk in units where lengths are 1e-4 and 1e3 times larger: every
/// engine built at run time (no code is generated for these) switches at
/// the steps where it switches on the walk itself, with good numbers.
fn in_other_units(walk: &Walk, models: &[&str]) {
    let statuses = walk.statuses();
    for s in [1e-4, 1e3] {
        let scaled = walk.scaled(s);
        assert_eq!(scaled.statuses(), statuses, "scaled by {s:e}");
        let report = scaled.check(&|g| f64_engines(g, None));
        println!("the same walk, lengths scaled by {s:e}\n{}", report.table);
        for (what, worst) in [("IDM", report.idm), ("DDM", report.ddm)] {
            if models.contains(&what) {
                assert!(
                    worst <= GOOD,
                    "{what} scaled by {s:e}: relative error {worst:e}"
                );
            }
        }
    }
}

/// The exact measure at every step, which must cross `threshold` once and
/// stay clear of it (so that no last-bit difference between engines
/// decides a step), with regular steps before and refused steps after.
fn assert_crosses_once(walk: &Walk, threshold: f64, measure: impl Fn(&Exact) -> f64) {
    let measures: Vec<f64> = walk.exact().iter().map(measure).collect();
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
    let walk = platform_walk();
    assert_crosses_once(&walk, PLATFORM_MIN_RCOND, |e| e.idm_checks.conditioning);
    let report =
        walk.check(&|g| f64_engines(g, Some(generated("sample-wide-stroke", Precision::F64))));
    println!("platform walk (distance: yaw to go, rad)\n{}", report.table);
    // The DDM has no platform singularity: it answers at every step.
    let exact = walk.exact();
    assert_eq!(exact.last().unwrap().expected().1, Status::Answered);
    // PLATFORM_MIN_RCOND refuses before the numbers go bad (the round trip
    // aside: docs/guarantees.md).
    for (what, worst) in [("IDM", report.idm), ("DDM", report.ddm)] {
        assert!(
            worst <= GOOD,
            "{what}: answered with a relative error {worst:e}"
        );
    }
    in_other_units(&walk, &["IDM", "DDM"]);
}

#[test]
fn toward_a_u_joint_singularity() {
    let walk = u_joint_walk();
    assert_crosses_once(&walk, U_JOINT_MIN_SINE, Exact::sine);
    let report =
        walk.check(&|g| f64_engines(g, Some(generated("sample-aligned-u-axis", Precision::F64))));
    println!(
        "U-joint walk (distance: platform offset across s, m)\n{}",
        report.table
    );
    // U_JOINT_MIN_SINE refuses before the numbers go bad (the round trip
    // aside: docs/guarantees.md).
    for (what, worst) in [("IDM", report.idm), ("DDM", report.ddm)] {
        assert!(
            worst <= GOOD,
            "{what}: answered with a relative error {worst:e}"
        );
    }
    in_other_units(&walk, &["IDM", "DDM"]);
}

#[test]
fn toward_a_singular_mass_matrix() {
    let walk = mass_matrix_walk();
    assert_crosses_once(&walk, DDM_MIN_PIVOT, |e| e.ddm_checks.conditioning);
    let report = walk.check(&|g| f64_engines(g, None));
    println!(
        "mass-matrix walk (distance: smallest moment / 0.35 kg m²)\n{}",
        report.table
    );
    in_other_units(&walk, &["DDM"]);
}

/// At `DDM_MIN_PIVOT = 1e-12` the DDM answers with up to ~`ε / pivot`
/// relative error. docs/guarantees.md: the threshold should be 1e-9.
#[test]
fn the_mass_matrix_threshold_comes_before_the_numbers_go_bad() {
    let report = mass_matrix_walk().check(&|g| f64_engines(g, None));
    assert!(report.ddm <= GOOD, "DDM: {:e}", report.ddm);
}

#[test]
fn the_generated_code_checks_the_thresholds_of_limits() {
    for (sine, rcond, pivot) in [
        (
            sample_wide_stroke::U_JOINT_MIN_SINE,
            sample_wide_stroke::PLATFORM_MIN_RCOND,
            sample_wide_stroke::DDM_MIN_PIVOT,
        ),
        (
            sample_aligned_u_axis::U_JOINT_MIN_SINE,
            sample_aligned_u_axis::PLATFORM_MIN_RCOND,
            sample_aligned_u_axis::DDM_MIN_PIVOT,
        ),
        (
            hexgen_generated::sample::U_JOINT_MIN_SINE,
            hexgen_generated::sample::PLATFORM_MIN_RCOND,
            hexgen_generated::sample::DDM_MIN_PIVOT,
        ),
        (
            hexgen_generated::asymmetric::U_JOINT_MIN_SINE,
            hexgen_generated::asymmetric::PLATFORM_MIN_RCOND,
            hexgen_generated::asymmetric::DDM_MIN_PIVOT,
        ),
    ] {
        assert_eq!(sine.to_bits(), U_JOINT_MIN_SINE.to_bits());
        assert_eq!(rcond.to_bits(), PLATFORM_MIN_RCOND.to_bits());
        assert_eq!(pivot.to_bits(), DDM_MIN_PIVOT.to_bits());
    }
}

/// Runs `check` on what the f32 functions say along the platform and the
/// U-joint walks, after printing their table.
fn on_f32_walks(check: impl Fn(&Walk, &[Exact], &[walk::Seen])) {
    let wide = generated("sample-wide-stroke", Precision::F32);
    let aligned = generated("sample-aligned-u-axis", Precision::F32);
    for (walk, code) in [(platform_walk(), wide), (u_joint_walk(), aligned)] {
        let exact = walk.exact();
        let seen = walk.observe(&code, &exact);
        let table = walk.table(&exact, &["generated f32"], std::slice::from_ref(&seen));
        println!("{} in f32\n{table}\n", walk.steps[0].geometry.name);
        check(&walk, &exact, &seen);
    }
}

#[test]
fn the_f32_code_never_answers_a_non_finite_number() {
    on_f32_walks(|walk, _, seen| {
        for (step, seen) in walk.steps.iter().zip(seen) {
            assert!(
                seen.finite,
                "{}: f32 at {:e}",
                step.geometry.name, step.distance
            );
        }
    });
}

// The f32 functions compare their f32 measures with thresholds of their own
// (`hexgen::limits::f32`): the f64 ones are below what f32 resolves.

/// `idm_f32` never refuses the platform singularity: its rounding keeps the
/// measured rcond above 1e-9, and it answers noise, even at the singular pose.
#[test]
fn the_f32_code_refuses_a_singular_platform() {
    on_f32_walks(|walk, exact, seen| {
        for ((step, exact), seen) in walk.steps.iter().zip(exact).zip(seen) {
            let singular = Status::Refused(Refusal::PlatformSingular);
            if exact.expected().0 == singular {
                assert_eq!(
                    seen.idm, singular,
                    "{} at distance {:e}: idm_f32 answered, relative error {:?}",
                    step.geometry.name, step.distance, seen.idm_error
                );
            }
        }
    });
}

/// Where the f32 functions answer, their numbers are good to 1e-3: they
/// refuse before f32's 7 digits are gone.
#[test]
fn the_f32_code_answers_only_with_good_numbers() {
    on_f32_walks(|walk, _, seen| {
        for (step, seen) in walk.steps.iter().zip(seen) {
            for (what, error) in [("idm", seen.idm_error), ("ddm", seen.ddm_error)] {
                assert!(
                    error.is_none_or(|e| e <= 1e-3),
                    "{} at distance {:e}: {what}_f32 relative error {error:?}",
                    step.geometry.name,
                    step.distance
                );
            }
        }
    });
}
