//! Generated modules as [`Engine`]s, so every check runs on generated code
//! too: one adapter for every module, whatever its models.
//!
//! The adapter knows nothing of a model's fields: it passes numbers in
//! field order, through the module structs' `from_array` / `to_array` and
//! hexgen's [`Numbers`] on the state types, both following the model's one
//! description. It plays the caller the generated functions expect: it
//! checks the rotation (which they trust) when every input is finite, as
//! the reference does. Their errors carry no numbers, so for a message the
//! adapter takes them from the symbolic model's own checks over f64.

use hexgen::limits::{self, Check, ModelError};
use hexgen::model::fk::{self, Search};
use hexgen::model::{Ddm, FkRates, Idm, Model};
use hexgen::numbers::Numbers;
use hexgen::state::{DdmInput, DdmOutput, FkInput, FkOutput, FkSearchInput, IdmInput, IdmOutput};
use hexgen::{Engine, Geometry};

/// A generated refusal, without numbers: the variant and its legs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Refusal {
    NonFiniteInput,
    NotARotation,
    /// Which legs are out, in leg order.
    OutOfStroke([bool; 6]),
    UJointSingular(usize),
    Unreachable(usize),
    RailSingular(usize),
    CrankSingular(usize),
    PlatformSingular,
    MassMatrixSingular,
    FkNotConverged,
    NonFiniteResult,
}

impl Refusal {
    /// The refusal a [`ModelError`] is, for comparing engines.
    pub fn of(error: &ModelError) -> Refusal {
        match error {
            ModelError::NonFinite { .. } => Refusal::NonFiniteInput,
            ModelError::NotARotation { .. } => Refusal::NotARotation,
            ModelError::OutOfStroke { legs } => {
                let mut out = [false; 6];
                for miss in legs {
                    out[miss.leg] = true;
                }
                Refusal::OutOfStroke(out)
            }
            ModelError::UJointSingular { leg, .. } => Refusal::UJointSingular(*leg),
            ModelError::Unreachable { leg } => Refusal::Unreachable(*leg),
            ModelError::RailSingular { leg, .. } => Refusal::RailSingular(*leg),
            ModelError::CrankSingular { leg, .. } => Refusal::CrankSingular(*leg),
            ModelError::PlatformSingular { .. } => Refusal::PlatformSingular,
            ModelError::MassMatrixSingular => Refusal::MassMatrixSingular,
            ModelError::NonFiniteResult => Refusal::NonFiniteResult,
            // The IDM's measure, met by the forward kinematics.
            ModelError::FkSingular { .. } => Refusal::PlatformSingular,
            ModelError::FkNotConverged { .. } => Refusal::FkNotConverged,
            ModelError::AccelerationsWithoutRates | ModelError::NotSupported { .. } => {
                panic!("not a refusal of generated code: {error}")
            }
        }
    }
}

/// Which of a module's two precisions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Precision {
    F64,
    /// Inputs rounded to `f32`, outputs widened back.
    F32,
}

/// A generated module's functions, over numbers in field order; as an
/// [`Engine`], its f64 functions called as [`engine_answer`] says.
pub trait Generated: Engine {
    /// This as an [`Engine`] (without trait upcasting, stable only since Rust 1.86).
    fn as_engine(&self) -> &dyn Engine;

    /// Model `model` (its [`Model::NAME`]) in `precision` on `input`;
    /// `None` if the module has no such function.
    fn call(
        &self,
        model: &str,
        precision: Precision,
        input: &[f64],
    ) -> Option<Result<Vec<f64>, Refusal>>;

    /// The geometry the module was generated from.
    fn geometry(&self) -> &Geometry;

    fn idm_f64(&self, input: &IdmInput) -> Result<IdmOutput, Refusal> {
        answer::<Idm, Self>(self, Precision::F64, input)
    }
    fn ddm_f64(&self, input: &DdmInput) -> Result<DdmOutput, Refusal> {
        answer::<Ddm, Self>(self, Precision::F64, input)
    }
    fn idm_f32(&self, input: &IdmInput) -> Result<IdmOutput, Refusal> {
        answer::<Idm, Self>(self, Precision::F32, input)
    }
    fn ddm_f32(&self, input: &DdmInput) -> Result<DdmOutput, Refusal> {
        answer::<Ddm, Self>(self, Precision::F32, input)
    }
}

