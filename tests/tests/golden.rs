//! Every engine against the golden files (Pinocchio's answers): the
//! reference, the symbolic interpreter, the generated code (f64, through
//! its `Engine` adapter; [`engines::all`] asserts it is there for the
//! examples) and the second formulation, 1e-9 relative on every line and
//! every output array, both models, both example geometries; and the
//! engines that compute the other leg kinds on theirs.

use hexgen_tests::physics::golden;
use hexgen_tests::{EXAMPLES, LEG_KIND_EXAMPLES, engines, example};

const TOLERANCE: f64 = 1e-9;

#[test]
fn every_engine_matches_the_golden_files() {
    for name in EXAMPLES {
        for (engine_name, engine) in engines::all(&example(name)) {
            let idm = golden::idm(engine.as_ref(), name, TOLERANCE);
            let ddm = golden::ddm(engine.as_ref(), name, TOLERANCE);
            eprintln!("{engine_name}, {name} vs golden: idm worst {idm}, ddm worst {ddm}");
            if engine_name == "reference" {
                let fk = golden::fk(engine.as_ref(), name, TOLERANCE);
                eprintln!("{engine_name}, {name} vs golden: fk worst {fk}");
            }
        }
    }
}

/// The rotary (6-RUS) and hexaglide (6-PUS) examples: every engine that
/// computes them, the same files and tolerance, and the reference's
/// forward kinematics (the one engine that has it).
#[test]
fn every_engine_of_the_leg_kinds_matches_their_golden_files() {
    for name in LEG_KIND_EXAMPLES {
        let engines = engines::all(&example(name));
        assert!(engines.iter().any(|(engine, _)| *engine == "reference"));
        for (engine_name, engine) in engines {
            let idm = golden::idm(engine.as_ref(), name, TOLERANCE);
            let ddm = golden::ddm(engine.as_ref(), name, TOLERANCE);
            eprintln!("{engine_name}, {name} vs golden: idm worst {idm}, ddm worst {ddm}");
            if engine_name == "reference" {
                let fk = golden::fk(engine.as_ref(), name, TOLERANCE);
                eprintln!("{engine_name}, {name} vs golden: fk worst {fk}");
            }
        }
    }
}
