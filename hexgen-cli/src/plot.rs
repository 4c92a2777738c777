//! The run as SVG plots (plotters): forces, tracking error, the actuators' positions, and on encoders the forward kinematics.
//!
//! Each series is drawn from at most [`MAX_POINTS`] samples (every k-th one
//! and the last), which keeps a 1 kHz run's files small; the curves are
//! smooth at that scale. Colours are fixed, so the files are deterministic.

use std::io;
use std::ops::Range;
use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use hexgen::limits::Coordinate;

use crate::human::number;
use hexgen::simulate::{Actuator, Run, Sample, Summary};

/// The file [`write_plots`] adds for a run on encoders.
pub const FK_PLOT: &str = "fk.svg";

/// The most points drawn per series.
pub const MAX_POINTS: usize = 1500;

const SIZE: (u32, u32) = (960, 600);

/// Six distinguishable colours (one per leg, or per axis).
const COLOURS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

/// Writes into `dir` (which must exist) `forces.svg`, `tracking_error.svg`,
/// the actuators' positions against their strokes, a file per leg kind
/// (`leg_lengths.svg`, `crank_angles.svg`, `slider_positions.svg`), and
/// [`FK_PLOT`] for a run on encoders; gives the files' names.
pub fn write_plots(run: &Run, dir: &Path) -> io::Result<Vec<String>> {
    let fail = |e: &dyn std::fmt::Display| io::Error::other(e.to_string());
    let mut written = vec!["forces.svg".to_string(), "tracking_error.svg".to_string()];
    forces(run, &dir.join(&written[0])).map_err(|e| fail(&e))?;
    tracking_error(run, &dir.join(&written[1])).map_err(|e| fail(&e))?;
    for group in Summary::of(run).actuators {
        let file = format!("{}.svg", group.actuator.positions_name().replace(' ', "_"));
        positions(run, &group.actuator, &group.legs, &dir.join(&file)).map_err(|e| fail(&e))?;
        written.push(file);
    }
    if run.samples.iter().any(|s| s.fk.is_some()) {
        fk(run, &dir.join(FK_PLOT)).map_err(|e| fail(&e))?;
        written.push(FK_PLOT.to_string());
    }
    Ok(written)
}

type Result = std::result::Result<(), Box<dyn std::error::Error>>;

/// One curve: its label and a value per sample.
struct Curve {
    label: String,
    colour: RGBColor,
    values: Vec<f64>,
}

/// `(t, value)` of every k-th sample and the last.
fn thinned(times: &[f64], values: &[f64]) -> Vec<(f64, f64)> {
    let stride = times.len().div_ceil(MAX_POINTS).max(1);
    let mut points: Vec<_> = times
        .iter()
        .zip(values)
        .step_by(stride)
        .map(|(&t, &v)| (t, v))
        .collect();
    if !(times.len() - 1).is_multiple_of(stride) {
        points.push((times[times.len() - 1], values[values.len() - 1]));
    }
    points
}

/// `[lo, hi]` padded by 5 % (and opened up when flat).
fn padded(lo: f64, hi: f64) -> Range<f64> {
    let span = hi - lo;
    let pad = if span > 0.0 {
        0.05 * span
    } else {
        (1e-3 * lo.abs()).max(1e-9)
    };
    (lo - pad)..(hi + pad)
}

/// Tick labels with as many decimals as the axis needs, or in scientific
/// notation for a very small range (the errors of a perfect model).
fn label_format(range: &Range<f64>) -> impl Fn(&f64) -> String + use<> {
    let step = (range.end - range.start) / 10.0;
    let decimals = (-step.log10().floor()).max(0.0) as usize;
    move |v: &f64| {
        if decimals > 4 {
            format!("{v:.1e}")
        } else {
            format!("{v:.decimals$}")
        }
    }
}

/// One chart of `curves` over time on `area`, with the extra (dashed)
/// horizontal `lines` (label, value) and a legend.
fn chart(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    times: &[f64],
    title: &str,
    y_label: &str,
    curves: &[Curve],
    lines: &[(String, f64)],
) -> Result {
    let values = curves
        .iter()
        .flat_map(|c| c.values.iter().copied())
        .chain(lines.iter().map(|&(_, v)| v));
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    let y_range = padded(lo, hi);
    let format = label_format(&y_range);
    // A run stopped after its first sample (t = 0) still gets an axis.
    let t_end = match times.last() {
        Some(&t) if t > 0.0 => t,
        _ => 1.0,
    };
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 22))
        .margin(14)
        .x_label_area_size(44)
        .y_label_area_size(80)
        .build_cartesian_2d(0.0..t_end, y_range)?;
    chart
        .configure_mesh()
        .x_desc("time (s)")
        .y_desc(y_label)
        .y_label_formatter(&format)
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 16))
        .draw()?;
    for curve in curves {
        let colour = curve.colour;
        chart
            .draw_series(LineSeries::new(
                thinned(times, &curve.values),
                colour.stroke_width(2),
            ))?
            .label(&curve.label)
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], colour.stroke_width(2)));
    }
    for (label, value) in lines {
        let style = BLACK.stroke_width(1);
        chart
            .draw_series(DashedLineSeries::new(
                [(0.0, *value), (t_end, *value)],
                8,
                5,
                style,
            ))?
            .label(label)
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], style));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 14))
        .draw()?;
    Ok(())
}

