//! The op-count report as a markdown table or as JSON.

use std::fmt::Write;

use super::{Counts, ModelOps, OpsReport};

/// How `hexgen ops` prints its report.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// A markdown table, readable as it is in a terminal.
    Table,
    /// One JSON object.
    Json,
}

impl OpsReport {
    /// The report in `format`, ending with a newline.
    pub fn render(&self, format: Format) -> String {
        match format {
            Format::Table => self.table(),
            Format::Json => {
                let mut json = serde_json::to_string_pretty(self).expect("plain numbers serialize");
                json.push('\n');
                json
            }
        }
    }

    fn table(&self) -> String {
        let mut out = String::new();
        let header = [
            "model", "engine", "mul", "add", "div", "neg", "sqrt", "calls", "total", "gen/ref",
            "cmp",
        ];
        let mut rows: Vec<[String; 11]> = Vec::new();
        for (model, ops) in [("IDM", &self.idm), ("DDM", &self.ddm)] {
            rows.push(row(model, "generated", &ops.generated, Some(ops)));
            rows.push(row(model, "reference", &ops.reference, None));
        }
        let widths: Vec<usize> = (0..header.len())
            .map(|i| {
                rows.iter()
                    .map(|r| r[i].len())
                    .fold(header[i].len(), usize::max)
            })
            .collect();
        let line = |cells: &[&str]| {
            let padded: Vec<String> = cells
                .iter()
                .zip(&widths)
                .enumerate()
                .map(|(i, (cell, &w))| {
                    if i < 2 {
                        format!("{cell:<w$}")
                    } else {
                        format!("{cell:>w$}")
                    }
                })
                .collect();
            format!("| {} |\n", padded.join(" | "))
        };
        let _ = writeln!(out, "Operation counts per call, {}:\n", self.geometry);
        out.push_str(&line(&header));
        let rule: Vec<String> = widths
            .iter()
            .enumerate()
            .map(|(i, &w)| {
                if i < 2 {
                    "-".repeat(w + 2)
                } else {
                    format!("{}:", "-".repeat(w + 1))
                }
            })
            .collect();
        out.push_str(&format!("|{}|\n", rule.join("|")));
        for r in &rows {
            let cells: Vec<&str> = r.iter().map(String::as_str).collect();
            out.push_str(&line(&cells));
        }
        let (idm, ddm) = (&self.idm, &self.ddm);
        let _ = writeln!(
            out,
            "\nGenerated: the emitted graph, each node once. Reference: counted by running it \
             over an operation-counting scalar at the home pose with a generic twist; its total \
             spans {}–{} (IDM) and {}–{} (DDM) over {} sampled workspace states. Not in the \
             totals: comparisons (cmp) and the operations a compiler folds (x·1, constants: \
             {} IDM, {} DDM). In them: additions of +0 that a compiler may remove ({} IDM, {} DDM).",
            idm.reference_range[0],
            idm.reference_range[1],
            ddm.reference_range[0],
            ddm.reference_range[1],
            self.sampled_states,
            idm.reference_folded,
            ddm.reference_folded,
            idm.reference_zero_additions,
            ddm.reference_zero_additions,
        );
        let fk = &self.fk;
        let _ = writeln!(
            out,
            "\nThe generated forward kinematics (a search of k steps runs the step k + 1 times):\n"
        );
        let _ = writeln!(
            out,
            "| call | mul | add | div | neg | sqrt | calls | total |"
        );
        let _ = writeln!(out, "|---|---:|---:|---:|---:|---:|---:|---:|");
        let tracking = format!("tracking ({} steps) + fk_rates", fk.tracking_steps);
        let with_idm = format!("tracking ({} steps) + fk_rates + IDM", fk.tracking_steps);
        let joint = format!("tracking ({} steps) + joint_idm", fk.tracking_steps);
        let home = format!("from home ({} steps)", fk.home_steps);
        for (call, c) in [
            ("one Newton step", &fk.step),
            ("fk_rates", &fk.rates),
            (tracking.as_str(), &fk.tracking),
            (with_idm.as_str(), &fk.tracking_with_idm),
            ("joint_idm (rate maps and IDM, one graph)", &fk.joint_idm),
            (joint.as_str(), &fk.tracking_joint_idm),
            (home.as_str(), &fk.from_home),
        ] {
            let _ = writeln!(
                out,
                "| {call} | {} | {} | {} | {} | {} | {} | {} |",
                c.multiplications,
                c.additions,
                c.divisions,
                c.negations,
                c.square_roots,
                c.calls,
                c.total
            );
        }
        out
    }
}

fn row(model: &str, engine: &str, c: &Counts, ratio_of: Option<&ModelOps>) -> [String; 11] {
    [
        model.to_string(),
        engine.to_string(),
        c.multiplications.to_string(),
        c.additions.to_string(),
        c.divisions.to_string(),
        c.negations.to_string(),
        c.square_roots.to_string(),
        c.calls.to_string(),
        c.total.to_string(),
        ratio_of.map_or(String::new(), |ops| format!("{:.3}", ops.ratio())),
        c.comparisons.map_or("-".to_string(), |n| n.to_string()),
    ]
}
