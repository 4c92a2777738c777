//! The f32 code walked into the leg singularities by moving the platform.
//!
//! The compiled rotary, and the hexaglide with its stroke opened
//! (`tests/geometries/hexaglide-wide-stroke.toml`), go toward leg 1's
//! singularity along a line from home (code exists only for a compiled
//! geometry, so the rod keeps its length), at a moving state. Every f64
//! engine switches status at the step the measure says; the f32 functions
//! never answer a non-finite number, answer within 1e-3 of the f64 model,
//! and refuse as their own threshold (`limits::f32`) says. The table
//! printed (`--nocapture`) is the measurement behind
//! `limits::f32::RAIL_MIN_COSINE` and `CRANK_MIN_COSINE`.

use std::fmt::Write as _;

use hexgen::Geometry;
use hexgen::limits;
use hexgen::model;
use hexgen::reference;
use hexgen::state::{DdmInput, DdmOutput, FkInput, IdmInput, IdmOutput, Pose};
use hexgen_tests::generated::{Generated, Refusal};
use hexgen_tests::outputs;
use hexgen_tests::{engines, relative_deviation};
use nalgebra::Vector3;

use crate::measures::{self, cosine, expected, moving, reach, tip};

hexgen_macros::hexapod!("geometries/hexaglide-wide-stroke.toml");
hexgen_tests::adapter!(WideHexaglide, hexaglide_wide_stroke, leg_kinds);

/// Leg 1's measure at the walk's steps: 0.5 down to 1e-3, ten steps a
/// decade, and 1.3 times each threshold (the f32 code's worst answered
/// case is just above its own); none within 26 % of a threshold (f64 or
/// f32), where a last bit could decide the status. Below 1e-3 the f64
/// model the f32 answers are measured against loses digits itself.
fn measures() -> Vec<f64> {
    let thresholds = [
        limits::RAIL_MIN_COSINE,
        limits::f32::RAIL_MIN_COSINE,
        limits::CRANK_MIN_COSINE,
        limits::f32::CRANK_MIN_COSINE,
    ];
    let mut steps: Vec<f64> = (0..=27)
        .map(|k| 0.5 * 10f64.powf(-f64::from(k) / 10.0))
        .chain(thresholds.map(|t| 1.3 * t))
        .filter(|c| thresholds.iter().all(|t| (c / t).log10().abs() > 0.1))
        .collect();
    steps.sort_by(|a, b| b.total_cmp(a));
    steps.dedup();
    steps
}

/// `2⁻²⁴`, f32's unit roundoff: the f32 errors are printed in it, times `c²`.
const UNIT: f64 = f32::EPSILON as f64 / 2.0;

/// The good f32 answer (docs/guarantees.md): within 1e-3 relative.
const GOOD_F32: f64 = 1e-3;

/// One step: leg 1's measure there (0: the edge of reach) and the state.
struct Step {
    measure: f64,
    input: IdmInput,
}

/// The walk on `geometry` from home along `direction` (a translation),
/// to where leg 1's measure is each of [`measures`], then to the edge
/// of its reach (by bisection on the position along the line).
fn walk(geometry: &Geometry, direction: [f64; 3]) -> Vec<Step> {
    let direction = Vector3::from(direction).normalize();
    let at = |t: f64| {
        let p = Vector3::from(geometry.home.position) + direction * t;
        moving(geometry, [p.x, p.y, p.z])
    };
    let gap = |t: f64, c: f64| reach(geometry, 0, &tip(geometry, &at(t), 0)) - c * c;
    let mut edge = 0.0;
    while gap(edge, 0.0) > 0.0 {
        edge += 1e-3;
    }
    let step = |c: f64| {
        let (mut inside, mut outside) = (0.0, edge);
        for _ in 0..200 {
            let mid = 0.5 * (inside + outside);
            if gap(mid, c) > 0.0 {
                inside = mid;
            } else {
                outside = mid;
            }
        }
        Step {
            measure: c,
            input: at(inside),
        }
    };
    measures().into_iter().chain([0.0]).map(step).collect()
}

