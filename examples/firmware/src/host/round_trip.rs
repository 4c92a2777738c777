//! DDM after IDM along the setpoint table, through `hexgen-generated`.

use core::hint::black_box;

use hexgen_firmware::{Controller, STATES};
use hexgen_generated::{asymmetric, sample};

/// The worst difference (m/s², rad/s²) between the table's accelerations
/// and `sample::ddm_f32` of the firmware's forces.
pub fn f32_sample() -> f32 {
    let mut controller = Controller::new();
    let mut worst = 0.0_f32;
    for (tick, state) in STATES.iter().enumerate() {
        let forces = controller.control_step(black_box(tick));
        let input = sample::DdmInput {
            position: state.position,
            rotation: state.rotation,
            velocity: state.velocity,
            angular_velocity: state.angular_velocity,
            forces,
        };
        let Ok(out) = sample::ddm_f32(black_box(&input)) else {
            return f32::INFINITY;
        };
        for i in 0..3 {
            worst = worst
                .max((out.acceleration[i] - state.acceleration[i]).abs())
                .max((out.angular_acceleration[i] - state.angular_acceleration[i]).abs());
        }
    }
    worst
}

/// The same in f64 for `asymmetric`, the table moved to its home
/// (`[0.01, -0.015, 0.62]`).
pub fn f64_asymmetric() -> f64 {
    let shift = [0.01, -0.015, 0.02];
    let v = |x: [f32; 3]| x.map(f64::from);
    let mut worst = 0.0_f64;
    for state in &STATES {
        let mut position = v(state.position);
        for (p, s) in position.iter_mut().zip(shift) {
            *p += s;
        }
        let idm = asymmetric::IdmInput {
            position,
            rotation: state.rotation.map(v),
            velocity: v(state.velocity),
            angular_velocity: v(state.angular_velocity),
            acceleration: v(state.acceleration),
            angular_acceleration: v(state.angular_acceleration),
        };
        let Ok(forces) = asymmetric::idm(black_box(&idm)).map(|out| out.forces) else {
            return f64::INFINITY;
        };
        let ddm = asymmetric::DdmInput {
            position: idm.position,
            rotation: idm.rotation,
            velocity: idm.velocity,
            angular_velocity: idm.angular_velocity,
            forces,
        };
        let Ok(out) = asymmetric::ddm(black_box(&ddm)) else {
            return f64::INFINITY;
        };
        for i in 0..3 {
            worst = worst
                .max((out.acceleration[i] - idm.acceleration[i]).abs())
                .max((out.angular_acceleration[i] - idm.angular_acceleration[i]).abs());
        }
    }
    worst
}
