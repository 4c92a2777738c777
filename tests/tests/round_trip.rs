//! IDM then DDM, and DDM then IDM, on random workspace states, every engine.

use hexgen_tests::physics::round_trip::{ddm_then_idm, idm_then_ddm};
use hexgen_tests::{EXAMPLES, engines, example};

const STATES: usize = 1000;

#[test]
fn ddm_undoes_idm() {
    for name in EXAMPLES {
        let geometry = example(name);
        for (engine_name, engine) in engines::all(&geometry) {
            let worst = idm_then_ddm(engine.as_ref(), &geometry, STATES, 21, 1e-9);
            eprintln!("{engine_name}, {name} idm->ddm ({STATES} states): worst {worst}");
        }
    }
}

#[test]
fn idm_undoes_ddm() {
    for name in EXAMPLES {
        let geometry = example(name);
        for (engine_name, engine) in engines::all(&geometry) {
            let worst = ddm_then_idm(engine.as_ref(), &geometry, STATES, 22, 1e-9);
            eprintln!("{engine_name}, {name} ddm->idm ({STATES} states): worst {worst}");
        }
    }
}
