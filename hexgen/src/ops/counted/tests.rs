use nalgebra::{ComplexField, Matrix3, Matrix6, RealField, Vector3, Vector6};
use num_traits::{One, Zero};

use super::{Counted, Tally, count};

fn counted<const N: usize>(values: [f64; N]) -> [Counted; N] {
    values.map(Counted::new)
}

#[test]
fn a_matrix_vector_product_is_nine_products_and_six_sums() {
    let m = Matrix3::from_row_slice(&counted([1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.5]));
    let v = Vector3::from(counted([0.5, -1.0, 2.0]));
    let (product, tally) = count(|| m * v);
    let expected = Tally {
        multiplications: 9,
        additions: 6,
        // nalgebra's gemv multiplies by alpha = 1 (9 times) and by beta = 1
        // (6 times), and tests a constant beta for zero per column (3 times):
        // a compiler removes those.
        folded: 18,
        ..Tally::default()
    };
    assert_eq!(tally, expected);
    assert_eq!(tally.operations(), 15);
    let exact = Matrix3::from_fn(|i, j| m[(i, j)].value()) * Vector3::new(0.5, -1.0, 2.0);
    assert_eq!(product.map(Counted::value), exact);
}

#[test]
fn a_norm_is_three_products_two_sums_a_sum_from_zero_and_a_root() {
    let v = Vector3::from(counted([3.0, 4.0, 12.0]));
    let (norm, tally) = count(|| v.norm());
    assert_eq!(norm.value(), 13.0);
    let expected = Tally {
        multiplications: 3,
        // nalgebra's norm_squared adds the dot product to a zero.
        additions: 3,
        zero_additions: 1,
        square_roots: 1,
        ..Tally::default()
    };
    assert_eq!(tally, expected);
}

#[test]
fn only_exact_identities_and_constants_are_folded() {
    let x = Counted::new(2.5);
    let (one, zero) = (Counted::one(), Counted::zero());
    let (_, tally) = count(|| {
        let _ = x * one + (-zero); // folded twice: x·1, x + (−0)
        let _ = one * (-one); // constants: folded
        let _ = x * -one; // one negation
        let _ = x * zero; // kept: NaN·0 is not 0
        let _ = x + zero; // kept (a zero addition): −0 + 0 is not −0
        let _ = x - zero; // folded
        let _ = x / one; // folded
    });
    let expected = Tally {
        multiplications: 1,
        additions: 1,
        zero_additions: 1,
        negations: 1,
        // x·1, the constant −0, x + (−0), the constant −1, 1·(−1), the
        // constant −1 again, x − 0, x / 1.
        folded: 8,
        ..Tally::default()
    };
    assert_eq!(tally, expected);
}

#[test]
fn every_kind_lands_in_its_own_column() {
    let (x, y) = (Counted::new(0.3), Counted::new(-0.7));
    let ((), tally) = count(|| {
        let _ = x / y;
        let _ = x.sqrt();
        let _ = x.atan2(y);
        let _ = ComplexField::abs(x);
        let _ = x < y;
        let _ = -x;
    });
    let expected = Tally {
        divisions: 1,
        square_roots: 1,
        calls: 2,
        comparisons: 1,
        negations: 1,
        ..Tally::default()
    };
    assert_eq!(tally, expected);
}

#[test]
fn a_factorization_over_counted_answers_as_over_f64() {
    let a =
        Matrix6::from_fn(|i, j| 1.0 / (1.0 + i as f64 + j as f64) + if i == j { 2.0 } else { 0.0 });
    let b = Vector6::from_fn(|i, _| (i as f64).sin());
    let over_f64 = a.lu().solve(&b).expect("regular");
    let (over_counted, tally) = count(|| {
        a.map(Counted::new)
            .lu()
            .solve(&b.map(Counted::new))
            .expect("regular")
    });
    assert_eq!(over_counted.map(Counted::value), over_f64);
    // An LU solve of a 6x6 system divides at least once per row.
    assert!(tally.divisions >= 6, "{tally:?}");
    assert!(tally.multiplications > 36, "{tally:?}");
}

#[test]
fn nested_counts_add_up_into_the_outer_one() {
    let x = Counted::new(1.5);
    let ((), outer) = count(|| {
        let _ = x * x;
        let ((), inner) = count(|| {
            let _ = x + x;
        });
        assert_eq!(inner.additions, 1);
        assert_eq!(inner.multiplications, 0);
    });
    assert_eq!((outer.multiplications, outer.additions), (1, 1));
}
