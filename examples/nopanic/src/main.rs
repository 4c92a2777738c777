//! A link-time proof that the generated models cannot panic.
//!
//! Each wrapper below calls one generated function, `idm`, `ddm`, `fk`,
//! `fk_rates` and their `_f32` twins of the example geometries
//! (`hexgen-generated`: the sample, the asymmetric, the rotary and the
//! hexaglide), and the firmware's control step (its FK, then its IDM).
//! With the feature `prove` each carries
//! dtolnay's `#[no_panic]`: a guard whose `Drop`, run only if the body
//! unwinds, calls a symbol that exists nowhere. If the optimiser cannot
//! delete every unwinding path, the link fails naming the wrapper:
//!
//! ```text
//! cargo build --release -p hexgen-nopanic --features prove --config 'profile.release.lto="fat"'
//! ```
//!
//! `.ci/run` runs it. Fat LTO puts `hexgen-generated`, `libm` and the
//! wrappers in one module, where the optimiser can see that no callee
//! unwinds; without LTO, or with thin LTO, every wrapper fails, since a call
//! into another crate might. `panic = "unwind"` (the release default) is
//! needed: with `abort` nothing unwinds and the guard proves nothing. The
//! inputs come through `black_box` into `#[inline(never)]` wrappers that
//! return the whole output, so the proof holds for every input, not for
//! constants folded through the code.
//!
//! It catches what it should (tried, then reverted): an index by the
//! runtime `tick` (`forces[tick]`) in `control_step`, or `.unwrap()` on
//! `idm_f32`'s result, fails the link with "ERROR\[no-panic\]: detected
//! panic in function `control_step`" (resp. `idm_f32`). Without the
//! feature the wrappers are plain functions, so `cargo build` and
//! `cargo clippy` of the workspace need none of this.

use std::hint::black_box;

use hexgen_firmware::Controller;
use hexgen_generated::{asymmetric, hexaglide, rotary, sample};

/// Wrappers of every function of one generated module, f64 and f32.
macro_rules! wrappers {
    ($module:ident) => {
        pub mod $module {
            use generated::{
                DdmInput, DdmOutput, Error, FkInput, FkOutput, FkRatesInput, FkRatesOutput,
                IdmInput, IdmOutput,
            };
            use hexgen_generated::$module as generated;

            #[cfg_attr(feature = "prove", no_panic::no_panic)]
            #[inline(never)]
            pub fn idm(input: &IdmInput<f64>) -> Result<IdmOutput<f64>, Error> {
                generated::idm(input)
            }

            #[cfg_attr(feature = "prove", no_panic::no_panic)]
            #[inline(never)]
            pub fn ddm(input: &DdmInput<f64>) -> Result<DdmOutput<f64>, Error> {
                generated::ddm(input)
            }

            #[cfg_attr(feature = "prove", no_panic::no_panic)]
            #[inline(never)]
            pub fn idm_f32(input: &IdmInput<f32>) -> Result<IdmOutput<f32>, Error> {
                generated::idm_f32(input)
            }

            #[cfg_attr(feature = "prove", no_panic::no_panic)]
            #[inline(never)]
            pub fn ddm_f32(input: &DdmInput<f32>) -> Result<DdmOutput<f32>, Error> {
                generated::ddm_f32(input)
            }

            #[cfg_attr(feature = "prove", no_panic::no_panic)]
            #[inline(never)]
            pub fn fk(input: &FkInput<f64>) -> Result<FkOutput<f64>, Error> {
                generated::fk(input)
            }

            #[cfg_attr(feature = "prove", no_panic::no_panic)]
            #[inline(never)]
            pub fn fk_f32(input: &FkInput<f32>) -> Result<FkOutput<f32>, Error> {
                generated::fk_f32(input)
            }

            #[cfg_attr(feature = "prove", no_panic::no_panic)]
            #[inline(never)]
            pub fn fk_rates(input: &FkRatesInput<f64>) -> Result<FkRatesOutput<f64>, Error> {
                generated::fk_rates(input)
            }

            #[cfg_attr(feature = "prove", no_panic::no_panic)]
            #[inline(never)]
            pub fn fk_rates_f32(input: &FkRatesInput<f32>) -> Result<FkRatesOutput<f32>, Error> {
                generated::fk_rates_f32(input)
            }
        }
    };
}

mod wrapped {
    use hexgen_firmware::Controller;

