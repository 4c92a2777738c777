//! The generated `idm_with_parameters` and `ddm_with_parameters` (opt-in
//! run-time parameters): with the file's values they are the generated
//! IDM's forces and DDM's acceleration, with another robot's base
//! parameters that robot's (the reference's, built on its own file), and
//! they refuse what `idm` and `ddm` refuse; `Parameters` are `hexgen
//! parameters`' names and values, in its order. Their `_f32` twins are
//! within `d·u·κ` of the f64 answers, the bound that
//! `generated_vs_reference.rs` derives (graph depth `d`, f32's unit
//! roundoff `u`, the state's sensitivity `κ` to a relative `u` on every
//! input, the parameters among them).

use hexgen::expand::Interpreted;
use hexgen::limits::ModelError;
use hexgen::numbers::Numbers;
use hexgen::parameters::{Base, SEED, Standard, WithParameters};
use hexgen::reference::Reference;
use hexgen::state::{DdmInput, IdmInput, WorkspaceSampler};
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
fn inputs(geometry: &Geometry, seed: u64, count: usize) -> Vec<IdmInput> {
    let mut sampler = WorkspaceSampler::new(geometry, seed);
    let home = geometry.home.position;
    (0..count)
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

/// The platform's acceleration as `[a; ρ α]`, `ρ` the platform's radius,
/// of any struct with its two fields (hexgen's, a generated module's, over
/// f64 or f32): one unit, so that one relative deviation is fair to both.
macro_rules! flat {
    ($accel:expr, $radius:expr) => {{
        let accel = &$accel;
        let linear = accel.acceleration.map(f64::from);
        let angular = accel.angular_acceleration.map(|x| f64::from(x) * $radius);
        linear.iter().chain(&angular).copied().collect::<Vec<f64>>()
    }};
}

/// The DDM's inputs at `inputs`' states, with the forces of the file's
/// IDM there (of a workspace motion), or none where it refuses.
fn ddm_inputs(geometry: &Geometry, seed: u64) -> Vec<DdmInput> {
    let reference = Reference::new(geometry.clone());
    inputs(geometry, seed, STATES)
        .into_iter()
        .map(|input| DdmInput {
            state: input.state,
            forces: reference.idm(&input).map_or([0.0; 6], |out| out.forces),
        })
        .collect()
}

/// The worst f32 error over `u κ` of one generated function on `states`,
/// each asserted within `depth · u · κ`: `f64_of` and `f32_of` are the
/// function in each precision at a state's numbers and parameters, `κ`
/// the largest relative change of its f64 answer under a relative `u` on
/// every number and parameter.
fn f32_ratio(
    name: &str,
    depth: f64,
    states: &[[f64; 24]],
    parameters: &[f64],
    f64_of: impl Fn(&[f64; 24], &[f64]) -> Vec<f64>,
    f32_of: impl Fn(&[f32; 24], &[f32]) -> Vec<f64>,
) -> f64 {
    let mut rng = ChaCha8Rng::seed_from_u64(29);
    let jitter = |x: f64, rng: &mut ChaCha8Rng| x * (1.0 + U * (2.0 * rng.random::<f64>() - 1.0));
    let narrowed: Vec<f32> = parameters.iter().map(|&x| narrow(x)).collect();
    let mut ratio = 0.0f64;
    for (k, numbers) in states.iter().enumerate() {
        let want = f64_of(numbers, parameters);
        let mut kappa = 1.0f64;
        for _ in 0..4 {
            let moved: [f64; 24] = numbers.map(|x| jitter(x, &mut rng));
            let values: Vec<f64> = parameters.iter().map(|&x| jitter(x, &mut rng)).collect();
            kappa = kappa.max(relative_deviation(&f64_of(&moved, &values), &want) / U);
        }
        let got = f32_of(&numbers.map(narrow), &narrowed);
        let error = relative_deviation(&got, &want);
        ratio = ratio.max(error / (U * kappa));
        assert!(
            error <= depth * U * kappa,
            "{name} #{k}: f32 error {error:.2e} > depth {depth} x u x κ {kappa:.1}"
        );
    }
    ratio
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
        for (k, input) in inputs(&geometry, 23, STATES).iter().enumerate() {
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

        // The DDM: the file's values give `ddm`'s acceleration, another
        // robot's its DDM's, on the same states and with the same refusals.
        let radius = hexgen::limits::platform_radius(&geometry);
        let (mut file, mut other, mut refused) = (0.0f64, 0.0f64, 0);
        for (k, input) in ddm_inputs(&geometry, 37).iter().enumerate() {
            let numbers = input.to_numbers().try_into().expect("the DDM's numbers");
            let generated = m::DdmInput::from_array(numbers);
            let folded = m::ddm(&generated);
            let with_file = m::ddm_with_parameters(&generated, &m::PARAMETERS);
            assert_eq!(folded.err(), with_file.err(), "{} #{k}: the same refusal", $name);
            let (Ok(folded), Ok(with_file)) = (folded, with_file) else {
                refused += 1;
                continue;
            };
            file = file.max(relative_deviation(&flat!(with_file, radius), &flat!(folded, radius)));
            let theirs = m::ddm_with_parameters(&generated, &theirs).expect("computable");
            let expected = robot.ddm(input).expect("the same kinematics").accel;
            other = other.max(relative_deviation(&flat!(theirs, radius), &flat!(expected, radius)));
        }
        eprintln!(
            "{}: DDM: the file's {file:.1e}, another robot's {other:.1e}; {refused} refused",
            $name
        );
        assert!(file <= TOL && other <= TOL, "{} DDM: {file:.1e} {other:.1e}", $name);
        // Base parameters no robot can have (the file's, negated: a negative
        // definite mass matrix) are refused by `ddm`'s own check.
        // So do the engines with them (`eval --parameters`, either engine).
        let negated = m::Parameters { values: m::PARAMETERS.values.map(|x| -x) };
        let engines = [
            WithParameters::new(&geometry, base.clone(), &negated.values),
            WithParameters::on(
                Box::new(Interpreted::new(geometry.clone())),
                &geometry,
                base.clone(),
                &negated.values,
            ),
        ];
        for (k, input) in ddm_inputs(&geometry, 47).iter().take(100).enumerate() {
            let numbers = input.to_numbers().try_into().expect("the DDM's numbers");
            let generated = m::DdmInput::from_array(numbers);
            if m::ddm(&generated).is_ok() {
                assert_eq!(
                    m::ddm_with_parameters(&generated, &negated).err(),
                    Some(m::Error::MassMatrixSingular),
                    "{}: negated parameters",
                    $name
                );
                // The interpreted regressor is slow: every tenth state.
                for engine in &engines[..if k % 10 == 0 { 2 } else { 1 }] {
                    assert_eq!(
                        engine.ddm(input).err(),
                        Some(ModelError::MassMatrixSingular),
                        "{}: an engine with negated parameters",
                        $name
                    );
                }
            }
        }
        assert!(refused > 0 && refused < STATES / 2, "{} DDM: {refused} refusals", $name);

        // f32: within depth · u · κ of the f64 answers on workspace states.
        let values = m::PARAMETERS.values.to_vec();
        let parameters = |p: &[f64]| m::Parameters { values: p.try_into().expect("B values") };
        let parameters_f32 = |p: &[f32]| m::Parameters { values: p.try_into().expect("B values") };
        let mut sampler = WorkspaceSampler::new(&geometry, 31);
        let states: Vec<[f64; 24]> = (0..STATES / 4)
            .map(|_| sampler.idm_input().to_numbers().try_into().expect("24"))
            .collect();
        let graph = hexgen::expand::idm_with_parameters(&geometry, &base, Rules::all());
        let ratio = f32_ratio(
            concat!($name, " idm"),
            depth(&graph.dag) as f64,
            &states,
            &values,
            |x, p| m::idm_with_parameters(&m::IdmInput::from_array(*x), &parameters(p))
                .expect("a workspace state").to_vec(),
            |x, p| m::idm_with_parameters_f32(&m::IdmInput::from_array(*x), &parameters_f32(p))
                .expect("f32 computes a workspace state").map(f64::from).to_vec(),
        );
        eprintln!("{}: idm f32 error / (u κ) at most {ratio:.1} (bound: depth {})", $name, depth(&graph.dag));
        let reference = Reference::new(geometry.clone());
        let states: Vec<[f64; 24]> = (0..STATES / 4)
            .map(|_| {
                let input = sampler.idm_input();
                let forces = reference.idm(&input).expect("a workspace state").forces;
                DdmInput { state: input.state, forces }.to_numbers().try_into().expect("24")
            })
            .collect();
        let graph = hexgen::expand::ddm_with_parameters(&geometry, &base, Rules::all());
        let ratio = f32_ratio(
            concat!($name, " ddm"),
            depth(&graph.dag) as f64,
            &states,
            &values,
            |x, p| flat!(m::ddm_with_parameters(&m::DdmInput::from_array(*x), &parameters(p))
                .expect("a workspace state"), radius),
            |x, p| flat!(m::ddm_with_parameters_f32(&m::DdmInput::from_array(*x), &parameters_f32(p))
                .expect("f32 computes a workspace state"), radius),
        );
        eprintln!("{}: ddm f32 error / (u κ) at most {ratio:.1} (bound: depth {})", $name, depth(&graph.dag));
    }};
}

