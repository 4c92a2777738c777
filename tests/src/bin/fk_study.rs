//! The numbers and the plots of `docs/fk.md`: round trips, tracking, and the
//! basin of the search from home, for both example geometries, on the
//! reference.
//!
//! `cargo run --release -p hexgen-tests --bin fk_study -- [OUT_DIR]` prints
//! the tables and writes `OUT_DIR/basin-NAME.svg` (default `docs/fk`).

use std::path::{Path, PathBuf};

use hexgen::limits;
use hexgen::reference::Reference;
use hexgen::{Engine, Geometry};
use hexgen_tests::fk::{self, Histogram, Outcome, Trial};
use hexgen_tests::{EXAMPLES, example};
use plotters::prelude::*;

/// Round trips per geometry, and trials per box.
const STATES: usize = 10_000;
/// The boxes of the table: the workspace scaled by these.
const BOXES: [f64; 6] = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
/// The plot's shells: distances 0.1, 0.2, … 6.0, this many trials each.
const SHELLS: usize = 60;
const SHELL_TRIALS: usize = 200;

fn main() {
    let out = std::env::args_os()
        .nth(1)
        .map_or_else(|| PathBuf::from("docs/fk"), PathBuf::from);
    std::fs::create_dir_all(&out).unwrap_or_else(|e| panic!("{}: {e}", out.display()));
    for name in EXAMPLES {
        let geometry = example(name);
        let engine = Reference::new(geometry.clone());
        println!("## {name}\n");
        agreement(&engine, &geometry);
        let opened = Reference::new(fk::opened(&geometry));
        basin_table(&opened, &geometry);
        let shells: Vec<(f64, Vec<Trial>)> = (1..=SHELLS)
            .map(|k| {
                let distance = 0.1 * k as f64;
                let trials = fk::basin_shell(&opened, &geometry, distance, SHELL_TRIALS, k as u64);
                (distance, trials)
            })
            .collect();
        let path = out.join(format!("basin-{name}.svg"));
        plot(&path, name, &shells).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        println!("wrote {}\n", path.display());
    }
}

/// The round trips from home and the tracking at 1 kHz.
fn agreement(engine: &dyn Engine, geometry: &Geometry) {
    let round_trip = fk::round_trip(engine, geometry, STATES, 31).unwrap_or_else(|e| panic!("{e}"));
    let tracking = fk::tracking(engine, geometry, 4.0, 1e-3).unwrap_or_else(|e| panic!("{e}"));
    for (what, a) in [
        (
            format!("round trip, {STATES} workspace states from home"),
            &round_trip,
        ),
        (
            "tracking, 4 s manoeuvre at 1 kHz from the previous pose".into(),
            &tracking,
        ),
    ] {
        println!("{what}:");
        println!(
            "  pose within {:.1e} m and {:.1e} rad; rates and accelerations within {} of the series' largest; residual at most {:.1e}",
            a.position,
            a.angle,
            a.worst_rate(),
            a.residual
        );
        println!(
            "  steps: {} (mean {:.2})",
            a.iterations,
            a.iterations.mean()
        );
    }
    println!();
}

/// The share of each outcome in boxes 1 to 6 times the workspace.
fn basin_table(engine: &dyn Engine, geometry: &Geometry) {
    println!(
        "| box | in the file's stroke | {} | steps to the true pose (mean, max) | other answers inside the workspace |",
        Outcome::ALL.map(Outcome::name).join(" | ")
    );
    println!("|{}", " --- |".repeat(Outcome::ALL.len() + 4));
    for (k, scale) in BOXES.into_iter().enumerate() {
        let trials = fk::basin_box(engine, geometry, scale, STATES, 41 + k as u64);
        let share = |n: usize| format!("{:.2} %", 100.0 * n as f64 / trials.len() as f64);
        let count = |o: Outcome| trials.iter().filter(|t| t.outcome == o).count();
        let mut steps = Histogram::default();
        for t in trials.iter().filter(|t| t.outcome == Outcome::True) {
            steps.add(t.iterations);
        }
        let others_inside = trials
            .iter()
            .filter(|t| t.outcome == Outcome::Other && t.answer_distance.is_some_and(|d| d <= 1.0))
            .count();
        println!(
            "| ×{scale} | {} | {} | {:.2}, {} | {others_inside} |",
            share(trials.iter().filter(|t| t.in_stroke).count()),
            Outcome::ALL.map(|o| share(count(o))).join(" | "),
            steps.mean(),
            steps.max().unwrap_or(0),
        );
    }
    println!();
}