/// The f64 symbolic model without its checks: the answer the f32 one is
/// measured against (where the reference answers, it agrees to 1e-9).
fn unchecked(geometry: &Geometry, idm: &IdmInput, ddm: &DdmInput) -> (IdmOutput, DdmOutput) {
    (
        model::idm(geometry, idm).output,
        model::ddm(geometry, ddm).output,
    )
}

/// At the edge the measure is rounding itself: out of reach or singular.
fn refused_at_edge(status: Option<Refusal>) -> bool {
    matches!(
        status,
        Some(Refusal::Unreachable(0) | Refusal::RailSingular(0) | Refusal::CrankSingular(0))
    )
}

/// Asserts that every f64 engine gives `want` at a step (a refusal at the
/// edge), and that the reference agrees with the f64 model to 1e-9 where it
/// answers; returns that agreement (IDM, DDM).
fn f64_engines_agree(
    engines: &[(&str, Box<dyn hexgen::Engine>)],
    at: &str,
    edge: bool,
    want: Option<Refusal>,
    input: &IdmInput,
    ddm_input: &DdmInput,
    (exact_idm, exact_ddm): (&IdmOutput, &DdmOutput),
) -> Option<[f64; 2]> {
    let mut agreement = None;
    for (engine_name, engine) in engines {
        let idm = engine.idm(input);
        let ddm = engine.ddm(ddm_input);
        for (model, got) in [
            ("idm", idm.as_ref().err().map(Refusal::of)),
            ("ddm", ddm.as_ref().err().map(Refusal::of)),
        ] {
            if edge {
                assert!(refused_at_edge(got), "{at}, {engine_name} {model}: {got:?}");
            } else {
                assert_eq!(got, want, "{at}, {engine_name} {model}");
            }
        }
        if *engine_name == "reference"
            && let (Ok(idm), Ok(ddm)) = (&idm, &ddm)
        {
            let errors = [
                outputs::error(idm, exact_idm),
                outputs::error(ddm, exact_ddm),
            ];
            assert!(
                errors[0].max(errors[1]) <= 1e-9,
                "{at}: the reference and the f64 model {errors:?}"
            );
            agreement = Some(errors);
        }
    }
    agreement
}

/// Every engine's forward kinematics, asked for the actuators' positions
/// at the step's pose from that pose, refuses a leg at its own singularity
/// as the IDM does (the search checks each RUS or PUS leg's measure at every
/// step, in every engine), and answers where the IDM answers (it has no U
/// joint to check).
fn fk_refuses_alike(
    engines: &[(&str, Box<dyn hexgen::Engine>)],
    geometry: &Geometry,
    at: &str,
    want: Option<Refusal>,
    input: &IdmInput,
) {
    let pose = Pose {
        position: input.state.position,
        rotation: input.state.rotation,
    };
    let fk_input = FkInput {
        actuator_positions: reference::actuator_positions(geometry, &pose),
        actuator_rates: None,
        actuator_accelerations: None,
        guess: Some(pose),
    };
    let want = want.filter(|refusal| !matches!(refusal, Refusal::UJointSingular(_)));
    let mut checked = 0;
    for (engine_name, engine) in engines {
        if *engine_name == "second formulation" {
            continue; // the dynamics alone
        }
        let got = engine.fk(&fk_input).err().map(|e| Refusal::of(&e));
        assert_eq!(got, want, "{at}, {engine_name} fk");
        checked += 1;
    }
    assert_eq!(
        checked, 3,
        "{at}: the reference, the symbolic model and the code"
    );
}

