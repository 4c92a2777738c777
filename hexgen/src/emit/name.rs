//! Rust names: the module of a geometry, the variables of its inputs.

use crate::numbers::Block;

/// The module name for a geometry called `name`: snake_case ASCII.
///
/// Lower-case letters, digits and `_` are kept; an upper-case letter is
/// lowered, after a `_` when it starts a word (`SamplePayload` →
/// `sample_payload`); every other character (`-`, space, `.`, non-ASCII)
/// separates words; repeated separators count once, and none is kept at
/// either end. A name left empty is `hexapod`; one starting with a digit
/// gets `hexapod_` in front; a Rust keyword gets `_` behind
/// (`"sample-payload"` → `sample_payload`, `"6-6 UPS"` → `hexapod_6_6_ups`,
/// `"type"` → `type_`).
pub fn module_name(name: &str) -> String {
    let mut out = String::new();
    let mut previous: Option<char> = None;
    for c in name.chars() {
        let word = match c {
            'a'..='z' | '0'..='9' => Some(c),
            'A'..='Z' => {
                let after_lower =
                    previous.is_some_and(|p| p.is_ascii_lowercase() || p.is_ascii_digit());
                if after_lower {
                    push_separator(&mut out);
                }
                Some(c.to_ascii_lowercase())
            }
            _ => None,
        };
        match word {
            Some(c) => out.push(c),
            None => push_separator(&mut out),
        }
        previous = Some(c);
    }
    while out.ends_with('_') {
        out.pop();
    }
    if out.is_empty() {
        return "hexapod".to_string();
    }
    if out.starts_with(|c: char| c.is_ascii_digit()) {
        out.insert_str(0, "hexapod_");
    }
    if KEYWORDS.contains(&out.as_str()) {
        out.push('_');
    }
    out
}

/// One `_` between words, none at the start.
fn push_separator(out: &mut String) {
    if !out.is_empty() && !out.ends_with('_') {
        out.push('_');
    }
}

/// Rust's strict and reserved keywords (2024 edition) that are snake_case.
const KEYWORDS: [&str; 51] = [
    "as", "async", "await", "break", "const", "continue", "crate", "dyn", "else", "enum", "extern",
    "false", "fn", "for", "gen", "if", "impl", "in", "let", "loop", "match", "mod", "move", "mut",
    "pub", "ref", "return", "self", "static", "struct", "super", "trait", "true", "type", "unsafe",
    "use", "where", "while", "abstract", "become", "box", "do", "final", "macro", "override",
    "priv", "typeof", "unsized", "virtual", "yield", "try",
];

/// The variable of each number of an input block: its symbol with its
/// indices (`position` → `p0, p1, p2`, `rotation` → `r00 … r22`,
/// `angular_velocity` → `omega0 …`, `forces` → `tau0 … tau5`).
pub(super) fn variables(block: &Block) -> Vec<String> {
    let mut names = vec![block.symbol.to_string()];
    for &n in &block.shape {
        names = names
            .iter()
            .flat_map(|name| (0..n).map(move |k| format!("{name}{k}")))
            .collect();
    }
    names
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn geometry_names_become_snake_case_identifiers() {
        let cases = [
            ("sample", "sample"),
            ("sample-payload", "sample_payload"),
            ("SamplePayload", "sample_payload"),
            ("HEXAPOD", "hexapod"),
            ("  my robot v2 ", "my_robot_v2"),
            ("6-6 UPS", "hexapod_6_6_ups"),
            ("a--b__c", "a_b_c"),
            ("Hexapode é", "hexapode"),
            ("", "hexapod"),
            ("---", "hexapod"),
            ("type", "type_"),
            ("self", "self_"),
        ];
        for (name, module) in cases {
            assert_eq!(module_name(name), module, "{name:?}");
        }
    }

    #[test]
    fn every_module_name_is_an_identifier() {
        for name in ["sample", "x y", "0", "Été", "a1B2", "crate", "_", "__x__"] {
            let module = module_name(name);
            assert!(
                syn::parse_str::<syn::Ident>(&module).is_ok(),
                "{name:?} -> {module}"
            );
        }
    }

    #[test]
    fn input_variables_follow_the_symbols_and_indices() {
        use crate::numbers::Numbers;
        let blocks = crate::state::DdmInput::<f64>::block_list();
        let names: Vec<String> = blocks.iter().flat_map(variables).collect();
        assert_eq!(names[3], "r00");
        assert_eq!(names[8], "r12");
        assert_eq!(names[15], "omega0");
        assert_eq!(names.last().map(String::as_str), Some("tau5"));
    }
}
