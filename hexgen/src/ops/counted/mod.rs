//! [`Counted`]: an f64 that tallies every arithmetic operation done on it.
//!
//! Running the generic reference over `Counted` instead of `f64` counts what
//! it really computes, nalgebra's factorizations included, instead of
//! estimating it. The value is always the f64 result, so the run answers as
//! the f64 reference does.
//!
//! A count should be what the compiled f64 code executes, so a value also
//! knows whether it is a *compile-time constant* (`zero()`, `one()`, `π`, …,
//! the literals nalgebra writes; never an input, a geometry number or a
//! result), and an operation is not counted but recorded as folded where an
//! IEEE-exact compiler removes it:
//!
//! - every operand is a constant (constant folding);
//! - `x·1`, `1·x`, `x/1`, `x + (−0)`, `(−0) + x`, `x − (+0)`: exactly `x`;
//! - `x·(−1)`, `(−1)·x`, `x/(−1)`, `(−0) − x`: exactly `−x`, one negation.
//!
//! Nothing else is folded: `x·0` and `x + (+0)` are not exact for every `x`
//! (NaN, ∞, `−0`), so a compiler keeps them and so does the count; the
//! additions of `+0` are also tallied apart ([`Tally::zero_additions`]),
//! since a compiler that proves `x ≠ −0` does remove them.
//!
//! The tally is per thread; [`count`] reads it around a closure.

mod traits;

use std::cell::Cell;
use std::fmt;
use std::ops::{
    Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Rem, RemAssign, Sub, SubAssign,
};

/// How many operations of each kind a computation did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Tally {
    pub multiplications: usize,
    /// Additions and subtractions.
    pub additions: usize,
    /// Of the additions, those of a run-time `x` and the constant `+0`
    /// (nalgebra's sums start at zero): a compiler removes one only where it
    /// proves `x ≠ −0` (`0 + x²`, say), so this bounds how far the count may
    /// exceed the compiled code's.
    pub zero_additions: usize,
    /// Divisions (a reciprocal or a remainder is one).
    pub divisions: usize,
    pub negations: usize,
    pub square_roots: usize,
    /// Everything else on numbers: `abs`, `min`, `max`, `clamp`, `atan2`,
    /// `asin`, any other elementary function.
    pub calls: usize,
    /// Comparisons (`<`, `==`, `is_zero`, `is_finite`, …): branches, which the
    /// emitted graphs do not have.
    pub comparisons: usize,
    /// Operations that a compiler removes (see the module doc): not counted above.
    pub folded: usize,
}

impl Tally {
    /// Every arithmetic operation and call: what [`OpCounts::operations`]
    /// counts for a graph (comparisons and folded operations are not in it).
    ///
    /// [`OpCounts::operations`]: crate::symbolic::OpCounts::operations
    pub fn operations(&self) -> usize {
        self.multiplications
            + self.additions
            + self.divisions
            + self.negations
            + self.square_roots
            + self.calls
    }

    fn plus(self, other: Tally) -> Tally {
        Tally {
            multiplications: self.multiplications + other.multiplications,
            additions: self.additions + other.additions,
            zero_additions: self.zero_additions + other.zero_additions,
            divisions: self.divisions + other.divisions,
            negations: self.negations + other.negations,
            square_roots: self.square_roots + other.square_roots,
            calls: self.calls + other.calls,
            comparisons: self.comparisons + other.comparisons,
            folded: self.folded + other.folded,
        }
    }
}

thread_local! {
    static TALLY: Cell<Tally> = const { Cell::new(Tally {
        multiplications: 0,
        additions: 0,
        zero_additions: 0,
        divisions: 0,
        negations: 0,
        square_roots: 0,
        calls: 0,
        comparisons: 0,
        folded: 0,
    }) };
}

/// Runs `f` and returns what it did on [`Counted`] numbers in this thread.
/// Nested counts add up into the outer one.
pub fn count<R>(f: impl FnOnce() -> R) -> (R, Tally) {
    let outer = TALLY.replace(Tally::default());
    let result = f();
    let inner = TALLY.replace(Tally::default());
    TALLY.set(outer.plus(inner));
    (result, inner)
}

/// The kinds of operation, one per [`Tally`] field.
#[derive(Clone, Copy, Debug)]
enum Op {
    Mul,
    Add,
    ZeroAdd,
    Div,
    Neg,
    Sqrt,
    Call,
    Cmp,
    Folded,
}

fn record(op: Op) {
    TALLY.with(|cell| {
        let mut t = cell.get();
        let slot = match op {
            Op::Mul => &mut t.multiplications,
            Op::Add => &mut t.additions,
            Op::ZeroAdd => {
                t.additions += 1;
                &mut t.zero_additions
            }
            Op::Div => &mut t.divisions,
            Op::Neg => &mut t.negations,
            Op::Sqrt => &mut t.square_roots,
            Op::Call => &mut t.calls,
            Op::Cmp => &mut t.comparisons,
            Op::Folded => &mut t.folded,
        };
        *slot += 1;
        cell.set(t);
    });
}

