//! Editing a geometry file's text: its tables' lines, keys set and removed, for the refusal tests.
//!
//! Tables are found by their header (`[platform]`, `[leg.rod]`, and
//! `legs[n]` for the n-th `[[legs]]`, from 1), ignoring comments; a table's
//! key lines run to the next header.

use std::ops::Range;

use crate::geometry_path;

/// The text of the bundled geometry `name`.
pub fn text(name: &str) -> String {
    let path = geometry_path(name);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// A line without its comment and surrounding blanks.
pub fn uncommented(line: &str) -> &str {
    line.split('#').next().unwrap_or("").trim()
}

/// The 0-based index of the header line of `table` (`"platform"`,
/// `"leg.rod"`, or `"legs[3]"` for the third `[[legs]]` entry).
pub fn header_index(lines: &[&str], table: &str) -> usize {
    let found = match table.strip_prefix("legs[") {
        Some(rest) => {
            let n: usize = rest.trim_end_matches(']').parse().expect("legs[n]");
            lines
                .iter()
                .enumerate()
                .filter(|(_, l)| uncommented(l) == "[[legs]]")
                .nth(n - 1)
        }
        None => lines
            .iter()
            .enumerate()
            .find(|(_, l)| uncommented(l) == format!("[{table}]")),
    };
    found.unwrap_or_else(|| panic!("no table `{table}`")).0
}

/// The 1-based line of the header of `table`.
pub fn header_line(text: &str, table: &str) -> usize {
    header_index(&text.lines().collect::<Vec<_>>(), table) + 1
}

/// The 0-based range of the key lines of `table` (up to the next header).
pub fn block(lines: &[&str], table: &str) -> Range<usize> {
    let start = header_index(lines, table) + 1;
    let end = (start..lines.len())
        .find(|&i| lines[i].trim_start().starts_with('['))
        .unwrap_or(lines.len());
    start..end
}

/// The index of `key`'s line in `range`, if it has one.
fn key_line(lines: &[&str], range: Range<usize>, key: &str) -> Option<usize> {
    range
        .into_iter()
        .find(|&i| lines[i].split('=').next().map(str::trim) == Some(key))
}

/// Sets `key = value` in `table` (replacing the key's line, or adding one
/// right under the header); the new text and the key's 1-based line.
pub fn set(text: &str, table: &str, key: &str, value: &str) -> (String, usize) {
    let mut lines: Vec<&str> = text.lines().collect();
    let range = block(&lines, table);
    let new = format!("{key} = {value}");
    let at = match key_line(&lines, range.clone(), key) {
        Some(i) => {
            lines[i] = &new;
            i
        }
        None => {
            lines.insert(range.start, &new);
            range.start
        }
    };
    (lines.join("\n") + "\n", at + 1)
}

/// Removes the line of `key` in `table`, which must exist.
pub fn remove(text: &str, table: &str, key: &str) -> String {
    let mut lines: Vec<&str> = text.lines().collect();
    let range = block(&lines, table);
    let i = key_line(&lines, range, key).unwrap_or_else(|| panic!("no `{key}` in `{table}`"));
    lines.remove(i);
    lines.join("\n") + "\n"
}

/// Inserts `snippet` (whole lines) at the end of `table`'s block; the new
/// text and the 1-based line of the snippet's first line.
pub fn append(text: &str, table: &str, snippet: &str) -> (String, usize) {
    let mut lines: Vec<&str> = text.lines().collect();
    let at = block(&lines, table).end;
    for (k, line) in snippet.lines().enumerate() {
        lines.insert(at + k, line);
    }
    (lines.join("\n") + "\n", at + 1)
}

/// Replaces the one occurrence of `from`.
pub fn edit(text: &str, from: &str, to: &str) -> String {
    assert_eq!(text.matches(from).count(), 1, "`{from}` must occur once");
    text.replacen(from, to, 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    const FILE: &str = "[platform]\nmass = 1 # kg\n\n[[legs]]\nx = 1\n[[legs]]\nx = 2\n";

    #[test]
    fn tables_are_found_by_header_and_legs_by_number() {
        assert_eq!(header_line(FILE, "platform"), 1);
        assert_eq!(header_line(FILE, "legs[2]"), 6);
        let lines: Vec<&str> = FILE.lines().collect();
        assert_eq!(block(&lines, "platform"), 1..3);
    }

    #[test]
    fn keys_are_set_added_and_removed() {
        let (text, line) = set(FILE, "legs[2]", "x", "3");
        assert_eq!((line, text.lines().nth(6)), (7, Some("x = 3")));
        let (text, line) = set(FILE, "platform", "volume", "2");
        assert_eq!((line, text.lines().nth(1)), (2, Some("volume = 2")));
        assert!(!remove(FILE, "platform", "mass").contains("mass"));
    }
}
