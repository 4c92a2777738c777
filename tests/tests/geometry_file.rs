//! The geometry file: the bundled examples read as geometry.md says, and
//! each refusal names the right key, the right line, and what is wrong.

use hexgen::Geometry;
use hexgen::geometry::GeometryError;
use hexgen::limits::U_JOINT_MIN_SINE;
use hexgen_tests::example;
use hexgen_tests::geometry_text::{
    append, block, edit, header_index, header_line, remove, set, text,
};

const ORIGIN: &str = "broken.toml";

// ---------------------------------------------------------------- helpers

/// The refusal of a file that must be refused.
fn refused(text: &str) -> GeometryError {
    match Geometry::from_toml_str(text, ORIGIN) {
        Ok(_) => panic!("accepted a broken file:\n{text}"),
        Err(e) => e,
    }
}

/// The refusal names `key` at `line` and its message has all of `words`.
fn assert_refusal(text: &str, key: Option<&str>, line: Option<usize>, words: &[&str]) {
    let e = refused(text);
    assert_eq!(e.origin, ORIGIN, "{e}");
    assert_eq!(e.key.as_deref(), key, "wrong key in: {e}");
    assert_eq!(e.line, line, "wrong line in: {e}");
    for word in words {
        assert!(e.message.contains(word), "`{word}` not in: {e}");
    }
}

fn sample() -> String {
    text("sample")
}