    wrappers!(sample);
    wrappers!(asymmetric);
    wrappers!(rotary);
    wrappers!(hexaglide);

    /// The firmware's whole step: table look-up, simulated sensors, FK from
    /// the previous pose, IDM, fault policy.
    #[cfg_attr(feature = "prove", no_panic::no_panic)]
    #[inline(never)]
    pub fn control_step(controller: &mut Controller, tick: usize) -> [f32; 6] {
        controller.control_step(tick)
    }
}

fn main() {
    println!("{}", exercise(black_box(0.6), black_box(0.62)));
}

/// Calls every wrapper once, at each geometry's height at rest; the line
/// shows the answers, so that no wrapper is dead code.
fn exercise(sample_height: f64, asymmetric_height: f64) -> String {
    let mut line = String::new();
    macro_rules! run {
        ($module:ident, $height:expr) => {{
            use $module::{DdmInput, IdmInput};
            let rotation = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
            let idm_input = black_box(IdmInput {
                position: [0.0, 0.0, $height],
                rotation,
                ..IdmInput::default()
            });
            let idm = wrapped::$module::idm(&idm_input);
            let forces = idm.map(|out| out.forces).unwrap_or_default();
            let ddm = wrapped::$module::ddm(&black_box(DdmInput {
                position: idm_input.position,
                rotation,
                forces,
                ..DdmInput::default()
            }));
            #[allow(clippy::cast_possible_truncation)]
            let f32_idm = wrapped::$module::idm_f32(&black_box(IdmInput {
                position: [0.0, 0.0, $height as f32],
                rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
                ..IdmInput::default()
            }));
            #[allow(clippy::cast_possible_truncation)]
            let f32_ddm = wrapped::$module::ddm_f32(&black_box(DdmInput {
                position: [0.0, 0.0, $height as f32],
                rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
                forces: forces.map(|f| f as f32),
                ..DdmInput::default()
            }));
            // The FK of the lengths the IDM gives, from home; its rates at the answer.
            let lengths = idm.map(|out| out.joint_positions.map(|q| q[2])).unwrap_or_default();
            let fk = wrapped::$module::fk(&black_box($module::FkInput {
                actuator_positions: lengths,
                guess_position: $module::HOME_POSITION,
                guess_rotation: $module::HOME_ROTATION,
            }));
            let rates = wrapped::$module::fk_rates(&black_box($module::FkRatesInput {
                position: idm_input.position,
                rotation,
                actuator_rates: [0.01; 6],
                actuator_accelerations: [0.1; 6],
            }));
            #[allow(clippy::cast_possible_truncation)]
            let narrow = |rows: [[f64; 3]; 3]| rows.map(|row| row.map(|x| x as f32));
            #[allow(clippy::cast_possible_truncation)]
            let f32_fk = wrapped::$module::fk_f32(&black_box($module::FkInput {
                actuator_positions: lengths.map(|q| q as f32),
                guess_position: $module::HOME_POSITION.map(|x| x as f32),
                guess_rotation: narrow($module::HOME_ROTATION),
            }));
            #[allow(clippy::cast_possible_truncation)]
            let f32_rates = wrapped::$module::fk_rates_f32(&black_box($module::FkRatesInput {
                position: [0.0, 0.0, $height as f32],
                rotation: narrow(rotation),
                actuator_rates: [0.01; 6],
                actuator_accelerations: [0.1; 6],
            }));
            line.push_str(&format!(
                "{}: idm {:?}, ddm {:?}, idm_f32 {:?}, ddm_f32 {:?}, fk {:?}, fk_rates {:?}, fk_f32 {:?}, fk_rates_f32 {:?}; ",
                stringify!($module),
                forces,
                ddm.map(|out| out.acceleration),
                f32_idm.map(|out| out.forces),
                f32_ddm.map(|out| out.acceleration),
                fk.map(|out| (out.position, out.iterations)),
                rates.map(|out| out.velocity),
                f32_fk.map(|out| (out.position, out.iterations)),
                f32_rates.map(|out| out.velocity),
            ));
        }};
    }
    run!(sample, sample_height);
    run!(asymmetric, asymmetric_height);
    run!(rotary, black_box(0.625));
    run!(hexaglide, black_box(0.418));
    let mut controller = Controller::new();
    let forces = wrapped::control_step(&mut controller, black_box(3));
    line.push_str(&format!("firmware step 3: {forces:?}"));
    line
}
