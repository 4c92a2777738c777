//! Shared helpers of the cross-checks: the bundled geometries, the golden
//! files, and one definition of "agrees to a relative tolerance".

pub mod dual;
pub mod engines;
pub mod fk;
pub mod generated;
pub mod geometry_text;
pub mod outputs;
pub mod physics;
pub mod scaling;
pub mod second_formulation;
pub mod trajectory;
pub mod vector;

use std::path::PathBuf;

use hexgen::Geometry;
use serde::de::DeserializeOwned;

/// The example geometries bundled with the project.
pub const EXAMPLES: [&str; 2] = ["sample", "asymmetric"];

/// The example geometries of the other leg kinds (`legs.md`): six RUS legs,
/// six PUS legs. Apart from [`EXAMPLES`] (U-P-S legs), for the checks that
/// only U-P-S legs have (geometry.md's joint angles, the cylinder) or that
/// are written for them; every engine of [`engines::all`] computes them.
pub const LEG_KIND_EXAMPLES: [&str; 2] = ["rotary", "hexaglide"];

/// The workspace root (the parent of this crate's manifest directory).
pub fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// `geometries/NAME.toml`.
pub fn geometry_path(name: &str) -> PathBuf {
    workspace_root()
        .join("geometries")
        .join(format!("{name}.toml"))
}

/// The bundled geometry `name`, which must be valid.
pub fn example(name: &str) -> Geometry {
    Geometry::from_path(geometry_path(name)).unwrap_or_else(|e| panic!("{e}"))
}

/// The hexaglide and the rotary, each with its first leg made a U-P-S leg
/// (a file may mix kinds, `legs.md`): "NAME with a U-P-S leg".
pub fn mixed_examples() -> Vec<Geometry> {
    let ups = "kind = \"UPS\"\n\
               [legs.cylinder]\nmass = 2.0\ncom = [0.0, 0.0, 0.15]\n\
               inertia = { xx = 0.02, yy = 0.02, zz = 0.001 }\n";
    [
        (
            "hexaglide",
            "slide_axis = [0.0, -1.0, 0.0]\nrod_length = 0.65\n",
            "[0.6, 1.2]",
        ),
        (
            "rotary",
            "crank_axis = [-0.984807753012208, 0.17364817766693041, 0.0]\n\
             crank_zero = [-0.17364817766693041, -0.984807753012208, 0.0]\n",
            "[0.4, 0.8]",
        ),
    ]
    .into_iter()
    .map(|(name, first, stroke)| {
        let text = std::fs::read_to_string(geometry_path(name)).expect("example");
        let mixed = text.replacen(
            first,
            &format!("{ups}[legs.actuator]\nstroke = {stroke}\n"),
            1,
        );
        assert_ne!(mixed, text, "{name}: its first leg's keys");
        let mut geometry =
            Geometry::from_toml_str(&mixed, "mixed").unwrap_or_else(|e| panic!("{e}"));
        geometry.name = format!("{name} with a U-P-S leg");
        geometry
    })
    .collect()
}

/// `tests/golden/NAME.MODEL.{in,out}.jsonl`, parsed line by line.
pub fn golden<In: DeserializeOwned, Out: DeserializeOwned>(
    name: &str,
    model: &str,
) -> Vec<(In, Out)> {
    let read = |end: &str| {
        let path = workspace_root()
            .join("tests/golden")
            .join(format!("{name}.{model}.{end}.jsonl"));
        std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
    };
    let (inputs, outputs) = (read("in"), read("out"));
    let parse =
        |line: &str| serde_json::from_str::<serde_json::Value>(line).expect("golden line is JSON");
    let pairs: Vec<_> = inputs
        .lines()
        .zip(outputs.lines())
        .map(|(i, o)| {
            (
                serde_json::from_value(parse(i)).expect("golden input matches the state types"),
                serde_json::from_value(parse(o)).expect("golden output matches the state types"),
            )
        })
        .collect();
    assert_eq!(pairs.len(), 200, "{name}.{model}: 200 golden states");
    pairs
}

