//! Shared helpers of the cross-checks: the bundled geometries, the golden
//! files, and one definition of "agrees to a relative tolerance".

pub mod dual;
pub mod engines;
pub mod fk;
pub mod generated;
pub mod physics;
pub mod second_formulation;
pub mod trajectory;
pub mod vector;

use std::path::PathBuf;

use hexgen::Geometry;
use serde::de::DeserializeOwned;

/// The example geometries bundled with the project.
pub const EXAMPLES: [&str; 2] = ["sample", "asymmetric"];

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

/// `max |actual − expected| ≤ tol · max |expected|` over a flattened array:
/// relative to the array's own scale, so a small component of a large
/// vector is not held to a tighter bound than the vector itself.
pub fn assert_close(what: &str, actual: &[f64], expected: &[f64], tol: f64) {
    assert_eq!(actual.len(), expected.len(), "{what}: lengths differ");
    let scale = expected.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let worst = actual
        .iter()
        .zip(expected)
        .fold(0.0f64, |m, (a, e)| m.max((a - e).abs()));
    assert!(
        worst <= tol * scale,
        "{what}: max deviation {worst:e} > {tol:e} x scale {scale:e}\n actual   {actual:?}\n expected {expected:?}"
    );
}

/// Flattens `[[f64; 3]; 6]` and the like.
pub fn flat<const N: usize, const M: usize>(rows: &[[f64; M]; N]) -> Vec<f64> {
    rows.iter().flatten().copied().collect()
}
