//! `hexgen parameters` and `hexgen identify` (`identify.md`): a geometry's base parameters, and their estimate from measured forces.
//!
//! Exit status: 0 when done; 2 when the geometry file, an input line or the
//! samples as a whole are refused (message on stderr, no file written); 1
//! when a file cannot be written.

use std::io::{self, BufRead};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use hexgen::geometry::LegKind;
use hexgen::limits::Coordinate;
use hexgen::model::Idm;
use hexgen::parameters::{self, Base, Measurement, ParametersFile};
use hexgen::{Engine, Geometry};

use crate::EngineName;
use crate::eval::input;
use crate::human::number;

use hexgen::parameters::SEED;

fn fail(code: u8, message: impl std::fmt::Display) -> ExitCode {
    eprintln!("error: {message}");
    ExitCode::from(code)
}

/// The geometry and its base parameters.
pub fn base_of(path: &Path) -> Result<(Geometry, Base), String> {
    let geometry = Geometry::from_path(path).map_err(|e| e.to_string())?;
    let base = Base::of(&geometry, SEED).map_err(|e| e.to_string())?;
    Ok((geometry, base))
}

/// The models of `geometry` with the base parameters of the file `file`
/// (P.json), by `engine`'s regressor: `eval --parameters`, `simulate
/// --parameters`. A file of another kinematics is refused, naming it.
pub fn with_parameters(
    geometry: &Geometry,
    engine: EngineName,
    file: &Path,
) -> Result<Box<dyn Engine>, String> {
    let text = std::fs::read_to_string(file).map_err(|e| format!("{}: {e}", file.display()))?;
    let parameters: ParametersFile =
        serde_json::from_str(&text).map_err(|e| format!("{}: {e}", file.display()))?;
    let base = Base::of(geometry, SEED).map_err(|e| e.to_string())?;
    let values = parameters
        .values_for(geometry, &base)
        .map_err(|e| format!("{}: {e}", file.display()))?;
    Ok(Box::new(parameters::WithParameters::on(
        engine.regressor(geometry.clone()),
        geometry,
        base,
        &values,
    )))
}

/// Writes `file` as pretty JSON, creating its folder.
fn write(file: &ParametersFile, path: &Path) -> io::Result<()> {
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent)?;
    }
    let text = serde_json::to_string_pretty(file).map_err(io::Error::other)?;
    std::fs::write(path, text + "\n")
}

/// `hexgen parameters GEOMETRY [-o P.json]`.
pub fn run_parameters(path: &Path, output: Option<&Path>) -> ExitCode {
    let (geometry, base) = match base_of(path) {
        Ok(x) => x,
        Err(message) => return fail(2, message),
    };
    let file = ParametersFile::nominal(&geometry, &base);
    // The file first: a reader that closes stdout early still gets it.
    if let Some(output) = output
        && let Err(e) = write(&file, output)
    {
        return fail(1, format!("{}: {e}", output.display()));
    }
    crate::stdout::report(|out| {
        writeln!(
            out,
            "{}: {} base parameters of {} standard (the rank of the regressor over {} random \
             workspace states: |R_kk|/|R_00| down to {:.1e} kept, {:.1e} and under dropped); \
             kinematics {}",
            geometry.name,
            base.len(),
            parameters::COUNT,
            parameters::STATES,
            base.gap.0,
            base.gap.1,
            file.kinematics
        )?;
        if !file.no_effect.is_empty() {
            writeln!(
                out,
                "no effect on the forces: {}",
                file.no_effect.join(", ")
            )?;
        }
        writeln!(out, "{:>4}  {:>14}  base parameter", "#", "value")?;
        for (k, entry) in file.parameters.iter().enumerate() {
            writeln!(
                out,
                "{:>4}  {:>14}  {}",
                k + 1,
                six(entry.value),
                entry.name
            )?;
        }
        if let Some(output) = output {
            writeln!(out, "wrote {}", output.display())?;
        }
        Ok(())
    })
}

/// The unit of the actuators' forces (`legs.md`): N for prismatic ones,
/// N·m for a RUS leg's motor, both named for a file that mixes them.
fn force_unit(geometry: &Geometry) -> &'static str {
    let revolute = |leg: &hexgen::geometry::Leg| matches!(leg.kind, LegKind::Rus(_));
    if geometry.legs.iter().all(revolute) {
        "N·m"
    } else if geometry.legs.iter().any(revolute) {
        "(N or N·m)"
    } else {
        "N"
    }
}

/// The residual's RMS in the actuators' unit: `0.498 N`, or for a robot
/// with legs of both `0.48 N (prismatic), 0.21 N·m (cranks)` (N and N·m
/// are not averaged together).
fn residual_rms(geometry: &Geometry, measured: &[[f64; 6]], predicted: &[[f64; 6]]) -> String {
    let rms = |coordinate: Coordinate| {
        let legs: Vec<usize> = (0..6)
            .filter(|&i| Coordinate::of(&geometry.legs[i].kind) == coordinate)
            .collect();
        let squares: f64 = measured
            .iter()
            .zip(predicted)
            .flat_map(|(m, p)| legs.iter().map(move |&i| (m[i] - p[i]).powi(2)))
            .sum();
        let count = legs.len() * measured.len();
        (count > 0).then(|| (squares / count as f64).sqrt())
    };
    match (rms(Coordinate::Length), rms(Coordinate::Angle)) {
        (Some(n), Some(nm)) => format!("{} N (prismatic), {} N·m (cranks)", number(n), number(nm)),
        (Some(n), None) => format!("{} N", number(n)),
        (None, Some(nm)) => format!("{} N·m", number(nm)),
        (None, None) => unreachable!("six legs"),
    }
}

