//! Outputs on demand: a module generated with only some outputs
//! (`hexgen_generated::controller::sample`: the IDM's forces, the DDM's
//! platform acceleration) computes exactly the numbers of the full module
//! (`hexgen_generated::sample`), bit for bit, since it is the same graph
//! without the nodes no kept output needs, and refuses exactly what it
//! refuses, on states inside and far outside the workspace, f64 and f32.

use hexgen::model::{Ddm, Idm, Model};
use hexgen::numbers::Numbers;
use hexgen::state::{DdmInput, WorkspaceSampler};
use hexgen_tests::example;
use hexgen_tests::generated::{
    Generated, GeneratedSample, GeneratedSampleController, Precision, Refusal,
};

const STATES: usize = 4_000;

/// The numbers of `model` from both modules, the full one's cut to the
/// chosen outputs (the leading ones in field order, here).
fn both(
    full: &dyn Generated,
    chosen: &dyn Generated,
    model: &str,
    precision: Precision,
    input: &[f64],
) -> (Result<Vec<f64>, Refusal>, Result<Vec<f64>, Refusal>) {
    let call = |g: &dyn Generated| g.call(model, precision, input).expect("the module has it");
    let (full, chosen) = (call(full), call(chosen));
    let kept = chosen.as_ref().map_or(0, Vec::len);
    (full.map(|numbers| numbers[..kept].to_vec()), chosen)
}

#[test]
fn chosen_outputs_are_the_full_modules_numbers_bit_for_bit() {
    let geometry = example("sample");
    let mut wide = geometry.clone();
    wide.workspace.translation = wide.workspace.translation.map(|x| 3.0 * x);
    wide.workspace.rotation_deg = wide.workspace.rotation_deg.map(|x| 3.0 * x);
    let full = GeneratedSample(geometry.clone());
    let chosen = GeneratedSampleController(geometry.clone());
    let (mut answered, mut refused) = (0, 0);
    for (range, seed) in [(&geometry, 21), (&wide, 22)] {
        let mut sampler = WorkspaceSampler::new(range, seed);
        for _ in 0..STATES {
            let idm = sampler.idm_input();
            let full_idm = full.idm_f64(&idm);
            let ddm = DdmInput {
                state: idm.state,
                forces: full_idm.map_or([100.0; 6], |out| out.forces),
            };
            for precision in [Precision::F64, Precision::F32] {
                for (model, input, len) in [
                    (Idm::NAME, idm.to_numbers(), 6),
                    (Ddm::NAME, ddm.to_numbers(), 6),
                ] {
                    let (want, got) = both(&full, &chosen, model, precision, &input);
                    if let Ok(numbers) = &got {
                        assert_eq!(numbers.len(), len, "{model}: only the chosen outputs");
                    }
                    let bits = |r: &Result<Vec<f64>, Refusal>| {
                        r.clone()
                            .map(|n| n.iter().map(|x| x.to_bits()).collect::<Vec<_>>())
                    };
                    assert_eq!(
                        bits(&got),
                        bits(&want),
                        "{model} {precision:?} at {input:?}"
                    );
                    match got {
                        Ok(_) => answered += 1,
                        Err(_) => refused += 1,
                    }
                }
            }
        }
    }
    eprintln!("{answered} answers and {refused} refusals agree");
    assert!(answered > STATES && refused > STATES / 10, "both kinds met");
}
