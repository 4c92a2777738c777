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
//!
//! The generated f32 functions exist only for compiled geometries, so their
//! walk (`pose_walk`) moves the platform instead, and measures them against
//! the f64 model: the numbers of `limits::f32::RAIL_MIN_COSINE`.

#[path = "leg_singularities/measures.rs"]
mod measures;
#[path = "leg_singularities/pose_walk.rs"]
mod pose_walk;

use hexgen::Geometry;
use hexgen::geometry::LegKind;
use hexgen::state::{DdmInput, IdmInput};
use hexgen_tests::generated::Refusal;
use hexgen_tests::{engines, example, flat, relative_deviation, scaling};
use measures::{expected, reach, state, tip};

/// Six digits (docs/guarantees.md's "good").
const GOOD: f64 = 1e-6;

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
        let want = expected(&geometry, &input, measures::F64);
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