/// Model `M` of a generated module, over hexgen's state types, with no
/// check added (the rotation is trusted, as the functions do).
pub fn answer<M: Model, G: Generated + ?Sized>(
    generated: &G,
    precision: Precision,
    input: &M::Input<f64>,
) -> Result<M::Output<f64>, Refusal> {
    let numbers = generated
        .call(M::NAME, precision, &input.to_numbers())
        .unwrap_or_else(|| panic!("the module has no `{}`", M::NAME))?;
    Ok(M::Output::<f64>::from_numbers(numbers)
        .unwrap_or_else(|| panic!("`{}` gives one number per output", M::NAME)))
}

/// Model `M` of a generated module as an [`Engine`] answers it: the
/// rotation checked first when every input is finite, a refusal given the
/// numbers of the symbolic model's checks.
pub fn engine_answer<M: Model, G: Generated + ?Sized>(
    generated: &G,
    input: &M::Input<f64>,
) -> Result<M::Output<f64>, ModelError> {
    let finite = hexgen::state::check_finite_input(input);
    if finite.is_ok() {
        hexgen::engine::check_input::<M>(input)?;
    }
    answer::<M, G>(generated, Precision::F64, input).map_err(|refusal| match refusal {
        Refusal::NonFiniteInput => finite
            .err()
            .unwrap_or(ModelError::NonFinite { what: "input" }),
        Refusal::NonFiniteResult => ModelError::NonFiniteResult,
        refusal => {
            let answer = M::equations(generated.geometry(), input);
            let checks: Vec<(Check, f64)> = answer.checks;
            match limits::verdict(&checks) {
                Err(error) if Refusal::of(&error) == refusal => error,
                // The symbolic model over f64 passes where the code refused:
                // the kind is the code's, the numbers unknown.
                _ => unknown_numbers(refusal),
            }
        }
    })
}

/// The error of `refusal` with its numbers unknown (NaN).
fn unknown_numbers(refusal: Refusal) -> ModelError {
    match refusal {
        Refusal::NonFiniteInput => ModelError::NonFinite { what: "input" },
        Refusal::NotARotation => ModelError::NotARotation {
            deviation: f64::NAN,
            determinant: f64::NAN,
        },
        Refusal::OutOfStroke(_) => ModelError::OutOfStroke { legs: Vec::new() },
        Refusal::UJointSingular(leg) => ModelError::UJointSingular {
            leg,
            sine: f64::NAN,
        },
        Refusal::Unreachable(leg) => ModelError::Unreachable { leg },
        Refusal::RailSingular(leg) => ModelError::RailSingular {
            leg,
            cosine: f64::NAN,
        },
        Refusal::CrankSingular(leg) => ModelError::CrankSingular {
            leg,
            cosine: f64::NAN,
        },
        Refusal::PlatformSingular => ModelError::PlatformSingular { rcond: f64::NAN },
        Refusal::MassMatrixSingular => ModelError::MassMatrixSingular,
        Refusal::FkNotConverged => ModelError::FkNotConverged {
            iterations: limits::FK_MAX_ITERATIONS,
            residual: f64::NAN,
        },
        Refusal::NonFiniteResult => ModelError::NonFiniteResult,
    }
}

/// The generated `fk` (or `fk_f32`) of a module from `input`'s guess.
pub fn search<G: Generated + ?Sized>(
    generated: &G,
    precision: Precision,
    input: &FkSearchInput,
) -> Result<Search, Refusal> {
    let numbers = generated
        .call("fk", precision, &input.to_numbers())
        .unwrap_or_else(|| panic!("the module has no `fk`"))?;
    let [p0, p1, p2, r @ .., iterations, residual]: [f64; 14] = numbers
        .try_into()
        .unwrap_or_else(|_| panic!("`fk` gives a pose, its steps and residual"));
    let rotation = [[r[0], r[1], r[2]], [r[3], r[4], r[5]], [r[6], r[7], r[8]]];
    Ok(Search {
        position: [p0, p1, p2],
        rotation,
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        iterations: iterations as usize,
        residual,
    })
}

