//! The markdown report of a measurement run: what `scripts/measure`
//! collected in one directory, criterion's estimates, and the targets.
//!
//! The directory holds `machine.txt` (lines shown as they are),
//! `ops-GEOMETRY.json` (`hexgen ops --format json`), `instructions.tsv`
//! (`FUNCTION<TAB>instructions per call`), `code.tsv` (`FUNCTION<TAB>bytes
//! <TAB>stack bytes`), `generation.jsonl` (`hexgen-measure generation`) and
//! `compile.txt` (seconds). A missing measurement shows as `n/a`.

use std::collections::BTreeMap;
use std::fmt::Write;
use std::fs;
use std::path::Path;

use hexgen_bench::{EngineKind, Function, GEOMETRIES, Model};
use serde_json::Value;

/// The targets of issue 4.
const IDM_MAX_NS: f64 = 300.0;
const DDM_MAX_NS: f64 = 600.0;
const MIN_SPEEDUP: f64 = 10.0;
const MAX_OPS_RATIO: f64 = 1.0 / 3.0;
const MAX_GENERATION_MS: f64 = 1000.0;
const MAX_COMPILE_S: f64 = 60.0;

/// Everything measured, by function name where it is per function.
struct Run {
    machine: Vec<String>,
    ops: BTreeMap<String, Value>,
    nanoseconds: BTreeMap<String, f64>,
    instructions: BTreeMap<String, f64>,
    code: BTreeMap<String, (f64, f64)>,
    generation: BTreeMap<String, Value>,
    compile_s: Option<f64>,
}

fn read(path: &Path) -> Option<String> {
    fs::read_to_string(path).ok()
}

/// `NAME<TAB>number…` lines.
fn tsv(path: &Path) -> BTreeMap<String, Vec<f64>> {
    let text = read(path).unwrap_or_default();
    text.lines()
        .filter_map(|line| {
            let mut cells = line.split('\t');
            let name = cells.next()?.to_string();
            let numbers: Option<Vec<f64>> = cells.map(|c| c.trim().parse().ok()).collect();
            Some((name, numbers?))
        })
        .collect()
}

/// Criterion's median estimate for `function`, in ns.
fn criterion_median(criterion: &Path, function: &Function) -> Option<f64> {
    let path = criterion
        .join(format!("{}_{}", function.geometry, function.model))
        .join(function.engine.to_string())
        .join("new/estimates.json");
    let estimates: Value = serde_json::from_str(&read(&path)?).ok()?;
    estimates["median"]["point_estimate"].as_f64()
}

impl Run {
    fn load(dir: &Path, criterion: &Path) -> Run {
        let functions = Function::all();
        let ops = GEOMETRIES
            .iter()
            .filter_map(|g| {
                let text = read(&dir.join(format!("ops-{g}.json")))?;
                Some((g.to_string(), serde_json::from_str(&text).ok()?))
            })
            .collect();
        let generation = read(&dir.join("generation.jsonl"))
            .unwrap_or_default()
            .lines()
            .filter_map(|line| serde_json::from_str::<Value>(line).ok())
            .filter_map(|v| Some((v["geometry"].as_str()?.to_string(), v)))
            .collect();
        Run {
            machine: read(&dir.join("machine.txt"))
                .unwrap_or_default()
                .lines()
                .map(str::to_string)
                .collect(),
            ops,
            nanoseconds: functions
                .iter()
                .filter_map(|f| Some((f.to_string(), criterion_median(criterion, f)?)))
                .collect(),
            instructions: tsv(&dir.join("instructions.tsv"))
                .into_iter()
                .filter_map(|(name, numbers)| Some((name, *numbers.first()?)))
                .collect(),
            code: tsv(&dir.join("code.tsv"))
                .into_iter()
                .filter_map(|(name, numbers)| Some((name, (*numbers.first()?, *numbers.get(1)?))))
                .collect(),
            generation,
            compile_s: read(&dir.join("compile.txt")).and_then(|s| s.trim().parse().ok()),
        }
    }
}

fn name(geometry: &'static str, model: Model, engine: EngineKind) -> String {
    Function {
        geometry,
        model,
        engine,
    }
    .to_string()
}

fn or_na(x: Option<String>) -> String {
    x.unwrap_or_else(|| "n/a".to_string())
}

fn verdict(met: Option<bool>) -> &'static str {
    match met {
        Some(true) => "met",
        Some(false) => "**missed**",
        None => "n/a",
    }
}

