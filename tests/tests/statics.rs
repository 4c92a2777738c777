//! Statics with massless legs, every engine: the forces hold the platform's
//! weight, each leg pushes along itself. The hand computation is
//! `physics::statics::holding_forces`: `Jᵀ tau = −(m g, (R c) × m g)` with
//! `Jᵀ`'s column i `[u_i; r_i × u_i]` (moments about the platform origin `p`),
//! solved by nalgebra's LU.

use hexgen_tests::physics::statics::{check, massless_legs, rest_states};
use hexgen_tests::{EXAMPLES, engines, example};

#[test]
fn massless_legs_hold_the_platform_weight() {
    for name in EXAMPLES {
        let geometry = massless_legs(&example(name));
        let states = rest_states(&geometry, 100, 3);
        for (engine_name, engine) in engines::all(&geometry) {
            let worst = check(engine.as_ref(), &geometry, &states, 1e-9);
            eprintln!(
                "{engine_name}, {name} statics ({} poses): worst {worst}",
                states.len()
            );
        }
    }
}