fn times(run: &Run) -> Vec<f64> {
    run.samples.iter().map(|s| s.time).collect()
}

/// One curve per leg of `value(sample)[leg] · scale`.
fn per_leg(run: &Run, value: impl Fn(&Sample) -> [f64; 6]) -> Vec<Curve> {
    (0..6)
        .map(|leg| Curve {
            label: format!("leg {}", leg + 1),
            colour: COLOURS[leg],
            values: run.samples.iter().map(|s| value(s)[leg]).collect(),
        })
        .collect()
}

fn forces(run: &Run, path: &Path) -> Result {
    let root = SVGBackend::new(path, SIZE).into_drawing_area();
    root.fill(&WHITE)?;
    let curves = per_leg(run, |s| s.forces);
    let (prismatic, revolute) = [Coordinate::Length, Coordinate::Angle]
        .map(|c| run.actuators.iter().any(|a| a.coordinate == c))
        .into();
    let (title, label) = match (prismatic, revolute) {
        (true, false) => ("Actuator forces", "force (N)"),
        (false, true) => ("Actuator torques", "torque (N·m)"),
        _ => ("Actuator forces and torques", "force (N), torque (N·m)"),
    };
    chart(&root, &times(run), title, label, &curves, &[])?;
    root.present()?;
    Ok(())
}

fn tracking_error(run: &Run, path: &Path) -> Result {
    let root = SVGBackend::new(path, (SIZE.0, SIZE.1 * 3 / 2)).into_drawing_area();
    root.fill(&WHITE)?;
    let panels = root.split_evenly((2, 1));
    let axes = ["x", "y", "z"];
    let curves = |offset: usize, prefix: &str| -> Vec<Curve> {
        (0..3)
            .map(|k| Curve {
                label: format!("{prefix}{}", axes[k]),
                colour: COLOURS[k],
                values: run
                    .samples
                    .iter()
                    .map(|s| s.error[offset + k] * 1e3)
                    .collect(),
            })
            .collect()
    };
    let t = times(run);
    chart(
        &panels[0],
        &t,
        "Tracking error: position p - p_ref",
        "position error (mm)",
        &curves(0, ""),
        &[],
    )?;
    chart(
        &panels[1],
        &t,
        "Tracking error: orientation log(R R_ref^T)",
        "orientation error (mrad)",
        &curves(3, "about "),
        &[],
    )?;
    root.present()?;
    Ok(())
}

/// The positions of the legs `legs` (of one kind, `actuator`'s) against
/// their strokes: metres, or a crank's degrees as in the file.
fn positions(run: &Run, actuator: &Actuator, legs: &[usize], path: &Path) -> Result {
    let root = SVGBackend::new(path, SIZE).into_drawing_area();
    root.fill(&WHITE)?;
    let (scale, unit) = match actuator.coordinate {
        Coordinate::Length => (1.0, " m"),
        Coordinate::Angle => (1f64.to_degrees(), "°"),
    };
    let curves: Vec<Curve> = per_leg(run, |s| s.actuators.map(|q| scale * q))
        .into_iter()
        .enumerate()
        .filter(|(leg, _)| legs.contains(leg))
        .map(|(_, curve)| curve)
        .collect();
    // One dashed line per distinct stroke end (one pair when the legs agree).
    let limits = actuator.limits_name();
    let mut ends: Vec<(String, f64)> = Vec::new();
    for (which, k) in [("min", 0), ("max", 1)] {
        let mut values: Vec<f64> = legs
            .iter()
            .map(|&leg| scale * run.actuators[leg].stroke[k])
            .collect();
        values.sort_by(f64::total_cmp);
        values.dedup();
        for v in values {
            ends.push((format!("{limits} {which} {}{unit}", number(v)), v));
        }
    }
    let name = actuator.positions_name();
    let mut title = format!("{name} against their {limits}s");
    title[..1].make_ascii_uppercase();
    let singular = name.trim_end_matches('s');
    chart(
        &root,
        &times(run),
        &title,
        &format!("{singular} ({})", unit.trim_start()),
        &curves,
        &ends,
    )?;
    root.present()?;
    Ok(())
}

