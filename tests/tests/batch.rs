//! The batch functions (`hexgen_generated::batch::sample`: `idm_batch`,
//! `ddm_batch` over two states per call, their f32 twins over four) answer for each
//! state exactly what the scalar function answers, bit for bit, its
//! refusal included, with refused and accepted states mixed in one call,
//! on states inside and far outside the workspace.

use hexgen::numbers::Numbers;
use hexgen::state::{DdmInput, WorkspaceSampler};
use hexgen_generated::batch::sample as m;
use hexgen_tests::example;
use hexgen_tests::generated::narrow;

const CALLS: usize = 2_000;

/// The bits of an answer, so that equal means equal to the last bit (NaN included).
fn bits<O: Copy, const N: usize>(
    answer: Result<O, m::Error>,
    numbers: impl Fn(&O) -> [u64; N],
) -> Result<[u64; N], m::Error> {
    answer.map(|out| numbers(&out))
}

/// The f64 batch function's answers for four states, two by two.
fn pairs<I: Copy, O: Copy>(states: &[I; 4], batch: fn(&[I; 2]) -> [O; 2]) -> [O; 4] {
    let ([a, b], [c, d]) = (
        batch(&[states[0], states[1]]),
        batch(&[states[2], states[3]]),
    );
    [a, b, c, d]
}

#[test]
fn each_lane_is_the_scalar_function_bit_for_bit() {
    let geometry = example("sample");
    let mut wide = geometry.clone();
    wide.workspace.translation = wide.workspace.translation.map(|x| 3.0 * x);
    wide.workspace.rotation_deg = wide.workspace.rotation_deg.map(|x| 3.0 * x);
    let mut sampler = WorkspaceSampler::new(&wide, 31);
    let (mut answered, mut refused) = (0, 0);
    for _ in 0..CALLS {
        let idm: [m::IdmInput<f64>; 4] = std::array::from_fn(|_| {
            let numbers: Vec<f64> = sampler.idm_input().to_numbers();
            m::IdmInput::from_array(numbers.try_into().expect("the IDM's inputs"))
        });
        let batch = pairs(&idm, m::idm_batch);
        let f32_idm = idm.map(|s| m::IdmInput::from_array(s.to_array().map(narrow)));
        let f32_batch = m::idm_batch_f32(&f32_idm);
        let ddm: [m::DdmInput<f64>; 4] = std::array::from_fn(|k| {
            let forces = m::idm(&idm[k]).map_or([300.0; 6], |out| out.forces);
            let state: Vec<f64> = idm[k].to_array()[..18].to_vec();
            let numbers: Vec<f64> = DdmInput::from_numbers(state.into_iter().chain(forces))
                .expect("state and forces")
                .to_numbers();
            m::DdmInput::from_array(numbers.try_into().expect("the DDM's inputs"))
        });
        let ddm_batch = pairs(&ddm, m::ddm_batch);
        let f32_ddm = ddm.map(|s| m::DdmInput::from_array(s.to_array().map(narrow)));
        let f32_ddm_batch = m::ddm_batch_f32(&f32_ddm);
        for k in 0..4 {
            let idm_bits = |o: &m::IdmOutput<f64>| o.to_array().map(f64::to_bits);
            assert_eq!(
                bits(batch[k], idm_bits),
                bits(m::idm(&idm[k]), idm_bits),
                "idm lane {k} at {:?}",
                idm[k]
            );
            let idm_f32_bits = |o: &m::IdmOutput<f32>| o.to_array().map(|x| u64::from(x.to_bits()));
            assert_eq!(
                bits(f32_batch[k], idm_f32_bits),
                bits(m::idm_f32(&f32_idm[k]), idm_f32_bits),
                "idm_f32 lane {k}"
            );
            let ddm_bits = |o: &m::DdmOutput<f64>| o.to_array().map(f64::to_bits);
            assert_eq!(
                bits(ddm_batch[k], ddm_bits),
                bits(m::ddm(&ddm[k]), ddm_bits),
                "ddm lane {k} at {:?}",
                ddm[k]
            );
            let ddm_f32_bits = |o: &m::DdmOutput<f32>| o.to_array().map(|x| u64::from(x.to_bits()));
            assert_eq!(
                bits(f32_ddm_batch[k], ddm_f32_bits),
                bits(m::ddm_f32(&f32_ddm[k]), ddm_f32_bits),
                "ddm_f32 lane {k}"
            );
            match batch[k] {
                Ok(_) => answered += 1,
                Err(_) => refused += 1,
            }
        }
    }
    eprintln!("{answered} IDM answers and {refused} refusals agree");
    assert!(answered > CALLS && refused > CALLS / 4, "both kinds met");
}

#[test]
fn a_non_finite_number_is_refused_in_its_own_lane_only() {
    let home = m::IdmInput {
        position: m::HOME_POSITION,
        rotation: m::HOME_ROTATION,
        ..m::IdmInput::default()
    };
    // Each f64 call (lanes 0 and 1, then 2 and 3) holds a good state and a
    // bad one; the f32 call all four.
    let mut states = [home; 4];
    states[1].velocity[1] = f64::NAN;
    states[3].acceleration[0] = f64::INFINITY;
    let answers = pairs(&states, m::idm_batch);
    assert!(answers[0].is_ok() && answers[2].is_ok(), "{answers:?}");
    assert_eq!(answers[0], m::idm(&home));
    assert_eq!(answers[2], m::idm(&home));
    assert_eq!(answers[1], Err(m::Error::NonFiniteInput));
    assert_eq!(answers[3], Err(m::Error::NonFiniteInput));
    let narrowed = states.map(|s| m::IdmInput::from_array(s.to_array().map(narrow)));
    let answers = m::idm_batch_f32(&narrowed);
    assert!(answers[0].is_ok() && answers[2].is_ok(), "{answers:?}");
    assert_eq!(answers[2], m::idm_f32(&narrowed[2]));
    assert_eq!(answers[1], Err(m::Error::NonFiniteInput));
    assert_eq!(answers[3], Err(m::Error::NonFiniteInput));
}
