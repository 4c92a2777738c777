//! The generated example modules (`hexgen-generated`) as [`Engine`]s, so
//! the physics checks run on generated code too.
//!
//! Each adapter converts the state types to the module's plain structs and
//! back, and plays the caller the generated functions expect: it checks
//! the rotation (which they trust) between their non-finite check and the
//! rest, as the reference does. Their errors carry no numbers, so the
//! adapter recomputes the ones [`ModelError`] shows (the non-finite key,
//! the leg length, the U-joint sine, the platform conditioning) from the
//! state, for the message only.

use hexgen::limits::{self, ModelError};
use hexgen::state::{
    DdmInput, DdmOutput, IdmInput, IdmOutput, PlatformAcceleration, PlatformState,
};
use hexgen::{Engine, Geometry};
use nalgebra::{Matrix3, Vector3};

/// The generated error kinds, common to every module.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Refusal {
    NonFiniteInput,
    OutOfStroke(usize),
    UJointSingular(usize),
    PlatformSingular,
    MassMatrixSingular,
    NonFiniteResult,
}

/// A generated module's four functions over the state types: inputs
/// converted (rounded to `f32` for the `f32` pair), outputs widened back to
/// `f64`, no check added (the rotation is trusted, as the functions do).
pub trait Generated: Engine {
    /// This as an [`Engine`] (without trait upcasting, for Rust 1.85).
    fn as_engine(&self) -> &dyn Engine;
    fn idm_f64(&self, input: &IdmInput) -> Result<IdmOutput, Refusal>;
    fn ddm_f64(&self, input: &DdmInput) -> Result<DdmOutput, Refusal>;
    fn idm_f32(&self, input: &IdmInput) -> Result<IdmOutput, Refusal>;
    fn ddm_f32(&self, input: &DdmInput) -> Result<DdmOutput, Refusal>;
}

fn narrow<const N: usize>(x: [f64; N]) -> [f32; N] {
    // Rounding to the nearest f32 is the point.
    #[allow(clippy::cast_possible_truncation)]
    x.map(|v| v as f32)
}

fn widen<const N: usize>(x: [f32; N]) -> [f64; N] {
    x.map(f64::from)
}

