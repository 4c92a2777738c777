//! `hexgen generate`: the Rust module of a geometry's models, to a file or
//! standard output.
//!
//! Written to a file (its folder created if missing), it also says on
//! stderr where the code went, what it costs (lines, operations per call,
//! generation time) and how to include it: by the file's absolute path,
//! since `include!` resolves a relative path from the file that includes
//! it. Exit status: 0 when written, 2 when the geometry file or an
//! `--outputs` choice is refused (message on stderr, nothing on stdout), 1
//! when the output fails (a closed pipe quietly).

use std::io::{self, Write};
use std::path::Path;
use std::process::ExitCode;
use std::time::Instant;

use hexgen::Geometry;
use hexgen::emit::{self, Cost, Math, Options, Outputs, Precision};
use hexgen::symbolic::OpCounts;

use crate::{MathName, PrecisionName};

/// The functions a module holds only when asked: `--batch`,
/// `--joint-idm`, `--run-time-parameters`, `--regressor`.
pub struct OptIns {
    pub batch: bool,
    pub joint_idm: bool,
    pub parameters: bool,
    pub regressor: bool,
}

pub fn run(
    path: &Path,
    output: Option<&Path>,
    math: MathName,
    precision: PrecisionName,
    outputs: &[String],
    opt_ins: OptIns,
) -> ExitCode {
    let OptIns {
        batch,
        joint_idm,
        parameters,
        regressor,
    } = opt_ins;
    let started = Instant::now();
    let outputs = match outputs
        .iter()
        .try_fold(Outputs::all(), |chosen, text| chosen.keep_text(text))
        .and_then(|chosen| chosen.emitted(joint_idm).map(|()| chosen))
    {
        Ok(outputs) => outputs,
        Err(error) => {
            eprintln!("error: --outputs: {error}");
            return ExitCode::from(2);
        }
    };
    let geometry = match Geometry::from_path(path) {
        Ok(geometry) => geometry,
        Err(error) => {
            eprintln!("error: {error}");
            return ExitCode::from(2);
        }
    };
    if (parameters || regressor)
        && let Err(error) = hexgen::parameters::Base::of(&geometry, hexgen::parameters::SEED)
    {
        let flag = if parameters {
            "--run-time-parameters"
        } else {
            "--regressor"
        };
        eprintln!("error: {flag}: {error}");
        return ExitCode::from(2);
    }
    let options = Options {
        math: match math {
            MathName::Libm => Math::Libm,
            MathName::Std => Math::Std,
        },
        precision: match precision {
            PrecisionName::F64 => Precision::F64,
            PrecisionName::F32 => Precision::F32,
            PrecisionName::Both => Precision::Both,
        },
        source: Some(path.display().to_string()),
        outputs,
        batch,
        joint_idm,
        parameters,
        regressor,
        ..Options::default()
    };
    let (code, cost) = emit::render_with_cost(&geometry, &options);
    let elapsed = started.elapsed();
    let written = match output {
        Some(file) => write(file, &code).map_err(|e| (file.display().to_string(), e)),
        None => {
            let mut out = io::stdout().lock();
            out.write_all(code.as_bytes())
                .and_then(|()| out.flush())
                .map_err(|e| ("standard output".to_string(), e))
        }
    };
    match written {
        Ok(()) => {
            if let Some(file) = output {
                let module = options
                    .module_name
                    .unwrap_or_else(|| emit::module_name(&geometry.name));
                eprint!(
                    "{}",
                    summary(file, &module, &code, &cost, elapsed.as_secs_f64())
                );
            }
            ExitCode::SUCCESS
        }
        Err((_, error)) if error.kind() == io::ErrorKind::BrokenPipe => ExitCode::from(1),
        Err((to, error)) => {
            eprintln!("error: cannot write {to}: {error}");
            ExitCode::from(1)
        }
    }
}

/// `code` into `file`, creating its folder (a fresh clone with the target
/// directory elsewhere has no `target/`).
fn write(file: &Path, code: &str) -> io::Result<()> {
    match file.parent() {
        Some(folder) if !folder.as_os_str().is_empty() => std::fs::create_dir_all(folder)?,
        _ => {}
    }
    std::fs::write(file, code)
}

/// Where the code went, what it costs and how to include it.
fn summary(file: &Path, module: &str, code: &str, cost: &Cost, seconds: f64) -> String {
    let row = |model: &str, c: &OpCounts| {
        // `fk` repeats its step: one step is what the graph counts.
        let per = if model == "fk_step" {
            "per Newton step"
        } else {
            "per call"
        };
        format!(
            "  {model}  {:>5} operations {per}: {:>5} mul, {:>5} add/sub, {:>3} div, {:>3} neg, {:>3} sqrt, {:>3} calls\n",
            c.operations(),
            c.multiplications,
            c.additions,
            c.divisions,
            c.negations,
            c.square_roots,
            c.calls
        )
    };
    let rows: String = cost.models.iter().map(|(name, c)| row(name, c)).collect();
    // Written a moment ago, so it resolves; if not, the path as given.
    let absolute = std::fs::canonicalize(file).unwrap_or_else(|_| file.to_path_buf());
    // The crates the code names: libm's math, the batch functions' `wide`
    // (without its `std` feature, for a `no_std` crate).
    let needs: Vec<&str> = [
        ("::libm::", "`libm = \"0.2\"`"),
        (
            "::wide::",
            "`wide = { version = \"1.7\", default-features = false }`",
        ),
    ]
    .into_iter()
    .filter(|(path, _)| code.contains(path))
    .map(|(_, dependency)| dependency)
    .collect();
    let needs = if needs.is_empty() {
        String::new()
    } else {
        format!(
            " (the crate needs {} in its [dependencies])",
            needs.join(" and ")
        )
    };
    format!(
        "wrote {}: module `{module}`, {} lines, generated in {:.0} ms\n{rows}\
         include it from any file with `include!({:?});`{needs}\n",
        file.display(),
        code.lines().count(),
        seconds * 1e3,
        absolute.display().to_string(),
    )
}