/// The longest chain of operations from an input to an output of `dag`:
/// the `d` of the f32 bound `d·u·κ` (`generated_vs_reference.rs`).
pub fn depth(dag: &hexgen::symbolic::Dag) -> usize {
    use hexgen::symbolic::Node;
    let mut depth = vec![0usize; dag.nodes().len()];
    for (i, node) in dag.nodes().iter().enumerate() {
        depth[i] = match node {
            Node::Const(_) | Node::Input(_) => 0,
            _ => 1 + node.operands().map(|a| depth[a.index()]).max().unwrap_or(0),
        };
    }
    let outputs = dag.outputs().iter().map(|&(_, id)| depth[id.index()]);
    outputs.max().unwrap_or(0)
}

/// `max |actual − expected| / max |expected|` over two arrays of one
/// length: relative to the array's own scale, so a small component of a
/// large vector is not held to a tighter bound than the vector itself.
/// Equal arrays are 0 apart, zeros included. Infinite when a number of
/// either array is not finite: a NaN (which `f64::max` would drop) or an
/// infinity (which would make the scale infinite) fails every bound.
pub fn relative_deviation(actual: &[f64], expected: &[f64]) -> f64 {
    assert_eq!(actual.len(), expected.len(), "lengths differ");
    if !actual.iter().chain(expected).all(|x| x.is_finite()) {
        return f64::INFINITY;
    }
    let scale = expected.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let worst = actual
        .iter()
        .zip(expected)
        .fold(0.0f64, |m, (a, e)| m.max((a - e).abs()));
    if worst == 0.0 { 0.0 } else { worst / scale }
}

/// [`relative_deviation`] `≤ tol`, a NaN or an infinity in either array a
/// failure.
pub fn assert_close(what: &str, actual: &[f64], expected: &[f64], tol: f64) {
    assert_eq!(actual.len(), expected.len(), "{what}: lengths differ");
    let deviation = relative_deviation(actual, expected);
    assert!(
        deviation <= tol,
        "{what}: relative deviation {deviation:e} > {tol:e}\n actual   {actual:?}\n expected {expected:?}"
    );
}

/// The larger of `a` and `b`, NaN if either is (`f64::max` drops a NaN;
/// std's `f64::maximum`, which keeps it, is not stable).
pub fn maximum(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        a.max(b)
    }
}

/// The smaller of `a` and `b`, NaN if either is (see [`maximum`]).
pub fn minimum(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        a.min(b)
    }
}

/// Flattens `[[f64; 3]; 6]` and the like.
pub fn flat<const N: usize, const M: usize>(rows: &[[f64; M]; N]) -> Vec<f64> {
    rows.iter().flatten().copied().collect()
}

