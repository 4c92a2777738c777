//! The control step a timer interrupt calls: the f32 IDM, with a fault policy.
//!
//! A model that refuses (a setpoint out of stroke, a NaN from a sensor, a
//! singular pose) must not stop the loop nor command garbage: the step
//! holds the last good forces, counts the fault and, after
//! [`MAX_CONSECUTIVE_FAULTS`] in a row, reports itself tripped so that the
//! application can brake the legs. Nothing here can panic or allocate.

use crate::sample::{Error, IdmInput, idm_f32};
use crate::trajectory::STATES;

/// Consecutive refusals after which the controller is tripped: holding
/// stale forces for longer than a few periods is no longer safe.
pub const MAX_CONSECUTIVE_FAULTS: u32 = 3;

/// The controller's state, owned by the timer interrupt (an RTIC
/// `#[local]` resource, or a `static` behind a critical section).
#[derive(Clone, Debug, PartialEq)]
pub struct Controller {
    forces: [f32; 6],
    faults: u32,
    consecutive: u32,
    last_fault: Option<Error>,
}

impl Controller {
    /// A controller that has not yet had a good answer: it commands zero
    /// force (the drives idle) until its first.
    pub const fn new() -> Self {
        Controller {
            forces: [0.0; 6],
            faults: 0,
            consecutive: 0,
            last_fault: None,
        }
    }

    /// The step of tick `tick`: the forces for setpoint `tick mod 16` of
    /// [`STATES`].
    pub fn control_step(&mut self, tick: usize) -> [f32; 6] {
        self.step(&STATES[tick % STATES.len()])
    }

    /// The actuator forces (N) for one setpoint: the IDM's, or on a
    /// refusal the last good ones.
    pub fn step(&mut self, setpoint: &IdmInput<f32>) -> [f32; 6] {
        match idm_f32(setpoint) {
            Ok(out) => {
                self.forces = out.forces;
                self.consecutive = 0;
            }
            Err(error) => {
                self.faults = self.faults.saturating_add(1);
                self.consecutive = self.consecutive.saturating_add(1);
                self.last_fault = Some(error);
            }
        }
        self.forces
    }

    /// The forces last commanded.
    pub const fn forces(&self) -> [f32; 6] {
        self.forces
    }

    /// Refusals since start (saturating).
    pub const fn faults(&self) -> u32 {
        self.faults
    }

    /// The latest refusal, if any.
    pub const fn last_fault(&self) -> Option<Error> {
        self.last_fault
    }

    /// Whether the last [`MAX_CONSECUTIVE_FAULTS`] steps all refused.
    pub const fn tripped(&self) -> bool {
        self.consecutive >= MAX_CONSECUTIVE_FAULTS
    }
}

impl Default for Controller {
    fn default() -> Self {
        Self::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sample::idm;

    fn to_f64(s: &IdmInput<f32>) -> IdmInput<f64> {
        let v = |x: [f32; 3]| x.map(f64::from);
        IdmInput {
            position: v(s.position),
            rotation: s.rotation.map(v),
            velocity: v(s.velocity),
            angular_velocity: v(s.angular_velocity),
            acceleration: v(s.acceleration),
            angular_acceleration: v(s.angular_acceleration),
        }
    }

    #[test]
    fn a_period_of_the_table_gives_the_f64_forces_to_f32_precision() {
        let mut controller = Controller::new();
        for tick in 0..2 * STATES.len() {
            let forces = controller.control_step(tick);
            let want = idm(&to_f64(&STATES[tick % STATES.len()]))
                .expect("the table is in the workspace")
                .forces;
            let scale = want.iter().fold(0.0_f64, |m, f| m.max(f.abs()));
            for (leg, (&got, &want)) in forces.iter().zip(&want).enumerate() {
                let error = (f64::from(got) - want).abs();
                assert!(
                    error < 1e-5 * scale,
                    "tick {tick} leg {leg}: {got} vs {want}"
                );
            }
            // A slow small circle: every leg still pushes the platform up.
            assert!(forces.iter().all(|&f| f > 0.0), "tick {tick}: {forces:?}");
        }
        assert_eq!(controller.faults(), 0);
        assert!(!controller.tripped());
    }

    #[test]
    fn a_refusal_holds_the_last_good_forces_and_counts() {
        let mut controller = Controller::new();
        let good = controller.control_step(5);
        let mut nan = STATES[6];
        nan.velocity[1] = f32::NAN;
        let mut far = STATES[6];
        far.position[2] = 2.0; // every leg past its 0.9 m stroke

        assert_eq!(controller.step(&nan), good);
        assert_eq!(controller.last_fault(), Some(Error::NonFiniteInput));
        assert_eq!(controller.step(&far), good);
        let every_leg = [true; 6];
        assert_eq!(
            controller.last_fault(),
            Some(Error::OutOfStroke { legs: every_leg })
        );
        assert_eq!(controller.faults(), 2);
        assert!(!controller.tripped(), "two in a row");
        assert_eq!(controller.step(&far), good);
        assert!(controller.tripped(), "three in a row");

        let fresh = controller.control_step(6);
        assert_ne!(fresh, good, "a good answer replaces the held forces");
        assert_eq!(controller.forces(), fresh);
        assert!(!controller.tripped(), "a good answer clears the trip");
        assert_eq!(controller.faults(), 3, "the count is kept");
    }

    #[test]
    fn before_a_good_answer_the_forces_are_zero() {
        let mut controller = Controller::new();
        let mut far = STATES[0];
        far.position[2] = 2.0;
        assert_eq!(controller.step(&far), [0.0; 6]);
    }
}
