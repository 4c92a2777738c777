//! A link-time proof that the generated models cannot panic.
//!
//! Each wrapper below calls one generated function, `idm`, `ddm`,
//! `idm_f32` and `ddm_f32` of the example geometries (`hexgen-generated`:
//! the sample, the asymmetric, the rotary and the hexaglide)
//! and the firmware's control step. With the feature `prove` each carries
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

/// Wrappers `idm`, `ddm`, `idm_f32`, `ddm_f32` of one generated module.
macro_rules! wrappers {
    ($module:ident) => {
        pub mod $module {
            use generated::{DdmInput, DdmOutput, Error, IdmInput, IdmOutput};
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
        }
    };
}

mod wrapped {
    use hexgen_firmware::Controller;

    wrappers!(sample);
    wrappers!(asymmetric);
    wrappers!(rotary);
    wrappers!(hexaglide);

    /// The firmware's whole step: table look-up, IDM, fault policy.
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
            line.push_str(&format!(
                "{}: idm {:?}, ddm {:?}, idm_f32 {:?}, ddm_f32 {:?}; ",
                stringify!($module),
                forces,
                ddm.map(|out| out.acceleration),
                f32_idm.map(|out| out.forces),
                f32_ddm.map(|out| out.acceleration),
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
