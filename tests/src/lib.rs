//! Shared helpers of the cross-checks: the bundled geometries, the golden
//! files, and one definition of "agrees to a relative tolerance".

pub mod dual;
pub mod engines;
pub mod fk;
pub mod generated;
pub mod geometry_text;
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
/// six PUS legs. Not (yet) among [`EXAMPLES`]: only the reference computes
/// them so far ([`engines::all`] gives the engines that do).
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
