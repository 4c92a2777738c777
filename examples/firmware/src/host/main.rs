//! `firmware-host`: the firmware linked into a freestanding x86_64 Linux
//! image, with no C library, no `std` and no allocator.
//!
//! It is what a microcontroller image is, on the machine at hand: its own
//! entry point, its own panic handler, `core`'s memory routines supplied by
//! hand ([`mem`]), output through raw system calls ([`sys`]). That it links
//! proves the crate graph needs nothing else; running it checks the control
//! loop: [`PERIODS`] periods of the setpoint table without a fault (the
//! FK of simulated encoders, then the IDM), then a refused reading whose
//! forces are held. Exit status 0 when both hold,
//! 1 when not, 101 on a panic. Build and run with
//!
//! ```text
//! cargo build --release -p hexgen-firmware --features host-image \
//!     --config 'profile.release.panic="abort"'
//! target/release/firmware-host
//! ```
#![no_std]
#![no_main]

mod mem;
mod round_trip;
mod sys;

use core::fmt::Write;
use core::hint::black_box;

use hexgen_firmware::{Controller, Encoders, SAMPLES, STATES};

/// Periods of the setpoint table the loop runs.
const PERIODS: usize = 100;

/// Ticks the loop runs.
const TICKS: usize = PERIODS * SAMPLES;

// The kernel enters with the stack 16-byte aligned and no return address;
// `extern "C"` code expects the alignment a `call` leaves, so the entry
// point aligns the stack and calls `main`.
core::arch::global_asm!(
    ".globl _start",
    "_start:",
    "xor ebp, ebp",
    "and rsp, -16",
    "call {main}",
    "ud2",
    main = sym main,
);

extern "C" fn main() -> ! {
    let mut controller = Controller::new();
    let mut mean = [0.0_f32; 6];
    // The timer interrupt's body; on a microcontroller each pass is one
    // tick, with `wfi` between them.
    #[allow(clippy::cast_precision_loss)] // 1600: exact
    let share = 1.0 / TICKS as f32;
    for tick in 0..TICKS {
        let forces = controller.control_step(black_box(tick));
        for (mean, force) in mean.iter_mut().zip(forces) {
            *mean += force * share;
        }
    }
    let table_faults = controller.faults();
    let steps = controller.most_iterations();
    let table_ok = table_faults == 0 && mean.iter().all(|f| f.is_finite() && *f > 0.0);
    let _ = writeln!(
        sys::Stdout,
        "firmware-host: {TICKS} ticks, {table_faults} faults, FK from the previous pose in at most \
         {steps} steps, mean forces {mean:.2?} N"
    );

    // A reading the FK refuses: the step must hold the last forces.
    let held = controller.forces();
    let mut far = Encoders::simulated(&STATES[0]);
    far.positions = [1.0; 6]; // every leg past its stroke
    let forces = controller.step(black_box(&far), &STATES[0]);
    let refusal_held = forces == held && controller.faults() == table_faults + 1;
    if let Some(fault) = controller.last_fault() {
        let _ = writeln!(
            sys::Stdout,
            "firmware-host: refused ({fault}), held the last forces: {refusal_held}"
        );
    }

    // The build.rs-generated crate links the same way: its DDMs undo the
    // IDMs along the table, in f32 (undoing the firmware's IDM) and f64.
    let (f32_worst, f64_worst) = (round_trip::f32_sample(), round_trip::f64_asymmetric());
    let round_trips = f32_worst < 1e-4 && f64_worst < 1e-11;
    let _ = writeln!(
        sys::Stdout,
        "firmware-host: ddm(idm) round trips, worst acceleration error: \
         sample f32 {f32_worst:.1e}, asymmetric f64 {f64_worst:.1e}"
    );
    sys::exit(if table_ok && refusal_held && round_trips {
        0
    } else {
        1
    })
}

#[panic_handler]
fn panic(info: &core::panic::PanicInfo<'_>) -> ! {
    let _ = writeln!(sys::Stdout, "firmware-host: {info}");
    sys::exit(101)
}
