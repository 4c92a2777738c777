//! The dynamic parameters: the reference's regressor against its IDM, the
//! base parameters (their number is the rank, the same from two state
//! sets), and identification from measured forces.

use hexgen::Engine;
use hexgen::parameters::{self, Base, Standard};
use hexgen::reference::Reference;
use hexgen::state::WorkspaceSampler;
use hexgen_tests::{example, relative_deviation};
use nalgebra::DMatrix;

const EXAMPLES: [&str; 2] = ["sample", "asymmetric"];

/// `W χ_file` is the reference IDM's forces on 10,000 random workspace
/// states of every example geometry, to 1e-10 relative; so is `W_b χ_b`.
#[test]
fn the_regressor_times_the_file_s_parameters_is_the_idm() {
    for name in EXAMPLES {
        let geometry = example(name);
        let reference = Reference::new(geometry.clone());
        let chi = nalgebra::DVector::from_row_slice(&Standard::of(&geometry).values());
        let base = Base::of(&geometry, 1).expect("base parameters");
        let chi_b = nalgebra::DVector::from_vec(base.values(&Standard::of(&geometry)));
        let mut sampler = WorkspaceSampler::new(&geometry, 7);
        let mut worst = [0.0f64; 2];
        for _ in 0..10_000 {
            let input = sampler.idm_input();
            let idm = reference.idm(&input).expect("a workspace state").forces;
            let w = reference.regressor(&input).expect("the same state");
            let standard = &w * &chi;
            let reduced = base.reduce(&w) * &chi_b;
            worst[0] = worst[0].max(relative_deviation(standard.as_slice(), &idm));
            worst[1] = worst[1].max(relative_deviation(reduced.as_slice(), &idm));
        }
        assert!(worst[0] <= 1e-10 && worst[1] <= 1e-10, "{name}: {worst:?}");
    }
}

/// The singular values of `w` with its columns scaled to unit norm (zero
/// columns left out), largest first.
fn scaled_singular_values(w: &DMatrix<f64>) -> Vec<f64> {
    let columns: Vec<_> = w
        .column_iter()
        .filter(|c| c.norm() > 0.0)
        .map(|c| c.normalize())
        .collect();
    let scaled = DMatrix::from_columns(&columns);
    let mut values: Vec<f64> = scaled.singular_values().iter().copied().collect();
    values.sort_by(|a, b| b.total_cmp(a));
    values
}

/// The number of base parameters is the rank of the stacked regressor (by
/// SVD, not the QR that chose them): `W_b` has full column rank, and `W`
/// has no more; two independent state sets give the same parameters, the
/// same combinations to 1e-9; and a parameter the file sets to zero (the
/// sample has no friction) is still one.
#[test]
fn base_parameters_are_the_rank_and_do_not_depend_on_the_states() {
    let names = parameters::names();
    for name in EXAMPLES {
        let geometry = example(name);
        let base = Base::of(&geometry, 1).expect("base parameters");
        let again = Base::of(&geometry, 2).expect("base parameters");
        assert_eq!(base.columns(), again.columns(), "{name}");
        assert_eq!(base.no_effect, again.no_effect, "{name}");
        for (a, b) in base.combinations.iter().zip(&again.combinations) {
            let terms = |c: &Vec<(usize, f64)>| c.iter().map(|t| t.0).collect::<Vec<_>>();
            assert_eq!(terms(a), terms(b), "{name}");
            for (x, y) in a.iter().zip(b) {
                assert!(
                    (x.1 - y.1).abs() <= 1e-9 * x.1.abs().max(1.0),
                    "{name}: {a:?} {b:?}"
                );
            }
        }
        // A third, fresh set of states: the rank by SVD.
        let w = parameters::stacked_regressor(&geometry, 3, parameters::STATES).expect("states");
        let all = scaled_singular_values(&w);
        let reduced = scaled_singular_values(&base.reduce(&w));
        let tolerance = parameters::RANK_TOLERANCE * all[0];
        let rank = all.iter().filter(|&&s| s > tolerance).count();
        assert_eq!(rank, base.len(), "{name}: rank {rank}");
        assert_eq!(reduced.len(), base.len());
        let smallest = reduced[reduced.len() - 1];
        assert!(
            smallest > 1e3 * tolerance,
            "{name}: W_b is nearly singular ({smallest:e})"
        );
        for leg in 1..=6 {
            for friction in parameters::LEG_PARAMETERS {
                let wanted = format!("leg{leg}.{friction}");
                let column = names.iter().position(|n| *n == wanted).expect("a name");
                assert!(
                    base.columns().contains(&column),
                    "{name}: {wanted} is a base parameter"
                );
            }
        }
    }
}

/// The groupings mechanics predicts: a rod's mass sits at its origin, the
/// S joint's centre, which moves with the platform, so it joins the
/// platform's mass (and, times `b`, its first moment); rod and cylinder
/// turn together, so their inertias about the U joint's axes add; a
/// cylinder turns about the fixed `A`, so its mass alone does nothing.
#[test]
fn base_parameters_group_as_mechanics_says() {
    for name in EXAMPLES {
        let geometry = example(name);
        let base = Base::of(&geometry, 1).expect("base parameters");
        let names = base.names();
        let has = |text: &str| {
            assert!(
                names.iter().any(|n| n == text),
                "{name}: no {text}\n{names:#?}"
            )
        };
        has(
            "platform.M + leg1.rod.M + leg2.rod.M + leg3.rod.M + leg4.rod.M + leg5.rod.M + leg6.rod.M",
        );
        for leg in 1..=6 {
            for p in ["XX", "XY", "XZ", "YY", "YZ", "ZZ"] {
                has(&format!("leg{leg}.cylinder.{p} + leg{leg}.rod.{p}"));
            }
        }
        let standard = parameters::names();
        let no_effect: Vec<&str> = base
            .no_effect
            .iter()
            .map(|&j| standard[j].as_str())
            .collect();
        let cylinders: Vec<String> = (1..=6).map(|leg| format!("leg{leg}.cylinder.M")).collect();
        assert_eq!(no_effect, cylinders, "{name}");
        // platform.MX's combination: each rod's mass times its b_x.
        let mx = &base.combinations[6];
        assert_eq!(standard[mx[0].0], "platform.MX");
        for (leg, spec) in geometry.legs.iter().enumerate() {
            let rod_m = standard
                .iter()
                .position(|n| *n == format!("leg{}.rod.M", leg + 1));
            let coefficient = mx.iter().find(|t| Some(t.0) == rod_m).map_or(0.0, |t| t.1);
            assert!(
                (coefficient - spec.platform[0]).abs() < 1e-9,
                "{name} leg {leg}: {coefficient}"
            );
        }
    }
}
