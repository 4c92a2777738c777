//! The numbers and the plots of `docs/fk.md`: round trips, tracking, and the
//! basin of the search from home, for both example geometries, on the
//! reference.
//!
//! `cargo run --release -p hexgen-tests --bin fk_study -- [OUT_DIR]` prints
//! the tables and writes `OUT_DIR/basin-NAME.svg` (default `docs/fk`).
//!
//! It also runs the basin with two step controls the reference does not use
//! (a backtracking line search, a capped step), on a small Newton search of
//! its own for U-P-S legs ([`Stepped`]), whose full steps must give the
//! reference's own table: the numbers behind "no step control".

use std::path::{Path, PathBuf};

use hexgen::limits;
use hexgen::reference::Reference;
use hexgen::state::{
    DdmInput, DdmOutput, FkInput, FkOutput, IdmInput, IdmOutput, Pose, rpy_to_rotation,
};
use hexgen::{Engine, Geometry, ModelError};
use hexgen_tests::fk::{self, Histogram, Outcome, Trial};
use hexgen_tests::{EXAMPLES, example};
use nalgebra::{Matrix3, Matrix6, Rotation3, Vector3, Vector6};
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
        step_rules(&geometry);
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

/// How a [`Stepped`] search scales its Newton step.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Rule {
    /// The full step, as the reference.
    Full,
    /// Halved until the largest residual decreases (at most 10 times).
    Backtracking,
    /// Scaled down to at most 0.2 rad and 0.2 platform radii.
    Capped,
}

/// A Newton search for U-P-S legs with a choice of step [`Rule`], written
/// here for the comparison only; its IDM is the reference's.
struct Stepped {
    geometry: Geometry,
    reference: Reference,
    rule: Rule,
}

impl Stepped {
    fn new(geometry: &Geometry, rule: Rule) -> Self {
        Stepped {
            geometry: geometry.clone(),
            reference: Reference::new(geometry.clone()),
            rule,
        }
    }

    /// Each leg's length and Jacobian row at `(p, R)`.
    fn legs(&self, p: &Vector3<f64>, r: &Rotation3<f64>) -> ([f64; 6], [[f64; 6]; 6]) {
        let mut lengths = [0.0; 6];
        let mut rows = [[0.0; 6]; 6];
        for (i, leg) in self.geometry.legs.iter().enumerate() {
            let rb = r * Vector3::from(leg.platform);
            let l = p + rb - Vector3::from(leg.base);
            let u = l / l.norm();
            let m = rb.cross(&u);
            lengths[i] = l.norm();
            rows[i] = [u.x, u.y, u.z, m.x, m.y, m.z];
        }
        (lengths, rows)
    }

    fn residual(&self, p: &Vector3<f64>, r: &Rotation3<f64>, measured: &[f64; 6]) -> f64 {
        let (lengths, _) = self.legs(p, r);
        (0..6).fold(0.0, |m, i| m.max((lengths[i] - measured[i]).abs()))
    }
}

impl Engine for Stepped {
    fn idm(&self, input: &IdmInput) -> Result<IdmOutput, ModelError> {
        self.reference.idm(input)
    }

    fn ddm(&self, input: &DdmInput) -> Result<DdmOutput, ModelError> {
        self.reference.ddm(input)
    }

    fn fk(&self, input: &FkInput) -> Result<FkOutput, ModelError> {
        let geometry = &self.geometry;
        let measured = &input.actuator_positions;
        let tolerances = geometry
            .legs
            .each_ref()
            .map(|leg| limits::fk_tolerance(leg.actuator.stroke));
        let radius = (geometry
            .legs
            .iter()
            .map(|leg| Vector3::from(leg.platform).norm_squared())
            .sum::<f64>()
            / 6.0)
            .sqrt();
        let home = geometry.home;
        let mut p = Vector3::from(home.position);
        let rows = rpy_to_rotation(home.rpy_deg.map(f64::to_radians));
        let mut r = Rotation3::from_matrix_unchecked(Matrix3::from_fn(|i, j| rows[i][j]));
        let mut iterations = 0;
        loop {
            let (lengths, rows) = self.legs(&p, &r);
            let error = Vector6::from_fn(|i, _| lengths[i] - measured[i]);
            let residual = error.amax();
            if (0..6).all(|i| error[i].abs() <= tolerances[i]) {
                let m = r.matrix();
                return Ok(FkOutput {
                    pose: Pose {
                        position: p.into(),
                        rotation: std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)])),
                    },
                    twist: None,
                    accel: None,
                    iterations,
                    residual,
                });
            }
            if iterations == limits::FK_MAX_ITERATIONS || !residual.is_finite() {
                return Err(ModelError::FkNotConverged {
                    iterations,
                    residual,
                });
            }
            let rcond = limits::platform_rcond(&rows, limits::platform_radius(geometry));
            let singular = ModelError::FkSingular {
                iteration: iterations,
                rcond,
            };
            let regular = rcond >= limits::PLATFORM_MIN_RCOND; // false for a NaN too
            if !regular {
                return Err(singular);
            }
            let jacobian = Matrix6::from_fn(|i, k| rows[i][k]);
            let step = jacobian.lu().solve(&-error).ok_or(singular)?;
            let (dp, dtheta) = (
                step.fixed_rows::<3>(0).into_owned(),
                step.fixed_rows::<3>(3).into_owned(),
            );
            let moved = |scale: f64| {
                let mut turned = Rotation3::new(dtheta * scale) * r;
                turned.renormalize();
                (p + dp * scale, turned)
            };
            let scale = match self.rule {
                Rule::Full => 1.0,
                Rule::Backtracking => {
                    let mut scale = 1.0;
                    for _ in 0..10 {
                        let (p1, r1) = moved(scale);
                        if self.residual(&p1, &r1, measured) < residual {
                            break;
                        }
                        scale /= 2.0;
                    }
                    scale
                }
                Rule::Capped => {
                    let size = (dp.norm() / radius).max(dtheta.norm());
                    (0.2 / size).min(1.0)
                }
            };
            (p, r) = moved(scale);
            iterations += 1;
        }
    }
}

/// The basin of each step rule, boxes ×1 to ×6.
fn step_rules(geometry: &Geometry) {
    println!("step rules (own U-P-S search; full steps must match the table above):\n");
    println!(
        "| box | rule | the true pose | another assembly | no convergence | singular | mean steps to the true pose |"
    );
    println!("|{}", " --- |".repeat(7));
    let opened = fk::opened(geometry);
    for (k, scale) in BOXES.into_iter().enumerate() {
        for rule in [Rule::Full, Rule::Backtracking, Rule::Capped] {
            let engine = Stepped::new(&opened, rule);
            let trials = fk::basin_box(&engine, geometry, scale, STATES, 41 + k as u64);
            let share = |o: Outcome| {
                let n = trials.iter().filter(|t| t.outcome == o).count();
                format!("{:.2} %", 100.0 * n as f64 / trials.len() as f64)
            };
            let mut steps = Histogram::default();
            for t in trials.iter().filter(|t| t.outcome == Outcome::True) {
                steps.add(t.iterations);
            }
            println!(
                "| ×{scale} | {rule:?} | {} | {} | {} | {} | {:.2} |",
                share(Outcome::True),
                share(Outcome::Other),
                share(Outcome::NotConverged),
                share(Outcome::Singular),
                steps.mean()
            );
        }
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
