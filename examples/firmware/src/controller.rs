//! The control step a timer interrupt calls: the legs' encoders read, the
//! f32 forward kinematics from the previous sample's pose, then the f32
//! IDM, with a fault policy.
//!
//! A model that refuses (a reading out of stroke, a NaN from a sensor, a
//! search that does not converge, a singular pose) must not stop the loop
//! nor command garbage: the step holds the last good forces (and the last
//! good pose, the next search's guess), counts the fault and, after
//! [`MAX_CONSECUTIVE_FAULTS`] in a row, reports itself tripped so that the
//! application can brake the legs. Nothing here can panic or allocate.

use crate::sample::{
    Error, FkInput, FkRatesInput, HOME_POSITION, HOME_ROTATION, IdmInput, fk_f32, fk_rates_f32,
    idm_f32,
};
use crate::sensors::Encoders;
use crate::trajectory::STATES;

/// Consecutive refusals after which the controller is tripped: holding
/// stale forces for longer than a few periods is no longer safe.
pub const MAX_CONSECUTIVE_FAULTS: u32 = 3;

/// The controller's state, owned by the timer interrupt (an RTIC
/// `#[local]` resource, or a `static` behind a critical section).
#[derive(Clone, Debug, PartialEq)]
pub struct Controller {
    forces: [f32; 6],
    /// The last pose the FK found: the next search's guess.
    position: [f32; 3],
    rotation: [[f32; 3]; 3],
    faults: u32,
    fk_faults: u32,
    consecutive: u32,
    last_fault: Option<Error>,
    most_iterations: usize,
}

#[allow(clippy::cast_possible_truncation)] // the home pose, rounded to f32
const fn narrow(v: [f64; 3]) -> [f32; 3] {
    [v[0] as f32, v[1] as f32, v[2] as f32]
}

impl Controller {
    /// A controller that has not yet had a good answer: it commands zero
    /// force (the drives idle) until its first, and its first search
    /// starts at the home pose.
    pub const fn new() -> Self {
        let r = HOME_ROTATION;
        Controller {
            forces: [0.0; 6],
            position: narrow(HOME_POSITION),
            rotation: [narrow(r[0]), narrow(r[1]), narrow(r[2])],
            faults: 0,
            fk_faults: 0,
            consecutive: 0,
            last_fault: None,
            most_iterations: 0,
        }
    }

    /// The step of tick `tick`: the encoders read (simulated, for setpoint
    /// `tick mod 16` of [`STATES`]), then the forces for that setpoint.
    pub fn control_step(&mut self, tick: usize) -> [f32; 6] {
        let setpoint = &STATES[tick % STATES.len()];
        self.step(&Encoders::simulated(setpoint), setpoint)
    }

