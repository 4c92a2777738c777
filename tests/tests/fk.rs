//! The forward kinematics on the reference: Pinocchio's golden files from
//! home, round trips from the IDM's joint coordinates, tracking along
//! `simulate`'s manoeuvre (`docs/fk.md` has the numbers and the basin).

use hexgen::limits;
use hexgen::reference::Reference;
use hexgen_tests::fk;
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

#[test]
fn fk_from_home_gives_back_every_workspace_state() {
    for name in EXAMPLES {
        let geometry = example(name);
        let engine = Reference::new(geometry.clone());
        let a = fk::round_trip(&engine, &geometry, 10_000, 31).unwrap_or_else(|e| panic!("{e}"));
        eprintln!(
            "{name} round trip: {:.1e} m, {:.1e} rad, rates {}, steps {}",
            a.position,
            a.angle,
            a.worst_rate(),
            a.iterations
        );
        assert!(a.position <= 1e-10 && a.angle <= 1e-10, "{a:?}");
        assert!(a.worst_rate().relative() <= 1e-10, "{}", a.worst_rate());
        assert!(a.iterations.max() <= Some(4), "{}", a.iterations);
    }
}

#[test]
fn fk_tracks_the_manoeuvre_at_1_khz_in_at_most_3_steps() {
    for name in EXAMPLES {
        let geometry = example(name);
        let engine = Reference::new(geometry.clone());
        let a = fk::tracking(&engine, &geometry, 4.0, 1e-3).unwrap_or_else(|e| panic!("{e}"));
        eprintln!(
            "{name} tracking: {:.1e} m, {:.1e} rad, steps {}",
            a.position, a.angle, a.iterations
        );
        assert_eq!(a.iterations.total(), 4001);
        assert!(a.iterations.max() <= Some(3), "{}", a.iterations);
        // Every step's residual is within the FK's own tolerance: 1e-12 m
        // for the longest legs of these examples.
        assert!(a.residual <= 1e-12, "{}", a.residual);
        assert!(a.position <= 1e-10 && a.angle <= 1e-10, "{a:?}");
    }
}

#[test]
fn fk_from_home_reaches_the_true_pose_over_the_box_twice_the_workspace() {
    for name in EXAMPLES {
        let geometry = example(name);
        let engine = Reference::new(fk::opened(&geometry));
        let trials = fk::basin_box(&engine, &geometry, 2.0, 1000, 42);
        for trial in &trials {
            assert_eq!(trial.outcome, fk::Outcome::True, "{name}: {trial:?}");
            assert!(trial.iterations < limits::FK_MAX_ITERATIONS / 2);
        }
    }
}
