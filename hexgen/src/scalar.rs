//! The arithmetic the models are written over: `f64` to run them, a graph
//! node handle ([`crate::symbolic::Expr`]) to expand them symbolically.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// A number the Khalil-Guegan equations can be written in. Implemented by
/// `f64` (run the model directly) and by `symbolic::Expr` (build its graph).
/// It lives at the crate root because both `model` and `symbolic` build on
/// it and neither may import the other.
///
/// `constant` takes no context: an implementation for graph nodes keeps
/// constants free-standing until they meet a node, and folds them.
pub trait Scalar:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    fn constant(value: f64) -> Self;
    fn sqrt(self) -> Self;
    /// −1, 0 or +1, with `sign(0) = 0` (Coulomb friction).
    fn sign(self) -> Self;
    fn abs(self) -> Self;
    /// `|self|` with the sign of `sign` (as `f64::copysign`: `+` for `+0`).
    fn copysign(self, sign: Self) -> Self;
    fn min(self, other: Self) -> Self;
    fn max(self, other: Self) -> Self;
    /// `atan2(self, x)`.
    fn atan2(self, x: Self) -> Self;
    fn asin(self) -> Self;
    /// Rotary legs' crank angles and the rotation updates of the forward
    /// kinematics need them.
    fn sin(self) -> Self;
    fn cos(self) -> Self;
}

impl Scalar for f64 {
    fn constant(value: f64) -> Self {
        value
    }
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    fn sign(self) -> Self {
        if self > 0.0 {
            1.0
        } else if self < 0.0 {
            -1.0
        } else {
            0.0
        }
    }
    fn abs(self) -> Self {
        f64::abs(self)
    }
    fn copysign(self, sign: Self) -> Self {
        f64::copysign(self, sign)
    }
    fn min(self, other: Self) -> Self {
        f64::min(self, other)
    }
    fn max(self, other: Self) -> Self {
        f64::max(self, other)
    }
    fn atan2(self, x: Self) -> Self {
        f64::atan2(self, x)
    }
    fn asin(self) -> Self {
        f64::asin(self)
    }
    fn sin(self) -> Self {
        f64::sin(self)
    }
    fn cos(self) -> Self {
        f64::cos(self)
    }
}
