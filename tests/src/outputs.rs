//! How far a model's outputs are from the exact ones, and whether they are finite.

use hexgen::numbers::Numbers;

use crate::{maximum, relative_deviation};

/// Every block of a model's output struct (`forces`, `joint_positions`,
/// …, as [`Numbers::block_list`] lists them), each relative to its own
/// scale ([`relative_deviation`]): the worst.
pub fn error<O: Numbers<f64>>(actual: &O, exact: &O) -> f64 {
    let (actual, exact) = (actual.to_numbers(), exact.to_numbers());
    let mut start = 0;
    O::block_list()
        .iter()
        .map(|block| {
            let block = start..start + block.len();
            start = block.end;
            relative_deviation(&actual[block.clone()], &exact[block])
        })
        .fold(0.0, maximum)
}

/// Whether every number of a model's output is finite.
pub fn finite<O: Numbers<f64>>(out: &O) -> bool {
    out.to_numbers().iter().all(|x| x.is_finite())
}
