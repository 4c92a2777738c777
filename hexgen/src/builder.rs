//! `hexgen::Builder`: generate a geometry's module from a build script, in
//! the style of prost-build.
//!
//! ```no_run
//! // In build.rs's `main`:
//! hexgen::Builder::new()
//!     .geometry("geometries/sample.toml")
//!     .compile()
//!     .unwrap_or_else(|error| panic!("{error}"));
//! ```
//!
//! writes `$OUT_DIR/sample.rs` (only when its bytes change, so that an
//! unchanged geometry does not rebuild the crate), which the crate includes
//! with `include!(concat!(env!("OUT_DIR"), "/sample.rs"));` to get `pub mod
//! sample`. The crate depends on `libm` unless `.math(Math::Std)`.
//! `.outputs("idm", &["forces"])` emits an IDM that computes the forces
//! alone (no joint angles, no spherical forces).
//! [`Builder::generate`] hands the code back instead of writing it.

use std::fmt;
use std::path::{Path, PathBuf};

use crate::emit::{self, Math, Options, Outputs, OutputsError, Precision};
use crate::geometry::{Geometry, GeometryError};

/// Generates the modules of geometry files into a directory.
#[derive(Clone, Debug, Default)]
pub struct Builder {
    geometries: Vec<PathBuf>,
    out_dir: Option<PathBuf>,
    math: Math,
    precision: Precision,
    /// `(model, output keys)` as given, checked by [`Builder::generate`].
    outputs: Vec<(String, Vec<String>)>,
    batch: bool,
    joint_idm: bool,
    parameters: bool,
    regressor: bool,
}

/// Why [`Builder::compile`] failed.
#[derive(Debug)]
pub enum BuildError {
    /// A geometry file was refused (its file, line and key are in the error).
    Geometry(GeometryError),
    /// Two geometry files would write the same module.
    SameModule {
        module: String,
        first: PathBuf,
        second: PathBuf,
    },
    /// Neither [`Builder::out_dir`] nor `OUT_DIR` (set by Cargo for build
    /// scripts) says where to write.
    NoOutDir,
    /// An output choice names what no model has (or names nothing).
    Outputs(OutputsError),
    /// Run-time parameters or the regressor were asked for a geometry
    /// whose base parameters could not be found.
    Parameters {
        path: PathBuf,
        error: crate::parameters::BaseError,
    },
    /// Writing a module failed.
    Write {
        path: PathBuf,
        error: std::io::Error,
    },
}

impl fmt::Display for BuildError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BuildError::Geometry(error) => write!(f, "{error}"),
            BuildError::SameModule {
                module,
                first,
                second,
            } => write!(
                f,
                "{} and {} would both generate module `{module}`",
                first.display(),
                second.display()
            ),
            BuildError::NoOutDir => write!(
                f,
                "OUT_DIR is not set: call `.out_dir(…)` outside a build script"
            ),
            BuildError::Outputs(error) => write!(f, "{error}"),
            BuildError::Parameters { path, error } => {
                write!(
                    f,
                    "{}: no base parameters for run-time parameters or the regressor: {error}",
                    shown(path)
                )
            }
            BuildError::Write { path, error } => {
                write!(f, "cannot write {}: {error}", path.display())
            }
        }
    }
}

impl std::error::Error for BuildError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            BuildError::Geometry(error) => Some(error),
            BuildError::Outputs(error) => Some(error),
            BuildError::Write { error, .. } => Some(error),
            _ => None,
        }
    }
}

impl From<GeometryError> for BuildError {
    fn from(error: GeometryError) -> Self {
        BuildError::Geometry(error)
    }
}

impl Builder {
    pub fn new() -> Self {
        Builder::default()
    }

    /// Adds a geometry file; its module is named after its `name` key
    /// ([`emit::module_name`]) and written to `<module>.rs`.
    pub fn geometry(mut self, path: impl AsRef<Path>) -> Self {
        self.geometries.push(path.as_ref().to_path_buf());
        self
    }

    /// Where square roots, `atan2` and `asin` come from ([`Math::Libm`] by default).
    pub fn math(mut self, math: Math) -> Self {
        self.math = math;
        self
    }

    /// Which float types to emit ([`Precision::Both`] by default).
    pub fn precision(mut self, precision: Precision) -> Self {
        self.precision = precision;
        self
    }

    /// Model `model` (`"idm"`) computes only the outputs `outputs`
    /// (`&["forces"]`, its output struct's keys), and its output struct
    /// holds only them: what is not needed for them leaves the code. Every
    /// output of every model by default. Names are checked by
    /// [`Builder::generate`] ([`emit::Outputs::keep`]).
    pub fn outputs(mut self, model: &str, outputs: &[&str]) -> Self {
        let outputs = outputs.iter().map(|s| (*s).to_string()).collect();
        self.outputs.push((model.to_string(), outputs));
        self
    }

