//! Power balance along a smooth trajectory through the workspace, every engine.

use hexgen_tests::physics::power::balance;
use hexgen_tests::trajectory::Trajectory;
use hexgen_tests::{EXAMPLES, engines, example};

#[test]
fn actuator_power_is_stored_or_burnt() {
    for name in EXAMPLES {
        let geometry = example(name);
        let trajectory = Trajectory::through_workspace(&geometry);
        for (engine_name, engine) in engines::all(&geometry) {
            let worst = balance(engine.as_ref(), &geometry, &trajectory, 4.0, 400, 1e-6);
            eprintln!("{engine_name}, {name} power balance (400 instants over 4 s): worst {worst}");
        }
    }
}