#[test]
fn run_time_parameters_give_the_robot_s_models_and_their_refusals() {
    check_module!("sample", hexgen_generated::sample);
    check_module!("asymmetric", hexgen_generated::asymmetric);
    check_module!("rotary", hexgen_generated::rotary);
    check_module!("hexaglide", hexgen_generated::hexaglide);
}

/// The generated base regressor (opt-in `regressor`): column `k` is the
/// reference's regressor's column of the standard parameter base
/// parameter `k` is named after (`Base::reduce`, written independently),
/// to 1e-10 of the column's size over 300 states; with the file's values
/// it gives `idm`'s forces to 1e-10 relative, and refuses what `idm`
/// refuses, on 10,000 states; its `_f32` twin's forces are within `d·u·κ`.
macro_rules! check_regressor {
    ($name:literal, $module:ident) => {{
        use hexgen_generated::regressor::$module as m;
        let geometry = example($name);
        let base = Base::of(&geometry, SEED).expect("base parameters");
        assert_eq!(m::PARAMETER_NAMES.to_vec(), base.names(&geometry), $name);
        let reference = Reference::new(geometry.clone());
        let mut sampler = WorkspaceSampler::new(&geometry, 41);
        let (mut size, mut deviation) = (vec![0.0f64; base.len()], vec![0.0f64; base.len()]);
        for _ in 0..300 {
            let input = sampler.idm_input();
            let numbers = input.to_numbers().try_into().expect("the IDM's numbers");
            let got = m::regressor(&m::IdmInput::from_array(numbers)).expect("a workspace state");
            let expected = base.reduce(&reference.regressor(&input).expect("the same state"));
            for (k, column) in got.iter().enumerate() {
                for (i, x) in column.iter().enumerate() {
                    size[k] = size[k].max(expected[(i, k)].abs());
                    deviation[k] = deviation[k].max((x - expected[(i, k)]).abs());
                }
            }
        }
        let worst = (0..base.len()).fold(0.0f64, |m, k| m.max(deviation[k] / size[k]));
        let (mut forces, mut refused) = (0.0f64, 0);
        for (k, input) in inputs(&geometry, 43, 10 * STATES).iter().enumerate() {
            let numbers = input.to_numbers().try_into().expect("the IDM's numbers");
            let input = m::IdmInput::from_array(numbers);
            let (idm, w) = (m::idm(&input), m::regressor(&input));
            assert_eq!(
                idm.as_ref().err(),
                w.as_ref().err(),
                "{} #{k}: the same refusal",
                $name
            );
            let (Ok(idm), Ok(w)) = (idm, w) else {
                refused += 1;
                continue;
            };
            let product: Vec<f64> = (0..6)
                .map(|i| {
                    w.iter()
                        .zip(m::PARAMETERS.values)
                        .map(|(c, x)| c[i] * x)
                        .sum()
                })
                .collect();
            forces = forces.max(relative_deviation(&product, &idm.forces));
        }
        eprintln!(
            "{}: regressor columns {worst:.1e}, W_b χ_b {forces:.1e}; {refused} refused",
            $name
        );
        assert!(
            worst <= TOL && forces <= TOL,
            "{}: {worst:.1e} {forces:.1e}",
            $name
        );
        assert!(
            refused > 0 && refused < 5 * STATES,
            "{}: {refused} refusals",
            $name
        );

        let graph = hexgen::expand::base_regressor(&geometry, &base, Rules::all());
        let states: Vec<[f64; 24]> = (0..STATES / 4)
            .map(|_| sampler.idm_input().to_numbers().try_into().expect("24"))
            .collect();
        let ratio = f32_ratio(
            concat!($name, " regressor"),
            depth(&graph.dag) as f64,
            &states,
            &m::PARAMETERS.values,
            |x, p| {
                let w = m::regressor(&m::IdmInput::from_array(*x)).expect("a workspace state");
                (0..6)
                    .map(|i| w.iter().zip(p).map(|(c, x)| c[i] * x).sum())
                    .collect()
            },
            |x, p| {
                let w = m::regressor_f32(&m::IdmInput::from_array(*x))
                    .expect("f32 computes a workspace state");
                let sum = |i: usize| w.iter().zip(p).map(|(c, x)| c[i] * x).sum::<f32>();
                (0..6).map(|i| f64::from(sum(i))).collect()
            },
        );
        eprintln!(
            "{}: regressor f32 error / (u κ) at most {ratio:.1} (bound: depth {})",
            $name,
            depth(&graph.dag)
        );
    }};
}

#[test]
fn the_generated_regressor_is_the_reference_s() {
    check_regressor!("sample", sample);
    check_regressor!("rotary", rotary);
}
