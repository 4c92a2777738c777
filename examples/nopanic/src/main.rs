//! A link-time proof that the generated models cannot panic.
//!
//! Each wrapper below calls one generated function, `idm`, `ddm`, `fk`,
//! `fk_rates`, `joint_idm`, `idm_with_parameters`, `ddm_with_parameters`
//! and their `_f32` twins of the example geometries
//! (`hexgen-generated`: the sample, the asymmetric, the rotary and the
//! hexaglide) and of the sample with only a controller's outputs
//! (`controller::sample`), those and the batch functions of
//! `batch::sample` (`idm_batch`, `ddm_batch`, `fk_rates_batch` and their
//! `_f32` twins), the base regressors of `regressor::{sample, rotary}`, and
//! the firmware's control step (its FK, then its IDM).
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

/// Wrappers of every function of one generated module, f64 and f32; with
/// `batch`, its batch functions too.
macro_rules! wrappers {
    ($name:ident, $($module:ident)::+) => {
        wrappers!(@ $name, [$($module)::+], {});
    };
    ($name:ident, $($module:ident)::+, batch) => {
        wrappers!(@ $name, [$($module)::+], {
            #[cfg_attr(feature = "prove", no_panic::no_panic)]
            #[inline(never)]
            pub fn idm_batch(states: &[IdmInput<f64>; 2]) -> [Result<IdmOutput<f64>, Error>; 2] {
                generated::idm_batch(states)
            }

            #[cfg_attr(feature = "prove", no_panic::no_panic)]
            #[inline(never)]
            pub fn ddm_batch(states: &[DdmInput<f64>; 2]) -> [Result<DdmOutput<f64>, Error>; 2] {
                generated::ddm_batch(states)
            }

            #[cfg_attr(feature = "prove", no_panic::no_panic)]
            #[inline(never)]
            pub fn fk_rates_batch(
                states: &[FkRatesInput<f64>; 2],
            ) -> [Result<FkRatesOutput<f64>, Error>; 2] {
                generated::fk_rates_batch(states)
            }

            #[cfg_attr(feature = "prove", no_panic::no_panic)]
            #[inline(never)]
            pub fn idm_batch_f32(
                states: &[IdmInput<f32>; 4],
            ) -> [Result<IdmOutput<f32>, Error>; 4] {
                generated::idm_batch_f32(states)
            }

            #[cfg_attr(feature = "prove", no_panic::no_panic)]
            #[inline(never)]
            pub fn ddm_batch_f32(
                states: &[DdmInput<f32>; 4],
            ) -> [Result<DdmOutput<f32>, Error>; 4] {
                generated::ddm_batch_f32(states)
            }

            #[cfg_attr(feature = "prove", no_panic::no_panic)]
            #[inline(never)]
            pub fn fk_rates_batch_f32(
                states: &[FkRatesInput<f32>; 4],
            ) -> [Result<FkRatesOutput<f32>, Error>; 4] {
                generated::fk_rates_batch_f32(states)
            }
        });
    };
    (@ $name:ident, [$($module:ident)::+], {$($batch:tt)*}) => {
        pub mod $name {
            use generated::{
                DdmInput, DdmOutput, Error, FkInput, FkOutput, FkRatesInput, FkRatesOutput,
                IdmInput, IdmOutput,
            };
            use hexgen_generated::$($module)::+ as generated;

            $($batch)*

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

/// Wrappers of a module's joint-space IDM, f64 and f32.
macro_rules! joint_wrappers {
    ($name:ident, $($module:ident)::+) => {
        pub mod $name {
            use generated::{Error, JointIdmInput, JointIdmOutput};
            use hexgen_generated::$($module)::+ as generated;

            #[cfg_attr(feature = "prove", no_panic::no_panic)]
            #[inline(never)]
            pub fn joint_idm(input: &JointIdmInput<f64>) -> Result<JointIdmOutput<f64>, Error> {
                generated::joint_idm(input)
            }

            #[cfg_attr(feature = "prove", no_panic::no_panic)]
            #[inline(never)]
            pub fn joint_idm_f32(input: &JointIdmInput<f32>) -> Result<JointIdmOutput<f32>, Error> {
                generated::joint_idm_f32(input)
            }
        }
    };
}

/// Wrappers of a module's forces with run-time parameters, f64 and f32.
macro_rules! parameters_wrappers {
    ($name:ident, $($module:ident)::+) => {
        pub mod $name {
            use generated::{DdmInput, Error, IdmInput, Parameters, PlatformAcceleration};
            use hexgen_generated::$($module)::+ as generated;

            #[cfg_attr(feature = "prove", no_panic::no_panic)]
            #[inline(never)]
            pub fn idm_with_parameters(
                input: &IdmInput<f64>,
                parameters: &Parameters<f64>,
            ) -> Result<[f64; 6], Error> {
                generated::idm_with_parameters(input, parameters)
            }

            #[cfg_attr(feature = "prove", no_panic::no_panic)]
            #[inline(never)]
            pub fn idm_with_parameters_f32(
                input: &IdmInput<f32>,
                parameters: &Parameters<f32>,
            ) -> Result<[f32; 6], Error> {
                generated::idm_with_parameters_f32(input, parameters)
            }

            #[cfg_attr(feature = "prove", no_panic::no_panic)]
            #[inline(never)]
            pub fn ddm_with_parameters(
                input: &DdmInput<f64>,
                parameters: &Parameters<f64>,
            ) -> Result<PlatformAcceleration<f64>, Error> {
                generated::ddm_with_parameters(input, parameters)
            }

            #[cfg_attr(feature = "prove", no_panic::no_panic)]
            #[inline(never)]
            pub fn ddm_with_parameters_f32(
                input: &DdmInput<f32>,
                parameters: &Parameters<f32>,
            ) -> Result<PlatformAcceleration<f32>, Error> {
                generated::ddm_with_parameters_f32(input, parameters)
            }
        }
    };
}

macro_rules! regressor_wrappers {
    ($name:ident) => {
        pub mod $name {
            use generated::{Error, IdmInput, PARAMETERS};
            use hexgen_generated::regressor::$name as generated;

            /// As many rows as base parameters.
            pub type Rows<T> = [[T; 6]; PARAMETERS.values.len()];

            #[cfg_attr(feature = "prove", no_panic::no_panic)]
            #[inline(never)]
            pub fn regressor(input: &IdmInput<f64>) -> Result<Rows<f64>, Error> {
                generated::regressor(input)
            }

            #[cfg_attr(feature = "prove", no_panic::no_panic)]
            #[inline(never)]
            pub fn regressor_f32(input: &IdmInput<f32>) -> Result<Rows<f32>, Error> {
                generated::regressor_f32(input)
            }
        }
    };
}

mod wrapped {
    use hexgen_firmware::Controller;

    wrappers!(sample, sample);
    wrappers!(asymmetric, asymmetric);
    wrappers!(rotary, rotary);
    wrappers!(hexaglide, hexaglide);
    wrappers!(controller, controller::sample);
    wrappers!(batch, batch::sample, batch);

    /// The joint-space IDM, in the modules generated with it.
    pub mod joint {
        joint_wrappers!(sample, sample);
        joint_wrappers!(asymmetric, asymmetric);
        joint_wrappers!(rotary, rotary);
        joint_wrappers!(hexaglide, hexaglide);
        joint_wrappers!(controller, controller::sample);
    }

    /// The forces with run-time parameters, in the modules generated with
    /// them.
    pub mod parameters {
        parameters_wrappers!(sample, sample);
        parameters_wrappers!(asymmetric, asymmetric);
        parameters_wrappers!(rotary, rotary);
        parameters_wrappers!(hexaglide, hexaglide);
    }

    /// The base regressors (`hexgen_generated::regressor`).
    pub mod regressor {
        regressor_wrappers!(sample);
        regressor_wrappers!(rotary);
    }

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
    // The FK's measured positions: those the module's own IDM gives (`own`:
    // a U-P-S leg's q3; `own_q1`: a crank's or slider's q1, legs.md), or
    // given (the controller's IDM computes no joint positions).
    macro_rules! lengths {
        (own, $idm:ident) => {
            $idm.map(|out| out.joint_positions.map(|q| q[2]))
                .unwrap_or_default()
        };
        (own_q1, $idm:ident) => {
            $idm.map(|out| out.joint_positions.map(|q| q[0]))
                .unwrap_or_default()
        };
        ($given:expr, $idm:ident) => {
            $given
        };
    }
    // Runs every scalar wrapper of one module; its value is the FK's lengths.
    macro_rules! run {
        ($name:ident, $($module:ident)::+, $height:expr, $lengths:tt) => {{
            use hexgen_generated::$($module)::+ as module;
            use module::{DdmInput, IdmInput};
            let rotation = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
            let idm_input = black_box(IdmInput {
                position: [0.0, 0.0, $height],
                rotation,
                ..IdmInput::default()
            });
            let idm = wrapped::$name::idm(&idm_input);
            let forces = idm.map(|out| out.forces).unwrap_or_default();
            let ddm = wrapped::$name::ddm(&black_box(DdmInput {
                position: idm_input.position,
                rotation,
                forces,
                ..DdmInput::default()
            }));
            #[allow(clippy::cast_possible_truncation)]
            let f32_idm = wrapped::$name::idm_f32(&black_box(IdmInput {
                position: [0.0, 0.0, $height as f32],
                rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
                ..IdmInput::default()
            }));
            #[allow(clippy::cast_possible_truncation)]
            let f32_ddm = wrapped::$name::ddm_f32(&black_box(DdmInput {
                position: [0.0, 0.0, $height as f32],
                rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
                forces: forces.map(|f| f as f32),
                ..DdmInput::default()
            }));
            // The FK of the lengths the IDM gives, from home; its rates at the answer.
            let lengths: [f64; 6] = lengths!($lengths, idm);
            let fk = wrapped::$name::fk(&black_box(module::FkInput {
                actuator_positions: lengths,
                guess_position: module::HOME_POSITION,
                guess_rotation: module::HOME_ROTATION,
            }));
            let rates = wrapped::$name::fk_rates(&black_box(module::FkRatesInput {
                position: idm_input.position,
                rotation,
                actuator_rates: [0.01; 6],
                actuator_accelerations: [0.1; 6],
            }));
            #[allow(clippy::cast_possible_truncation)]
            let narrow = |rows: [[f64; 3]; 3]| rows.map(|row| row.map(|x| x as f32));
            #[allow(clippy::cast_possible_truncation)]
            let f32_fk = wrapped::$name::fk_f32(&black_box(module::FkInput {
                actuator_positions: lengths.map(|q| q as f32),
                guess_position: module::HOME_POSITION.map(|x| x as f32),
                guess_rotation: narrow(module::HOME_ROTATION),
            }));
            #[allow(clippy::cast_possible_truncation)]
            let f32_rates = wrapped::$name::fk_rates_f32(&black_box(module::FkRatesInput {
                position: [0.0, 0.0, $height as f32],
                rotation: narrow(rotation),
                actuator_rates: [0.01; 6],
                actuator_accelerations: [0.1; 6],
            }));
            line.push_str(&format!(
                "{}: idm {:?}, ddm {:?}, idm_f32 {:?}, ddm_f32 {:?}, fk {:?}, fk_rates {:?}, fk_f32 {:?}, fk_rates_f32 {:?}; ",
                stringify!($name),
                forces,
                ddm.map(|out| out.acceleration),
                f32_idm.map(|out| out.forces),
                f32_ddm.map(|out| out.acceleration),
                fk.map(|out| (out.position, out.iterations)),
                rates.map(|out| out.velocity),
                f32_fk.map(|out| (out.position, out.iterations)),
                f32_rates.map(|out| out.velocity),
            ));
            lengths
        }};
    }
    let sample_lengths = run!(sample, sample, sample_height, own);
    run!(asymmetric, asymmetric, asymmetric_height, own);
    run!(rotary, rotary, black_box(0.625), own_q1);
    run!(hexaglide, hexaglide, black_box(0.418), own_q1);
    run!(
        controller,
        controller::sample,
        sample_height,
        sample_lengths
    );
    run!(batch, batch::sample, sample_height, own);
    // The joint-space IDM of each module generated with it, at its height.
    macro_rules! joint {
        ($name:ident, $($module:ident)::+, $height:expr) => {{
            use hexgen_generated::$($module)::+::JointIdmInput;
            let rotation = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
            let input = black_box(JointIdmInput {
                position: [0.0, 0.0, $height],
                rotation,
                actuator_rates: [0.01; 6],
                actuator_accelerations: [0.1; 6],
            });
            let f64_answer = wrapped::joint::$name::joint_idm(&input);
            #[allow(clippy::cast_possible_truncation)]
            let f32_answer = wrapped::joint::$name::joint_idm_f32(&black_box(JointIdmInput {
                position: [0.0, 0.0, $height as f32],
                rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
                actuator_rates: [0.01; 6],
                actuator_accelerations: [0.1; 6],
            }));
            line.push_str(&format!(
                "{}: joint_idm {:?}, joint_idm_f32 {:?}; ",
                stringify!($name),
                f64_answer.map(|out| out.forces),
                f32_answer.map(|out| out.forces),
            ));
        }};
    }
    joint!(sample, sample, sample_height);
    joint!(asymmetric, asymmetric, asymmetric_height);
    joint!(rotary, rotary, black_box(0.625));
    joint!(hexaglide, hexaglide, black_box(0.418));
    joint!(controller, controller::sample, sample_height);
    // The forces with run-time parameters (the file's, through black_box).
    macro_rules! with_parameters {
        ($name:ident, $height:expr) => {{
            use hexgen_generated::$name::{DdmInput, IdmInput, PARAMETERS, PARAMETERS_F32};
            let rotation = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
            let input = black_box(IdmInput {
                position: [0.0, 0.0, $height],
                rotation,
                velocity: [0.01; 3],
                angular_velocity: [0.0; 3],
                acceleration: [0.1; 3],
                angular_acceleration: [0.0; 3],
            });
            let f64_answer =
                wrapped::parameters::$name::idm_with_parameters(&input, &black_box(PARAMETERS));
            #[allow(clippy::cast_possible_truncation)]
            let f32_answer = wrapped::parameters::$name::idm_with_parameters_f32(
                &black_box(IdmInput {
                    position: [0.0, 0.0, $height as f32],
                    rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
                    velocity: [0.01; 3],
                    angular_velocity: [0.0; 3],
                    acceleration: [0.1; 3],
                    angular_acceleration: [0.0; 3],
                }),
                &black_box(PARAMETERS_F32),
            );
            let ddm_answer = wrapped::parameters::$name::ddm_with_parameters(
                &black_box(DdmInput {
                    position: [0.0, 0.0, $height],
                    rotation,
                    velocity: [0.01; 3],
                    angular_velocity: [0.0; 3],
                    forces: [100.0; 6],
                }),
                &black_box(PARAMETERS),
            );
            #[allow(clippy::cast_possible_truncation)]
            let ddm_f32_answer = wrapped::parameters::$name::ddm_with_parameters_f32(
                &black_box(DdmInput {
                    position: [0.0, 0.0, $height as f32],
                    rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
                    velocity: [0.01; 3],
                    angular_velocity: [0.0; 3],
                    forces: [100.0; 6],
                }),
                &black_box(PARAMETERS_F32),
            );
            line.push_str(&format!(
                "{}: idm_with_parameters {f64_answer:?}, idm_with_parameters_f32 {f32_answer:?}, \
                 ddm_with_parameters {ddm_answer:?}, ddm_with_parameters_f32 {ddm_f32_answer:?}; ",
                stringify!($name),
            ));
        }};
    }
    with_parameters!(sample, sample_height);
    with_parameters!(asymmetric, asymmetric_height);
    with_parameters!(rotary, black_box(0.625));
    with_parameters!(hexaglide, black_box(0.418));
    macro_rules! regressor {
        ($name:ident, $height:expr) => {{
            use hexgen_generated::regressor::$name::IdmInput;
            let input = IdmInput {
                position: [0.0, 0.0, $height],
                rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
                acceleration: [0.1; 3],
                ..IdmInput::default()
            };
            let w = wrapped::regressor::$name::regressor(&black_box(input));
            #[allow(clippy::cast_possible_truncation)]
            let w_f32 = wrapped::regressor::$name::regressor_f32(&black_box(IdmInput {
                position: [0.0, 0.0, $height as f32],
                rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
                acceleration: [0.1; 3],
                ..IdmInput::default()
            }));
            // The first row is enough to show that it ran.
            line.push_str(&format!(
                "{}: regressor {:?}, regressor_f32 {:?}; ",
                stringify!($name),
                w.map(|w| w[0]),
                w_f32.map(|w| w[0]),
            ));
        }};
    }
    regressor!(sample, sample_height);
    regressor!(rotary, black_box(0.625));
    {
        use hexgen_generated::batch::sample::{DdmInput, FkRatesInput, IdmInput};
        let heights = black_box([0.58, 0.6, 0.62, 2.0]);
        let states = heights.map(|height| IdmInput {
            position: [0.0, 0.0, height],
            rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            ..IdmInput::default()
        });
        // Two f64 states per call (one answered, one out of reach), four f32.
        let pair = [states[1], states[3]];
        let forces =
            wrapped::batch::idm_batch(&pair).map(|out| out.map(|o| o.forces).unwrap_or_default());
        let ddm = wrapped::batch::ddm_batch(&black_box(std::array::from_fn(|k| DdmInput {
            position: pair[k].position,
            rotation: pair[k].rotation,
            forces: forces[k],
            ..DdmInput::default()
        })));
        let rates = wrapped::batch::fk_rates_batch(&black_box(pair.map(|s| FkRatesInput {
            position: s.position,
            rotation: s.rotation,
            actuator_rates: [0.01; 6],
            actuator_accelerations: [0.1; 6],
        })));
        #[allow(clippy::cast_possible_truncation)]
        let f32_states = states.map(|s| IdmInput {
            position: s.position.map(|x| x as f32),
            rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            ..IdmInput::default()
        });
        let f32_idm = wrapped::batch::idm_batch_f32(&f32_states);
        let f32_ddm =
            wrapped::batch::ddm_batch_f32(&black_box(std::array::from_fn(|k| DdmInput {
                position: f32_states[k].position,
                rotation: f32_states[k].rotation,
                forces: f32_idm[k].map_or([0.0; 6], |o| o.forces),
                ..DdmInput::default()
            })));
        let f32_rates =
            wrapped::batch::fk_rates_batch_f32(&black_box(f32_states.map(|s| FkRatesInput {
                position: s.position,
                rotation: s.rotation,
                actuator_rates: [0.01; 6],
                actuator_accelerations: [0.1; 6],
            })));
        line.push_str(&format!(
            "batch: idm {:?}, ddm {:?}, fk_rates {:?}, idm_f32 {:?}, ddm_f32 {:?}, fk_rates_f32 {:?}; ",
            forces,
            ddm.map(|out| out.map(|o| o.acceleration)),
            rates.map(|out| out.map(|o| o.velocity)),
            f32_idm.map(|out| out.map(|o| o.forces)),
            f32_ddm.map(|out| out.map(|o| o.acceleration)),
            f32_rates.map(|out| out.map(|o| o.velocity)),
        ));
    }
    let mut controller = Controller::new();
    let forces = wrapped::control_step(&mut controller, black_box(3));
    line.push_str(&format!("firmware step 3: {forces:?}"));
    line
}
