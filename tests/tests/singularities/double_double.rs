//! Double-double numbers (about 106 bits): the models' ground truth near a singularity.
//!
//! The model of `hexgen::model` is written over [`Scalar`]; run over
//! [`DoubleDouble`] it computes the same equations with a unit roundoff of
//! about 1e-32, so near a singularity, where an f64 engine loses
//! `log10(κ)` digits, its answer is still exact to f64 precision and the
//! f64 engines' error can be measured against it.
//!
//! The arithmetic is Dekker's and Knuth's error-free transformations (with
//! `mul_add` for the product). `atan2` and `asin` are only as accurate as
//! f64 (they serve the joint angles, outputs that nothing else depends on),
//! but `asin` is taken as `atan2(x, √(1 − x²))` so that it keeps full f64
//! accuracy next to ±1, where the f64 engines' `asin` loses digits.

use std::cmp::Ordering;
use std::ops::{Add, Div, Mul, Neg, Sub};

use hexgen::model::Scalar;

/// `hi + lo` with `|lo| ≤ ulp(hi) / 2`.
#[derive(Clone, Copy, Debug, Default)]
pub struct DoubleDouble {
    pub hi: f64,
    pub lo: f64,
}

/// `a + b = s + e` exactly.
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// `a + b = s + e` exactly, for `|a| ≥ |b|`.
fn quick_two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    (s, b - (s - a))
}

/// `a b = p + e` exactly.
fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    (p, a.mul_add(b, -p))
}

impl DoubleDouble {
    fn new((hi, lo): (f64, f64)) -> Self {
        DoubleDouble { hi, lo }
    }

    /// The nearest f64.
    pub fn to_f64(self) -> f64 {
        self.hi + self.lo
    }
}

impl From<f64> for DoubleDouble {
    fn from(hi: f64) -> Self {
        DoubleDouble { hi, lo: 0.0 }
    }
}

impl PartialEq for DoubleDouble {
    fn eq(&self, other: &Self) -> bool {
        self.hi == other.hi && self.lo == other.lo
    }
}

impl PartialOrd for DoubleDouble {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        match self.hi.partial_cmp(&other.hi)? {
            Ordering::Equal => self.lo.partial_cmp(&other.lo),
            unequal => Some(unequal),
        }
    }
}

impl Add for DoubleDouble {
    type Output = Self;
    fn add(self, b: Self) -> Self {
        let (s, e) = two_sum(self.hi, b.hi);
        let (t, f) = two_sum(self.lo, b.lo);
        let (s, e) = quick_two_sum(s, e + t);
        DoubleDouble::new(quick_two_sum(s, e + f))
    }
}

impl Neg for DoubleDouble {
    type Output = Self;
    fn neg(self) -> Self {
        DoubleDouble {
            hi: -self.hi,
            lo: -self.lo,
        }
    }
}

impl Sub for DoubleDouble {
    type Output = Self;
    fn sub(self, b: Self) -> Self {
        self + -b
    }
}

impl Mul for DoubleDouble {
    type Output = Self;
    fn mul(self, b: Self) -> Self {
        let (p, e) = two_prod(self.hi, b.hi);
        let e = e + (self.hi * b.lo + self.lo * b.hi);
        DoubleDouble::new(quick_two_sum(p, e))
    }
}

impl Div for DoubleDouble {
    type Output = Self;
    fn div(self, b: Self) -> Self {
        let q1 = self.hi / b.hi;
        let r = self - b * q1.into();
        let q2 = r.hi / b.hi;
        let r = r - b * q2.into();
        let q3 = r.hi / b.hi;
        DoubleDouble::new(quick_two_sum(q1, q2)) + q3.into()
    }
}

impl Scalar for DoubleDouble {
    fn constant(value: f64) -> Self {
        value.into()
    }

    fn sqrt(self) -> Self {
        if self.hi <= 0.0 {
            return f64::sqrt(self.hi).into(); // 0, or NaN below 0
        }
        // One Newton step from the f64 root doubles its 53 bits.
        let root: Self = self.hi.sqrt().into();
        root + ((self - root * root) / (root + root))
    }

    fn sign(self) -> Self {
        self.hi.sign().into()
    }

    fn abs(self) -> Self {
        if self.hi < 0.0 { -self } else { self }
    }

    fn copysign(self, sign: Self) -> Self {
        let magnitude = self.abs();
        if sign.hi.is_sign_negative() {
            -magnitude
        } else {
            magnitude
        }
    }

    fn min(self, other: Self) -> Self {
        if other < self { other } else { self }
    }

    fn max(self, other: Self) -> Self {
        if other > self { other } else { self }
    }

    fn atan2(self, x: Self) -> Self {
        self.to_f64().atan2(x.to_f64()).into()
    }

    fn asin(self) -> Self {
        let one = Self::from(1.0);
        let cosine = ((one - self) * (one + self)).sqrt();
        self.atan2(cosine)
    }

    // The walks' legs have no trigonometry in their dynamics: f64 accuracy
    // is as good as atan2's above.
    fn sin(self) -> Self {
        self.to_f64().sin().into()
    }

    fn cos(self) -> Self {
        self.to_f64().cos().into()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arithmetic_keeps_the_bits_f64_loses() {
        let third = DoubleDouble::from(1.0) / DoubleDouble::from(3.0);
        let back = third * DoubleDouble::from(3.0) - DoubleDouble::from(1.0);
        assert!(back.to_f64().abs() < 1e-31, "{back:?}");
        let two = DoubleDouble::from(2.0);
        let root = two.sqrt();
        assert!((root * root - two).to_f64().abs() < 1e-31);
        // (1 + 2⁻⁶⁰) − 1: f64 gives 0.
        let tiny = (DoubleDouble::from(1.0) + DoubleDouble::from(2f64.powi(-60))) - 1.0.into();
        assert_eq!(tiny.to_f64(), 2f64.powi(-60));
    }
}