const COLOURS: [RGBColor; 5] = [
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(127, 127, 127),
];

type PlotResult = Result<(), Box<dyn std::error::Error>>;

/// Outcome shares and steps against the distance from home, one point per shell.
fn plot(path: &Path, name: &str, shells: &[(f64, Vec<Trial>)]) -> PlotResult {
    let root = SVGBackend::new(path, (960, 760)).into_drawing_area();
    root.fill(&WHITE)?;
    let (top, bottom) = root.split_vertically(400);
    let x_end = shells.last().map_or(1.0, |(d, _)| *d);

    let mut shares = ChartBuilder::on(&top)
        .caption(
            format!("{name}: forward kinematics from home, by distance from home"),
            ("sans-serif", 22),
        )
        .margin(14)
        .x_label_area_size(44)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..x_end, 0.0..100.0)?;
    shares
        .configure_mesh()
        .x_desc("distance from home (1 = the workspace box's boundary)")
        .y_desc("share of searches (%)")
        .draw()?;
    let share = |trials: &[Trial], keep: &dyn Fn(&Trial) -> bool| {
        100.0 * trials.iter().filter(|t| keep(t)).count() as f64 / trials.len() as f64
    };
    for (outcome, colour) in Outcome::ALL.into_iter().zip(COLOURS) {
        let points: Vec<(f64, f64)> = shells
            .iter()
            .map(|(d, trials)| (*d, share(trials, &|t| t.outcome == outcome)))
            .collect();
        if points.iter().all(|&(_, s)| s == 0.0) {
            continue;
        }
        shares
            .draw_series(LineSeries::new(points, colour.stroke_width(2)))?
            .label(outcome.name())
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 18, y)], colour.stroke_width(2)));
    }
    let in_stroke: Vec<(f64, f64)> = shells
        .iter()
        .map(|(d, trials)| (*d, share(trials, &|t| t.in_stroke)))
        .collect();
    shares
        .draw_series(DashedLineSeries::new(
            in_stroke,
            6,
            4,
            BLACK.stroke_width(1),
        ))?
        .label("inside the file's stroke")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 18, y)], BLACK.stroke_width(1)));
    shares
        .configure_series_labels()
        .position(SeriesLabelPosition::LowerLeft)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()?;

    let bound = limits::FK_MAX_ITERATIONS as f64;
    let mut steps = ChartBuilder::on(&bottom)
        .margin(14)
        .x_label_area_size(44)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..x_end, 0.0..bound + 1.0)?;
    steps
        .configure_mesh()
        .x_desc("distance from home (1 = the workspace box's boundary)")
        .y_desc("Newton steps to the true pose")
        .draw()?;
    let stat = |pick: &dyn Fn(&Histogram) -> f64| -> Vec<(f64, f64)> {
        shells
            .iter()
            .filter_map(|(d, trials)| {
                let mut h = Histogram::default();
                for t in trials.iter().filter(|t| t.outcome == Outcome::True) {
                    h.add(t.iterations);
                }
                (h.total() > 0).then(|| (*d, pick(&h)))
            })
            .collect()
    };
    let mean = stat(&|h| h.mean());
    let max = stat(&|h| h.max().unwrap_or(0) as f64);
    steps
        .draw_series(LineSeries::new(mean, COLOURS[0].stroke_width(2)))?
        .label("mean")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 18, y)], COLOURS[0].stroke_width(2)));
    steps
        .draw_series(LineSeries::new(max, COLOURS[3].stroke_width(2)))?
        .label("max")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 18, y)], COLOURS[3].stroke_width(2)));
    steps
        .draw_series(DashedLineSeries::new(
            [(0.0, bound), (x_end, bound)],
            6,
            4,
            BLACK.stroke_width(1),
        ))?
        .label("the bound, FK_MAX_ITERATIONS")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 18, y)], BLACK.stroke_width(1)));
    steps
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    Ok(())
}