/// `geometry` with other inertial parameters and friction than its file:
/// the same kinematics, a heavier, off-centre platform with products of
/// inertia, other legs (each body heavier, its centre of mass moved), and
/// more friction everywhere. The inertial changes are relative to the
/// file's values or to the robot's size; the frictions also get fixed
/// amounts in the file's units (1 N·s/m, 0.5 N, …), so that a robot whose
/// file has none gets some: a change that means more in other units, which
/// the parameters tests, relative to the forces, do not depend on.
pub fn other_robot(geometry: &Geometry) -> Geometry {
    let mut robot = geometry.clone();
    // The robot's size: its platform's radius.
    let size = geometry
        .legs
        .iter()
        .map(|l| l.platform.iter().map(|x| x * x).sum::<f64>().sqrt())
        .fold(0.0, f64::max);
    let p = &mut robot.platform;
    p.mass *= 1.13;
    p.com = [
        p.com[0] + 0.05 * size,
        p.com[1] - 0.03 * size,
        p.com[2] + 0.1 * size,
    ];
    let trace = p.inertia[0][0] + p.inertia[1][1] + p.inertia[2][2];
    for (i, j, x) in [(0, 1, 0.006), (0, 2, -0.002), (1, 2, 0.003)] {
        p.inertia[i][j] += x * trace;
        p.inertia[j][i] += x * trace;
    }
    p.inertia[0][0] *= 1.1;
    // A massless body gets some: a share of the platform's.
    let share = 0.02 * p.mass;
    for (i, leg) in robot.legs.iter_mut().enumerate() {
        let k = i as f64;
        let first = leg.first_body_mut();
        first.mass = first.mass * (1.1 + 0.05 * k) + share;
        first.com = [
            first.com[0] + 0.01 * size,
            first.com[1] - 0.007 * size,
            first.com[2] + 0.02 * size,
        ];
        leg.rod.mass = leg.rod.mass * (1.05 + 0.03 * k) + share;
        leg.rod.com = [
            leg.rod.com[0] - 0.004 * size,
            leg.rod.com[1] + 0.007 * size,
            leg.rod.com[2] * 1.1,
        ];
        leg.rod.inertia[0][0] *= 1.3;
        leg.actuator.inertia *= 1.2 + 0.02 * k;
        leg.actuator.viscous = leg.actuator.viscous * (1.3 + 0.1 * k) + 1.0;
        leg.actuator.coulomb = leg.actuator.coulomb * (1.2 + 0.05 * k) + 0.5;
        leg.u_joint_viscous = [
            leg.u_joint_viscous[0] * 1.4 + 0.05,
            leg.u_joint_viscous[1] * (1.2 + 0.05 * k) + 0.04,
        ];
    }
    robot
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::Worst;

    const EXPECTED: [f64; 3] = [1.0, -2.0, 3.0];

    /// `EXPECTED` with its `k`th number `bad`, and `EXPECTED` itself.
    fn spoiled(k: usize, bad: f64) -> Vec<f64> {
        let mut v = EXPECTED.to_vec();
        v[k] = bad;
        v
    }

    fn panics(f: impl FnOnce() + std::panic::UnwindSafe) -> bool {
        std::panic::catch_unwind(f).is_err()
    }

    #[test]
    fn a_non_finite_number_fails_assert_close() {
        assert!(!panics(|| assert_close("same", &EXPECTED, &EXPECTED, 0.0)));
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for k in 0..3 {
                let v = spoiled(k, bad);
                assert!(
                    panics(|| assert_close("actual", &v, &EXPECTED, 1e300)),
                    "actual {v:?}"
                );
                assert!(
                    panics(|| assert_close("expected", &EXPECTED, &v, 1e300)),
                    "expected {v:?}"
                );
            }
        }
    }

    #[test]
    fn relative_deviation_is_relative_to_the_expected_scale_and_infinite_off_the_reals() {
        assert_eq!(
            relative_deviation(&[1.0, 2.2], &[1.0, 2.0]),
            (2.2 - 2.0) / 2.0
        );
        assert_eq!(relative_deviation(&[0.0; 3], &[0.0; 3]), 0.0);
        assert_eq!(relative_deviation(&[0.0, 1e-300], &[0.0; 2]), f64::INFINITY);
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for k in 0..3 {
                let v = spoiled(k, bad);
                assert_eq!(relative_deviation(&v, &EXPECTED), f64::INFINITY, "{v:?}");
                assert_eq!(relative_deviation(&EXPECTED, &v), f64::INFINITY, "{v:?}");
            }
        }
    }

    #[test]
    fn maximum_and_minimum_keep_a_nan_wherever_it_comes() {
        let with_nan = [1.0, f64::NAN, 3.0];
        for order in [[0, 1, 2], [1, 0, 2], [2, 0, 1], [0, 2, 1]] {
            let values = order.map(|i| with_nan[i]);
            assert!(
                values.iter().copied().fold(0.0, maximum).is_nan(),
                "{values:?}"
            );
            assert!(
                values.iter().copied().fold(f64::INFINITY, minimum).is_nan(),
                "{values:?}"
            );
        }
        assert_eq!([1.0, -3.0, 2.0].into_iter().fold(0.0, maximum), 2.0);
        assert_eq!(
            [1.0, -3.0, 2.0].into_iter().fold(f64::INFINITY, minimum),
            -3.0
        );
    }

    #[test]
    fn a_non_finite_number_fails_worst_compare() {
        let mut fine = Worst::default();
        fine.compare(|| "same".into(), &EXPECTED, &EXPECTED);
        fine.assert_within("same", 0.0);
        let mut nan = Worst::default();
        nan.record(|| "nan".into(), f64::NAN);
        assert!(panics(move || nan.assert_within("nan", 1e300)));
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for k in 0..3 {
                let v = spoiled(k, bad);
                for (actual, expected) in [(&v[..], &EXPECTED[..]), (&EXPECTED[..], &v[..])] {
                    let mut worst = Worst::default();
                    worst.compare(|| "spoiled".into(), actual, expected);
                    assert!(
                        panics(move || worst.assert_within("spoiled", 1e300)),
                        "{actual:?} vs {expected:?}"
                    );
                }
            }
        }
    }
}
