//! Physics checks over any [`hexgen::Engine`]: each takes `&dyn Engine`, so
//! the same check runs for every engine (reference, symbolic, generated,
//! second formulation), and returns the worst deviation it measured.

pub mod agreement;
pub mod chain;
pub mod energy;
pub mod golden;
pub mod power;
pub mod round_trip;
pub mod statics;
pub mod virtual_work;

use std::fmt;

/// The worst relative deviation seen by a check, and where.
#[derive(Clone, Debug, Default)]
pub struct Worst {
    pub deviation: f64,
    pub at: String,
}

impl Worst {
    /// Records [`crate::relative_deviation`] (infinite if a number is not
    /// finite); returns it.
    pub fn compare(
        &mut self,
        at: impl FnOnce() -> String,
        actual: &[f64],
        expected: &[f64],
    ) -> f64 {
        self.record(at, crate::relative_deviation(actual, expected))
    }

    /// Records an already relative deviation (NaN counts as infinitely bad).
    pub fn record(&mut self, at: impl FnOnce() -> String, deviation: f64) -> f64 {
        let deviation = if deviation.is_nan() {
            f64::INFINITY
        } else {
            deviation
        };
        if deviation > self.deviation || self.at.is_empty() {
            self.deviation = self.deviation.max(deviation);
            self.at = at();
        }
        deviation
    }

    /// Panics unless every recorded deviation is within `tol`.
    pub fn assert_within(&self, check: &str, tol: f64) {
        assert!(
            self.deviation <= tol,
            "{check}: worst deviation {:e} > {tol:e} at {}",
            self.deviation,
            self.at
        );
    }
}

impl fmt::Display for Worst {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{:.2e} (at {})", self.deviation, self.at)
    }
}