fn unit(v: [f64; 3]) -> [f64; 3] {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    v.map(|x| x / n)
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn assert_vec(what: &str, actual: [f64; 3], expected: [f64; 3], tol: f64) {
    let worst = (0..3).fold(0.0, |m, k| {
        hexgen_tests::maximum(m, (actual[k] - expected[k]).abs())
    });
    assert!(
        worst <= tol,
        "{what}: {actual:?} != {expected:?} (off by {worst:e})"
    );
}

/// `u0` as geometry.md defines it, for an `s` away from ±ez.
fn expected_zero_direction(s: [f64; 3]) -> [f64; 3] {
    let along = s[2];
    unit([-along * s[0], -along * s[1], 1.0 - along * s[2]])
}

// ---------------------------------------------------------- bundled files

#[test]
fn sample_reads_with_defaults_resolved() {
    let g = example("sample");
    assert_eq!(g.name, "sample");
    assert_eq!(g.gravity, [0.0, 0.0, -9.81]);
    assert_eq!(g.platform.mass, 15.0);
    assert_eq!(
        g.platform.inertia,
        [[0.35, 0.0, 0.0], [0.0, 0.35, 0.0], [0.0, 0.0, 0.65]]
    );
    assert_eq!(g.legs[0].base, [0.492404, -0.086824, 0.0]);
    assert_eq!(g.legs[5].platform, [0.102606, -0.281908, 0.0]);
    for (i, leg) in g.legs.iter().enumerate() {
        let what = format!("leg {}", i + 1);
        assert_eq!(leg.cylinder.mass, 2.0, "{what}");
        assert_eq!(leg.rod.com, [0.0, 0.0, -0.20], "{what}");
        assert_eq!(leg.actuator.stroke, [0.50, 0.90], "{what}");
        assert_eq!(leg.u_joint_viscous, [0.0, 0.0], "{what}");
        let s = unit(cross([0.0, 0.0, 1.0], leg.base));
        assert_vec(&format!("{what} u_axis"), leg.u_axis, s, 1e-15);
        assert_vec(
            &format!("{what} zero_direction"),
            leg.zero_direction,
            expected_zero_direction(s),
            1e-15,
        );
    }
    assert_eq!(g.home.position, [0.0, 0.0, 0.6]);
    assert_eq!(g.workspace.rotation_deg, [10.0, 10.0, 10.0]);
}

#[test]
fn asymmetric_merges_per_leg_overrides_key_by_key() {
    let g = example("asymmetric");
    assert_eq!(g.gravity, [0.0, -3.355218, -9.218385]);
    assert_eq!(
        g.platform.inertia,
        [
            [0.29, -0.011, 0.006],
            [-0.011, 0.33, 0.009],
            [0.006, 0.009, 0.52]
        ]
    );
    let default_rod = hexgen::geometry::Body {
        mass: 0.9,
        com: [-0.003, 0.002, -0.21],
        inertia: [
            [0.011, -0.0001, 0.0],
            [-0.0001, 0.0105, 0.0],
            [0.0, 0.0, 0.0008],
        ],
    };
    let own_rod = hexgen::geometry::Body {
        mass: 1.6,
        com: [0.015, -0.01, -0.17],
        inertia: [
            [0.016, 0.0002, -0.0004],
            [0.0002, 0.015, 0.0003],
            [-0.0004, 0.0003, 0.0016],
        ],
    };
    let default_actuator = hexgen::geometry::Actuator {
        inertia: 0.35,
        viscous: 12.0,
        coulomb: 3.5,
        stroke: [0.45, 1.00],
    };
    let own_actuator = hexgen::geometry::Actuator {
        inertia: 1.2,
        viscous: 45.0,
        coulomb: 9.0,
        stroke: [0.45, 1.00],
    };
    let given_axes = [
        None,
        Some([0.200916, 0.974444, 0.100458]),
        None,
        Some([-0.928279, 0.309426, 0.206284]),
        None,
        Some([0.099875, -0.299626, 0.948815]),
    ];
    for (i, leg) in g.legs.iter().enumerate() {
        let what = format!("leg {}", i + 1);
        let rod = if i == 2 { own_rod } else { default_rod };
        assert_eq!(leg.rod, rod, "{what} rod");
        let actuator = if i == 4 {
            own_actuator
        } else {
            default_actuator
        };
        assert_eq!(leg.actuator, actuator, "{what} actuator");
        assert_eq!(leg.cylinder.mass, 2.4, "{what} cylinder");
        assert_eq!(leg.cylinder.inertia[0][2], 0.0005, "{what} cylinder");
        assert_eq!(leg.u_joint_viscous, [0.8, 0.5], "{what} u_joint");
        let s = match given_axes[i] {
            Some(given) => unit(given),
            None => unit(cross([0.0, 0.0, 1.0], leg.base)),
        };
        assert_vec(&format!("{what} u_axis"), leg.u_axis, s, 1e-15);
        assert!((dot(leg.u_axis, leg.u_axis) - 1.0).abs() < 1e-15, "{what}");
        let u0 = leg.zero_direction;
        assert_vec(
            &format!("{what} zero_direction"),
            u0,
            expected_zero_direction(s),
            1e-15,
        );
        assert!(dot(u0, s).abs() < 1e-15, "{what}: u0 orthogonal to s");
        assert!(u0[2] > 0.0, "{what}: u0 points up");
    }
}

#[test]
fn a_leg_table_overrides_only_the_keys_it_gives() {
    // Leg 3's rod gives only a mass: com and inertia stay the defaults.
    let text = text("asymmetric");
    let lines: Vec<&str> = text.lines().collect();
    let rod = block(&lines, "legs.rod");
    let mut kept: Vec<&str> = lines[..rod.start].to_vec();
    kept.push("mass = 1.6");
    kept.extend(&lines[rod.end..]);
    let g = Geometry::from_toml_str(&(kept.join("\n") + "\n"), ORIGIN).expect("valid");
    assert_eq!(g.legs[2].rod.mass, 1.6);
    assert_eq!(g.legs[2].rod.com, [-0.003, 0.002, -0.21]);
    assert_eq!(g.legs[2].rod.inertia[0][1], -0.0001);

    // An inline inertia is one value: its missing products are 0, not the
    // default's `xy = -0.0001`.
    let (text, _) = set(
        &text,
        "legs.rod",
        "inertia",
        "{ xx = 0.016, yy = 0.015, zz = 0.0016 }",
    );
    let g = Geometry::from_toml_str(&text, ORIGIN).expect("valid");
    assert_eq!(
        g.legs[2].rod.inertia,
        [[0.016, 0.0, 0.0], [0.0, 0.015, 0.0], [0.0, 0.0, 0.0016]]
    );
    assert_eq!(
        g.legs[1].rod.inertia[0][1], -0.0001,
        "other legs keep theirs"
    );
}

#[test]
fn zero_direction_switches_to_ex_within_1e_6_of_vertical() {
    let ex = [1.0, 0.0, 0.0];
    for (axis, expected) in [
        ("[0.0, 0.0, 1.0]", ex),
        ("[0.0, 0.0, -2.0]", ex),
        // 5e-7 from ez: still "vertical".
        ("[5e-7, 0.0, 1.0]", unit([1.0, 0.0, -5e-7])),
        // 1e-3 from ez: the ez rule, u0 nearly -ex.
        (
            "[1e-3, 0.0, 1.0]",
            expected_zero_direction(unit([1e-3, 0.0, 1.0])),
        ),
        ("[0.0, 3.0, 4.0]", [0.0, -0.8, 0.6]),
    ] {
        let (text, _) = set(&sample(), "legs[1]", "u_axis", axis);
        let g = Geometry::from_toml_str(&text, ORIGIN).unwrap_or_else(|e| panic!("{e}"));
        let leg = &g.legs[0];
        assert_vec(
            &format!("u0 for {axis}"),
            leg.zero_direction,
            expected,
            1e-12,
        );
        assert!(dot(leg.zero_direction, leg.u_axis).abs() < 1e-12, "{axis}");
    }
    let g = Geometry::from_toml_str(
        &set(&sample(), "legs[1]", "u_axis", "[1e-3, 0.0, 1.0]").0,
        ORIGIN,
    )
    .expect("valid");
    assert!(
        g.legs[0].zero_direction[0] < -0.99,
        "the ez rule gives about -ex"
    );
}

#[test]
fn integers_are_numbers() {
    let (text, _) = set(&sample(), "platform", "mass", "15");
    let g = Geometry::from_toml_str(&text, ORIGIN).expect("valid");
    assert_eq!(g.platform.mass, 15.0);
}

#[test]
fn a_plane_lamina_printed_to_six_digits_is_possible() {
    // xx = 0.1234564, yy = 0.2345674, zz = xx + yy = 0.3580238, each printed
    // with six digits: zz now exceeds xx + yy by 1e-6 (2.8e-6 of zz).
    let (text, _) = set(
        &sample(),
        "platform",
        "inertia",
        "{ xx = 0.123456, yy = 0.234567, zz = 0.358024 }",
    );
    Geometry::from_toml_str(&text, ORIGIN).unwrap_or_else(|e| panic!("{e}"));
    // 1e-3 of zz over the bound is no rounding.
    let (text, line) = set(
        &sample(),
        "platform",
        "inertia",
        "{ xx = 0.1, yy = 0.2, zz = 0.3003 }",
    );
    assert_refusal(
        &text,
        Some("platform.inertia"),
        Some(line),
        &["exceeds the sum"],
    );
}

#[test]
fn a_base_anchor_on_the_z_axis_with_an_explicit_u_axis_is_accepted() {
    let (text, _) = set(&sample(), "legs[1]", "base", "[0.0, 0.0, 0.0]");
    let (text, _) = set(&text, "legs[1]", "u_axis", "[0.0, 2.0, 0.0]");
    let g = Geometry::from_toml_str(&text, ORIGIN).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(g.legs[0].u_axis, [0.0, 1.0, 0.0]);
}

#[test]
fn errors_display_origin_line_key_and_message() {
    let (text, line) = set(&sample(), "platform", "mass", "-1.0");
    let shown = refused(&text).to_string();
    assert!(
        shown.starts_with(&format!("{ORIGIN}:{line}: `platform.mass`: negative mass")),
        "{shown}"
    );
}

#[test]
fn lines_are_counted_in_crlf_files_too() {
    let (text, line) = set(&sample(), "leg.rod", "mass", "-1.0");
    let crlf = text.replace('\n', "\r\n");
    assert_refusal(&crlf, Some("leg.rod.mass"), Some(line), &["negative mass"]);
    Geometry::from_toml_str(&sample().replace('\n', "\r\n"), ORIGIN).expect("valid");
}

#[test]
fn no_prefix_of_a_valid_file_panics() {
    for name in ["sample", "asymmetric"] {
        let text = text(name);
        for end in (0..text.len()).filter(|&i| text.is_char_boundary(i)) {
            // Any answer will do, but it must be an answer.
            let _ = Geometry::from_toml_str(&text[..end], ORIGIN);
        }
        assert!(Geometry::from_toml_str(&text, ORIGIN).is_ok());
    }
}

#[test]
fn no_random_edit_of_a_valid_file_panics() {
    use rand::{RngExt, SeedableRng};
    // Tokens that stress the reader: non-finite and extreme numbers, zeros,
    // signs, and TOML structure.
    const TOKENS: [&str; 16] = [
        "-", "0", "0.0", "nan", "inf", "1e308", "-1e308", "5e-324", "1e-320", "[", "]", "=", "\n",
        "\"", "#", "{",
    ];
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let mut refused = 0;
    for name in ["sample", "asymmetric"] {
        let text = text(name);
        for _ in 0..1500 {
            let mut edited = text.clone();
            for _ in 0..rng.random_range(1..4) {
                let at = rng.random_range(0..edited.len());
                if !edited.is_char_boundary(at) {
                    continue;
                }
                let end = (at + rng.random_range(0..4)).min(edited.len());
                if !edited.is_char_boundary(end) {
                    continue;
                }
                let token = TOKENS[rng.random_range(0..TOKENS.len())];
                edited.replace_range(at..end, token);
            }
            if let Err(e) = Geometry::from_toml_str(&edited, ORIGIN) {
                assert!(!e.message.is_empty());
                refused += 1;
            }
        }
    }
    assert!(
        refused > 1000,
        "most random edits break the file ({refused})"
    );
}

// ---------------------------------------------------------------- refusals

#[test]
fn empty_file() {
    for text in ["", "\n\n", "# only a comment\n"] {
        assert_refusal(text, None, None, &["empty"]);
    }
}

#[test]
fn invalid_toml_gives_the_line() {
    let (text, line) = set(&sample(), "leg.rod", "mass", "");
    assert_refusal(&text, None, Some(line), &["not valid TOML"]);
    let (text, line) = append(&sample(), "platform", "mass = 16.0");
    assert_refusal(
        &text,
        None,
        Some(line),
        &["not valid TOML", "duplicate key"],
    );
}

#[test]
fn wrong_type() {
    let (text, line) = set(&sample(), "platform", "mass", "\"heavy\"");
    assert_refusal(
        &text,
        Some("platform.mass"),
        Some(line),
        &["wrong type", "expected a number", "found a string"],
    );
    let (text, line) = set(&sample(), "legs[2]", "base", "0.5");
    assert_refusal(
        &text,
        Some("legs[2].base"),
        Some(line),
        &["wrong type", "array of 3 numbers", "found a float"],
    );
    let (text, line) = set(&sample(), "leg.rod", "com", "[0.0, -0.20]");
    assert_refusal(
        &text,
        Some("leg.rod.com"),
        Some(line),
        &["wrong length", "array of 3 numbers", "found 2 elements"],
    );
    let (text, line) = set(&sample(), "home", "rpy_deg", "[0.0, true, 0.0]");
    assert_refusal(
        &text,
        Some("home.rpy_deg"),
        Some(line),
        &["element 2", "wrong type", "found a boolean"],
    );
    let (text, line) = set(&sample(), "legs[1]", "rod", "3");
    assert_refusal(
        &text,
        Some("legs[1].rod"),
        Some(line),
        &["wrong type", "expected a table", "found an integer"],
    );
    let text = edit(&sample(), "name = \"sample\"", "name = 7");
    assert_refusal(&text, Some("name"), Some(4), &["expected a string"]);
}

#[test]
fn unknown_key_in_a_nested_table() {
    let (text, line) = set(&sample(), "leg.rod", "colour", "\"red\"");
    assert_refusal(
        &text,
        Some("leg.rod.colour"),
        Some(line),
        &[
            "unknown key `colour`",
            "in table `leg.rod`",
            "`mass`, `com`, `inertia`",
        ],
    );
    let (text, line) = set(
        &sample(),
        "platform",
        "inertia",
        "{ xx = 0.35, yy = 0.35, zz = 0.65, xw = 0.1 }",
    );
    assert_refusal(
        &text,
        Some("platform.inertia.xw"),
        Some(line),
        &["unknown key `xw`", "in table `platform.inertia`"],
    );
    let (text, line) = append(&sample(), "legs[4]", "[legs.piston]\nmass = 1.0");
    assert_refusal(
        &text,
        Some("legs[4].piston"),
        Some(line),
        &["unknown key `piston`", "in table `legs[4]`"],
    );
    let (text, line) = set(&sample(), "legs[6]", "u-axis", "[1.0, 0.0, 0.0]");
    assert_refusal(&text, Some("legs[6].u-axis"), Some(line), &["unknown key"]);
    let text = edit(
        &sample(),
        "name = \"sample\"",
        "name = \"sample\"\ncolor = 1",
    );
    assert_refusal(
        &text,
        Some("color"),
        Some(5),
        &["unknown key `color`", "at the top level"],
    );
}

#[test]
fn missing_key() {
    let text = remove(&sample(), "platform", "mass");
    assert_refusal(
        &text,
        Some("platform.mass"),
        Some(header_line(&text, "platform")),
        &["missing key `mass`", "in table `platform`"],
    );
    let text = remove(&sample(), "legs[3]", "platform");
    assert_refusal(
        &text,
        Some("legs[3].platform"),
        Some(header_line(&text, "legs[3]")),
        &["missing key `platform`", "in table `legs[3]`"],
    );
    let (text, line) = set(&sample(), "platform", "inertia", "{ xx = 0.35, zz = 0.65 }");
    assert_refusal(
        &text,
        Some("platform.inertia.yy"),
        Some(line),
        &["missing key `yy`", "in table `platform.inertia`"],
    );
    // Missing from the defaults and from the leg: reported at the first leg.
    let text = remove(&sample(), "leg.actuator", "stroke");
    assert_refusal(
        &text,
        Some("legs[1].actuator.stroke"),
        Some(header_line(&text, "legs[1]")),
        &[
            "missing key `stroke`",
            "`legs[1].actuator`",
            "`leg.actuator`",
        ],
    );
    let text = remove(&sample(), "leg.cylinder", "com");
    assert_refusal(
        &text,
        Some("legs[1].cylinder.com"),
        Some(header_line(&text, "legs[1]")),
        &["missing key `com`"],
    );
    let text = edit(&sample(), "name = \"sample\"\n", "");
    assert_refusal(
        &text,
        Some("name"),
        None,
        &["missing key `name`", "top level"],
    );
    let text = sample();
    let lines: Vec<&str> = text.lines().collect();
    let home = block(&lines, "home");
    let without_home: Vec<&str> = lines[..home.start - 1]
        .iter()
        .chain(&lines[home.end..])
        .copied()
        .collect();
    assert_refusal(
        &(without_home.join("\n") + "\n"),
        Some("home"),
        None,
        &["missing key `home`", "top level"],
    );
}

/// The sample with its last `[[legs]]` entry removed, or one more added.
fn with_legs(count: usize) -> String {
    let text = sample();
    let lines: Vec<&str> = text.lines().collect();
    let sixth = header_index(&lines, "legs[6]");
    let end = block(&lines, "legs[6]").end;
    let mut out: Vec<&str> = lines[..end].to_vec();
    match count {
        5 => out.truncate(sixth),
        7 => out.extend([
            "[[legs]]",
            "base = [0.0, -0.5, 0.0]",
            "platform = [0.0, -0.3, 0.0]",
            "",
        ]),
        _ => {}
    }
    out.extend(&lines[end..]);
    out.join("\n") + "\n"
}

#[test]
fn not_six_legs() {
    let five = with_legs(5);
    assert_refusal(
        &five,
        Some("legs"),
        Some(header_line(&five, "legs[1]")),
        &["exactly six", "has 5"],
    );
    let seven = with_legs(7);
    assert_refusal(
        &seven,
        Some("legs"),
        Some(header_line(&seven, "legs[7]")),
        &["exactly six", "has 7"],
    );
    let none = with_legs(6).replace("[[legs]]", "[[spare]]");
    assert_refusal(
        &none,
        Some("spare"),
        Some(header_line(&sample(), "legs[1]")),
        &["unknown key"],
    );
    let inline = edit(
        &sample(),
        "name = \"sample\"",
        "name = \"sample\"\nlegs = []",
    );
    assert!(
        refused(&inline).message.contains("not valid TOML"),
        "legs given twice"
    );
}

#[test]
fn non_finite_numbers() {
    for literal in ["nan", "+nan", "-nan", "inf", "+inf", "-inf", "1e999"] {
        let (text, line) = set(&sample(), "platform", "mass", literal);
        assert_refusal(
            &text,
            Some("platform.mass"),
            Some(line),
            &["not a finite number", literal],
        );
    }
    let (text, line) = set(&sample(), "home", "position", "[0.0, 0.0, inf]");
    assert_refusal(
        &text,
        Some("home.position"),
        Some(line),
        &["element 3", "not a finite number"],
    );
    // Optional keys too.
    let (text, line) = set(&sample(), "leg.actuator", "coulomb", "nan");
    assert_refusal(
        &text,
        Some("leg.actuator.coulomb"),
        Some(line),
        &["not a finite"],
    );
    let text = edit(&sample(), "[0.0, 0.0, -9.81]", "[0.0, 0.0, -inf]");
    assert_refusal(
        &text,
        Some("gravity"),
        Some(5),
        &["element 3", "not a finite"],
    );
    let (text, line) = set(&sample(), "legs[5]", "u_axis", "[nan, 0.0, 1.0]");
    assert_refusal(
        &text,
        Some("legs[5].u_axis"),
        Some(line),
        &["element 1", "not a finite"],
    );
    let (text, line) = set(
        &sample(),
        "platform",
        "inertia",
        "{ xx = 0.35, yy = 0.35, zz = 0.65, xy = -inf }",
    );
    assert_refusal(
        &text,
        Some("platform.inertia.xy"),
        Some(line),
        &["not a finite"],
    );
}

#[test]
fn negative_mass() {
    let (text, line) = set(&sample(), "leg.rod", "mass", "-1.0");
    assert_refusal(
        &text,
        Some("leg.rod.mass"),
        Some(line),
        &["negative mass", "-1"],
    );
    let (text, line) = append(&sample(), "legs[4]", "[legs.cylinder]\nmass = -2.0");
    assert_refusal(
        &text,
        Some("legs[4].cylinder.mass"),
        Some(line + 1),
        &["negative mass", "-2"],
    );
    // Zero is a mass.
    let (text, _) = set(&sample(), "leg.rod", "mass", "0.0");
    Geometry::from_toml_str(&text, ORIGIN).unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn impossible_inertia() {
    let (text, line) = set(
        &sample(),
        "platform",
        "inertia",
        "{ xx = 0.1, yy = 0.1, zz = 0.65 }",
    );
    assert_refusal(
        &text,
        Some("platform.inertia"),
        Some(line),
        &[
            "not a physically possible inertia",
            "exceeds the sum of the other two",
        ],
    );
    // Every diagonal entry is possible; the product makes it indefinite
    // (principal moments 0.4, 0.1, -0.2).
    let (text, line) = set(
        &sample(),
        "leg.cylinder",
        "inertia",
        "{ xx = 0.1, yy = 0.1, zz = 0.1, xy = 0.3 }",
    );
    assert_refusal(
        &text,
        Some("leg.cylinder.inertia"),
        Some(line),
        &["not positive semi-definite", "-2.000e-1"],
    );
    let (text, line) = set(
        &sample(),
        "leg.rod",
        "inertia",
        "{ xx = -0.012, yy = 0.012, zz = 0.0003 }",
    );
    assert_refusal(
        &text,
        Some("leg.rod.inertia"),
        Some(line),
        &["not positive semi-definite"],
    );
    // In a leg's own table, as a [header] table rather than inline.
    let (text, line) = append(
        &sample(),
        "legs[2]",
        "[legs.rod.inertia]\nxx = 0.01\nyy = 0.01\nzz = 0.03",
    );
    assert_refusal(
        &text,
        Some("legs[2].rod.inertia"),
        Some(line),
        &["exceeds the sum"],
    );
}

#[test]
fn an_inertia_rounding_cannot_explain_is_refused_by_how_much() {
    // A negative principal moment, and a triangle violation, each 1e-5 over:
    // more than rounding six significant digits of their entries explains
    // (5e-6 of each: 6.5e-6 and 7.0e-6 here).
    for (inertia, words) in [
        (
            "{ xx = -0.00001, yy = 0.65, zz = 0.65 }",
            &[
                "not positive semi-definite",
                "-1.00000e-5",
                "by 1.000e-5 kg m^2",
                "6.500e-6",
            ][..],
        ),
        (
            "{ xx = 0.35, yy = 0.35, zz = 0.70001 }",
            &[
                "principal moment 7.00010e-1 exceeds",
                "by 1.000e-5 kg m^2",
                "7.000e-6",
            ][..],
        ),
    ] {
        let (text, line) = set(&sample(), "platform", "inertia", inertia);
        assert_refusal(&text, Some("platform.inertia"), Some(line), words);
    }
    // The rule is the same in any units: the six-digit lamina of
    // `a_plane_lamina_printed_to_six_digits_is_possible` and the triangle
    // violation above, scaled by 1e-20.
    let (text, _) = set(
        &sample(),
        "platform",
        "inertia",
        "{ xx = 0.123456e-20, yy = 0.234567e-20, zz = 0.358024e-20 }",
    );
    Geometry::from_toml_str(&text, ORIGIN).unwrap_or_else(|e| panic!("{e}"));
    let (text, line) = set(
        &sample(),
        "leg.rod",
        "inertia",
        "{ xx = 0.35e-20, yy = 0.35e-20, zz = 0.70001e-20 }",
    );
    assert_refusal(
        &text,
        Some("leg.rod.inertia"),
        Some(line),
        &["exceeds", "by 1.000e-25 kg m^2", "7.000e-26"],
    );
    // A product of inertia 1e-5 over what makes the tensor singular: its
    // own rounding (5e-6 of 0.3) and the diagonal's cannot explain it.
    let (text, line) = set(
        &sample(),
        "leg.cylinder",
        "inertia",
        "{ xx = 0.3, yy = 0.3, zz = 0.6, xy = 0.30001 }",
    );
    assert_refusal(
        &text,
        Some("leg.cylinder.inertia"),
        Some(line),
        &["not positive semi-definite"],
    );
}

#[test]
fn numbers_the_models_cannot_compute_with_are_refused_at_their_key() {
    for (table, key, value, element) in [
        ("platform", "mass", "1.7976931348623157e308", None),
        ("platform", "mass", "1e-60", None),
        ("leg.rod", "com", "[0.0, 0.0, -2e51]", Some(3)),
        ("legs[3]", "base", "[1e-51, 0.469846, 0.0]", Some(1)),
        ("leg.actuator", "viscous", "1e300", None),
    ] {
        let (text, line) = set(&sample(), table, key, value);
        let mut words = vec!["out of the range the models compute in", "1e-50", "1e50"];
        let element = element.map(|n| format!("element {n}"));
        words.extend(element.as_deref());
        assert_refusal(&text, Some(&format!("{table}.{key}")), Some(line), &words);
    }
    // At the bounds and at zero: computed.
    for (key, value) in [("mass", "1e50"), ("mass", "1e-50"), ("mass", "0.0")] {
        let (text, _) = set(&sample(), "platform", key, value);
        Geometry::from_toml_str(&text, ORIGIN).unwrap_or_else(|e| panic!("{value}: {e}"));
    }
}

#[test]
fn zero_u_axis() {
    for zero in ["[0.0, 0.0, 0.0]", "[-0.0, 0.0, -0.0]"] {
        let (text, line) = set(&sample(), "legs[2]", "u_axis", zero);
        assert_refusal(
            &text,
            Some("legs[2].u_axis"),
            Some(line),
            &["zero-length axis", "cannot be normalized"],
        );
    }
}

#[test]
fn a_direction_of_any_length_is_normalized() {
    // Leg 2's default axis, scaled to every size f64 holds (subnormal too):
    // the same direction. A direction has no unit and no size threshold.
    let s = example("sample").legs[1].u_axis;
    for size in [5e-324, 1e-300, 1e-200, 1e-12, 1.0, 1e200, 1e300] {
        let given = s.map(|x| x * size);
        let (text, _) = set(&sample(), "legs[2]", "u_axis", &format!("{given:?}"));
        let g = Geometry::from_toml_str(&text, ORIGIN).unwrap_or_else(|e| panic!("{e}"));
        let expected = if size < 1e-320 {
            // 5e-324 is the one subnormal: s's components round to 0 or 5e-324.
            unit(given.map(|x| x / 5e-324))
        } else {
            s
        };
        assert_vec(
            &format!("u_axis x {size:e}"),
            g.legs[1].u_axis,
            expected,
            1e-15,
        );
        let n = dot(g.legs[1].u_axis, g.legs[1].u_axis).sqrt();
        assert!((n - 1.0).abs() < 1e-15, "|u_axis| = {n} at {size:e}");
    }
    let (text, _) = set(&sample(), "legs[2]", "u_axis", "[1e-200, 1e-200, 0.0]");
    let g = Geometry::from_toml_str(&text, ORIGIN).unwrap_or_else(|e| panic!("{e}"));
    let half = 0.5f64.sqrt();
    assert_vec(
        "[1e-200, 1e-200, 0]",
        g.legs[1].u_axis,
        [half, half, 0.0],
        2e-16,
    );
}

#[test]
fn a_base_anchor_next_to_the_z_axis_has_its_default_u_axis() {
    // 1e-12 m from the axis: ez x A has a direction, whatever its length.
    let (text, _) = set(&sample(), "legs[1]", "base", "[0.0, 1e-12, 0.0]");
    let g = Geometry::from_toml_str(&text, ORIGIN).unwrap_or_else(|e| panic!("{e}"));
    assert_vec("u_axis", g.legs[0].u_axis, [-1.0, 0.0, 0.0], 0.0);
}

#[test]
fn base_anchor_on_the_z_axis_without_u_axis() {
    let (text, _) = set(&sample(), "legs[3]", "base", "[0.0, 0.0, 0.1]");
    assert_refusal(
        &text,
        Some("legs[3].u_axis"),
        Some(header_line(&text, "legs[3]")),
        &["missing key `u_axis`", "z axis"],
    );
}

#[test]
fn coincident_base_anchors() {
    let g = example("sample");
    let [x, y, z] = g.legs[0].base;
    // 5e-10 m apart: one point.
    let moved = format!("[{}, {y}, {z}]", x + 5e-10);
    let (text, line) = set(&sample(), "legs[4]", "base", &moved);
    assert_refusal(
        &text,
        Some("legs[4].base"),
        Some(line),
        &["coincident anchors", "`legs[1].base`", "1e-9"],
    );
}

#[test]
fn coincident_platform_anchors() {
    let (text, line) = set(
        &sample(),
        "legs[2]",
        "platform",
        "[0.192836, -0.229813, 0.0]",
    );
    assert_refusal(
        &text,
        Some("legs[2].platform"),
        Some(line),
        &["coincident anchors", "`legs[1].platform`"],
    );
}

#[test]
fn coincident_anchors_are_judged_against_the_robots_size() {
    // The sample scaled by 1e-4 (`tests/geometries/sample-micro.toml`): its
    // anchors lie 1e-4 m apart, so 5e-14 m is one point there as 5e-10 m is
    // in the sample, and 5e-12 m is two (and a regular platform).
    let micro = std::fs::read_to_string(
        hexgen_tests::workspace_root().join("tests/geometries/sample-micro.toml"),
    )
    .expect("sample-micro.toml");
    let [x, y, z] = Geometry::from_toml_str(&micro, ORIGIN).expect("valid").legs[0].base;
    let (text, line) = set(
        &micro,
        "legs[4]",
        "base",
        &format!("[{}, {y}, {z}]", x + 5e-14),
    );
    assert_refusal(
        &text,
        Some("legs[4].base"),
        Some(line),
        &["coincident anchors", "`legs[1].base`", "within 1e-9 of the"],
    );
    // 5e-12 m apart, legs 1 and 2 share no joint.
    let (text, _) = set(
        &micro,
        "legs[2]",
        "base",
        &format!("[{}, {y}, {z}]", x + 5e-12),
    );
    if let Err(e) = Geometry::from_toml_str(&text, ORIGIN) {
        assert!(!e.message.contains("coincident"), "{e}");
    }
}

#[test]
fn u_axis_parallel_to_the_leg_at_home() {
    let g = example("sample");
    let leg = &g.legs[0];
    let b = leg.platform;
    let along = [
        b[0] - leg.base[0],
        b[1] - leg.base[1],
        b[2] + 0.6 - leg.base[2],
    ];
    let (text, line) = set(&sample(), "legs[1]", "u_axis", &format!("{along:?}"));
    assert_refusal(
        &text,
        Some("legs[1].u_axis"),
        Some(line),
        &["parallel to leg 1 at home", "singular"],
    );
    // Tilted off the leg by about 2e-6 rad: allowed, since U_JOINT_MIN_SINE is 1e-6.
    let off = unit(cross(along, [0.0, 0.0, 1.0]));
    let n = (dot(along, along)).sqrt();
    let tilted: [f64; 3] = std::array::from_fn(|k| along[k] / n + 2.0 * U_JOINT_MIN_SINE * off[k]);
    let (text, _) = set(&sample(), "legs[1]", "u_axis", &format!("{tilted:?}"));
    Geometry::from_toml_str(&text, ORIGIN).unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn home_outside_the_stroke() {
    let (text, _) = set(&sample(), "home", "position", "[0.0, 0.0, 0.95]");
    assert_refusal(
        &text,
        Some("leg.actuator.stroke"),
        Some(
            text.lines()
                .position(|l| l.starts_with("stroke"))
                .expect("stroke")
                + 1,
        ),
        &["home pose outside the stroke", "leg 1", "[0.5, 0.9]"],
    );
    // A leg's own stroke, too short for the sample's home legs (0.6857 m).
    let (text, line) = append(&sample(), "legs[4]", "[legs.actuator]\nstroke = [0.5, 0.6]");
    assert_refusal(
        &text,
        Some("legs[4].actuator.stroke"),
        Some(line + 1),
        &["leg 4", "outside its stroke [0.5, 0.6]"],
    );
}

#[test]
fn impossible_stroke() {
    for stroke in ["[0.90, 0.50]", "[0.5, 0.5]", "[0.0, 0.9]", "[-0.1, 0.9]"] {
        let (text, line) = set(&sample(), "leg.actuator", "stroke", stroke);
        assert_refusal(
            &text,
            Some("leg.actuator.stroke"),
            Some(line),
            &["impossible stroke", "0 < min < max"],
        );
    }
}

/// The rcond printed in a singular-platform refusal.
fn rcond_in(e: &GeometryError) -> f64 {
    let after = e
        .message
        .split("rcond = ")
        .nth(1)
        .unwrap_or_else(|| panic!("{e}"));
    after
        .split(' ')
        .next()
        .and_then(|x| x.parse().ok())
        .unwrap_or_else(|| panic!("{e}"))
}

#[test]
fn singular_home_rotated_by_90_degrees() {
    // Base and platform are similar semi-regular hexagons in parallel planes:
    // turned by 90° about z the legs all belong to one linear complex
    // (Fichter's singularity), at any height. At 0.45 m every leg is in
    // stroke (0.591 m and 0.858 m), so only the platform is at fault.
    let (text, _) = set(&sample(), "home", "position", "[0.0, 0.0, 0.45]");
    let (text, _) = set(&text, "home", "rpy_deg", "[0.0, 0.0, 90.0]");
    assert_refusal(
        &text,
        Some("home"),
        Some(header_line(&text, "home")),
        &["singular at home", "leg Jacobian"],
    );
    assert!(rcond_in(&refused(&text)) < 1e-14);
    // 60° is regular: the refusal is the 90° turn, not the height.
    let (text, _) = set(&text, "home", "rpy_deg", "[0.0, 0.0, 60.0]");
    Geometry::from_toml_str(&text, ORIGIN).unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn singular_home_every_leg_meets_the_z_axis() {
    // Each platform anchor straight above its base anchor's radius (b = 0.6 A):
    // every leg lies in a vertical plane through the z axis, so no leg force
    // has a moment about z: the platform cannot resist a torque about z.
    let g = example("sample");
    let mut text = sample();
    for (i, leg) in g.legs.iter().enumerate() {
        let b = leg.base.map(|x| 0.6 * x);
        text = set(
            &text,
            &format!("legs[{}]", i + 1),
            "platform",
            &format!("{b:?}"),
        )
        .0;
    }
    assert_refusal(
        &text,
        Some("home"),
        Some(header_line(&text, "home")),
        &["singular at home"],
    );
    assert!(rcond_in(&refused(&text)) < 1e-14);
}

#[test]
fn other_impossible_numbers() {
    let (text, line) = set(&sample(), "workspace", "translation", "[-0.05, 0.05, 0.05]");
    assert_refusal(
        &text,
        Some("workspace.translation"),
        Some(line),
        &["negative workspace half-width", "element 1"],
    );
    let (text, line) = set(&sample(), "workspace", "rotation_deg", "[10.0, 10.0, -1.0]");
    assert_refusal(
        &text,
        Some("workspace.rotation_deg"),
        Some(line),
        &["element 3"],
    );
    for (key, what) in [
        ("inertia", "actuator inertia"),
        ("viscous", "viscous friction"),
        ("coulomb", "Coulomb friction"),
    ] {
        let (text, line) = set(&sample(), "leg.actuator", key, "-1.0");
        assert_refusal(
            &text,
            Some(&format!("leg.actuator.{key}")),
            Some(line),
            &[&format!("negative {what}")],
        );
    }
    let (text, line) = append(
        &sample(),
        "legs[6]",
        "[legs.u_joint]\nviscous = [0.1, -0.1]",
    );
    assert_refusal(
        &text,
        Some("legs[6].u_joint.viscous"),
        Some(line + 1),
        &["negative viscous friction", "element 2"],
    );
    let text = edit(&sample(), "name = \"sample\"", "name = \" \"");
    assert_refusal(&text, Some("name"), Some(4), &["must not be empty"]);
}
