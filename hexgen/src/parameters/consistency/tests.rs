use super::*;
use crate::geometry::Body;

fn example(name: &str) -> Geometry {
    let path = format!("{}/../geometries/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    Geometry::from_path(path).unwrap_or_else(|e| panic!("{e}"))
}

fn body(mass: f64, com: [f64; 3], inertia: [[f64; 3]; 3]) -> Inertial {
    Inertial::of(&Body { mass, com, inertia })
}

/// The same body in millimetres: `J` by 1e6, `MS` by 1e3.
fn in_millimetres(body: &Inertial) -> Inertial {
    let mut ten = body.0;
    for (k, value) in ten.iter_mut().enumerate() {
        *value *= match k {
            0..6 => 1e6,
            6..9 => 1e3,
            _ => 1.0,
        };
    }
    Inertial(ten)
}

#[test]
fn bodies_a_robot_can_have_are_possible_in_any_units() {
    let diagonal = |a, b, c| [[a, 0.0, 0.0], [0.0, b, 0.0], [0.0, 0.0, c]];
    let cases = [
        (
            body(2.0, [0.1, -0.2, 0.3], diagonal(0.02, 0.03, 0.04)),
            true,
        ),
        // A point mass off the origin: on the boundary, still possible.
        (body(1.0, [1.0, 0.0, 0.0], diagonal(0.0, 0.0, 0.0)), true),
        // A plane lamina: ZZ = XX + YY exactly.
        (body(1.0, [0.0; 3], diagonal(0.1, 0.2, 0.3)), true),
        (Inertial([0.0; 10]), true),
        // ZZ beyond XX + YY: no mass distribution has it.
        (body(1.0, [0.0; 3], diagonal(0.1, 0.2, 0.4)), false),
        (body(-1.0, [0.0; 3], diagonal(0.1, 0.1, 0.1)), false),
        // A first moment without a mass.
        (
            Inertial([0.1, 0.0, 0.0, 0.1, 0.0, 0.1, 0.01, 0.0, 0.0, 0.0]),
            false,
        ),
        (body(1.0, [0.0; 3], diagonal(f64::NAN, 0.1, 0.1)), false),
    ];
    for (k, (body, expected)) in cases.iter().enumerate() {
        assert_eq!(possible(body), *expected, "case {k}: {body:?}");
        assert_eq!(possible(&in_millimetres(body)), *expected, "case {k} in mm");
    }
}

#[test]
fn every_example_files_own_base_parameters_are_consistent() {
    for name in [
        "sample",
        "asymmetric",
        "sample-payload",
        "rotary",
        "hexaglide",
    ] {
        let geometry = example(name);
        let base = Base::of(&geometry, 1).expect("base parameters");
        let values = base.values(&Standard::of(&geometry));
        assert_eq!(
            consistency(&geometry, &base, &values, &[]),
            Consistency::Consistent,
            "{name}"
        );
        // The witness has the given base values, each to the rounding of
        // the terms that make it (in its own units).
        let witness = witness(&geometry, &base, &values);
        let again = base.values(&witness);
        let standard = witness.values();
        for ((a, b), combination) in again.iter().zip(&values).zip(&base.combinations) {
            let terms: f64 = combination
                .iter()
                .map(|&(j, c)| (c * standard[j]).abs())
                .sum();
            assert!((a - b).abs() <= 1e-12 * terms, "{name}: {a} {b}");
        }
    }
}

#[test]
fn a_negative_friction_alone_is_inconsistent_and_names_it() {
    let geometry = example("sample");
    let base = Base::of(&geometry, 1).expect("base parameters");
    let standard = names(&geometry);
    let viscous = standard
        .iter()
        .position(|n| n == "leg1.actuator.viscous")
        .expect("a standard parameter");
    let k = base
        .combinations
        .iter()
        .position(|c| c.as_slice() == [(viscous, 1.0)])
        .expect("the actuator's viscous friction is a base parameter alone");
    let mut values = base.values(&Standard::of(&geometry));
    values[k] = -0.5;
    let answer = consistency(&geometry, &base, &values, &[]);
    assert_eq!(
        answer,
        Consistency::Inconsistent {
            parameter: "leg1.actuator.viscous (= -0.5, σ 0)".into(),
        }
    );
    assert!(
        answer
            .to_string()
            .contains("leg1.actuator.viscous (= -0.5, σ 0) must be ≥ 0")
    );
    // Within 3σ of its bound, it counts as at it.
    let mut sigma = vec![0.0; values.len()];
    sigma[k] = 0.2;
    assert_eq!(
        consistency(&geometry, &base, &values, &sigma),
        Consistency::Consistent
    );
    sigma[k] = 0.1;
    assert!(matches!(
        consistency(&geometry, &base, &values, &sigma),
        Consistency::Inconsistent { .. }
    ));
}

#[test]
fn a_grouped_inertia_made_impossible_is_not_shown_consistent() {
    // A combination of several standard parameters, its own a body's ZZ:
    // hugely negative, no parameter alone is out of bounds, and the
    // file's witness has a negative ZZ.
    let geometry = example("sample");
    let base = Base::of(&geometry, 1).expect("base parameters");
    let standard = names(&geometry);
    let k = base
        .combinations
        .iter()
        .position(|c| c.len() > 1 && standard[c[0].0].ends_with(".ZZ"))
        .expect("a grouped ZZ");
    let mut values = base.values(&Standard::of(&geometry));
    values[k] = -1e3;
    match consistency(&geometry, &base, &values, &[]) {
        Consistency::Undecided { part } => assert!(!part.is_empty()),
        other => panic!("{other:?}"),
    }
}

#[test]
fn an_impossible_crank_or_slider_is_named_as_such() {
    // The base parameter named after leg 1's crank's ZZ (or slider's M), a
    // combination: hugely negative, the witness's crank (slider) is no body.
    for (name, own, part) in [
        ("rotary", "leg1.crank.ZZ", "leg 1's crank"),
        ("hexaglide", "leg1.slider.M", "leg 1's slider"),
    ] {
        let geometry = example(name);
        let base = Base::of(&geometry, 1).expect("base parameters");
        let standard = names(&geometry);
        let k = base
            .combinations
            .iter()
            .position(|c| standard[c[0].0] == own)
            .expect("a base parameter");
        assert!(base.combinations[k].len() > 1, "{name}: {own} is grouped");
        let mut values = base.values(&Standard::of(&geometry));
        values[k] = -1e3 * values[k].abs().max(1.0);
        let answer = consistency(&geometry, &base, &values, &[]);
        assert_eq!(
            answer,
            Consistency::Undecided { part: part.into() },
            "{name}"
        );
        assert!(answer.to_string().contains(part), "{answer}");
    }
}

/// `geometry` (the sample, or the sample in units `s` times larger: masses
/// by s³, lengths by s, inertias by s⁵) with a 2 kg platform of small
/// inertia and 0.2 kg rods: a robot the sample's kinematics cannot tell
/// from one whose platform and rods are heavier, as long as the sums agree.
fn light_platform(geometry: &Geometry, s: f64) -> Geometry {
    let mut light = geometry.clone();
    let diagonal = |a: f64, b: f64, c: f64| [[a, 0.0, 0.0], [0.0, b, 0.0], [0.0, 0.0, c]];
    let s5 = s.powi(5);
    light.platform = Body {
        mass: 2.0 * s.powi(3),
        com: [0.0, 0.0, 0.05 * s],
        inertia: diagonal(0.02 * s5, 0.02 * s5, 0.03 * s5),
    };
    for leg in &mut light.legs {
        leg.rod.mass *= 0.2;
        leg.rod.inertia = leg.rod.inertia.map(|row| row.map(|x| 0.2 * x));
    }
    light
}

/// The base residual of `witness`, the largest over the base parameters
/// relative to the largest value of its kind (inertias, first moments,
/// masses, each friction: values in one unit), or absolute where those
/// are all zero (the sample's frictions, zero in any units).
fn residual(geometry: &Geometry, base: &Base, witness: &Standard, values: &[f64]) -> f64 {
    let standard = names(geometry);
    let kind = |k: usize| {
        let own = &standard[base.combinations[k][0].0];
        match own.rsplit('.').next().expect("a name") {
            "XX" | "XY" | "XZ" | "YY" | "YZ" | "ZZ" => "J",
            "MX" | "MY" | "MZ" => "MS",
            other => other,
        }
    };
    let scale = |k: usize| {
        (0..values.len())
            .filter(|&l| kind(l) == kind(k))
            .map(|l| values[l].abs())
            .fold(0.0, f64::max)
    };
    let found = base.values(witness);
    (0..values.len())
        .map(|k| {
            let size = scale(k);
            (found[k] - values[k]).abs() / if size > 0.0 { size } else { 1.0 }
        })
        .fold(0.0, f64::max)
}

/// Every body and friction of `standard` possible.
fn all_possible(standard: &Standard) -> bool {
    std::iter::once(&standard.platform)
        .chain(standard.legs.iter().flat_map(|leg| [&leg.first, &leg.rod]))
        .all(possible)
        && standard
            .legs
            .iter()
            .all(|leg| leg.friction.iter().all(|&x| x >= 0.0))
}

#[test]
fn a_lighter_platform_s_witness_is_found_when_the_simple_one_fails() {
    // Every leg kind, and the sample in units 1000 times larger: the same
    // answers, the same number of projections.
    let mut iterations = Vec::new();
    for (name, s) in [
        ("geometries/sample", 1.0),
        ("tests/geometries/sample-large", 1e3),
        ("geometries/sample-payload", 1.0),
        ("geometries/asymmetric", 1.0),
        ("geometries/rotary", 1.0),
        ("geometries/hexaglide", 1.0),
    ] {
        let geometry = example(&format!("../{name}"));
        let base = Base::of(&geometry, 1).expect("base parameters");
        let truth = Standard::of(&light_platform(&geometry, s));
        assert!(all_possible(&truth), "{name}: the true robot is a robot");
        let values = base.values(&truth);
        // The sample's rods are 1 kg each: the simple witness's platform
        // has 2 + 6·0.2 − 6 kg.
        let simple = witness(&geometry, &base, &values);
        assert!(!possible(&simple.platform), "{name}: {:?}", simple.platform);
        let found = search(&geometry, &base, &values).expect("a witness");
        assert!(found.iterations > 0, "{name}");
        assert!(all_possible(&found.witness), "{name}");
        let r = residual(&geometry, &base, &found.witness, &values);
        assert!(r <= 1e-9, "{name}: residual {r}");
        assert_eq!(
            consistency(&geometry, &base, &values, &[]),
            Consistency::Consistent,
            "{name}"
        );
        eprintln!("{name}: {} projections, residual {r:.1e}", found.iterations);
        iterations.push(found.iterations);
    }
    assert!(iterations[0].abs_diff(iterations[1]) <= 1, "{iterations:?}");
}

#[test]
fn a_negative_total_mass_is_not_shown_consistent_in_any_units() {
    // `platform.M + Σ legi.rod.M` below zero: every body's mass is ≥ 0, so
    // no search can succeed.
    for name in ["geometries/sample", "tests/geometries/sample-large"] {
        let geometry = example(&format!("../{name}"));
        let base = Base::of(&geometry, 1).expect("base parameters");
        let standard = names(&geometry);
        let k = base
            .combinations
            .iter()
            .position(|c| standard[c[0].0] == "platform.M")
            .expect("the mass is a base parameter");
        assert_eq!(base.combinations[k].len(), 7, "{name}: the rods' masses");
        let mut values = base.values(&Standard::of(&geometry));
        values[k] *= -0.01;
        assert!(search(&geometry, &base, &values).is_none(), "{name}");
        assert_eq!(
            consistency(&geometry, &base, &values, &[]),
            Consistency::Undecided {
                part: "the platform".into()
            },
            "{name}"
        );
    }
}

#[test]
fn a_negative_total_mass_is_consistent_only_within_wide_enough_sigmas() {
    // The sample's base values with `platform.M + Σ legi.rod.M` at −5 % of
    // itself: no robot has them exactly. Every value known to 40 %: the
    // sample with every mass and inertia times 0.3 (base values linear in
    // them) is within 3σ of each. Known to 1 %: the mass is still below
    // zero by more than 3σ.
    let geometry = example("sample");
    let base = Base::of(&geometry, 1).expect("base parameters");
    let standard = names(&geometry);
    let k = base
        .combinations
        .iter()
        .position(|c| standard[c[0].0] == "platform.M")
        .expect("the mass is a base parameter");
    let mut values = base.values(&Standard::of(&geometry));
    values[k] *= -0.05;
    let sigma = |fraction: f64| -> Vec<f64> { values.iter().map(|v| fraction * v.abs()).collect() };
    let wide = sigma(0.4);
    let allowance: Vec<f64> = wide.iter().map(|s| SIGMAS * s).collect();
    let found = search_within(&geometry, &base, &values, &allowance).expect("a witness");
    assert!(all_possible(&found.witness));
    for ((a, v), s) in base.values(&found.witness).iter().zip(&values).zip(&wide) {
        assert!(
            (a - v).abs() <= SIGMAS * s * (1.0 + 1e-9) + 1e-12,
            "{a} {v} {s}"
        );
    }
    eprintln!("within 3σ of 40 %: {} projections", found.iterations);
    let part = "the platform".to_string();
    assert_eq!(
        consistency(&geometry, &base, &values, &wide),
        Consistency::WithinSigmas { part: part.clone() }
    );
    assert!(
        consistency(&geometry, &base, &values, &wide)
            .to_string()
            .starts_with("physically consistent within 3σ: ")
    );
    assert_eq!(
        consistency(&geometry, &base, &values, &sigma(0.01)),
        Consistency::Undecided { part }
    );
}
