//! Rust names: the module of a geometry, the variables of its inputs.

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

/// The variable of a graph input: the symbol of its field in `eval.md`
/// with its indices (`position[2]` → `p2`, `rotation[1][2]` → `r12`,
/// `angular_velocity[0]` → `omega0`, `angular_acceleration[1]` → `alpha1`,
/// `forces[5]` → `tau5`); any other path with its brackets as `_`.
pub(super) fn input_variable(path: &str) -> String {
    let field = path.split('[').next().unwrap_or(path);
    let indices = &path[field.len()..];
    let symbol = SYMBOLS
        .iter()
        .find(|&&(name, _)| name == field)
        .map(|&(_, symbol)| symbol);
    match symbol {
        Some(symbol) => format!("{symbol}{}", indices.replace(['[', ']'], "")),
        None => path.replace(['[', '.'], "_").replace(']', ""),
    }
}

/// The input fields and their symbols.
const SYMBOLS: [(&str, &str); 7] = [
    ("position", "p"),
    ("rotation", "r"),
    ("velocity", "v"),
    ("angular_velocity", "omega"),
    ("acceleration", "a"),
    ("angular_acceleration", "alpha"),
    ("forces", "tau"),
];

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
    fn input_variables_follow_the_paths() {
        assert_eq!(input_variable("rotation[1][2]"), "r12");
        assert_eq!(input_variable("angular_velocity[0]"), "omega0");
        assert_eq!(input_variable("angular_acceleration[2]"), "alpha2");
        assert_eq!(input_variable("forces[5]"), "tau5");
        assert_eq!(
            input_variable("checks.leg_lengths[5]"),
            "checks_leg_lengths_5"
        );
    }
}