/// One line of `identify`'s input: the `idm` keys and `"forces"`.
fn measurement(line: &str) -> Result<Measurement, String> {
    let input = input::parse::<Idm>(line).map_err(|e| e.to_string())?;
    let value: serde_json::Value = serde_json::from_str(line).map_err(|e| e.to_string())?;
    let forces = value
        .get("forces")
        .ok_or_else(|| "missing key \"forces\"".to_string())?;
    let forces: [f64; 6] = serde_json::from_value(forces.clone())
        .map_err(|_| format!("\"forces\" must be six numbers, not {forces}"))?;
    if let Some(i) = forces.iter().position(|f| !f.is_finite()) {
        return Err(format!("\"forces\"[{i}] is not a finite number"));
    }
    Ok(Measurement { input, forces })
}

/// `hexgen identify GEOMETRY -o P.json < samples.jsonl`.
pub fn run_identify(path: &Path, output: &Path) -> ExitCode {
    let (geometry, base) = match base_of(path) {
        Ok(x) => x,
        Err(message) => return fail(2, message),
    };
    let mut samples = Vec::new();
    for (index, line) in io::stdin().lock().lines().enumerate() {
        let line = match line {
            Ok(line) => line,
            Err(e) => return fail(2, format!("line {}: {e}", index + 1)),
        };
        match measurement(line.trim_end_matches('\r')) {
            Ok(sample) => samples.push(sample),
            Err(message) => return fail(2, format!("line {}: {message}", index + 1)),
        }
    }
    let estimate = match parameters::identify(&geometry, &base, &samples) {
        Ok(estimate) => estimate,
        // One sample per line: a refused sample's index is its line's.
        Err(parameters::IdentifyError::Refused { index, error }) => {
            return fail(
                2,
                format!("line {}: the model refuses its motion: {error}", index + 1),
            );
        }
        Err(error) => return fail(2, error),
    };
    let mut file = ParametersFile::new(&geometry, &base, &estimate.values);
    for (entry, &sigma) in file.parameters.iter_mut().zip(&estimate.sigma) {
        entry.sigma = Some(sigma);
        entry.relative_sigma_percent = Some(100.0 * sigma / entry.value.abs());
    }
    file.identification = Some(parameters::Identification {
        samples: samples.len(),
        condition_number: estimate.condition_number,
        residual_rms: estimate.residual_rms,
        weights: estimate.weights,
    });
    if let Err(e) = write(&file, output) {
        return fail(1, format!("{}: {e}", output.display()));
    }
    let plot = plot_path(output);
    let measured: Vec<[f64; 6]> = samples.iter().map(|s| s.forces).collect();
    if let Err(e) = crate::plot::measured_against_predicted(
        &measured,
        &estimate.predicted,
        force_unit(&geometry),
        &plot,
    ) {
        return fail(1, format!("{}: {e}", plot.display()));
    }
    crate::stdout::report(|out| {
        writeln!(
            out,
            "identified {} base parameters of `{}` from {} samples ({} equations): condition number \
             {}, residual RMS {}",
            base.len(),
            geometry.name,
            samples.len(),
            6 * samples.len(),
            number(estimate.condition_number),
            residual_rms(&geometry, &measured, &estimate.predicted)
        )?;
        writeln!(
            out,
            "{:>4}  {:>14}  {:>11}  {:>9}  base parameter",
            "#", "estimate", "σ", "%σ"
        )?;
        for (k, entry) in file.parameters.iter().enumerate() {
            let percent = entry.relative_sigma_percent.unwrap_or(f64::NAN);
            writeln!(
                out,
                "{:>4}  {:>14}  {:>11}  {:>9}  {}",
                k + 1,
                six(entry.value),
                number(entry.sigma.unwrap_or(f64::NAN)),
                if percent.is_finite() {
                    format!("{}%", number(percent))
                } else {
                    "∞".into()
                },
                entry.name
            )?;
        }
        writeln!(
            out,
            "{}",
            parameters::consistency(&geometry, &base, &estimate.values, &estimate.sigma)
        )?;
        writeln!(out, "wrote {}, {}", output.display(), plot.display())?;
        Ok(())
    })
}

/// `P.json` → `P.svg`.
fn plot_path(output: &Path) -> PathBuf {
    output.with_extension("svg")
}

/// `x` to six significant digits, trailing zeros dropped (a parameter's
/// value; P.json holds every digit).
fn six(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let magnitude = x.abs().log10().floor() as i32;
    if (-3..6).contains(&magnitude) {
        let decimals = (5 - magnitude).max(0) as usize;
        let text = format!("{x:.decimals$}");
        if text.contains('.') {
            return text.trim_end_matches('0').trim_end_matches('.').to_string();
        }
        return text;
    }
    format!("{x:.5e}")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// N and N·m are never averaged together: a robot of both kinds of
    /// actuator gets one RMS per unit, each over its own legs.
    #[test]
    fn the_residual_rms_is_one_per_unit() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../geometries/rotary.toml");
        let mut geometry = Geometry::from_path(path).expect("the rotary");
        let measured = vec![[1.0; 6], [1.0; 6]];
        // Residuals 4 on the first leg, 3 on the others: √(61/6) over all.
        let predicted = vec![[-3.0, -2.0, -2.0, -2.0, -2.0, -2.0]; 2];
        assert_eq!(residual_rms(&geometry, &measured, &predicted), "3.19 N·m");
        geometry.legs[0].kind = LegKind::Ups;
        assert_eq!(
            residual_rms(&geometry, &measured, &predicted),
            "4 N (prismatic), 3 N·m (cranks)"
        );
    }
}
