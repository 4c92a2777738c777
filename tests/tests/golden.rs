//! Every engine against the golden files (Pinocchio's answers): the
//! reference, the symbolic interpreter, the generated code (f64, through
//! its `Engine` adapter; [`engines::all`] asserts it is there for the
//! examples) and the second formulation, 1e-9 relative
//! on every line and every output array, both models, every example
//! geometry (the two of U-P-S legs, the rotary and the hexaglide); and
//! every engine that computes it (all but the second formulation) on the
//! forward kinematics, from home as the only guess.

use hexgen_tests::physics::golden;
use hexgen_tests::{EXAMPLES, LEG_KIND_EXAMPLES, engines, example};

const TOLERANCE: f64 = 1e-9;

#[test]
fn every_engine_matches_the_golden_files() {
    for name in EXAMPLES.into_iter().chain(LEG_KIND_EXAMPLES) {
        for (engine_name, engine) in engines::all(&example(name)) {
            let idm = golden::idm(engine.as_ref(), name, TOLERANCE);
            let ddm = golden::ddm(engine.as_ref(), name, TOLERANCE);
            eprintln!("{engine_name}, {name} vs golden: idm worst {idm}, ddm worst {ddm}");
        }
        for (engine_name, engine) in engines::fk(&example(name)) {
            let fk = golden::fk(engine.as_ref(), name, TOLERANCE);
            eprintln!("{engine_name}, {name} vs golden: fk worst {fk}");
        }
    }
}