/// Declares a `Refusal` conversion, an [`Engine`] and [`Generated`] over one
/// generated module.
macro_rules! adapter {
    ($engine:ident, $($module:ident)::+) => {
        #[doc = concat!("`", stringify!($($module)::+), "`'s functions as an [`Engine`] (f64) and [`Generated`].")]
        pub struct $engine {
            geometry: Geometry,
        }

        impl $engine {
            /// `geometry` must be the one the module was generated from; it
            /// only serves the numbers of error messages.
            pub fn new(geometry: Geometry) -> Self {
                $engine { geometry }
            }
        }

        impl From<$($module)::+::Error> for Refusal {
            fn from(error: $($module)::+::Error) -> Self {
                use $($module)::+::Error;
                match error {
                    Error::NonFiniteInput => Refusal::NonFiniteInput,
                    Error::OutOfStroke { leg } => Refusal::OutOfStroke(leg),
                    Error::UJointSingular { leg } => Refusal::UJointSingular(leg),
                    Error::PlatformSingular => Refusal::PlatformSingular,
                    Error::MassMatrixSingular => Refusal::MassMatrixSingular,
                    Error::NonFiniteResult => Refusal::NonFiniteResult,
                }
            }
        }

        impl Generated for $engine {
            fn as_engine(&self) -> &dyn Engine {
                self
            }

            fn idm_f64(&self, input: &IdmInput) -> Result<IdmOutput, Refusal> {
                use $($module)::+ as m;
                let s = &input.state;
                let out = m::idm(&m::IdmInput {
                    position: s.position,
                    rotation: s.rotation,
                    velocity: s.velocity,
                    angular_velocity: s.angular_velocity,
                    acceleration: input.accel.acceleration,
                    angular_acceleration: input.accel.angular_acceleration,
                })?;
                Ok(IdmOutput {
                    forces: out.forces,
                    joint_positions: out.joint_positions,
                    joint_velocities: out.joint_velocities,
                    joint_accelerations: out.joint_accelerations,
                    spherical_forces: out.spherical_forces,
                })
            }

            fn ddm_f64(&self, input: &DdmInput) -> Result<DdmOutput, Refusal> {
                use $($module)::+ as m;
                let s = &input.state;
                let out = m::ddm(&m::DdmInput {
                    position: s.position,
                    rotation: s.rotation,
                    velocity: s.velocity,
                    angular_velocity: s.angular_velocity,
                    forces: input.forces,
                })?;
                Ok(DdmOutput {
                    accel: PlatformAcceleration {
                        acceleration: out.acceleration,
                        angular_acceleration: out.angular_acceleration,
                    },
                    joint_accelerations: out.joint_accelerations,
                })
            }

            fn idm_f32(&self, input: &IdmInput) -> Result<IdmOutput, Refusal> {
                use $($module)::+ as m;
                let s = &input.state;
                let out = m::idm_f32(&m::IdmInput {
                    position: narrow(s.position),
                    rotation: s.rotation.map(narrow),
                    velocity: narrow(s.velocity),
                    angular_velocity: narrow(s.angular_velocity),
                    acceleration: narrow(input.accel.acceleration),
                    angular_acceleration: narrow(input.accel.angular_acceleration),
                })?;
                Ok(IdmOutput {
                    forces: widen(out.forces),
                    joint_positions: out.joint_positions.map(widen),
                    joint_velocities: out.joint_velocities.map(widen),
                    joint_accelerations: out.joint_accelerations.map(widen),
                    spherical_forces: out.spherical_forces.map(widen),
                })
            }

            fn ddm_f32(&self, input: &DdmInput) -> Result<DdmOutput, Refusal> {
                use $($module)::+ as m;
                let s = &input.state;
                let out = m::ddm_f32(&m::DdmInput {
                    position: narrow(s.position),
                    rotation: s.rotation.map(narrow),
                    velocity: narrow(s.velocity),
                    angular_velocity: narrow(s.angular_velocity),
                    forces: narrow(input.forces),
                })?;
                Ok(DdmOutput {
                    accel: PlatformAcceleration {
                        acceleration: widen(out.acceleration),
                        angular_acceleration: widen(out.angular_acceleration),
                    },
                    joint_accelerations: out.joint_accelerations.map(widen),
                })
            }
        }

        impl Engine for $engine {
            fn idm(&self, input: &IdmInput) -> Result<IdmOutput, ModelError> {
                let keys = idm_keys(input);
                caller_checks(&keys, &input.state)?;
                self.idm_f64(input)
                    .map_err(|e| model_error(e, &self.geometry, &keys, &input.state))
            }

            fn ddm(&self, input: &DdmInput) -> Result<DdmOutput, ModelError> {
                let keys = ddm_keys(input);
                caller_checks(&keys, &input.state)?;
                self.ddm_f64(input)
                    .map_err(|e| model_error(e, &self.geometry, &keys, &input.state))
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

adapter!(GeneratedSample, hexgen_generated::sample);
adapter!(GeneratedAsymmetric, hexgen_generated::asymmetric);
adapter!(GeneratedSamplePayload, hexgen_generated::sample_payload);
adapter!(GeneratedSampleMassless, sample_massless);
adapter!(GeneratedAsymmetricMassless, asymmetric_massless);
adapter!(GeneratedSampleMicro, sample_micro);
adapter!(GeneratedSampleLarge, sample_large);

/// The generated module of the example `name` (`sample` or `asymmetric`
/// in `hexgen-generated`, or the scaled `sample-micro` and `sample-large`
/// of `tests/geometries`), for `geometry` (that example's).
pub fn example(name: &str, geometry: &Geometry) -> Option<Box<dyn Generated>> {
    match name {
        "sample" => Some(Box::new(GeneratedSample::new(geometry.clone()))),
        "asymmetric" => Some(Box::new(GeneratedAsymmetric::new(geometry.clone()))),
        "sample-micro" => Some(Box::new(GeneratedSampleMicro::new(geometry.clone()))),
        "sample-large" => Some(Box::new(GeneratedSampleLarge::new(geometry.clone()))),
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
    let candidates: [(&'static str, std::path::PathBuf, Make); 7] = [
        ("generated", crate::geometry_path("sample"), |g| {
            Box::new(GeneratedSample::new(g))
        }),
        ("generated", crate::geometry_path("asymmetric"), |g| {
            Box::new(GeneratedAsymmetric::new(g))
        }),
        ("generated", crate::geometry_path("sample-payload"), |g| {
            Box::new(GeneratedSamplePayload::new(g))
        }),
        ("generated (macro)", massless("sample"), |g| {
            Box::new(GeneratedSampleMassless::new(g))
        }),
        ("generated (macro)", massless("asymmetric"), |g| {
            Box::new(GeneratedAsymmetricMassless::new(g))
        }),
        ("generated (macro)", scaled("micro"), |g| {
            Box::new(GeneratedSampleMicro::new(g))
        }),
        ("generated (macro)", scaled("large"), |g| {
            Box::new(GeneratedSampleLarge::new(g))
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

type Keys<'a> = Vec<(&'static str, &'a [f64])>;

fn state_keys(s: &PlatformState) -> Keys<'_> {
    vec![
        ("position", &s.position[..]),
        ("rotation", s.rotation.as_flattened()),
        ("velocity", &s.velocity[..]),
        ("angular_velocity", &s.angular_velocity[..]),
    ]
}

fn idm_keys(input: &IdmInput) -> Keys<'_> {
    let mut keys = state_keys(&input.state);
    keys.push(("acceleration", &input.accel.acceleration[..]));
    keys.push((
        "angular_acceleration",
        &input.accel.angular_acceleration[..],
    ));
    keys
}

fn ddm_keys(input: &DdmInput) -> Keys<'_> {
    let mut keys = state_keys(&input.state);
    keys.push(("forces", &input.forces[..]));
    keys
}

/// The first key (in `eval.md`'s order) holding a non-finite number.
fn non_finite(keys: &Keys<'_>) -> Option<&'static str> {
    keys.iter()
        .find(|(_, numbers)| numbers.iter().any(|x| !x.is_finite()))
        .map(|&(what, _)| what)
}

/// What the caller of a generated function checks: the rotation, once
/// every input is finite (a non-finite input is the function's to report).
fn caller_checks(keys: &Keys<'_>, state: &PlatformState) -> Result<(), ModelError> {
    match non_finite(keys) {
        Some(_) => Ok(()),
        None => limits::check_rotation(&state.rotation),
    }
}

/// The [`ModelError`] of a generated refusal, its numbers recomputed.
fn model_error(
    refusal: Refusal,
    geometry: &Geometry,
    keys: &Keys<'_>,
    state: &PlatformState,
) -> ModelError {
    match refusal {
        Refusal::NonFiniteInput => ModelError::NonFinite {
            what: non_finite(keys).unwrap_or("input"),
        },
        Refusal::OutOfStroke(leg) => ModelError::OutOfStroke {
            leg,
            length: leg_vector(geometry, state, leg).norm(),
            stroke: geometry.legs[leg].actuator.stroke,
        },
        Refusal::UJointSingular(leg) => {
            let u = leg_vector(geometry, state, leg).normalize();
            let s = Vector3::from(geometry.legs[leg].u_axis);
            ModelError::UJointSingular {
                leg,
                sine: s.cross(&u).norm(),
            }
        }
        Refusal::PlatformSingular => {
            let rotation = rotation(state);
            let columns = std::array::from_fn(|i| {
                let u = leg_vector(geometry, state, i).normalize();
                let r = rotation * Vector3::from(geometry.legs[i].platform);
                let m = r.cross(&u);
                [u[0], u[1], u[2], m[0], m[1], m[2]]
            });
            ModelError::PlatformSingular {
                rcond: limits::platform_rcond(&columns, limits::platform_radius(geometry)),
            }
        }
        Refusal::MassMatrixSingular => ModelError::MassMatrixSingular,
        Refusal::NonFiniteResult => ModelError::NonFiniteResult,
    }
}

fn rotation(state: &PlatformState) -> Matrix3<f64> {
    Matrix3::from_fn(|i, j| state.rotation[i][j])
}

/// `L = p + R b − A` of leg `leg`.
fn leg_vector(geometry: &Geometry, state: &PlatformState, leg: usize) -> Vector3<f64> {
    let spec = &geometry.legs[leg];
    Vector3::from(state.position) + rotation(state) * Vector3::from(spec.platform)
        - Vector3::from(spec.base)
}
