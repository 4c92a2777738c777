use super::*;
use crate::engine::Engine;

fn example(name: &str) -> Geometry {
    let path = format!("{}/../geometries/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    Geometry::from_path(path).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn counting_the_reference_does_not_change_its_answers() {
    for name in ["sample", "asymmetric"] {
        let geometry = example(name);
        let reference = Reference::new(geometry.clone());
        let mut sampler = WorkspaceSampler::new(&geometry, 3);
        for _ in 0..10 {
            let input = sampler.idm_input();
            let idm = reference.idm(&input);
            assert_eq!(reference.idm_over::<Counted>(&input), idm);
            let ddm_input = DdmInput {
                state: input.state,
                forces: idm.map_or([10.0; 6], |out| out.forces),
            };
            assert_eq!(
                reference.ddm_over::<Counted>(&ddm_input),
                reference.ddm(&ddm_input)
            );
        }
    }
}

#[test]
fn the_report_holds_both_sides_counts() {
    let geometry = example("sample");
    let report = measure(&geometry, "sample").expect("the home pose is regular");
    let reference = Reference::new(geometry.clone());
    let (idm, ddm) = count_reference(&reference, &counting_state(&geometry)).expect("regular");
    assert_eq!(report.idm.reference, Counts::from(idm));
    assert_eq!(report.ddm.reference, Counts::from(ddm));
    let graph = expand::idm(&geometry, Rules::all()).dag.op_counts();
    assert_eq!(report.idm.generated, Counts::from(graph));
    assert_eq!(report.idm.generated.total, graph.operations());
    assert_eq!(report.ddm.reference.total, ddm.operations());
    let [low, high] = report.idm.reference_range;
    assert!(low <= idm.operations() && idm.operations() <= high);
    assert!(report.sampled_states > 0);
    let ratio = report.ddm.ratio();
    assert_eq!(
        ratio,
        report.ddm.generated.total as f64 / report.ddm.reference.total as f64
    );
    // Counting twice gives the same numbers.
    assert_eq!(measure(&geometry, "sample").expect("regular"), report);
}

#[test]
fn the_table_has_a_row_per_model_and_engine_and_the_json_every_count() {
    let report = measure(&example("asymmetric"), "asymmetric").expect("regular");
    let table = report.render(Format::Table);
    let rows: Vec<&str> = table.lines().filter(|l| l.starts_with("| ")).collect();
    // Both models' table, then the forward kinematics' (header and seven calls).
    assert_eq!(rows.len(), 13, "{table}");
    assert!(rows[6].starts_with("| one Newton step |"), "{table}");
    let joint = format!(
        "| tracking ({} steps) + joint_idm |",
        report.fk.tracking_steps
    );
    assert!(rows[11].starts_with(&joint), "{table}");
    let home = format!("| from home ({} steps) |", report.fk.home_steps);
    assert!(rows[12].starts_with(&home), "{table}");
    assert!(rows[0].contains("mul") && rows[0].contains("gen/ref"));
    let idm_generated = format!(" {} |", report.idm.generated.total);
    assert!(
        rows[1].starts_with("| IDM   | generated")
            && rows[1].contains(&idm_generated)
            && rows[1].contains(&format!("{:.3}", report.idm.ratio())),
        "{table}"
    );
    assert!(rows[4].starts_with("| DDM   | reference"), "{table}");

    let json: serde_json::Value =
        serde_json::from_str(&report.render(Format::Json)).expect("valid JSON");
    assert_eq!(json["geometry"], "asymmetric");
    assert_eq!(
        json["ddm"]["reference"]["multiplications"],
        report.ddm.reference.multiplications
    );
    assert!(json["idm"]["generated"]["comparisons"].is_null());
}

#[test]
fn the_fk_calls_are_their_steps_and_the_rate_maps() {
    // Every leg kind: the actuators' positions are the actuated joint's,
    // a U-P-S leg's q3 but an R-U-S or P-U-S leg's q1 (legs.md).
    for name in ["sample", "asymmetric", "rotary", "hexaglide"] {
        let geometry = example(name);
        let report = measure(&geometry, name).expect("regular");
        let fk = report.fk;
        let step = expand::expand::<FkStep>(&geometry, Rules::all())
            .dag
            .op_counts();
        let rates = expand::expand::<FkRates>(&geometry, Rules::all())
            .dag
            .op_counts();
        assert_eq!(fk.step, Counts::from(step));
        assert_eq!(fk.rates, Counts::from(rates));
        // A millisecond from the pose: Newton's quadratic convergence takes
        // one or two steps; from home, three to five (docs/fk.md).
        assert!(
            (1..=3).contains(&fk.tracking_steps),
            "{name}: {}",
            fk.tracking_steps
        );
        assert!(
            (3..=5).contains(&fk.home_steps),
            "{name}: {}",
            fk.home_steps
        );
        let passes = fk.tracking_steps + 1;
        assert_eq!(
            fk.tracking.total,
            passes * step.operations() + rates.operations()
        );
        assert_eq!(
            fk.tracking.multiplications,
            passes * step.multiplications + rates.multiplications
        );
        assert_eq!(
            fk.tracking_with_idm.total,
            fk.tracking.total + report.idm.generated.total
        );
        assert_eq!(fk.from_home.total, (fk.home_steps + 1) * step.operations());
        // One graph computes once what the rate maps and the IDM share.
        assert_eq!(
            fk.tracking_joint_idm.total,
            passes * step.operations() + fk.joint_idm.total
        );
        assert!(
            fk.joint_idm.total < rates.operations() + report.idm.generated.total,
            "{name}: {} against {} + {}",
            fk.joint_idm.total,
            rates.operations(),
            report.idm.generated.total
        );
    }
}
