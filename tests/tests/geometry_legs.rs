//! The leg kinds of the geometry file (`legs.md`): the rotary and the
//! hexaglide examples read as legs.md says, a file may mix kinds, and each
//! refusal of legs.md names the right key, the right line, and what is wrong.

use hexgen::Geometry;
use hexgen::geometry::{GeometryError, LegKind};
use hexgen_tests::example;
use hexgen_tests::geometry_text::{header_line, remove, set, text};

const ORIGIN: &str = "broken.toml";

// ---------------------------------------------------------------- helpers

fn refused(text: &str) -> GeometryError {
    match Geometry::from_toml_str(text, ORIGIN) {
        Ok(_) => panic!("accepted a broken file:\n{text}"),
        Err(e) => e,
    }
}

fn accepted(text: &str) -> Geometry {
    Geometry::from_toml_str(text, ORIGIN).unwrap_or_else(|e| panic!("{e}"))
}

/// The refusal names `key` at `line` and its message has all of `words`.
fn assert_refusal(text: &str, key: &str, line: usize, words: &[&str]) {
    let e = refused(text);
    assert_eq!(e.origin, ORIGIN, "{e}");
    assert_eq!(e.key.as_deref(), Some(key), "wrong key in: {e}");
    assert_eq!(e.line, Some(line), "wrong line in: {e}");
    for word in words {
        assert!(e.message.contains(word), "`{word}` not in: {e}");
    }
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a.iter().zip(&b).map(|(x, y)| x * y).sum()
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn unit(v: [f64; 3]) -> [f64; 3] {
    let n = dot(v, v).sqrt();
    v.map(|x| x / n)
}

fn close(what: &str, a: [f64; 3], b: [f64; 3], tol: f64) {
    let d = (0..3).map(|k| (a[k] - b[k]).abs()).fold(0.0, f64::max);
    // `!(d <= tol)` so that a NaN fails.
    assert!(d <= tol, "{what}: {a:?} vs {b:?}");
}

// ---------------------------------------------------------- bundled files

#[test]
fn rotary_reads_as_six_rus_legs_with_the_defaults_of_leg() {
    let g = example("rotary");
    for (i, leg) in g.legs.iter().enumerate() {
        let LegKind::Rus(rus) = leg.kind else {
            panic!("leg {} is {}", i + 1, leg.kind.name())
        };
        assert_eq!((rus.crank_length, rus.rod_length), (0.2, 0.55));
        assert_eq!(rus.crank.mass, 1.2);
        assert_eq!(leg.rod.com, [0.0, 0.0, 0.275]);
        assert_eq!(leg.actuator.inertia, 0.04);
        assert_eq!(leg.u_joint_viscous, [0.02, 0.02]);
        // The range in radians; the U joint's first axis is the motor's.
        assert_eq!(
            leg.actuator.stroke,
            [-75f64.to_radians(), 75f64.to_radians()]
        );
        assert_eq!(leg.u_axis, rus.crank_axis);
        assert!(dot(rus.crank_axis, rus.crank_zero).abs() < 1e-15);
        // The cranks turn up for q1 > 0 and are near horizontal at home:
        // the root inside the range, whichever its sign, is σ = ±1.
        assert!(rus.branch == 1.0 || rus.branch == -1.0);
        assert_eq!(leg.cylinder.mass, 0.0);
    }
}

#[test]
fn hexaglide_reads_as_six_pus_legs_with_default_u_axes() {
    let g = example("hexaglide");
    for (i, leg) in g.legs.iter().enumerate() {
        let LegKind::Pus(pus) = leg.kind else {
            panic!("leg {} is {}", i + 1, leg.kind.name())
        };
        assert_eq!(pus.rod_length, 0.65);
        assert_eq!(pus.slider.com, [0.0, 0.0, 0.04]);
        assert_eq!(leg.actuator.stroke, [0.02, 0.62]);
        // s_u = normalize(s × ez), n0 = unit(ez − (ez·s_u) s_u) = ez here.
        let s_u = unit(cross(pus.slide_axis, [0.0, 0.0, 1.0]));
        close("u_axis", leg.u_axis, s_u, 1e-15);
        close("n0", leg.zero_direction, [0.0, 0.0, 1.0], 1e-15);
        // The file's comment: each rod leans inward along its rail, branch +1.
        assert_eq!(pus.branch, 1.0, "leg {}", i + 1);
    }
}

/// A hexaglide whose first leg is a U-P-S leg, and a rotary whose first
/// leg is: a file may mix kinds, each leg reading its own kind's keys.
pub fn mixed() -> [String; 2] {
    let ups = "kind = \"UPS\"\n\
               [legs.cylinder]\nmass = 2.0\ncom = [0.0, 0.0, 0.15]\n\
               inertia = { xx = 0.02, yy = 0.02, zz = 0.001 }\n";
    let hexaglide = text("hexaglide").replacen(
        "[[legs]]\nbase = [0.15, 0.9, 0.0]\nplatform = [0.234923, 0.085505, -0.03]\n\
         slide_axis = [0.0, -1.0, 0.0]\nrod_length = 0.65\n",
        &format!(
            "[[legs]]\nbase = [0.15, 0.9, 0.0]\nplatform = [0.234923, 0.085505, -0.03]\n{ups}\
             [legs.actuator]\nstroke = [0.6, 1.2]\n"
        ),
        1,
    );
    let rotary = text("rotary").replacen(
        "[[legs]]\nbase = [0.086824, 0.492404, 0.08]\nplatform = [0.229813, 0.192836, -0.04]\n\
         crank_axis = [-0.984807753012208, 0.17364817766693041, 0.0]\n\
         crank_zero = [-0.17364817766693041, -0.984807753012208, 0.0]\n",
        &format!(
            "[[legs]]\nbase = [0.086824, 0.492404, 0.08]\nplatform = [0.229813, 0.192836, -0.04]\n\
             {ups}[legs.actuator]\nstroke = [0.4, 0.8]\n"
        ),
        1,
    );
    assert!(hexaglide.contains("kind = \"UPS\"") && rotary.contains("kind = \"UPS\""));
    [hexaglide, rotary]
}

#[test]
fn a_file_may_mix_kinds() {
    for (text, other) in mixed().iter().zip(["PUS", "RUS"]) {
        let g = accepted(text);
        assert_eq!(g.legs[0].kind, LegKind::Ups);
        assert_eq!(g.legs[0].cylinder.mass, 2.0);
        assert!(g.legs[1..].iter().all(|leg| leg.kind.name() == other));
    }
}

#[test]
fn two_sliders_may_share_a_rail_origin_but_two_motors_may_not_share_an_axis_point() {
    let hexaglide = text("hexaglide");
    let (shared, _) = set(&hexaglide, "legs[2]", "base", "[0.15, 0.9, 0.0]");
    let g = accepted(&shared);
    assert_eq!(g.legs[0].base, g.legs[1].base);
    let rotary = text("rotary");
    let (shared, line) = set(&rotary, "legs[2]", "base", "[0.086824, 0.492404, 0.08]");
    assert_refusal(&shared, "legs[2].base", line, &["coincident anchors"]);
}

#[test]
fn a_crank_zero_within_1e_6_of_orthogonal_is_made_orthogonal() {
    let s = [-0.984807753012208, 0.17364817766693041, 0.0];
    let e1 = [-0.17364817766693041, -0.984807753012208, 0.0];
    let tilted = [0, 1, 2].map(|k| e1[k] + 5e-7 * s[k]);
    let value = format!("[{}, {}, {}]", tilted[0], tilted[1], tilted[2]);
    let (text, _) = set(&text("rotary"), "legs[1]", "crank_zero", &value);
    let g = accepted(&text);
    let LegKind::Rus(rus) = g.legs[0].kind else {
        panic!("RUS")
    };
    assert!(dot(rus.crank_zero, rus.crank_axis).abs() < 1e-16);
    close("crank_zero", rus.crank_zero, e1, 1e-15);
    // Twice the tolerance is refused.
    let tilted = [0, 1, 2].map(|k| e1[k] + 2e-6 * s[k]);
    let value = format!("[{}, {}, {}]", tilted[0], tilted[1], tilted[2]);
    let (text, line) = set(&self::text("rotary"), "legs[1]", "crank_zero", &value);
    assert_refusal(&text, "legs[1].crank_zero", line, &["not orthogonal"]);
}

#[test]
fn a_given_branch_is_kept() {
    let (given, _) = set(&text("hexaglide"), "legs[3]", "branch", "1");
    let g = accepted(&given);
    assert!(matches!(g.legs[2].kind, LegKind::Pus(p) if p.branch == 1.0));
}

// ---------------------------------------------------------- refusals

#[test]
fn a_missing_kind_specific_key_is_named_at_its_leg() {
    let rotary = text("rotary");
    for key in ["crank_axis", "crank_zero"] {
        let broken = remove(&rotary, "legs[2]", key);
        let key_path = format!("legs[2].{key}");
        let words = ["missing key", key, "RUS"];
        assert_refusal(&broken, &key_path, header_line(&broken, "legs[2]"), &words);
    }
    let broken = remove(&rotary, "leg", "crank_length");
    let words = ["missing key `crank_length`", "leg"];
    assert_refusal(
        &broken,
        "legs[1].crank_length",
        header_line(&broken, "legs[1]"),
        &words,
    );
    let broken = remove(&rotary, "leg.actuator", "range_deg");
    let words = ["missing key `range_deg`"];
    let line = header_line(&broken, "legs[1]");
    assert_refusal(&broken, "legs[1].actuator.range_deg", line, &words);
    let hexaglide = text("hexaglide");
    let broken = remove(&hexaglide, "legs[4]", "rod_length");
    let line = header_line(&broken, "legs[4]");
    assert_refusal(
        &broken,
        "legs[4].rod_length",
        line,
        &["missing key `rod_length`", "PUS"],
    );
    let broken = remove(&hexaglide, "legs[4]", "slide_axis");
    let line = header_line(&broken, "legs[4]");
    assert_refusal(
        &broken,
        "legs[4].slide_axis",
        line,
        &["missing key `slide_axis`"],
    );
    let broken = hexaglide.replacen("[leg.slider]", "[leg.unused]", 1);
    let e = refused(&broken);
    assert!(e.message.contains("unknown key `unused`"), "{e}");
}

#[test]
fn a_key_of_another_kind_is_refused_at_its_line() {
    let sample = text("sample");
    let (broken, line) = set(&sample, "legs[3]", "rod_length", "0.5");
    let words = ["`rod_length` is a key of RUS and PUS legs", "UPS leg"];
    assert_refusal(&broken, "legs[3].rod_length", line, &words);
    let (broken, line) = set(&text("rotary"), "legs[2]", "u_axis", "[1.0, 0.0, 0.0]");
    let words = ["`u_axis` is a key of UPS and PUS legs", "RUS leg"];
    assert_refusal(&broken, "legs[2].u_axis", line, &words);
    let (broken, line) = set(&text("hexaglide"), "legs[5]", "crank_length", "0.2");
    assert_refusal(
        &broken,
        "legs[5].crank_length",
        line,
        &["RUS legs", "PUS leg"],
    );
    let (broken, line) = set(&text("hexaglide"), "legs[1]", "branch", "1");
    assert!(accepted(&broken).legs[0].kind.name() == "PUS" && line > 0);
    let (broken, line) = set(&sample, "legs[1]", "branch", "1");
    assert_refusal(&broken, "legs[1].branch", line, &["RUS and PUS legs"]);
}

#[test]
fn a_default_that_no_leg_uses_is_refused() {
    let (broken, line) = set(&text("rotary"), "leg.actuator", "stroke", "[0.1, 0.2]");
    let words = ["`actuator.stroke`", "UPS and PUS", "no leg of this file"];
    assert_refusal(&broken, "leg.actuator.stroke", line, &words);
    let (broken, line) = set(&text("sample"), "leg.actuator", "range_deg", "[-10, 10]");
    assert_refusal(&broken, "leg.actuator.range_deg", line, &["RUS"]);
    let broken = text("sample").replacen(
        "[leg.cylinder]",
        "[leg]\nrod_length = 0.5\n[leg.cylinder]",
        1,
    );
    let line = header_line(&broken, "leg") + 1;
    assert_refusal(&broken, "leg.rod_length", line, &["no leg of this file"]);
    let (broken, line) = set(&text("hexaglide"), "leg", "crank_length", "0.2");
    assert_refusal(&broken, "leg.crank_length", line, &["RUS"]);
}

#[test]
fn kind_branch_and_lengths_are_checked_where_written() {
    let (broken, line) = set(&text("rotary"), "leg", "kind", "\"RPS\"");
    assert_refusal(&broken, "leg.kind", line, &["unknown leg kind `RPS`"]);
    let (broken, line) = set(&text("rotary"), "leg", "kind", "3");
    assert_refusal(&broken, "leg.kind", line, &["expected a string"]);
    let (broken, line) = set(&text("hexaglide"), "legs[2]", "branch", "2");
    assert_refusal(&broken, "legs[2].branch", line, &["1 or -1"]);
    let (broken, line) = set(&text("hexaglide"), "legs[2]", "branch", "1.0");
    assert_refusal(&broken, "legs[2].branch", line, &["expected an integer"]);
    let (broken, line) = set(&text("hexaglide"), "legs[2]", "rod_length", "-0.65");
    assert_refusal(&broken, "legs[2].rod_length", line, &["> 0"]);
    let (broken, line) = set(&text("rotary"), "leg", "crank_length", "0");
    assert_refusal(&broken, "leg.crank_length", line, &["> 0"]);
    let (broken, line) = set(&text("rotary"), "leg.actuator", "range_deg", "[-200, 200]");
    assert_refusal(&broken, "leg.actuator.range_deg", line, &["min + 360"]);
    let (broken, line) = set(&text("hexaglide"), "legs[6]", "slide_axis", "[0, 0, 0]");
    assert_refusal(&broken, "legs[6].slide_axis", line, &["zero-length"]);
}

#[test]
fn a_vertical_rail_must_give_its_u_axis() {
    let (broken, _) = set(
        &text("hexaglide"),
        "legs[2]",
        "slide_axis",
        "[0.0, 1e-7, 1.0]",
    );
    let e = refused(&broken);
    assert_eq!(e.key.as_deref(), Some("legs[2].u_axis"), "{e}");
    assert_eq!(e.line, Some(header_line(&broken, "legs[2]")), "{e}");
    assert!(e.message.contains("missing key `u_axis`"), "{e}");
}

#[test]
fn a_home_pose_out_of_reach_or_of_stroke_or_ambiguous_is_refused() {
    let hexaglide = text("hexaglide");
    // Leg 1 at home: D·s = 0.8145, |D|² = 0.8212, so a rod under 0.40 m
    // cannot reach; with 0.65 m the roots are 0.300 (σ = 1) and 1.329 m.
    let (broken, line) = set(&hexaglide, "legs[1]", "rod_length", "0.3");
    assert_refusal(
        &broken,
        "legs[1].rod_length",
        line,
        &["out of reach", "leg 1"],
    );
    let (broken, _) = set(&hexaglide, "legs[1]", "branch", "-1");
    let line = header_line(&broken, "leg.actuator") + 4;
    assert_refusal(
        &broken,
        "leg.actuator.stroke",
        line,
        &["branch -1", "1.329"],
    );
    let (broken, line) = set(&hexaglide, "leg.actuator", "stroke", "[0.02, 1.5]");
    let header = header_line(&broken, "legs[1]");
    assert_refusal(
        &broken,
        "legs[1]",
        header,
        &["ambiguous branch", "0.29", "1.32"],
    );
    assert!(line > 0);
    let (broken, line) = set(&hexaglide, "leg.actuator", "stroke", "[0.4, 0.6]");
    assert_refusal(
        &broken,
        "leg.actuator.stroke",
        line,
        &["outside the stroke", "leg 1"],
    );
    // Leg 1's roots at home are -1.51 deg (σ = 1) and 125.21 deg; a range
    // holding only the second picks it, one holding neither is refused,
    // q1 counted in the range's own turn.
    let rotary = text("rotary");
    let (second, _) = set(&rotary, "leg.actuator", "range_deg", "[100, 180]");
    let g = accepted(&second);
    assert!(matches!(g.legs[0].kind, LegKind::Rus(r) if r.branch == -1.0));
    let (broken, line) = set(&rotary, "leg.actuator", "range_deg", "[130, 200]");
    assert_refusal(
        &broken,
        "leg.actuator.range_deg",
        line,
        &["outside", "358.4", "485.2"],
    );
}
