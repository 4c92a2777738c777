//! The report's section on build configurations (issue 12): every measured
//! function built for each target (`default`, `x86-64-v3`, `native`), its
//! time per state from `hexgen-measure time` (rounds interleaved, the
//! reference among them; `times[-TARGET].tsv`), its instructions per state
//! under callgrind (`instructions[-TARGET].tsv`) and its machine code
//! (`code[-TARGET].tsv`), and the targets.

use std::collections::BTreeMap;
use std::fmt::Write;
use std::fs;
use std::path::Path;

use hexgen_bench::{EngineKind, Function, Model};

/// The targets `scripts/measure` builds for, as it names their files.
pub const TARGETS: [&str; 3] = ["default", "x86-64-v3", "native"];

/// Issue 12's goals (sample, f64).
const DEFAULT_MAX_NS: f64 = 200.0;
const V3_MAX_NS: f64 = 120.0;
const BATCH_MAX_NS: f64 = 60.0;
const MIN_SPEEDUP: f64 = 8.0;
const MAX_INSTRUCTIONS: f64 = 2400.0;
/// No configuration slower than this times the default build of its precision.
const MAX_SLOWDOWN: f64 = 1.1;

/// `times.tsv` for `default`, `times-x86-64-v3.tsv` for the others.
fn file(dir: &Path, stem: &str, target: &str) -> std::path::PathBuf {
    if target == "default" {
        dir.join(format!("{stem}.tsv"))
    } else {
        dir.join(format!("{stem}-{target}.tsv"))
    }
}

/// The median of each function's values (`NAME<TAB>value` lines, a name
/// once per round), and the first column otherwise.
fn medians(path: &Path) -> BTreeMap<String, f64> {
    let mut values: BTreeMap<String, Vec<f64>> = BTreeMap::new();
    for line in fs::read_to_string(path).unwrap_or_default().lines() {
        let mut cells = line.split('\t');
        let (Some(name), Some(value)) = (cells.next(), cells.next()) else {
            continue;
        };
        if let Ok(value) = value.trim().parse::<f64>() {
            values.entry(name.to_string()).or_default().push(value);
        }
    }
    values
        .into_iter()
        .map(|(name, mut v)| {
            v.sort_by(f64::total_cmp);
            let mid = v.len() / 2;
            let median = if v.len() % 2 == 0 {
                (v[mid - 1] + v[mid]) / 2.0
            } else {
                v[mid]
            };
            (name, median)
        })
        .collect()
}

struct Target {
    ns: BTreeMap<String, f64>,
    instructions: BTreeMap<String, f64>,
    code: BTreeMap<String, f64>,
}

fn cell(x: Option<f64>) -> String {
    x.map_or_else(|| "n/a".to_string(), |x| format!("{x:.0}"))
}

fn verdict(met: Option<bool>) -> &'static str {
    match met {
        Some(true) => "met",
        Some(false) => "**missed**",
        None => "n/a",
    }
}

