//! The README's numbers that the code produces: the summary its first
//! command prints, and the operation counts of its table. A change in
//! either fails here until the README is updated.

use std::path::{Path, PathBuf};
use std::process::Command;

use hexgen::Geometry;
use hexgen::ops;

const BIN: &str = env!("CARGO_BIN_EXE_hexgen");

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn readme() -> String {
    std::fs::read_to_string(root().join("README.md")).expect("README.md")
}

/// The fenced block that follows `after` in the README.
fn block_after(readme: &str, after: &str) -> String {
    let start = readme.find(after).unwrap_or_else(|| panic!("{after:?}"));
    let rest = &readme[start..];
    let open = rest.find("```text\n").expect("a text block") + "```text\n".len();
    let close = rest[open..].find("```").expect("closed") + open;
    rest[open..close].to_string()
}

/// `generated in N ms` with the time left out: it is the one number that
/// changes from run to run.
fn without_time(text: &str) -> String {
    let (head, tail) = text.split_once("generated in ").expect("a time");
    let (_, tail) = tail.split_once(" ms").expect("in ms");
    format!("{head}generated in … ms{tail}")
}

/// The README's first command, in a folder laid out like a fresh clone
/// (no `target/`), prints the summary the README shows, but for the time
/// and the folder the clone is in (`/path/to/hexgen` in the README).
#[test]
fn the_first_command_prints_what_the_readme_shows() {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    let clone = std::env::temp_dir().join(format!("hexgen-readme-{}-{nanos}", std::process::id()));
    std::fs::create_dir_all(clone.join("geometries")).expect("temp dir");
    std::fs::copy(
        root().join("geometries/sample.toml"),
        clone.join("geometries/sample.toml"),
    )
    .expect("copied");
    let out = Command::new(BIN)
        .current_dir(&clone)
        .args([
            "generate",
            "geometries/sample.toml",
            "-o",
            "target/sample.rs",
        ])
        .output()
        .expect("the hexgen binary runs");
    let stderr = String::from_utf8(out.stderr).expect("UTF-8");
    assert!(out.status.success(), "{stderr}");
    let folder = std::fs::canonicalize(&clone).expect("exists");
    let printed = stderr.replace(&folder.display().to_string(), "/path/to/hexgen");
    std::fs::remove_dir_all(&clone).expect("clean up");
    let shown = block_after(&readme(), "The first prints");
    assert_eq!(without_time(&printed), without_time(&shown));
}

/// The table's row `label`, its cells after the label.
fn row(readme: &str, label: &str) -> Vec<String> {
    let line = readme
        .lines()
        .find(|line| line.starts_with(&format!("| {label} |")))
        .unwrap_or_else(|| panic!("no row {label:?}"));
    line.split('|')
        .map(str::trim)
        .filter(|cell| !cell.is_empty())
        .skip(1)
        .map(String::from)
        .collect()
}

/// `1965` as `1,965`.
fn thousands(n: usize) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

#[test]
fn the_operation_counts_in_the_table_are_what_ops_counts() {
    let mut generated = Vec::new();
    let mut reference = Vec::new();
    let mut ratio = Vec::new();
    for name in ["sample", "asymmetric"] {
        let path = root().join(format!("geometries/{name}.toml"));
        let geometry = Geometry::from_path(&path).expect("valid");
        let report = ops::measure(&geometry, name).expect("counted");
        for model in [&report.idm, &report.ddm] {
            generated.push(thousands(model.generated.total));
            reference.push(thousands(model.reference.total));
            ratio.push(format!("{:.2}", model.ratio()));
        }
    }
    let readme = readme();
    assert_eq!(row(&readme, "operations per call, generated"), generated);
    assert_eq!(
        row(
            &readme,
            "operations per call, reference (counted over an op-counting scalar)"
        ),
        reference
    );
    assert_eq!(
        row(&readme, "ratio generated / reference (target ≤ 0.33)"),
        ratio
    );
}
