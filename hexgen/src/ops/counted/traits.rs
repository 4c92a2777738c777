//! The traits nalgebra asks of a scalar, for [`Counted`]: num-traits,
//! approx, simba's `SimdValue`/`SubsetOf`, `ComplexField` and `RealField`,
//! each delegating to f64 and counting what it does.

use approx::{AbsDiffEq, RelativeEq, UlpsEq};
use nalgebra::{ComplexField, Field, RealField, SimdValue};
use num_traits::{FromPrimitive, Num, One, Signed, Zero};
use simba::scalar::SubsetOf;

use super::{Counted, Op, record};

impl Zero for Counted {
    fn zero() -> Self {
        Counted::constant(0.0)
    }

    fn is_zero(&self) -> bool {
        *self == Counted::zero()
    }
}

impl One for Counted {
    fn one() -> Self {
        Counted::constant(1.0)
    }
}

impl Num for Counted {
    type FromStrRadixErr = <f64 as Num>::FromStrRadixErr;

    fn from_str_radix(src: &str, radix: u32) -> Result<Self, Self::FromStrRadixErr> {
        f64::from_str_radix(src, radix).map(Counted::new)
    }
}

impl Signed for Counted {
    fn abs(&self) -> Self {
        self.unary(Op::Call, f64::abs)
    }

    fn abs_sub(&self, other: &Self) -> Self {
        self.binary(*other, Op::Call, |a, b| (a - b).max(0.0))
    }

    fn signum(&self) -> Self {
        self.unary(Op::Call, f64::signum)
    }

    fn is_positive(&self) -> bool {
        *self > Counted::zero()
    }

    fn is_negative(&self) -> bool {
        *self < Counted::zero()
    }
}

impl FromPrimitive for Counted {
    fn from_i64(n: i64) -> Option<Self> {
        Some(Counted::new(n as f64))
    }

    fn from_u64(n: u64) -> Option<Self> {
        Some(Counted::new(n as f64))
    }

    fn from_f64(n: f64) -> Option<Self> {
        Some(Counted::new(n))
    }
}

impl AbsDiffEq for Counted {
    type Epsilon = Counted;

    fn default_epsilon() -> Self {
        Counted::constant(f64::default_epsilon())
    }

    fn abs_diff_eq(&self, other: &Self, epsilon: Self) -> bool {
        record(Op::Cmp);
        self.value.abs_diff_eq(&other.value, epsilon.value)
    }
}

impl RelativeEq for Counted {
    fn default_max_relative() -> Self {
        Counted::constant(f64::default_max_relative())
    }

    fn relative_eq(&self, other: &Self, epsilon: Self, max_relative: Self) -> bool {
        record(Op::Cmp);
        self.value
            .relative_eq(&other.value, epsilon.value, max_relative.value)
    }
}

impl UlpsEq for Counted {
    fn default_max_ulps() -> u32 {
        f64::default_max_ulps()
    }

    fn ulps_eq(&self, other: &Self, epsilon: Self, max_ulps: u32) -> bool {
        record(Op::Cmp);
        self.value.ulps_eq(&other.value, epsilon.value, max_ulps)
    }
}

/// A scalar: one lane.
impl SimdValue for Counted {
    const LANES: usize = 1;
    type Element = Counted;
    type SimdBool = bool;

    fn splat(val: Counted) -> Self {
        val
    }

    fn extract(&self, _: usize) -> Counted {
        *self
    }

    unsafe fn extract_unchecked(&self, _: usize) -> Counted {
        *self
    }

    fn replace(&mut self, _: usize, val: Counted) {
        *self = val;
    }

    unsafe fn replace_unchecked(&mut self, _: usize, val: Counted) {
        *self = val;
    }

    fn select(self, cond: bool, other: Self) -> Self {
        if cond { self } else { other }
    }
}

impl Field for Counted {}

impl SubsetOf<Counted> for Counted {
    fn to_superset(&self) -> Counted {
        *self
    }

    fn from_superset_unchecked(element: &Counted) -> Self {
        *element
    }

    fn is_in_subset(_: &Counted) -> bool {
        true
    }
}

/// Converting a number in is not an operation; it makes a run-time number.
macro_rules! float_subset {
    ($($float:ty),*) => {$(
        impl SubsetOf<Counted> for $float {
            fn to_superset(&self) -> Counted {
                Counted::new(f64::from(*self))
            }

            fn from_superset_unchecked(element: &Counted) -> Self {
                element.value as $float
            }

            fn is_in_subset(_: &Counted) -> bool {
                true
            }
        }
    )*};
}

float_subset!(f32, f64);

/// `fn name(self) -> Self`, counted as one `op`.
macro_rules! unary {
    ($op:ident: $($name:ident),* $(,)?) => {$(
        fn $name(self) -> Self {
            self.unary(Op::$op, f64::$name)
        }
    )*};
}

