//! Forward-mode automatic differentiation: dual numbers `x + ẋ ε`, `ε² = 0`.
//!
//! Evaluating a function on duals gives its value and its exact directional
//! derivative (no step size, no truncation). [`Dual`] nests: a dual of duals
//! carries second derivatives.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// The arithmetic the second formulation is written over: `f64`, or a dual.
pub trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    fn constant(value: f64) -> Self;
    /// The plain number underneath (every derivative part dropped).
    fn value(self) -> f64;
    fn sqrt(self) -> Self;
    fn sin(self) -> Self;
    fn cos(self) -> Self;
    fn asin(self) -> Self;
    /// `atan2(self, x)`.
    fn atan2(self, x: Self) -> Self;
}

impl Real for f64 {
    fn constant(value: f64) -> Self {
        value
    }
    fn value(self) -> f64 {
        self
    }
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    fn sin(self) -> Self {
        f64::sin(self)
    }
    fn cos(self) -> Self {
        f64::cos(self)
    }
    fn asin(self) -> Self {
        f64::asin(self)
    }
    fn atan2(self, x: Self) -> Self {
        f64::atan2(self, x)
    }
}

/// `re + eps ε`: a number and its derivative along one direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dual<T> {
    pub re: T,
    pub eps: T,
}

impl<T: Real> Dual<T> {
    pub fn new(re: T, eps: T) -> Self {
        Dual { re, eps }
    }
}

impl<T: Real> Add for Dual<T> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Dual::new(self.re + o.re, self.eps + o.eps)
    }
}

impl<T: Real> Sub for Dual<T> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Dual::new(self.re - o.re, self.eps - o.eps)
    }
}

impl<T: Real> Mul for Dual<T> {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        Dual::new(self.re * o.re, self.re * o.eps + self.eps * o.re)
    }
}

impl<T: Real> Div for Dual<T> {
    type Output = Self;
    fn div(self, o: Self) -> Self {
        let q = self.re / o.re;
        Dual::new(q, (self.eps - q * o.eps) / o.re)
    }
}

impl<T: Real> Neg for Dual<T> {
    type Output = Self;
    fn neg(self) -> Self {
        Dual::new(-self.re, -self.eps)
    }
}

impl<T: Real> Real for Dual<T> {
    fn constant(value: f64) -> Self {
        Dual::new(T::constant(value), T::constant(0.0))
    }
    fn value(self) -> f64 {
        self.re.value()
    }
    fn sqrt(self) -> Self {
        let root = self.re.sqrt();
        Dual::new(root, self.eps / (T::constant(2.0) * root))
    }
    fn sin(self) -> Self {
        Dual::new(self.re.sin(), self.re.cos() * self.eps)
    }
    fn cos(self) -> Self {
        Dual::new(self.re.cos(), -(self.re.sin() * self.eps))
    }
    fn asin(self) -> Self {
        let one = T::constant(1.0);
        Dual::new(self.re.asin(), self.eps / (one - self.re * self.re).sqrt())
    }
    fn atan2(self, x: Self) -> Self {
        let (y, x) = (self, x);
        let r2 = x.re * x.re + y.re * y.re;
        Dual::new(y.re.atan2(x.re), (x.re * y.eps - y.re * x.eps) / r2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn d(re: f64, eps: f64) -> Dual<f64> {
        Dual::new(re, eps)
    }

    #[test]
    fn derivatives_match_calculus() {
        let x = d(0.3, 1.0);
        let close =
            |a: f64, b: f64| assert!((a - b).abs() <= 1e-15 * b.abs().max(1.0), "{a} vs {b}");
        close((x * x * x).eps, 3.0 * 0.09);
        close((Dual::constant(1.0) / x).eps, -1.0 / 0.09);
        close(x.sqrt().eps, 0.5 / 0.3f64.sqrt());
        close(x.sin().eps, 0.3f64.cos());
        close(x.cos().eps, -(0.3f64.sin()));
        close(x.asin().eps, 1.0 / (1.0 - 0.09f64).sqrt());
        // d/dx atan2(x², 1 − x) = (2x(1 − x) + x²) / ((1 − x)² + x⁴)
        let y = (x * x).atan2(Dual::constant(1.0) - x);
        close(y.eps, (2.0 * 0.3 * 0.7 + 0.09) / (0.49 + 0.0081));
    }

    #[test]
    fn nested_duals_give_second_derivatives() {
        // f(t) = sin(t²): f'' = 2 cos(t²) − 4 t² sin(t²).
        let t = 0.7;
        let x = Dual::new(d(t, 1.0), d(1.0, 0.0));
        let f = (x * x).sin();
        let expected = 2.0 * (t * t).cos() - 4.0 * t * t * (t * t).sin();
        assert!((f.eps.eps - expected).abs() < 1e-14);
    }
}
