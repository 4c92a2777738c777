//! What each model costs in operations: the emitted graphs' counts beside
//! the generic reference's, counted by running it.
//!
//! The generated side is [`OpCounts`] of the graph that the emitter writes
//! out (every node computed once). The reference side is not estimated: the
//! reference runs over [`Counted`], an f64 that tallies each operation done
//! on it (nalgebra's QR, LU and Cholesky included), on one state, the home
//! pose with a generic twist and acceleration; the DDM takes the forces
//! that the IDM answers there. Both sides count the models' arithmetic
//! between the inputs and the outputs, the checks' numbers included; neither
//! counts the f64 checks on the inputs (finiteness, the reference's rotation
//! test) nor the comparison of the checks with their limits.

mod counted;
mod report;

pub use counted::{Counted, Tally, count};
pub use report::Format;

use serde::Serialize;

use crate::expand;
use crate::geometry::Geometry;
use crate::limits::ModelError;
use crate::reference::Reference;
use crate::state::{
    DdmInput, IdmInput, PlatformAcceleration, PlatformState, WorkspaceSampler, rpy_to_rotation,
};
use crate::symbolic::{OpCounts, Rules};

/// Operation counts of one computation.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct Counts {
    pub multiplications: usize,
    /// Additions and subtractions.
    pub additions: usize,
    pub divisions: usize,
    pub negations: usize,
    pub square_roots: usize,
    /// `abs`, `min`, `max`, `sign`, `atan2`, `asin`, … (see [`Tally::calls`]).
    pub calls: usize,
    /// Comparisons (branches): the reference's only; a graph has none.
    pub comparisons: Option<usize>,
    /// Every operation but comparisons.
    pub total: usize,
}

impl From<OpCounts> for Counts {
    fn from(c: OpCounts) -> Self {
        Counts {
            multiplications: c.multiplications,
            additions: c.additions,
            divisions: c.divisions,
            negations: c.negations,
            square_roots: c.square_roots,
            calls: c.calls,
            comparisons: None,
            total: c.operations(),
        }
    }
}

impl From<Tally> for Counts {
    fn from(t: Tally) -> Self {
        Counts {
            multiplications: t.multiplications,
            additions: t.additions,
            divisions: t.divisions,
            negations: t.negations,
            square_roots: t.square_roots,
            calls: t.calls,
            comparisons: Some(t.comparisons),
            total: t.operations(),
        }
    }
}

/// One model: the emitted graph's counts and the reference's.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ModelOps {
    pub generated: Counts,
    pub reference: Counts,
    /// The reference's total over sampled workspace states, smallest and
    /// largest: how much its count depends on the state.
    pub reference_range: [usize; 2],
    /// Operations the reference did that a compiler folds (not in its counts).
    pub reference_folded: usize,
    /// Of its additions, those of a `+0` ([`Tally::zero_additions`]).
    pub reference_zero_additions: usize,
}

impl ModelOps {
    /// `generated.total / reference.total`.
    pub fn ratio(&self) -> f64 {
        self.generated.total as f64 / self.reference.total as f64
    }
}

/// Both models of one geometry.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OpsReport {
    pub geometry: String,
    pub idm: ModelOps,
    pub ddm: ModelOps,
    /// How many sampled states `reference_range` covers, besides the counting state.
    pub sampled_states: usize,
}

/// How many workspace states the reference's range is taken over.
const SAMPLED_STATES: usize = 64;

/// The home pose, moving and accelerating in every direction at once (so
/// no term of the reference vanishes by a zero input).
pub fn counting_state(geometry: &Geometry) -> IdmInput {
    IdmInput {
        state: PlatformState {
            position: geometry.home.position,
            rotation: rpy_to_rotation(geometry.home.rpy_deg.map(f64::to_radians)),
            velocity: [0.12, -0.08, 0.05],
            angular_velocity: [0.3, -0.2, 0.25],
        },
        accel: PlatformAcceleration {
            acceleration: [1.5, -0.7, 2.0],
            angular_acceleration: [0.8, 1.2, -0.6],
        },
    }
}

/// The DDM's input at an IDM state: the forces the IDM answers there.
fn ddm_input(reference: &Reference, input: &IdmInput) -> Result<DdmInput, ModelError> {
    let output = reference.idm_over::<f64>(input)?;
    Ok(DdmInput {
        state: input.state,
        forces: output.forces,
    })
}

/// What the reference did on [`Counted`] numbers for one IDM and one DDM
/// call at `input`.
pub fn count_reference(
    reference: &Reference,
    input: &IdmInput,
) -> Result<(Tally, Tally), ModelError> {
    let ddm = ddm_input(reference, input)?;
    let (idm_answer, idm) = count(|| reference.idm_over::<Counted>(input));
    idm_answer?;
    let (ddm_answer, ddm_tally) = count(|| reference.ddm_over::<Counted>(&ddm));
    ddm_answer?;
    Ok((idm, ddm_tally))
}

/// The op counts of both models of `geometry`, emitted and reference. Fails
/// when the reference refuses the [`counting_state`].
pub fn measure(geometry: &Geometry, name: &str) -> Result<OpsReport, ModelError> {
    let reference = Reference::new(geometry.clone());
    let (idm, ddm) = count_reference(&reference, &counting_state(geometry))?;

    // The counting state is one of the range; a sampled state that the
    // reference refuses (out of stroke) is drawn again, a bounded number of times.
    let mut ranges = [idm, ddm].map(|t| [t.operations(); 2]);
    let mut sampler = WorkspaceSampler::new(geometry, 1);
    let mut sampled = 0;
    for _ in 0..100 * SAMPLED_STATES {
        if sampled == SAMPLED_STATES {
            break;
        }
        let Ok(tallies) = count_reference(&reference, &sampler.idm_input()) else {
            continue;
        };
        for (range, tally) in ranges.iter_mut().zip([tallies.0, tallies.1]) {
            range[0] = range[0].min(tally.operations());
            range[1] = range[1].max(tally.operations());
        }
        sampled += 1;
    }

    let generated_idm = expand::idm(geometry, Rules::all()).dag.op_counts();
    let generated_ddm = expand::ddm(geometry, Rules::all()).dag.op_counts();
    Ok(OpsReport {
        geometry: name.to_string(),
        idm: ModelOps {
            generated: generated_idm.into(),
            reference: idm.into(),
            reference_range: ranges[0],
            reference_folded: idm.folded,
            reference_zero_additions: idm.zero_additions,
        },
        ddm: ModelOps {
            generated: generated_ddm.into(),
            reference: ddm.into(),
            reference_range: ranges[1],
            reference_folded: ddm.folded,
            reference_zero_additions: ddm.zero_additions,
        },
        sampled_states: sampled,
    })
}

#[cfg(test)]
mod tests;
