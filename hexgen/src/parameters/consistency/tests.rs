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
    // The U-P-S examples: the regressor has no R-U-S or P-U-S leg yet.
    for name in ["sample", "asymmetric", "sample-payload"] {
        let geometry = example(name);
        let base = Base::of(&geometry, 1).expect("base parameters");
        let values = base.values(&Standard::of(&geometry));
        assert_eq!(
            consistency(&geometry, &base, &values, &[]),
            Consistency::Consistent,
            "{name}"
        );
        // The witness has the given base values.
        let again = base.values(&witness(&geometry, &base, &values));
        for (a, b) in again.iter().zip(&values) {
            assert!((a - b).abs() <= 1e-12 * b.abs().max(1.0), "{name}: {a} {b}");
        }
    }
}

#[test]
fn a_negative_friction_alone_is_inconsistent_and_names_it() {
    let geometry = example("sample");
    let base = Base::of(&geometry, 1).expect("base parameters");
    let standard = names();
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
    let standard = names();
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
