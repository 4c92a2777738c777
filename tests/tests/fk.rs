//! The forward kinematics: Pinocchio's golden files from home.

use hexgen::reference::Reference;
use hexgen_tests::physics::golden;
use hexgen_tests::{EXAMPLES, example};

#[test]
fn fk_matches_golden_from_home() {
    for name in EXAMPLES {
        let engine = Reference::new(example(name));
        let worst = golden::fk(&engine, name, 1e-9);
        eprintln!("reference, {name} fk vs golden: worst {worst}");
    }
}
