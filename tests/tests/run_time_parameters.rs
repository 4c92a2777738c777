//! The generated `idm_with_parameters` (opt-in run-time parameters): with
//! the file's values it is the generated IDM's forces, with another
//! robot's base parameters that robot's forces (the reference's, built on
//! its own file), and it refuses what `idm` refuses; its `Parameters` are
//! `hexgen parameters`' names and values, in its order. Its `_f32` twin
//! is within `d·u·κ` of the f64 forces, the bound that
//! `generated_vs_reference.rs` derives (graph depth `d`, f32's unit
//! roundoff `u`, the state's sensitivity `κ` to a relative `u` on every
//! input, the parameters among them).

use hexgen::numbers::Numbers;
use hexgen::parameters::{Base, SEED, Standard};
use hexgen::reference::Reference;
use hexgen::state::{IdmInput, WorkspaceSampler};
use hexgen::symbolic::Rules;
use hexgen::{Engine, Geometry};
use hexgen_tests::{depth, example, other_robot, relative_deviation};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

const STATES: usize = 1000;
/// Two f64 computations of the same forces by different formulas.
const TOL: f64 = 1e-10;

/// States of the workspace box and of one six times its size around home,
/// where legs leave their strokes and the models refuse.
fn inputs(geometry: &Geometry, seed: u64) -> Vec<IdmInput> {
    let mut sampler = WorkspaceSampler::new(geometry, seed);
    let home = geometry.home.position;
    (0..STATES)
        .map(|k| {
            let mut input = sampler.idm_input();
            if k % 4 == 3 {
                for (p, h) in input.state.position.iter_mut().zip(home) {
                    *p = h + 6.0 * (*p - h);
                }
            }
            input
        })
        .collect()
}

/// f32's unit roundoff.
const U: f64 = f32::EPSILON as f64 / 2.0;

/// Rounds to the nearest `f32`: the point of the f32 functions.
#[allow(clippy::cast_possible_truncation)]
fn narrow(x: f64) -> f32 {
    x as f32
}

macro_rules! check_module {
    ($name:literal, $($module:ident)::+) => {{
        use $($module)::+ as m;
        let geometry = example($name);
        let base = Base::of(&geometry, SEED).expect("base parameters");
        // The struct is hexgen parameters' list, value for value.
        assert_eq!(m::PARAMETER_NAMES.to_vec(), base.names(&geometry), $name);
        assert_eq!(m::PARAMETERS.values.to_vec(), base.values(&Standard::of(&geometry)));
        let truth = other_robot(&geometry);
        let theirs = m::Parameters {
            values: base
                .values(&Standard::of(&truth))
                .try_into()
                .expect("one value per base parameter"),
        };
        let robot = Reference::new(truth);
        let (mut file, mut other, mut refused) = (0.0f64, 0.0f64, 0);
        for (k, input) in inputs(&geometry, 23).iter().enumerate() {
            let numbers = input.to_numbers().try_into().expect("the IDM's numbers");
            let generated = m::IdmInput::from_array(numbers);
            let folded = m::idm(&generated);
            let with_file = m::idm_with_parameters(&generated, &m::PARAMETERS);
            assert_eq!(folded.err(), with_file.err(), "{} #{k}: the same refusal", $name);
            let (Ok(folded), Ok(with_file)) = (folded, with_file) else {
                refused += 1;
                continue;
            };
            file = file.max(relative_deviation(&with_file, &folded.forces));
            let with_theirs = m::idm_with_parameters(&generated, &theirs).expect("computable");
            let expected = robot.idm(input).expect("the same kinematics").forces;
            other = other.max(relative_deviation(&with_theirs, &expected));
        }
        eprintln!(
            "{}: the file's {file:.1e}, another robot's {other:.1e}; {refused} refused",
            $name
        );
        assert!(file <= TOL && other <= TOL, "{}: {file:.1e} {other:.1e}", $name);
        assert!(refused > 0 && refused < STATES / 2, "{}: {refused} refusals", $name);

        // f32: within depth · u · κ of the f64 forces on workspace states.
        let graph = hexgen::expand::idm_with_parameters(&geometry, &base, Rules::all());
        let d = depth(&graph.dag) as f64;
        let mut rng = ChaCha8Rng::seed_from_u64(29);
        let mut sampler = WorkspaceSampler::new(&geometry, 31);
        let mut ratio = 0.0f64;
        let jitter = |x: f64, rng: &mut ChaCha8Rng| x * (1.0 + U * (2.0 * rng.random::<f64>() - 1.0));
        for k in 0..STATES / 4 {
            let numbers: [f64; 24] = sampler.idm_input().to_numbers().try_into().expect("24");
            let want = m::idm_with_parameters(&m::IdmInput::from_array(numbers), &m::PARAMETERS)
                .expect("a workspace state");
            let mut kappa = 1.0f64;
            for _ in 0..4 {
                let input = m::IdmInput::from_array(numbers.map(|x| jitter(x, &mut rng)));
                let parameters = m::Parameters { values: m::PARAMETERS.values.map(|x| jitter(x, &mut rng)) };
                let moved = m::idm_with_parameters(&input, &parameters).expect("a perturbed state");
                kappa = kappa.max(relative_deviation(&moved, &want) / U);
            }
            let got = m::idm_with_parameters_f32(
                &m::IdmInput::from_array(numbers.map(narrow)),
                &m::PARAMETERS_F32,
            )
            .unwrap_or_else(|e| panic!("{} #{k}: f32 refuses: {e:?}", $name));
            let error = relative_deviation(&got.map(f64::from), &want);
            ratio = ratio.max(error / (U * kappa));
            assert!(
                error <= d * U * kappa,
                "{} #{k}: f32 error {error:.2e} > depth {d} x u x κ {kappa:.1}",
                $name
            );
        }
        eprintln!("{}: f32 error / (u κ) at most {ratio:.1} (bound: depth {d})", $name);
    }};
}

#[test]
fn run_time_parameters_give_the_robot_s_forces_and_the_idm_s_refusals() {
    check_module!("sample", hexgen_generated::sample);
    check_module!("asymmetric", hexgen_generated::asymmetric);
    check_module!("rotary", hexgen_generated::rotary);
    check_module!("hexaglide", hexgen_generated::hexaglide);
}