/// The forward kinematics at each sample: its residual (a fault drawn at
/// zero), its iterations and the faults so far.
fn fk(run: &Run, path: &Path) -> Result {
    let root = SVGBackend::new(path, (SIZE.0, SIZE.1 * 3 / 2)).into_drawing_area();
    root.fill(&WHITE)?;
    let panels = root.split_evenly((2, 1));
    let records: Vec<_> = run.samples.iter().map(|s| s.fk).collect();
    let residual = records
        .iter()
        .map(|r| r.map_or(0.0, |r| if r.fault { 0.0 } else { r.residual * 1e9 }))
        .collect();
    let iterations = records
        .iter()
        .map(|r| r.map_or(0.0, |r| r.iterations as f64))
        .collect();
    let faults = records
        .iter()
        .scan(0.0, |count, r| {
            *count += r.map_or(0.0, |r| f64::from(u8::from(r.fault)));
            Some(*count)
        })
        .collect();
    let t = times(run);
    chart(
        &panels[0],
        &t,
        "Forward kinematics: residual max |q(X) - q_measured|",
        "residual (nm; nrad for a rotary actuator)",
        &[Curve {
            label: "residual".to_string(),
            colour: COLOURS[0],
            values: residual,
        }],
        &[],
    )?;
    chart(
        &panels[1],
        &t,
        "Forward kinematics: Newton iterations from the previous sample's pose",
        "count",
        &[
            Curve {
                label: "iterations".to_string(),
                colour: COLOURS[1],
                values: iterations,
            },
            Curve {
                label: "faults so far".to_string(),
                colour: COLOURS[3],
                values: faults,
            },
        ],
        &[],
    )?;
    root.present()?;
    Ok(())
}

/// `hexgen identify`'s plot: each force the estimate predicts against the
/// one measured, a colour per leg, and the line where they are equal;
/// `unit` is the actuators' (`N`, `N·m` for cranks, `(N or N·m)`).
pub fn measured_against_predicted(
    measured: &[[f64; 6]],
    predicted: &[[f64; 6]],
    unit: &str,
    path: &Path,
) -> io::Result<()> {
    scatter(measured, predicted, unit, path).map_err(|e| io::Error::other(e.to_string()))
}

fn scatter(measured: &[[f64; 6]], predicted: &[[f64; 6]], unit: &str, path: &Path) -> Result {
    let what = match unit {
        "N" => "force",
        "N·m" => "torque",
        _ => "force or torque",
    };
    let root = SVGBackend::new(path, (SIZE.0, SIZE.0)).into_drawing_area();
    root.fill(&WHITE)?;
    let all = measured
        .iter()
        .chain(predicted)
        .flat_map(|f| f.iter().copied());
    let (lo, hi) = all.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    let range = padded(lo, hi);
    let format = label_format(&range);
    let mut chart = ChartBuilder::on(&root)
        .caption(
            format!("Identified model: predicted against measured {what}s"),
            ("sans-serif", 22),
        )
        .margin(14)
        .x_label_area_size(44)
        .y_label_area_size(80)
        .build_cartesian_2d(range.clone(), range.clone())?;
    chart
        .configure_mesh()
        .x_desc(format!(
            "measured {what} ({})",
            unit.trim_matches(['(', ')'])
        ))
        .y_desc(format!(
            "predicted {what} ({})",
            unit.trim_matches(['(', ')'])
        ))
        .x_label_formatter(&format)
        .y_label_formatter(&format)
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 16))
        .draw()?;
    // At most MAX_POINTS samples, every k-th one.
    let stride = measured.len().div_ceil(MAX_POINTS).max(1);
    for (leg, colour) in COLOURS.iter().enumerate() {
        let colour = *colour;
        let points: Vec<(f64, f64)> = measured
            .iter()
            .zip(predicted)
            .step_by(stride)
            .map(|(m, p)| (m[leg], p[leg]))
            .collect();
        chart
            .draw_series(
                points
                    .into_iter()
                    .map(|p| Circle::new(p, 2, colour.filled())),
            )?
            .label(format!("leg {}", leg + 1))
            .legend(move |(x, y)| Circle::new((x + 10, y), 3, colour.filled()));
    }
    let style = BLACK.stroke_width(1);
    chart
        .draw_series(LineSeries::new(
            [(range.start, range.start), (range.end, range.end)],
            style,
        ))?
        .label("predicted = measured")
        .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], style));
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 14))
        .draw()?;
    root.present()?;
    Ok(())
}
