//! Walks into the leg singularities of `legs.md`: a PUS leg whose rod turns
//! orthogonal to its rail, a RUS leg whose rod turns into the plane of its
//! crank and motor axis (where the closure's two roots meet), and past them
//! where the rod cannot reach. Along each walk every engine that computes
//! the kind gives the status that the leg's own measure, computed here
//! afresh, says (the same step in every engine and in every unit: the walk
//! is run on the robot scaled by 1e-4 and 1e3 too), and while it answers,
//! its answers are finite and its IDM and DDM undo each other.
//!
//! The walk is on the leg, at the home pose: leg 1's rod is shortened until
//! its measure is 0.3 down to `3·10⁻¹²`, then to the singularity and past
//! it; the other legs stay regular. The IDM-then-DDM residuals it prints
//! (`--nocapture`) are the numbers of `limits::RAIL_MIN_COSINE`.

use hexgen::Geometry;
use hexgen::geometry::LegKind;
use hexgen::limits::{CRANK_MIN_COSINE, RAIL_MIN_COSINE, U_JOINT_MIN_SINE};
use hexgen::state::{DdmInput, IdmInput, PlatformAcceleration, PlatformState, rpy_to_rotation};
use hexgen_tests::generated::Refusal;
use hexgen_tests::physics::chain::actuated;
use hexgen_tests::{engines, example, flat, relative_deviation, scaling};
use nalgebra::{Matrix3, Vector3};

/// Six digits (docs/guarantees.md's "good").
const GOOD: f64 = 1e-6;

/// The robot at home, moving (so that every term of the models is there),
/// at 0.37 m/s and 2.3 rad/s.
fn state(geometry: &Geometry) -> IdmInput {
    IdmInput {
        state: PlatformState {
            position: geometry.home.position,
            rotation: rpy_to_rotation(geometry.home.rpy_deg.map(f64::to_radians)),
            velocity: [0.2, -0.3, 0.1],
            angular_velocity: [1.0, 0.5, -2.0],
        },
        accel: PlatformAcceleration {
            acceleration: [0.3, -0.2, 0.5],
            angular_acceleration: [0.4, 0.3, -0.6],
        },
    }
}

/// Leg `i`'s S joint at `input`'s pose.
fn tip(geometry: &Geometry, input: &IdmInput, i: usize) -> Vector3<f64> {
    let rotation = Matrix3::from_fn(|r, c| input.state.rotation[r][c]);
    Vector3::from(input.state.position) + rotation * Vector3::from(geometry.legs[i].platform)
}

/// Leg `i`'s closure radicand over `ℓ²` at `tip` (negative: out of reach).
fn reach(geometry: &Geometry, i: usize, tip: &Vector3<f64>) -> f64 {
    let leg = &geometry.legs[i];
    let d = tip - Vector3::from(leg.base);
    match leg.kind {
        LegKind::Pus(pus) => {
            let along = d.dot(&Vector3::from(pus.slide_axis));
            let l = pus.rod_length;
            (along * along - d.norm_squared() + l * l) / (l * l)
        }
        LegKind::Rus(rus) => {
            let s = Vector3::from(rus.crank_axis);
            let across = d - s * d.dot(&s);
            let (r, l) = (rus.crank_length, rus.rod_length);
            let k = (d.norm_squared() + r * r - l * l) / (2.0 * r);
            (across.norm_squared() - k * k) / (l * l)
        }
        LegKind::Ups => panic!("a U-P-S leg"),
    }
}

/// The status the legs' measures call for at `input`, in the models' order.
fn expected(geometry: &Geometry, input: &IdmInput) -> Option<Refusal> {
    let tips: Vec<Vector3<f64>> = (0..6).map(|i| tip(geometry, input, i)).collect();
    if let Some(i) = (0..6).find(|&i| reach(geometry, i, &tips[i]) < 0.0) {
        return Some(Refusal::Unreachable(i));
    }
    let mut out = [false; 6];
    let mut singular = None;
    for (i, leg) in geometry.legs.iter().enumerate() {
        let (q1, c) = actuated(leg, &tips[i]);
        let [min, max] = leg.actuator.stroke;
        out[i] = !(min..=max).contains(&q1);
        let n = (tips[i] - c).normalize();
        let sine = Vector3::from(leg.u_axis).cross(&n).norm();
        let (cosine, limit, refusal) = match leg.kind {
            LegKind::Pus(pus) => (
                n.dot(&Vector3::from(pus.slide_axis)).abs(),
                RAIL_MIN_COSINE,
                Refusal::RailSingular(i),
            ),
            LegKind::Rus(rus) => {
                let s = Vector3::from(rus.crank_axis);
                let e_c = (c - Vector3::from(leg.base)) / rus.crank_length;
                (
                    n.dot(&s.cross(&e_c)).abs(),
                    CRANK_MIN_COSINE,
                    Refusal::CrankSingular(i),
                )
            }
            LegKind::Ups => panic!("a U-P-S leg"),
        };
        if singular.is_none() && sine < U_JOINT_MIN_SINE {
            singular = Some(Refusal::UJointSingular(i));
        }
        if singular.is_none() && cosine < limit {
            singular = Some(refusal);
        }
    }
    if out.iter().any(|&o| o) {
        return Some(Refusal::OutOfStroke(out));
    }
    singular
}