    /// Also emit the batch functions (`idm_batch`, …: two states per call,
    /// four for `idm_batch_f32`, side by side in SIMD lanes). Off by default;
    /// the crate then depends on `wide` (`default-features = false` for
    /// `no_std`).
    pub fn batch(mut self, batch: bool) -> Self {
        self.batch = batch;
        self
    }

    /// Also emit the joint-space IDM (`joint_idm`: the twist, acceleration
    /// and IDM from the actuators' rates and accelerations at the pose `fk`
    /// found). Off by default.
    pub fn joint_idm(mut self, joint_idm: bool) -> Self {
        self.joint_idm = joint_idm;
        self
    }

    /// Also emit the IDM's forces and the DDM's platform acceleration with
    /// base parameters given at run time (`idm_with_parameters`,
    /// `ddm_with_parameters`, `Parameters`, `PARAMETERS`: the file's
    /// values). Off by default.
    pub fn parameters(mut self, parameters: bool) -> Self {
        self.parameters = parameters;
        self
    }

    /// Also emit the base regressor (`regressor`: the IDM's forces per
    /// unit of each base parameter, for identification or adaptation on
    /// the robot; with `Parameters` and `PARAMETER_NAMES`). Off by default.
    pub fn regressor(mut self, regressor: bool) -> Self {
        self.regressor = regressor;
        self
    }

    /// The directory to write to, instead of `$OUT_DIR`.
    pub fn out_dir(mut self, dir: impl AsRef<Path>) -> Self {
        self.out_dir = Some(dir.as_ref().to_path_buf());
        self
    }

    /// Reads every geometry and generates its module, without writing
    /// anything: `(module name, code)` in the order the geometries were
    /// added. Prints `cargo:rerun-if-changed` for each file, so that Cargo
    /// reruns the build script when one is edited.
    pub fn generate(&self) -> Result<Vec<(String, String)>, BuildError> {
        let mut outputs = Outputs::all();
        for (model, kept) in &self.outputs {
            let kept: Vec<&str> = kept.iter().map(String::as_str).collect();
            outputs = outputs.keep(model, &kept).map_err(BuildError::Outputs)?;
        }
        outputs
            .emitted(self.joint_idm)
            .map_err(BuildError::Outputs)?;
        let mut modules: Vec<(String, &PathBuf, Geometry)> = Vec::new();
        for path in &self.geometries {
            println!("cargo:rerun-if-changed={}", path.display());
            let geometry = Geometry::from_path(path)?;
            if self.parameters || self.regressor {
                crate::parameters::Base::of(&geometry, crate::parameters::SEED).map_err(
                    |error| BuildError::Parameters {
                        path: path.clone(),
                        error,
                    },
                )?;
            }
            let module = emit::module_name(&geometry.name);
            if let Some((_, first, _)) = modules.iter().find(|(m, _, _)| *m == module) {
                return Err(BuildError::SameModule {
                    module,
                    first: (*first).clone(),
                    second: path.clone(),
                });
            }
            modules.push((module, path, geometry));
        }
        Ok(modules
            .into_iter()
            .map(|(module, path, geometry)| {
                let options = Options {
                    math: self.math,
                    precision: self.precision,
                    module_name: Some(module.clone()),
                    source: Some(shown(path)),
                    track: None,
                    outputs: outputs.clone(),
                    batch: self.batch,
                    joint_idm: self.joint_idm,
                    parameters: self.parameters,
                    regressor: self.regressor,
                };
                let code = emit::render(&geometry, &options);
                (module, code)
            })
            .collect())
    }

    /// [`Builder::generate`], then writes each module to `<module>.rs` in
    /// the output directory, but only where the file's bytes differ: a
    /// rewritten identical file would make Cargo rebuild the crate that
    /// includes it. Nothing is written if a geometry is refused.
    pub fn compile(self) -> Result<(), BuildError> {
        let out_dir = match self.out_dir.clone() {
            Some(dir) => dir,
            None => std::env::var_os("OUT_DIR")
                .map(PathBuf::from)
                .ok_or(BuildError::NoOutDir)?,
        };
        for (module, code) in self.generate()? {
            let file = out_dir.join(format!("{module}.rs"));
            write_if_changed(&file, &code)
                .map_err(|error| BuildError::Write { path: file, error })?;
        }
        Ok(())
    }
}

/// Writes `code` to `file` unless it already holds exactly these bytes.
fn write_if_changed(file: &Path, code: &str) -> std::io::Result<()> {
    match std::fs::read(file) {
        Ok(existing) if existing == code.as_bytes() => Ok(()),
        _ => std::fs::write(file, code),
    }
}

/// `path` as the generated doc names it: relative to the package being
/// built when it lies under it, so the code does not depend on where the
/// package sits on disk.
fn shown(path: &Path) -> String {
    let manifest = std::env::var_os("CARGO_MANIFEST_DIR").map(PathBuf::from);
    let relative = manifest
        .as_deref()
        .and_then(|dir| path.strip_prefix(dir).ok());
    relative.unwrap_or(path).display().to_string()
}
