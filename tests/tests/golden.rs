//! Every engine against the golden files (Pinocchio's answers): 1e-9
//! relative on every line and every output array, both models, both
//! example geometries.

use hexgen_tests::physics::golden;
use hexgen_tests::{EXAMPLES, engines, example};

const TOLERANCE: f64 = 1e-9;

#[test]
fn idm_matches_golden() {
    for name in EXAMPLES {
        for (engine_name, engine) in engines::all(&example(name)) {
            let worst = golden::idm(engine.as_ref(), name, TOLERANCE);
            eprintln!("{engine_name}, {name} idm vs golden: worst {worst}");
        }
    }
}

#[test]
fn ddm_matches_golden() {
    for name in EXAMPLES {
        for (engine_name, engine) in engines::all(&example(name)) {
            let worst = golden::ddm(engine.as_ref(), name, TOLERANCE);
            eprintln!("{engine_name}, {name} ddm vs golden: worst {worst}");
        }
    }
}