/// `fn name() -> Self` for f64's constants.
macro_rules! constants {
    ($($name:ident = $value:expr),* $(,)?) => {$(
        fn $name() -> Self {
            Counted::constant($value)
        }
    )*};
}

impl ComplexField for Counted {
    type RealField = Counted;

    fn from_real(re: Self) -> Self {
        re
    }

    fn real(self) -> Self {
        self
    }

    fn imaginary(self) -> Self {
        Counted::zero()
    }

    fn modulus_squared(self) -> Self {
        self * self
    }

    fn argument(self) -> Self {
        if self >= Counted::zero() {
            Counted::zero()
        } else {
            Counted::pi()
        }
    }

    fn scale(self, factor: Self) -> Self {
        self * factor
    }

    fn unscale(self, factor: Self) -> Self {
        self / factor
    }

    fn conjugate(self) -> Self {
        self
    }

    fn recip(self) -> Self {
        Counted::one() / self
    }

    /// Two operations, whether or not the machine fuses them.
    fn mul_add(self, a: Self, b: Self) -> Self {
        self * a + b
    }

    fn hypot(self, other: Self) -> Self {
        self.binary(other, Op::Call, f64::hypot)
    }

    fn sin_cos(self) -> (Self, Self) {
        (self.sin(), self.cos())
    }

    fn log(self, base: Self) -> Self {
        self.binary(base, Op::Call, f64::log)
    }

    fn powi(self, n: i32) -> Self {
        self.unary(Op::Call, |x| x.powi(n))
    }

    fn powf(self, n: Self) -> Self {
        self.binary(n, Op::Call, f64::powf)
    }

    fn powc(self, n: Self) -> Self {
        self.binary(n, Op::Call, f64::powf)
    }

    fn is_finite(&self) -> bool {
        record(if self.constant { Op::Folded } else { Op::Cmp });
        self.value.is_finite()
    }

    fn try_sqrt(self) -> Option<Self> {
        (self >= Counted::zero()).then(|| self.sqrt())
    }

    fn norm1(self) -> Self {
        self.unary(Op::Call, f64::abs)
    }

    fn modulus(self) -> Self {
        self.unary(Op::Call, f64::abs)
    }

    fn abs(self) -> Self {
        self.unary(Op::Call, f64::abs)
    }

    unary!(Sqrt: sqrt);
    unary!(Call: floor, ceil, round, trunc, fract, sin, cos, tan, asin, acos, atan);
    unary!(Call: sinh, cosh, tanh, asinh, acosh, atanh, log2, log10, ln, ln_1p);
    unary!(Call: exp, exp2, exp_m1, cbrt);
}

impl RealField for Counted {
    fn is_sign_positive(&self) -> bool {
        record(if self.constant { Op::Folded } else { Op::Cmp });
        self.value.is_sign_positive()
    }

    fn is_sign_negative(&self) -> bool {
        record(if self.constant { Op::Folded } else { Op::Cmp });
        self.value.is_sign_negative()
    }

    fn copysign(self, sign: Self) -> Self {
        self.binary(sign, Op::Call, f64::copysign)
    }

    fn max(self, other: Self) -> Self {
        self.binary(other, Op::Call, f64::max)
    }

    fn min(self, other: Self) -> Self {
        self.binary(other, Op::Call, f64::min)
    }

    /// One call; simba's f64 `clamp` (two comparisons) gives the same value.
    fn clamp(self, min: Self, max: Self) -> Self {
        let constant = self.constant && min.constant && max.constant;
        record(if constant { Op::Folded } else { Op::Call });
        let value = <f64 as RealField>::clamp(self.value, min.value, max.value);
        Counted { value, constant }
    }

    fn atan2(self, other: Self) -> Self {
        self.binary(other, Op::Call, f64::atan2)
    }

    fn min_value() -> Option<Self> {
        Some(Counted::constant(f64::MIN))
    }

    fn max_value() -> Option<Self> {
        Some(Counted::constant(f64::MAX))
    }

    constants! {
        pi = std::f64::consts::PI,
        two_pi = std::f64::consts::TAU,
        frac_pi_2 = std::f64::consts::FRAC_PI_2,
        frac_pi_3 = std::f64::consts::FRAC_PI_3,
        frac_pi_4 = std::f64::consts::FRAC_PI_4,
        frac_pi_6 = std::f64::consts::FRAC_PI_6,
        frac_pi_8 = std::f64::consts::FRAC_PI_8,
        frac_1_pi = std::f64::consts::FRAC_1_PI,
        frac_2_pi = std::f64::consts::FRAC_2_PI,
        frac_2_sqrt_pi = std::f64::consts::FRAC_2_SQRT_PI,
        e = std::f64::consts::E,
        log2_e = std::f64::consts::LOG2_E,
        log10_e = std::f64::consts::LOG10_E,
        ln_2 = std::f64::consts::LN_2,
        ln_10 = std::f64::consts::LN_10,
    }
}