/// Walks `code` (the module of `geometry`) along `direction`: asserts
/// every f64 engine's status and the f32 functions' status, finiteness and
/// errors at each step; prints the table.
fn check(name: &str, geometry: &Geometry, code: &dyn Generated, direction: [f64; 3]) {
    let steps = walk(geometry, direction);
    let mut f64_engines = engines::all(geometry);
    if !f64_engines
        .iter()
        .any(|(name, _)| name.starts_with("generated"))
    {
        // The opened hexaglide, compiled here only.
        f64_engines.push((
            "generated (macro)",
            Box::new(WideHexaglide(geometry.clone())),
        ));
    }
    assert_eq!(f64_engines.len(), 4, "{name}: three engines and the code");
    let first = &steps[0].input;
    let forces = model::idm(geometry, first).output.forces;
    let mut table = String::from(
        "measure | f64 status | idm_f32, ddm_f32 status | idm_f32 error (forces) | ddm_f32 error (accelerations) | reference vs f64 model: idm, ddm",
    );
    let mut seen = Vec::new();
    // The largest f32 error times c²/u (IDM, DDM): how it grows.
    let mut growth = [0.0f64; 2];
    let mut f64_statuses = Vec::new();
    let mut f32_statuses = Vec::new();
    for step in &steps {
        let c = step.measure;
        let at = format!("{name} at measure {c:e}");
        let input = &step.input;
        let ddm_input = DdmInput {
            state: input.state,
            forces,
        };
        let (measured, _, _) = cosine(geometry, input, 0, measures::F64);
        let edge = c == 0.0;
        // At the edge, the square root of the radicand's rounding.
        let tolerance = if edge { 1e-6 } else { 1e-6 * c };
        assert!(
            (measured - c).abs() <= tolerance,
            "{at}: the rod's cosine is {measured:e}"
        );
        // Every f64 engine: the status the measure says, at the same step.
        let want = expected(geometry, input, measures::F64);
        let (exact_idm, exact_ddm) = unchecked(geometry, input, &ddm_input);
        let agreement = f64_engines_agree(
            &f64_engines,
            &at,
            edge,
            want,
            input,
            &ddm_input,
            (&exact_idm, &exact_ddm),
        );
        if !edge {
            fk_refuses_alike(&f64_engines, geometry, &at, want, input);
        }
        // The f32 functions, checked once the table is out.
        let idm = code.idm_f32(input);
        let ddm = code.ddm_f32(&ddm_input);
        let errors = [
            idm.as_ref().ok().map(|out| outputs::error(out, &exact_idm)),
            idm.as_ref()
                .ok()
                .map(|out| relative_deviation(&out.forces, &exact_idm.forces)),
            ddm.as_ref().ok().map(|out| outputs::error(out, &exact_ddm)),
            ddm.as_ref().ok().map(|out| {
                let accel = |o: &DdmOutput| {
                    let a = o.accel;
                    [a.acceleration, a.angular_acceleration].concat()
                };
                relative_deviation(&accel(out), &accel(&exact_ddm))
            }),
        ];
        let show = |e: Option<f64>| e.map_or("refused".to_string(), |e| format!("{e:.1e}"));
        let _ = write!(
            table,
            "\n{c:7.1e} | {want:?} | {:?}, {:?} | {} ({}) | {} ({}) | {}",
            idm.as_ref().err(),
            ddm.as_ref().err(),
            show(errors[0]),
            show(errors[1]),
            show(errors[2]),
            show(errors[3]),
            agreement.map_or("refused".into(), |[i, d]| format!("{i:.1e}, {d:.1e}")),
        );
        for (k, error) in [errors[0], errors[2]].into_iter().enumerate() {
            if !edge {
                growth[k] = growth[k].max(error.unwrap_or(0.0) * c * c / UNIT);
            }
        }
        let want_f32 = expected(geometry, input, measures::F32);
        seen.push((
            at,
            edge,
            want_f32,
            [
                (
                    "idm_f32",
                    idm.as_ref().err().copied(),
                    errors[0],
                    idm.as_ref().map_or(true, outputs::finite),
                ),
                (
                    "ddm_f32",
                    ddm.as_ref().err().copied(),
                    errors[2],
                    ddm.as_ref().map_or(true, outputs::finite),
                ),
            ],
        ));
        if !edge {
            f64_statuses.push(want);
            f32_statuses.push(want_f32);
        }
    }
    println!(
        "{name}: leg 1 into its singularity, f32 against f64; largest error × c² / u: IDM {:.1}, DDM {:.1}\n{table}\n",
        growth[0], growth[1]
    );
    // The f32 functions: the status of the measure against their own
    // threshold, finite numbers, good ones.
    for (at, edge, want_f32, models) in seen {
        for (model, got, error, finite) in models {
            assert!(finite, "{at}: {model} answered a non-finite number");
            if edge {
                assert!(refused_at_edge(got), "{at}: {model} {got:?}");
            } else {
                assert_eq!(got, want_f32, "{at}: {model}");
            }
            assert!(
                error.is_none_or(|e| e <= GOOD_F32),
                "{at}: {model} relative error {error:?}"
            );
        }
    }
    // Both thresholds are crossed, with steps on both sides.
    let singular = match geometry.legs[0].kind {
        hexgen::geometry::LegKind::Pus(_) => Refusal::RailSingular(0),
        _ => Refusal::CrankSingular(0),
    };
    for (what, statuses) in [("f64", &f64_statuses), ("f32", &f32_statuses)] {
        assert!(
            statuses.contains(&None) && statuses.contains(&Some(singular)),
            "{name} {what}: {statuses:?}"
        );
        assert!(
            statuses.iter().all(|s| s.is_none() || *s == Some(singular)),
            "{name} {what}: only leg 1 refuses, {statuses:?}"
        );
    }
}