/// The forward kinematics of a generated module as an [`Engine`] answers
/// it: the engines' checks before the search (`fk::search_input`), the
/// module's `fk` from the guess, then its `fk_rates` at the answer when
/// rates are given; a refusal given the numbers of the symbolic model's
/// own search over f64.
pub fn engine_fk<G: Generated + ?Sized>(
    generated: &G,
    input: &FkInput,
) -> Result<FkOutput, ModelError> {
    let geometry = generated.geometry();
    let start = fk::search_input(geometry, input)?;
    let model = || fk::search(&start, |at| fk::fk_step(geometry, at));
    let found = search(generated, Precision::F64, &start).map_err(|refusal| match model() {
        Err(error) if Refusal::of(&error) == refusal => error,
        _ => unknown_numbers(refusal),
    })?;
    found.answer(input, |at| {
        answer::<FkRates, G>(generated, Precision::F64, at).map_err(|refusal| match refusal {
            Refusal::PlatformSingular => ModelError::FkSingular {
                iteration: found.iterations,
                rcond: f64::NAN,
            },
            refusal => unknown_numbers(refusal),
        })
    })
}

/// Rounds to the nearest `f32`: the point of the f32 functions.
#[allow(clippy::cast_possible_truncation)]
pub fn narrow(x: f64) -> f32 {
    x as f32
}