fn model_key(model: Model) -> &'static str {
    match model {
        Model::Idm => "idm",
        Model::Ddm => "ddm",
    }
}

fn model_title(model: Model) -> &'static str {
    match model {
        Model::Idm => "IDM",
        Model::Ddm => "DDM",
    }
}

impl Run {
    fn ops_section(&self, out: &mut String) {
        let _ = writeln!(
            out,
            "### Operations per call\n\n\
             Generated: the emitted graph's nodes (`hexgen ops`); reference: counted by running \
             it over an operation-counting scalar. Target: generated ≤ 1/3 of the reference.\n\n\
             | geometry | model | generated | reference | generated/reference | target |\n\
             |---|---|---:|---:|---:|---|"
        );
        for g in GEOMETRIES {
            for model in [Model::Idm, Model::Ddm] {
                let ops = self.ops.get(g).map(|v| &v[model_key(model)]);
                let total = |side: &str| ops.and_then(|o| o[side]["total"].as_f64());
                let (generated, reference) = (total("generated"), total("reference"));
                let ratio = generated.zip(reference).map(|(a, b)| a / b);
                let _ = writeln!(
                    out,
                    "| {g} | {} | {} | {} | {} | {} |",
                    model_title(model),
                    or_na(generated.map(|x| format!("{x:.0}"))),
                    or_na(reference.map(|x| format!("{x:.0}"))),
                    or_na(ratio.map(|r| format!("{r:.3}"))),
                    verdict(ratio.map(|r| r <= MAX_OPS_RATIO)),
                );
            }
        }
    }

    fn speed_section(&self, out: &mut String) {
        let _ = writeln!(
            out,
            "\n### Time per call\n\n\
             Criterion median over the cycled states (ns), and instructions per call under \
             callgrind (deterministic). Targets: generated f64 ≥ 10× faster than the reference, \
             and under 300 ns (IDM) / 600 ns (DDM).\n\n\
             | geometry | model | f64 ns | f32 ns | reference ns | speed-up (f64) | target | \
             f64 instr | f32 instr | reference instr | instr ratio (ref/f64) |\n\
             |---|---|---:|---:|---:|---:|---|---:|---:|---:|---:|"
        );
        for g in GEOMETRIES {
            for model in [Model::Idm, Model::Ddm] {
                let ns = |e| self.nanoseconds.get(&name(g, model, e)).copied();
                let instr = |e| self.instructions.get(&name(g, model, e)).copied();
                let (f64_ns, f32_ns, ref_ns) = (
                    ns(EngineKind::F64),
                    ns(EngineKind::F32),
                    ns(EngineKind::Reference),
                );
                let speedup = f64_ns.zip(ref_ns).map(|(a, b)| b / a);
                let limit = match model {
                    Model::Idm => IDM_MAX_NS,
                    Model::Ddm => DDM_MAX_NS,
                };
                let met = speedup
                    .zip(f64_ns)
                    .map(|(s, t)| s >= MIN_SPEEDUP && t < limit);
                let instr_ratio = instr(EngineKind::Reference)
                    .zip(instr(EngineKind::F64))
                    .map(|(r, f)| r / f);
                let _ = writeln!(
                    out,
                    "| {g} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
                    model_title(model),
                    or_na(f64_ns.map(|x| format!("{x:.0}"))),
                    or_na(f32_ns.map(|x| format!("{x:.0}"))),
                    or_na(ref_ns.map(|x| format!("{x:.0}"))),
                    or_na(speedup.map(|x| format!("{x:.1}×"))),
                    verdict(met),
                    or_na(instr(EngineKind::F64).map(|x| format!("{x:.0}"))),
                    or_na(instr(EngineKind::F32).map(|x| format!("{x:.0}"))),
                    or_na(instr(EngineKind::Reference).map(|x| format!("{x:.0}"))),
                    or_na(instr_ratio.map(|x| format!("{x:.1}×"))),
                );
            }
        }
    }

    fn code_section(&self, out: &mut String) {
        let _ = writeln!(
            out,
            "\n### Machine code of the generated functions\n\n\
             Release build, x86-64: the symbol's size (`nm --print-size`) and the stack frame \
             its prologue reserves (`sub rsp, N` in `objdump -d`).\n\n\
             | function | code bytes | stack bytes |\n|---|---:|---:|"
        );
        for function in Function::all() {
            if function.engine == EngineKind::Reference {
                continue;
            }
            let code = self.code.get(&function.to_string());
            let _ = writeln!(
                out,
                "| `{function}` | {} | {} |",
                or_na(code.map(|c| format!("{:.0}", c.0))),
                or_na(code.map(|c| format!("{:.0}", c.1))),
            );
        }
    }

