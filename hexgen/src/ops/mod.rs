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
use crate::model::{FkRates, FkStep, JointIdm};
use crate::reference::Reference;
use crate::state::{
    DdmInput, FkSearchInput, IdmInput, PlatformAcceleration, PlatformState, Pose, WorkspaceSampler,
    rpy_to_rotation,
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

impl Counts {
    /// `n` times these, plus `other`'s.
    fn times_plus(self, n: usize, other: Counts) -> Counts {
        let add = |a: usize, b: usize| n * a + b;
        Counts {
            multiplications: add(self.multiplications, other.multiplications),
            additions: add(self.additions, other.additions),
            divisions: add(self.divisions, other.divisions),
            negations: add(self.negations, other.negations),
            square_roots: add(self.square_roots, other.square_roots),
            calls: add(self.calls, other.calls),
            comparisons: None,
            total: add(self.total, other.total),
        }
    }
}

/// The generated forward kinematics: one Newton step, the rate maps, and
/// whole calls. A search of `k` steps runs the step's code `k + 1` times
/// (the last pass for its errors and conditioning only). The reference's
/// FK is f64 alone, not counted.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FkOps {
    /// `fk`'s loop body: the `fk_step` graph.
    pub step: Counts,
    /// `fk_rates`: twist and acceleration at the answer.
    pub rates: Counts,
    /// Steps of a tracking call: the counting state's positions from the
    /// pose a millisecond before (its twist backwards), by the model's own
    /// search.
    pub tracking_steps: usize,
    /// `fk` with those steps, then `fk_rates`.
    pub tracking: Counts,
    /// The same, then the IDM: a controller's tick on actuator measurements.
    pub tracking_with_idm: Counts,
    /// `joint_idm` (opt-in): the rate maps and the IDM in one graph.
    pub joint_idm: Counts,
    /// `fk` with the tracking steps, then `joint_idm`: the same tick, the
    /// legs' kinematics shared.
    pub tracking_joint_idm: Counts,
    /// Steps from home: the most over sampled workspace states.
    pub home_steps: usize,
    /// `fk` from home with those steps.
    pub from_home: Counts,
}

/// Both models of one geometry.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OpsReport {
    pub geometry: String,
    pub idm: ModelOps,
    pub ddm: ModelOps,
    pub fk: FkOps,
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
    let fk = fk_ops(geometry, &reference, Counts::from(generated_idm))?;
    Ok(OpsReport {
        fk,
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

/// [`FkOps`] at the [`counting_state`].
fn fk_ops(geometry: &Geometry, reference: &Reference, idm: Counts) -> Result<FkOps, ModelError> {
    use crate::model::fk::{fk_step, search};
    let state = counting_state(geometry).state;
    // What the actuators read there, whatever the legs' kind (legs.md).
    let positions = crate::reference::actuator_positions(
        geometry,
        &Pose {
            position: state.position,
            rotation: state.rotation,
        },
    );
    let dt = 1e-3;
    let before: [f64; 3] = std::array::from_fn(|k| state.position[k] - dt * state.velocity[k]);
    // R a millisecond before: exp(−[ω dt]×) R.
    let turn = crate::model::fk::exp_so3(state.angular_velocity.map(|x| -x * dt));
    let r = &state.rotation;
    let turned: [[f64; 3]; 3] = std::array::from_fn(|i| {
        std::array::from_fn(|j| (0..3).map(|m| turn[i][m] * r[m][j]).sum::<f64>())
    });
    let steps = |position, rotation| {
        let start = FkSearchInput {
            actuator_positions: positions,
            guess_position: position,
            guess_rotation: rotation,
        };
        search(&start, |at| fk_step(geometry, at)).map(|found| found.iterations)
    };
    let tracking_steps = steps(before, turned)?;
    // From home: the most steps over sampled workspace states (the
    // counting state is home itself).
    let home = rpy_to_rotation(geometry.home.rpy_deg.map(f64::to_radians));
    let mut sampler = WorkspaceSampler::new(geometry, 1);
    let mut home_steps = 0;
    for _ in 0..SAMPLED_STATES {
        let state = sampler.idm_input();
        if reference.idm_over::<f64>(&state).is_err() {
            continue;
        }
        let pose = Pose {
            position: state.state.position,
            rotation: state.state.rotation,
        };
        let start = FkSearchInput {
            actuator_positions: crate::reference::actuator_positions(geometry, &pose),
            guess_position: geometry.home.position,
            guess_rotation: home,
        };
        let found = search(&start, |at| fk_step(geometry, at))?;
        home_steps = home_steps.max(found.iterations);
    }
    let step = Counts::from(
        expand::expand::<FkStep>(geometry, Rules::all())
            .dag
            .op_counts(),
    );
    let rates = Counts::from(
        expand::expand::<FkRates>(geometry, Rules::all())
            .dag
            .op_counts(),
    );
    let tracking = step.times_plus(tracking_steps + 1, rates);
    let joint_idm = Counts::from(
        expand::expand::<JointIdm>(geometry, Rules::all())
            .dag
            .op_counts(),
    );
    Ok(FkOps {
        step,
        rates,
        tracking_steps,
        tracking,
        tracking_with_idm: idm.times_plus(1, tracking),
        joint_idm,
        tracking_joint_idm: step.times_plus(tracking_steps + 1, joint_idm),
        home_steps,
        from_home: step.times_plus(home_steps + 1, Counts::default()),
    })
}

#[cfg(test)]
mod tests;
