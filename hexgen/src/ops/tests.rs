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
    assert_eq!(rows.len(), 5, "{table}");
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
