//! The generated functions (`hexgen-generated`, through their [`Engine`]
//! adapters) against Pinocchio's golden answers: every output to 1e-9 of
//! its array's scale, as the reference is held to.

use hexgen_tests::physics::golden;
use hexgen_tests::{EXAMPLES, example, generated};

const TOL: f64 = 1e-9;

#[test]
fn generated_idm_agrees_with_the_golden_files() {
    for name in EXAMPLES {
        let engine = generated::example(name, &example(name)).expect("a generated module");
        let worst = golden::idm(engine.as_engine(), name, TOL);
        eprintln!("generated {name} idm vs golden: worst {worst}");
    }
}

#[test]
fn generated_ddm_agrees_with_the_golden_files() {
    for name in EXAMPLES {
        let engine = generated::example(name, &example(name)).expect("a generated module");
        let worst = golden::ddm(engine.as_engine(), name, TOL);
        eprintln!("generated {name} ddm vs golden: worst {worst}");
    }
}