/// The section, for what `dir` holds.
pub fn section(dir: &Path, out: &mut String) {
    let targets: Vec<(&str, Target)> = TARGETS
        .iter()
        .map(|&t| {
            (
                t,
                Target {
                    ns: medians(&file(dir, "times", t)),
                    instructions: medians(&file(dir, "instructions", t)),
                    code: medians(&file(dir, "code", t)),
                },
            )
        })
        .collect();
    let _ = writeln!(
        out,
        "\n### Every configuration (issue 12)\n\n\
         The sample geometry. ns: time per state, the median over rounds in which every \
         function (the reference among them) is timed in turn, pinned to one core, so the \
         load of the shared machine weighs on all alike; instr: instructions per state \
         (callgrind); code: bytes of the function's symbol. Engines: `f64`, `f32` the \
         default module (libm, every output); `-std` with `--math std`; `-controller` with \
         only the IDM's `forces` and the DDM's platform acceleration; `-batch` two states \
         per call (four over f32), per state.\n"
    );
    let mut header = String::from("| function |");
    let mut rule = String::from("|---|");
    for (t, _) in &targets {
        let _ = write!(header, " {t} ns | {t} instr |");
        rule.push_str("---:|---:|");
    }
    header.push_str(" code bytes (default) |");
    rule.push_str("---:|");
    let _ = writeln!(out, "{header}\n{rule}");
    let sample: Vec<Function> = Function::all()
        .into_iter()
        .filter(|f| f.geometry == "sample")
        .collect();
    for function in &sample {
        let name = function.to_string();
        let mut row = format!("| `{name}` |");
        for (_, target) in &targets {
            let _ = write!(
                row,
                " {} | {} |",
                cell(target.ns.get(&name).copied()),
                cell(target.instructions.get(&name).copied())
            );
        }
        let _ = write!(row, " {} |", cell(targets[0].1.code.get(&name).copied()));
        let _ = writeln!(out, "{row}");
    }

    // The slowest configuration against the default build of its precision.
    let mut worst: Option<(f64, String)> = None;
    for function in &sample {
        if function.engine == EngineKind::Reference || function.engine.states_per_call() > 1 {
            continue;
        }
        let base = Function {
            engine: if function.engine.is_f32() {
                EngineKind::F32
            } else {
                EngineKind::F64
            },
            ..*function
        };
        if matches!(
            function.engine,
            EngineKind::F64Controller | EngineKind::F32Controller
        ) {
            continue; // less work, not another build of the same
        }
        let Some(&default) = targets[0].1.ns.get(&base.to_string()) else {
            continue;
        };
        for (t, target) in &targets {
            if let Some(&ns) = target.ns.get(&function.to_string()) {
                let ratio = ns / default;
                if worst.as_ref().is_none_or(|(w, _)| ratio > *w) {
                    worst = Some((ratio, format!("`{function}` on {t}")));
                }
            }
        }
    }

    let ns = |t: usize, f: &str| targets[t].1.ns.get(f).copied();
    let instr = |f: &str| targets[0].1.instructions.get(f).copied();
    let _ = writeln!(
        out,
        "\n| goal (sample, f64) | IDM | DDM | verdict |\n|---|---:|---:|---|"
    );
    let both = |a: Option<f64>, b: Option<f64>, ok: &dyn Fn(f64) -> bool| {
        verdict(a.zip(b).map(|(a, b)| ok(a) && ok(b)))
    };
    let goal = |out: &mut String,
                what: &str,
                a: Option<f64>,
                b: Option<f64>,
                unit: &str,
                ok: &dyn Fn(f64) -> bool| {
        let shown =
            |x: Option<f64>| x.map_or_else(|| "n/a".to_string(), |x| format!("{x:.1}{unit}"));
        let _ = writeln!(
            out,
            "| {what} | {} | {} | {} |",
            shown(a),
            shown(b),
            both(a, b, ok)
        );
    };
    let model = |m: Model, engine: &str| format!("sample/{m}/{engine}");
    let (idm, ddm) = (Model::Idm, Model::Ddm);
    goal(
        out,
        "default target ≤ 200 ns",
        ns(0, &model(idm, "f64")),
        ns(0, &model(ddm, "f64")),
        " ns",
        &|x| x <= DEFAULT_MAX_NS,
    );
    let speedup = |m: Model| {
        ns(0, &model(m, "reference"))
            .zip(ns(0, &model(m, "f64")))
            .map(|(r, g)| r / g)
    };
    goal(
        out,
        "≥ 8× the reference, same run",
        speedup(idm),
        speedup(ddm),
        "×",
        &|x| x >= MIN_SPEEDUP,
    );
    goal(
        out,
        "≤ 2,400 instructions",
        instr(&model(idm, "f64")),
        instr(&model(ddm, "f64")),
        "",
        &|x| x <= MAX_INSTRUCTIONS,
    );
    goal(
        out,
        "x86-64-v3 ≤ 120 ns",
        ns(1, &model(idm, "f64")),
        ns(1, &model(ddm, "f64")),
        " ns",
        &|x| x <= V3_MAX_NS,
    );
    let best_batch = |m: Model| {
        (0..targets.len())
            .filter_map(|t| ns(t, &model(m, "f64-batch")))
            .min_by(f64::total_cmp)
    };
    goal(
        out,
        "batch ≤ 60 ns per state (best target)",
        best_batch(idm),
        best_batch(ddm),
        " ns",
        &|x| x <= BATCH_MAX_NS,
    );
    let controller = |m: Model| ns(0, &model(m, "f64-controller"));
    let _ = writeln!(
        out,
        "| a controller's outputs only, default target | {} | {} | |",
        cell(controller(idm)),
        cell(controller(ddm))
    );
    let _ = writeln!(
        out,
        "\nThe slowest build against the default build of its precision: {}; target ≤ {MAX_SLOWDOWN}×: {}.",
        worst.as_ref().map_or_else(
            || "n/a".to_string(),
            |(r, what)| format!("{r:.2}× ({what})")
        ),
        verdict(worst.as_ref().map(|(r, _)| *r <= MAX_SLOWDOWN)),
    );
}