/// Declares `$name`, a [`Generated`] over the generated module `$module`:
/// one line per model it has (`idm`, `ddm`, `fk`, `fk_rates`, and with
/// `joint` the opt-in `joint_idm`), in f64 and f32.
#[macro_export]
macro_rules! adapter {
    // A module of a robot with RUS or PUS legs (`legs.md`): its `Error` has
    // their refusals too.
    ($name:ident, $($module:ident)::+, leg_kinds $(, $joint:ident)?) => {
        $crate::adapter!(
            @ $name,
            [$($module)::+],
            [Unreachable, RailSingular, CrankSingular],
            [$($joint)?]
        );
    };
    ($name:ident, $($module:ident)::+ $(, $joint:ident)?) => {
        $crate::adapter!(@ $name, [$($module)::+], [], [$($joint)?]);
    };
    (@ $name:ident, [$($module:ident)::+], [$($extra:ident),*], [$($joint:ident)?]) => {
        #[doc = concat!("`", stringify!($($module)::+), "` as a [`Generated`]($crate::generated::Generated).")]
        pub struct $name(pub hexgen::Geometry);

        impl From<$($module)::+::Error> for $crate::generated::Refusal {
            fn from(error: $($module)::+::Error) -> Self {
                use $($module)::+::Error;
                use $crate::generated::Refusal;
                match error {
                    Error::NonFiniteInput => Refusal::NonFiniteInput,
                    Error::NotARotation => Refusal::NotARotation,
                    Error::OutOfStroke { legs } => Refusal::OutOfStroke(legs),
                    Error::UJointSingular { leg } => Refusal::UJointSingular(leg),
                    Error::PlatformSingular => Refusal::PlatformSingular,
                    Error::MassMatrixSingular => Refusal::MassMatrixSingular,
                    Error::FkNotConverged => Refusal::FkNotConverged,
                    Error::NonFiniteResult => Refusal::NonFiniteResult,
                    $(Error::$extra { leg } => Refusal::$extra(leg),)*
                }
            }
        }

        impl hexgen::Engine for $name {
            fn idm(
                &self,
                input: &hexgen::state::IdmInput,
            ) -> Result<hexgen::state::IdmOutput, hexgen::ModelError> {
                $crate::generated::engine_answer::<hexgen::model::Idm, Self>(self, input)
            }
            fn ddm(
                &self,
                input: &hexgen::state::DdmInput,
            ) -> Result<hexgen::state::DdmOutput, hexgen::ModelError> {
                $crate::generated::engine_answer::<hexgen::model::Ddm, Self>(self, input)
            }
            fn fk(
                &self,
                input: &hexgen::state::FkInput,
            ) -> Result<hexgen::state::FkOutput, hexgen::ModelError> {
                $crate::generated::engine_fk(self, input)
            }
        }

        impl $crate::generated::Generated for $name {
            fn as_engine(&self) -> &dyn hexgen::Engine {
                self
            }

            fn geometry(&self) -> &hexgen::Geometry {
                &self.0
            }

            fn call(
                &self,
                model: &str,
                precision: $crate::generated::Precision,
                input: &[f64],
            ) -> Option<Result<Vec<f64>, $crate::generated::Refusal>> {
                use $($module)::+ as m;
                use $crate::generated::{Precision, narrow};
                macro_rules! call {
                    ($function:path, $input:ident, $float:ty, $to:expr, $from:expr) => {{
                        let numbers: Vec<$float> = input.iter().copied().map($to).collect();
                        let numbers = numbers.try_into().unwrap_or_else(|_| {
                            panic!("{} numbers for {}", input.len(), stringify!($input))
                        });
                        $function(&m::$input::from_array(numbers))
                            .map(|out| out.to_array().into_iter().map($from).collect())
                            .map_err(Into::into)
                    }};
                }
                // The search's output holds a count: its numbers by hand.
                macro_rules! fk {
                    ($function:path, $float:ty, $to:expr, $from:expr) => {{
                        let numbers: Vec<$float> = input.iter().copied().map($to).collect();
                        let numbers = numbers.try_into().unwrap_or_else(|_| {
                            panic!("{} numbers for FkInput", input.len())
                        });
                        $function(&m::FkInput::from_array(numbers))
                            .map(|out| {
                                let mut n: Vec<f64> = out.position.into_iter().map($from).collect();
                                n.extend(out.rotation.into_iter().flatten().map($from));
                                #[allow(clippy::cast_precision_loss)]
                                n.push(out.iterations as f64);
                                n.push($from(out.residual));
                                n
                            })
                            .map_err(Into::into)
                    }};
                }
                Some(match (model, precision) {
                    ("idm", Precision::F64) => call!(m::idm, IdmInput, f64, |x| x, |x| x),
                    ("idm", Precision::F32) => call!(m::idm_f32, IdmInput, f32, narrow, f64::from),
                    ("ddm", Precision::F64) => call!(m::ddm, DdmInput, f64, |x| x, |x| x),
                    ("ddm", Precision::F32) => call!(m::ddm_f32, DdmInput, f32, narrow, f64::from),
                    ("fk", Precision::F64) => fk!(m::fk, f64, |x| x, |x| x),
                    ("fk", Precision::F32) => fk!(m::fk_f32, f32, narrow, f64::from),
                    ("fk_rates", Precision::F64) => {
                        call!(m::fk_rates, FkRatesInput, f64, |x| x, |x| x)
                    }
                    ("fk_rates", Precision::F32) => {
                        call!(m::fk_rates_f32, FkRatesInput, f32, narrow, f64::from)
                    }
                    $(
                        ("joint_idm", Precision::F64) => {
                            let _ = stringify!($joint);
                            call!(m::joint_idm, JointIdmInput, f64, |x| x, |x| x)
                        }
                        ("joint_idm", Precision::F32) => {
                            call!(m::joint_idm_f32, JointIdmInput, f32, narrow, f64::from)
                        }
                    )?
                    _ => return None,
                })
            }
        }
    };
}

// The examples with massless legs, for the statics check, and the sample
// scaled by 1e-4 and 1e3, for the invariance of every threshold to units
// (generated by the macro, the second way in).
hexgen_macros::hexapod!("geometries/sample-massless.toml");
hexgen_macros::hexapod!("geometries/asymmetric-massless.toml");
hexgen_macros::hexapod!("geometries/sample-micro.toml");
hexgen_macros::hexapod!("geometries/sample-large.toml");