#[test]
fn the_f32_code_toward_a_rod_orthogonal_to_its_rail() {
    let geometry =
        hexgen_tests::workspace_root().join("tests/geometries/hexaglide-wide-stroke.toml");
    let geometry = Geometry::from_path(geometry).unwrap_or_else(|e| panic!("{e}"));
    let code = WideHexaglide(geometry.clone());
    // Away from leg 1's rail line and up, 30° above the horizontal.
    check(
        "hexaglide-wide-stroke",
        &geometry,
        &code,
        [0.866_025_403_784_438_6, 0.0, 0.5],
    );
}

#[test]
fn the_f32_code_toward_a_rod_in_its_crank_plane() {
    let geometry = hexgen_tests::example("rotary");
    let code = hexgen_tests::generated::example("rotary", &geometry).expect("compiled");
    check("rotary", &geometry, code.as_ref(), [0.25, -1.0, -0.25]);
}

#[test]
fn the_generated_code_checks_the_leg_thresholds_of_limits() {
    let f32 = |x: f64| hexgen_tests::generated::narrow(x).to_bits();
    for (rail, crank) in [
        (
            hexaglide_wide_stroke::RAIL_MIN_COSINE_F32,
            hexaglide_wide_stroke::CRANK_MIN_COSINE_F32,
        ),
        (
            hexgen_generated::hexaglide::RAIL_MIN_COSINE_F32,
            hexgen_generated::hexaglide::CRANK_MIN_COSINE_F32,
        ),
        (
            hexgen_generated::rotary::RAIL_MIN_COSINE_F32,
            hexgen_generated::rotary::CRANK_MIN_COSINE_F32,
        ),
    ] {
        assert_eq!(rail.to_bits(), f32(limits::f32::RAIL_MIN_COSINE));
        assert_eq!(crank.to_bits(), f32(limits::f32::CRANK_MIN_COSINE));
    }
    assert_eq!(
        hexaglide_wide_stroke::RAIL_MIN_COSINE.to_bits(),
        limits::RAIL_MIN_COSINE.to_bits()
    );
}