/// `geometry` with leg 1's rod length `l`, and a stroke (range) that holds
/// every `q1` of the walk.
fn with_rod(geometry: &Geometry, l: f64) -> Geometry {
    let mut g = geometry.clone();
    let leg = &mut g.legs[0];
    match &mut leg.kind {
        LegKind::Pus(pus) => {
            pus.rod_length = l;
            leg.actuator.stroke = [1e-3, 10.0];
        }
        LegKind::Rus(rus) => {
            rus.rod_length = l;
            leg.actuator.stroke = [-3.1, 3.1];
        }
        LegKind::Ups => panic!("a U-P-S leg"),
    }
    g
}

/// Leg 1's rod length at which its measure at `input` is `cosine`
/// (`reach = cosine²`), by bisection between the example's length and
/// where the rod no longer reaches.
fn rod_for(geometry: &Geometry, input: &IdmInput, cosine: f64) -> f64 {
    let rod = |g: &Geometry| match g.legs[0].kind {
        LegKind::Pus(p) => p.rod_length,
        LegKind::Rus(r) => r.rod_length,
        LegKind::Ups => panic!("a U-P-S leg"),
    };
    let gap = |l: f64| {
        let g = with_rod(geometry, l);
        reach(&g, 0, &tip(&g, input, 0)) - cosine * cosine
    };
    let (mut long, mut short) = (rod(geometry), rod(geometry));
    while gap(short) > 0.0 {
        short *= 0.9;
    }
    for _ in 0..200 {
        let mid = 0.5 * (long + short);
        if gap(mid) > 0.0 {
            long = mid
        } else {
            short = mid
        }
    }
    long
}

/// The walk of `name`: every step's status in every engine, as the
/// measures say; the statuses, step by step, for the scaled comparison.
fn walk(name: &str, scale: f64) -> Vec<Option<Refusal>> {
    let plain = example(name);
    let base_input = state(&plain);
    // Below ~1e-7 the measure is the rounding of the closure's radicand
    // (its square root: 3e-8 for these robots), the status there a refusal
    // as out of reach or singular, whichever the rounding says.
    let lengths: Vec<(String, f64, bool)> = [0.3, 0.1, 0.03, 0.015, 0.007, 0.003]
        .into_iter()
        .chain((4..=12).map(|k| 3.0 * 10f64.powi(-k)))
        .map(|c| {
            (
                format!("measure {c:e}"),
                rod_for(&plain, &base_input, c),
                c < 1e-7,
            )
        })
        .chain([(
            "at the singularity".into(),
            rod_for(&plain, &base_input, 0.0),
            true,
        )])
        .chain([(
            "past it".into(),
            rod_for(&plain, &base_input, 0.0) * (1.0 - 1e-6),
            true,
        )])
        .collect();
    let mut statuses = Vec::new();
    for (label, l, at_or_past) in lengths {
        let geometry = scaling::geometry(&with_rod(&plain, l), scale);
        let mut input = base_input;
        input.state.position = base_input.state.position.map(|x| x * scale);
        input.state.velocity = base_input.state.velocity.map(|x| x * scale);
        input.accel.acceleration = base_input.accel.acceleration.map(|x| x * scale);
        let want = expected(&geometry, &input);
        for (engine_name, engine) in engines::all(&geometry) {
            let what = format!("{name} x{scale:e}, {engine_name}, {label}");
            let idm = engine.idm(&input);
            let forces = idm.as_ref().map(|out| out.forces).unwrap_or([0.0; 6]);
            let ddm = engine.ddm(&DdmInput {
                state: input.state,
                forces,
            });
            for (model, got) in [
                ("idm", idm.as_ref().err().map(Refusal::of)),
                ("ddm", ddm.as_ref().err().map(Refusal::of)),
            ] {
                if at_or_past {
                    // At the meeting of the roots the measure is rounding
                    // itself: refused, as out of reach or singular.
                    assert!(
                        matches!(
                            got,
                            Some(
                                Refusal::Unreachable(0)
                                    | Refusal::RailSingular(0)
                                    | Refusal::CrankSingular(0)
                            )
                        ),
                        "{what} {model}: {got:?}"
                    );
                } else {
                    assert_eq!(got, want, "{what} {model}");
                }
            }
            if let (Ok(idm), Ok(ddm)) = (&idm, &ddm) {
                let all = flat(&idm.joint_accelerations).into_iter().chain(idm.forces);
                assert!(all.into_iter().all(f64::is_finite), "{what}: {idm:?}");
                let back = [
                    relative_deviation(&ddm.accel.acceleration, &input.accel.acceleration),
                    relative_deviation(
                        &ddm.accel.angular_acceleration,
                        &input.accel.angular_acceleration,
                    ),
                ];
                let worst = back[0].max(back[1]);
                assert!(worst <= GOOD, "{what}: idm -> ddm {worst:e}");
                eprintln!("{what}: answered, idm -> ddm {worst:.1e}");
            } else {
                eprintln!("{what}: {:?}", idm.err());
            }
        }
        statuses.push(if at_or_past { None } else { want });
    }
    statuses
}

#[test]
fn a_rod_turning_orthogonal_to_its_rail_is_refused_where_its_measure_says() {
    let statuses = walk("hexaglide", 1.0);
    assert!(statuses.contains(&None) && statuses.contains(&Some(Refusal::RailSingular(0))));
    for scale in [1e-4, 1e3] {
        assert_eq!(walk("hexaglide", scale), statuses, "scaled by {scale:e}");
    }
}

#[test]
fn a_rod_turning_into_its_crank_plane_is_refused_where_its_measure_says() {
    let statuses = walk("rotary", 1.0);
    assert!(statuses.contains(&None) && statuses.contains(&Some(Refusal::CrankSingular(0))));
    for scale in [1e-4, 1e3] {
        assert_eq!(walk("rotary", scale), statuses, "scaled by {scale:e}");
    }
}