adapter!(GeneratedSample, hexgen_generated::sample, joint);
adapter!(GeneratedAsymmetric, hexgen_generated::asymmetric, joint);
adapter!(GeneratedSamplePayload, hexgen_generated::sample_payload);
adapter!(GeneratedRotary, hexgen_generated::rotary, leg_kinds, joint);
adapter!(
    GeneratedHexaglide,
    hexgen_generated::hexaglide,
    leg_kinds,
    joint
);
adapter!(
    GeneratedSampleController,
    hexgen_generated::controller::sample
);
adapter!(GeneratedSampleMassless, sample_massless);
adapter!(GeneratedAsymmetricMassless, asymmetric_massless);
adapter!(GeneratedSampleMicro, sample_micro);
adapter!(GeneratedSampleLarge, sample_large);

/// The generated module of the example `name` (`sample`, `asymmetric`,
/// `rotary` or `hexaglide` in `hexgen-generated`, or the scaled `sample-micro` and `sample-large`
/// of `tests/geometries`), for `geometry` (that example's).
pub fn example(name: &str, geometry: &Geometry) -> Option<Box<dyn Generated>> {
    match name {
        "sample" => Some(Box::new(GeneratedSample(geometry.clone()))),
        "asymmetric" => Some(Box::new(GeneratedAsymmetric(geometry.clone()))),
        "rotary" => Some(Box::new(GeneratedRotary(geometry.clone()))),
        "hexaglide" => Some(Box::new(GeneratedHexaglide(geometry.clone()))),
        "sample-micro" => Some(Box::new(GeneratedSampleMicro(geometry.clone()))),
        "sample-large" => Some(Box::new(GeneratedSampleLarge(geometry.clone()))),
        _ => None,
    }
}

/// The generated engines whose geometry is `geometry` (as far as the models
/// see it: its name, home and workspace aside), with their names.
pub fn engines(geometry: &Geometry) -> Vec<(&'static str, Box<dyn Engine>)> {
    let root = crate::workspace_root();
    let massless = |name: &str| root.join(format!("tests/geometries/{name}-massless.toml"));
    let scaled = |name: &str| root.join(format!("tests/geometries/sample-{name}.toml"));
    type Make = fn(Geometry) -> Box<dyn Engine>;
    let candidates: [(&'static str, std::path::PathBuf, Make); 9] = [
        ("generated", crate::geometry_path("rotary"), |g| {
            Box::new(GeneratedRotary(g))
        }),
        ("generated", crate::geometry_path("hexaglide"), |g| {
            Box::new(GeneratedHexaglide(g))
        }),
        ("generated", crate::geometry_path("sample"), |g| {
            Box::new(GeneratedSample(g))
        }),
        ("generated", crate::geometry_path("asymmetric"), |g| {
            Box::new(GeneratedAsymmetric(g))
        }),
        ("generated", crate::geometry_path("sample-payload"), |g| {
            Box::new(GeneratedSamplePayload(g))
        }),
        ("generated (macro)", massless("sample"), |g| {
            Box::new(GeneratedSampleMassless(g))
        }),
        ("generated (macro)", massless("asymmetric"), |g| {
            Box::new(GeneratedAsymmetricMassless(g))
        }),
        ("generated (macro)", scaled("micro"), |g| {
            Box::new(GeneratedSampleMicro(g))
        }),
        ("generated (macro)", scaled("large"), |g| {
            Box::new(GeneratedSampleLarge(g))
        }),
    ];
    candidates
        .into_iter()
        .filter(|(_, path, _)| {
            let source = Geometry::from_path(path).unwrap_or_else(|e| panic!("{e}"));
            same_models(&source, geometry)
        })
        .map(|(name, _, engine)| (name, engine(geometry.clone())))
        .collect()
}

/// Whether two geometries have the same models: equal but for the name,
/// the home pose and the workspace box, which the models do not read.
pub fn same_models(a: &Geometry, b: &Geometry) -> bool {
    let mut b = b.clone();
    b.name.clone_from(&a.name);
    b.home = a.home;
    b.workspace = a.workspace;
    *a == b
}