    fn cost_section(&self, out: &mut String) {
        let _ = writeln!(
            out,
            "\n### Generation and build\n\n\
             Median of repeated runs in one process (ms): each model's expansion into its graph, \
             and the whole module (both expansions, emission, formatting). Target: both models \
             in under 1 s.\n\n\
             | geometry | expand IDM | expand DDM | whole module | target |\n|---|---:|---:|---:|---|"
        );
        for g in GEOMETRIES {
            let generation = self.generation.get(g);
            let ms = |key: &str| generation.and_then(|v| v[key].as_f64());
            let module = ms("module_ms");
            let _ = writeln!(
                out,
                "| {g} | {} | {} | {} | {} |",
                or_na(ms("expand_idm_ms").map(|x| format!("{x:.1}"))),
                or_na(ms("expand_ddm_ms").map(|x| format!("{x:.1}"))),
                or_na(module.map(|x| format!("{x:.1}"))),
                verdict(module.map(|x| x < MAX_GENERATION_MS)),
            );
        }
        let _ = writeln!(
            out,
            "\nRelease build of `hexgen-generated` (both geometries, f64 and f32, its build \
             script run again, its dependencies already built): {} s; target < 60 s: {}.",
            or_na(self.compile_s.map(|s| format!("{s:.1}"))),
            verdict(self.compile_s.map(|s| s < MAX_COMPILE_S)),
        );
    }
}

pub fn run(dir: &Path, criterion: &Path) -> Result<(), String> {
    if !dir.is_dir() {
        return Err(format!("no directory {}", dir.display()));
    }
    let run = Run::load(dir, criterion);
    let mut out = String::new();
    let _ = writeln!(out, "### Machine\n");
    for line in &run.machine {
        let _ = writeln!(out, "- {line}");
    }
    out.push('\n');
    run.ops_section(&mut out);
    run.speed_section(&mut out);
    crate::configurations::section(dir, &mut out);
    run.code_section(&mut out);
    run.cost_section(&mut out);
    print!("{out}");
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A run directory with some measurements, in the system's temp dir.
    fn fake_run(tag: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("hexgen-table-{tag}-{}", std::process::id()));
        let criterion = dir.join("criterion");
        for (engine, ns) in [("f64", 200.0), ("reference", 2500.0)] {
            let path = criterion.join("sample_idm").join(engine).join("new");
            fs::create_dir_all(&path).expect("temp dir");
            let estimates = format!(r#"{{"median": {{"point_estimate": {ns}}}}}"#);
            fs::write(path.join("estimates.json"), estimates).expect("temp file");
        }
        fs::write(dir.join("machine.txt"), "CPU: test\n").expect("temp file");
        let instructions = "sample/idm/f64\t1234.5\nsample/idm/reference\t4938\n";
        fs::write(dir.join("instructions.tsv"), instructions).expect("temp file");
        fs::write(dir.join("compile.txt"), "75.2\n").expect("temp file");
        let ops = r#"{"idm": {"generated": {"total": 100}, "reference": {"total": 400}},
                      "ddm": {"generated": {"total": 200}, "reference": {"total": 500}}}"#;
        fs::write(dir.join("ops-sample.json"), ops).expect("temp file");
        dir
    }

    #[test]
    fn the_report_shows_each_measurement_against_its_target() {
        let dir = fake_run("targets");
        let run = Run::load(&dir, &dir.join("criterion"));
        let mut out = String::new();
        run.ops_section(&mut out);
        run.speed_section(&mut out);
        run.cost_section(&mut out);
        fs::remove_dir_all(&dir).expect("temp dir");
        assert!(
            out.contains("| sample | IDM | 100 | 400 | 0.250 | met |"),
            "{out}"
        );
        assert!(
            out.contains("| sample | DDM | 200 | 500 | 0.400 | **missed** |"),
            "{out}"
        );
        assert!(
            out.contains(
                "| sample | IDM | 200 | n/a | 2500 | 12.5× | met | 1234 | n/a | 4938 | 4.0× |"
            ),
            "{out}"
        );
        assert!(
            out.contains("| asymmetric | IDM | n/a | n/a | n/a | n/a | n/a |"),
            "{out}"
        );
        assert!(out.contains("75.2 s; target < 60 s: **missed**"), "{out}");
    }
}