    /// The actuator forces (N) for one sample: the platform's pose and
    /// twist from the encoders (the FK from the previous pose, its rate map
    /// at the answer), the setpoint's accelerations, the IDM's forces; on
    /// a refusal the last good ones.
    pub fn step(&mut self, encoders: &Encoders, setpoint: &IdmInput<f32>) -> [f32; 6] {
        match self.measured(encoders, setpoint) {
            Ok(forces) => {
                self.forces = forces;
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

    fn measured(
        &mut self,
        encoders: &Encoders,
        setpoint: &IdmInput<f32>,
    ) -> Result<[f32; 6], Error> {
        let search = FkInput {
            actuator_positions: encoders.positions,
            guess_position: self.position,
            guess_rotation: self.rotation,
        };
        let pose = fk_f32(&search).inspect_err(|_| {
            self.fk_faults = self.fk_faults.saturating_add(1);
        })?;
        self.position = pose.position;
        self.rotation = pose.rotation;
        self.most_iterations = self.most_iterations.max(pose.iterations);
        let twist = fk_rates_f32(&FkRatesInput {
            position: pose.position,
            rotation: pose.rotation,
            actuator_rates: encoders.rates,
            actuator_accelerations: [0.0; 6],
        })?;
        let input = IdmInput {
            position: pose.position,
            rotation: pose.rotation,
            velocity: twist.velocity,
            angular_velocity: twist.angular_velocity,
            acceleration: setpoint.acceleration,
            angular_acceleration: setpoint.angular_acceleration,
        };
        Ok(idm_f32(&input)?.forces)
    }

    /// The forces last commanded.
    pub const fn forces(&self) -> [f32; 6] {
        self.forces
    }

    /// The pose the FK last found (its next guess): `p` and `R`.
    pub const fn pose(&self) -> ([f32; 3], [[f32; 3]; 3]) {
        (self.position, self.rotation)
    }

    /// Refusals since start (saturating), the FK's included.
    pub const fn faults(&self) -> u32 {
        self.faults
    }

    /// Of [`Controller::faults`], the forward kinematics' refusals.
    pub const fn fk_faults(&self) -> u32 {
        self.fk_faults
    }

    /// The most Newton steps a search has taken.
    pub const fn most_iterations(&self) -> usize {
        self.most_iterations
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
            // The FK found the setpoint's pose.
            let (position, _) = controller.pose();
            let setpoint = STATES[tick % STATES.len()].position;
            for k in 0..3 {
                assert!((position[k] - setpoint[k]).abs() < 1e-5, "tick {tick}");
            }
        }
        assert_eq!(controller.faults(), 0);
        assert!(
            controller.most_iterations() <= 3,
            "{}",
            controller.most_iterations()
        );
        assert!(!controller.tripped());
    }

    #[test]
    fn a_refusal_holds_the_last_good_forces_and_pose_and_counts() {
        let mut controller = Controller::new();
        let good = controller.control_step(5);
        let pose = controller.pose();
        let setpoint = STATES[6];
        let mut nan = Encoders::simulated(&setpoint);
        nan.positions[1] = f32::NAN;
        let mut far = nan;
        far.positions = [1.0; 6]; // every leg past its 0.9 m stroke

        assert_eq!(controller.step(&nan, &setpoint), good);
        assert_eq!(controller.last_fault(), Some(Error::NonFiniteInput));
        assert_eq!(controller.step(&far, &setpoint), good);
        let every_leg = [true; 6];
        assert_eq!(
            controller.last_fault(),
            Some(Error::OutOfStroke { legs: every_leg })
        );
        assert_eq!((controller.faults(), controller.fk_faults()), (2, 2));
        assert_eq!(controller.pose(), pose, "the guess is kept");
        assert!(!controller.tripped(), "two in a row");
        assert_eq!(controller.step(&far, &setpoint), good);
        assert!(controller.tripped(), "three in a row");

        let fresh = controller.control_step(6);
        assert_ne!(fresh, good, "a good answer replaces the held forces");
        assert_eq!(controller.forces(), fresh);
        assert!(!controller.tripped(), "a good answer clears the trip");
        assert_eq!(controller.faults(), 3, "the count is kept");
    }

    #[test]
    fn an_idm_refusal_after_a_good_search_is_a_fault_but_not_the_fks() {
        let mut controller = Controller::new();
        let mut setpoint = STATES[0];
        let encoders = Encoders::simulated(&setpoint);
        setpoint.acceleration[0] = f32::NAN;
        assert_eq!(controller.step(&encoders, &setpoint), [0.0; 6]);
        assert_eq!(controller.last_fault(), Some(Error::NonFiniteInput));
        assert_eq!((controller.faults(), controller.fk_faults()), (1, 0));
    }

    #[test]
    fn before_a_good_answer_the_forces_are_zero() {
        let mut controller = Controller::new();
        let mut far = Encoders::simulated(&STATES[0]);
        far.positions = [1.0; 6];
        assert_eq!(controller.step(&far, &STATES[0]), [0.0; 6]);
    }
}