/// An f64 that counts the operations done on it (see the module doc).
#[derive(Clone, Copy, Debug)]
pub struct Counted {
    value: f64,
    constant: bool,
}

impl Counted {
    /// A run-time number: an input, a geometry number, a result.
    pub const fn new(value: f64) -> Self {
        Counted {
            value,
            constant: false,
        }
    }

    /// A compile-time constant.
    pub const fn constant(value: f64) -> Self {
        Counted {
            value,
            constant: true,
        }
    }

    pub const fn value(self) -> f64 {
        self.value
    }

    pub const fn is_constant(self) -> bool {
        self.constant
    }

    /// Whether this is the constant `c`, bit for bit (so `+0` is not `−0`).
    fn is(self, c: f64) -> bool {
        self.constant && self.value.to_bits() == c.to_bits()
    }

    /// `f(self)`, counted as `op` unless `self` is a constant.
    fn unary(self, op: Op, f: impl FnOnce(f64) -> f64) -> Self {
        let value = f(self.value);
        if self.constant {
            record(Op::Folded);
            Counted::constant(value)
        } else {
            record(op);
            Counted::new(value)
        }
    }

    /// `f(self, other)`, counted as `op` unless both are constants.
    fn binary(self, other: Self, op: Op, f: impl FnOnce(f64, f64) -> f64) -> Self {
        let value = f(self.value, other.value);
        if self.constant && other.constant {
            record(Op::Folded);
            Counted::constant(value)
        } else {
            record(op);
            Counted::new(value)
        }
    }

    /// `x` itself, where an exact identity removes an operation.
    fn folded(x: Self) -> Self {
        record(Op::Folded);
        x
    }

    /// A comparison, counted unless both sides are constants.
    fn compare<R>(self, other: Self, f: impl FnOnce(f64, f64) -> R) -> R {
        record(if self.constant && other.constant {
            Op::Folded
        } else {
            Op::Cmp
        });
        f(self.value, other.value)
    }
}

impl fmt::Display for Counted {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(&self.value, f)
    }
}

impl PartialEq for Counted {
    fn eq(&self, other: &Self) -> bool {
        self.compare(*other, |a, b| a == b)
    }
}

impl PartialOrd for Counted {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        self.compare(*other, |a, b| a.partial_cmp(&b))
    }
}

impl Neg for Counted {
    type Output = Counted;
    fn neg(self) -> Counted {
        self.unary(Op::Neg, |x| -x)
    }
}

impl Add for Counted {
    type Output = Counted;
    fn add(self, rhs: Counted) -> Counted {
        let both = self.constant && rhs.constant;
        if !both && self.is(-0.0) {
            Counted::folded(rhs)
        } else if !both && rhs.is(-0.0) {
            Counted::folded(self)
        } else if !both && (self.is(0.0) || rhs.is(0.0)) {
            self.binary(rhs, Op::ZeroAdd, |a, b| a + b)
        } else {
            self.binary(rhs, Op::Add, |a, b| a + b)
        }
    }
}

impl Sub for Counted {
    type Output = Counted;
    fn sub(self, rhs: Counted) -> Counted {
        let both = self.constant && rhs.constant;
        if !both && rhs.is(0.0) {
            Counted::folded(self)
        } else if !both && self.is(-0.0) {
            -rhs
        } else {
            self.binary(rhs, Op::Add, |a, b| a - b)
        }
    }
}

impl Mul for Counted {
    type Output = Counted;
    fn mul(self, rhs: Counted) -> Counted {
        let both = self.constant && rhs.constant;
        if both {
            self.binary(rhs, Op::Mul, |a, b| a * b)
        } else if self.is(1.0) {
            Counted::folded(rhs)
        } else if rhs.is(1.0) {
            Counted::folded(self)
        } else if self.is(-1.0) {
            -rhs
        } else if rhs.is(-1.0) {
            -self
        } else {
            self.binary(rhs, Op::Mul, |a, b| a * b)
        }
    }
}

impl Div for Counted {
    type Output = Counted;
    fn div(self, rhs: Counted) -> Counted {
        let both = self.constant && rhs.constant;
        if !both && rhs.is(1.0) {
            Counted::folded(self)
        } else if !both && rhs.is(-1.0) {
            -self
        } else {
            self.binary(rhs, Op::Div, |a, b| a / b)
        }
    }
}

impl Rem for Counted {
    type Output = Counted;
    fn rem(self, rhs: Counted) -> Counted {
        self.binary(rhs, Op::Div, |a, b| a % b)
    }
}

/// `a op= b` as `a = a op b`, counted as that operation.
macro_rules! assign_ops {
    ($($trait:ident $method:ident $op:tt;)*) => {$(
        impl $trait for Counted {
            fn $method(&mut self, rhs: Counted) {
                *self = *self $op rhs;
            }
        }
    )*};
}

assign_ops! {
    AddAssign add_assign +;
    SubAssign sub_assign -;
    MulAssign mul_assign *;
    DivAssign div_assign /;
    RemAssign rem_assign %;
}

#[cfg(test)]
mod tests;
