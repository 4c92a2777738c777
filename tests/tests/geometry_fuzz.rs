//! Fuzzing the geometry reader: no input panics it, every refusal is a
//! message naming the file, and every file it accepts keeps the validator's
//! promises. CI-sized runs; `fuzz/README.md` says how to run them longer.

use std::cell::Cell;
use std::fmt::Write as _;

use hexgen::geometry::GeometryError;
use hexgen_tests::{EXAMPLES, workspace_root};
use proptest::prelude::*;
use proptest::sample::Index;
use proptest::strategy::Union;
use proptest::test_runner::{Config, FileFailurePersistence, RngSeed, TestError, TestRunner};

/// The answers every fuzzer checks, shared with the cargo-fuzz target.
#[path = "../../fuzz/oracle.rs"]
mod oracle;

use oracle::{dot, norm, read};

/// The seed of the CI-sized run.
const CI_SEED: u64 = 0x6e0_6e0;

// ------------------------------------------------------------ the runs

/// The CI-sized run: `cases` cases from a fixed seed, the same every time.
/// `PROPTEST_CASES=n` asks for a longer run, from a fresh random seed each
/// time unless `PROPTEST_RNG_SEED=n` fixes it.
fn config(cases: u32) -> Config {
    let env = |name| std::env::var(name).ok();
    let longer = env("PROPTEST_CASES").and_then(|n| n.parse().ok());
    let defaults = Config::default();
    let rng_seed = match (env("PROPTEST_RNG_SEED"), longer) {
        (None, None) => RngSeed::Fixed(CI_SEED),
        _ => defaults.rng_seed,
    };
    Config {
        cases: longer.unwrap_or(cases),
        rng_seed,
        source_file: Some(file!()),
        // A failing case is kept in `geometry_fuzz.proptest-regressions`
        // beside this file and replayed first from then on.
        failure_persistence: Some(Box::new(FileFailurePersistence::WithSource(
            "proptest-regressions",
        ))),
        ..defaults
    }
}

/// Runs `strategy` through the oracle's [`read`]; returns how many inputs
/// were accepted, and how many were tried.
fn run<S: Strategy>(cases: u32, strategy: S, text: impl Fn(&S::Value) -> String) -> (u32, u32) {
    run_with(cases, strategy, &text, |value| read(&text(value)).is_ok())
}

/// [`run`] with a `check` of its own (true for an accepted input); `text`
/// shows the minimal failing input.
fn run_with<S: Strategy>(
    cases: u32,
    strategy: S,
    text: impl Fn(&S::Value) -> String,
    check: impl Fn(&S::Value) -> bool,
) -> (u32, u32) {
    let accepted = Cell::new(0);
    let total = Cell::new(0);
    let mut runner = TestRunner::new(config(cases));
    let outcome = runner.run(&strategy, |value| {
        let ok = check(&value);
        total.set(total.get() + 1);
        accepted.set(accepted.get() + u32::from(ok));
        Ok(())
    });
    match outcome {
        Ok(()) => {}
        Err(TestError::Fail(why, value)) => {
            panic!("{why}\n--- minimal failing input ---\n{}", text(&value))
        }
        Err(e) => panic!("{e}"),
    }
    eprintln!("{} of {} cases accepted", accepted.get(), total.get());
    (accepted.get(), total.get())
}

// ------------------------------------------------------------ (a) raw input

#[test]
fn arbitrary_bytes_never_panic() {
    let bytes = prop::collection::vec(any::<u8>(), 0..2000);
    run(512, bytes, |b| String::from_utf8_lossy(b).into_owned());
}

#[test]
fn arbitrary_strings_never_panic() {
    run(512, any::<String>(), String::clone);
    // Short lines over TOML's own alphabet reach past the first character.
    let toml_ish = "([a-z_ .=\\[\\]{},\"'#0-9+-]{0,30}\r?\n){0,30}";
    run(1024, toml_ish, String::clone);
}

/// Pieces of a geometry file, glued at random: deeper than characters.
#[test]
fn token_soup_never_panics() {
    const PIECES: &[&str] = &[
        " = ", "=", ".", ",", "[", "]", "[[", "]]", "{", "}", "\n", "\r\n", " ", "#", "\"", "'",
        "\"\"\"", "0", "-1", "0.5", "1e308", "-1e999", "nan", "inf", "-inf", "5e-324", "0x10",
        "1_0", "true", "\"s\"",
    ];
    const SNIPPETS: &[&str] = &[
        "1979-05-27",
        "[0.0, 0.0, 0.6]",
        "[0.5, 0.9]",
        "{ xx = 1, yy = 1, zz = 1 }",
        "\n[[legs]]\n",
        "\n[leg.actuator]\n",
    ];
    let tokens: Vec<&str> = keys()
        .chain(PIECES.iter().chain(SNIPPETS).copied())
        .collect();
    let soup = prop::collection::vec(prop::sample::select(tokens), 0..120);
    run(2048, soup, |tokens| tokens.concat());
}

// ------------------------------------------------------------ (b) schema trees

/// A TOML value as the generator builds it; [`document`] writes it out.
#[derive(Clone, Debug)]
enum Node {
    /// A scalar exactly as the file writes it (`1.5`, `nan`, `"x"`, `true`).
    Literal(String),
    /// An array; one of tables all in [`Style::Header`] is `[[key]]` entries.
    Array(Vec<Node>),
    Table(Vec<(String, Node)>, Style),
}

/// How a table is written where TOML lets it choose.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Style {
    /// `[path.key]` (inside an inline table or array: inline after all).
    Header,
    /// `key = { .. }`.
    Inline,
    /// `key.sub = ..` lines in the parent.
    Dotted,
}

/// The TOML text of a top-level table.
fn document(root: &[(String, Node)]) -> String {
    let mut out = String::new();
    body_lines(&mut out, &[], root);
    out
}

/// `key = value` lines of a table, then its `[header]` sub-tables.
fn body_lines(out: &mut String, path: &[String], entries: &[(String, Node)]) {
    let headed = |node: &Node| match node {
        Node::Table(_, style) => *style == Style::Header,
        Node::Array(items) => table_array(items),
        Node::Literal(_) => false,
    };
    for (key, node) in entries.iter().filter(|(_, node)| !headed(node)) {
        match node {
            Node::Table(sub, Style::Dotted) if !sub.is_empty() => {
                for (sub_key, value) in sub {
                    let _ = writeln!(out, "{}.{} = {}", bare(key), bare(sub_key), inline(value));
                }
            }
            _ => {
                let _ = writeln!(out, "{} = {}", bare(key), inline(node));
            }
        }
    }
    for (key, node) in entries.iter().filter(|(_, node)| headed(node)) {
        let mut sub = path.to_vec();
        sub.push(bare(key));
        match node {
            Node::Table(entries, _) => {
                let _ = writeln!(out, "\n[{}]", sub.join("."));
                body_lines(out, &sub, entries);
            }
            Node::Array(items) => {
                for item in items {
                    if let Node::Table(entries, _) = item {
                        let _ = writeln!(out, "\n[[{}]]", sub.join("."));
                        body_lines(out, &sub, entries);
                    }
                }
            }
            Node::Literal(_) => {}
        }
    }
}

fn table_array(items: &[Node]) -> bool {
    !items.is_empty()
        && items
            .iter()
            .all(|item| matches!(item, Node::Table(_, Style::Header)))
}

fn inline(node: &Node) -> String {
    match node {
        Node::Literal(text) => text.clone(),
        Node::Array(items) => {
            let items: Vec<_> = items.iter().map(inline).collect();
            format!("[{}]", items.join(", "))
        }
        Node::Table(entries, _) => {
            let entries: Vec<_> = entries
                .iter()
                .map(|(key, value)| format!("{} = {}", bare(key), inline(value)))
                .collect();
            format!("{{ {} }}", entries.join(", "))
        }
    }
}

/// A key as TOML writes it: bare where it may be, else quoted.
fn bare(key: &str) -> String {
    let is_bare = !key.is_empty()
        && key
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
    if is_bare { key.into() } else { quoted(key) }
}

fn quoted(text: &str) -> String {
    let mut out = String::from("\"");
    for c in text.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if c.is_control() => {
                let _ = write!(out, "\\u{:04X}", u32::from(c));
            }
            c => out.push(c),
        }
    }
    out + "\""
}

/// How often a field is not what the schema wants, in ‰.
#[derive(Clone, Copy, Debug)]
struct Noise(u32);

type Entry = Option<(String, Node)>;

/// A number the way a file may write it, extreme values included.
fn any_number() -> BoxedStrategy<String> {
    const EXTREMES: &str = "nan +nan -nan inf +inf -inf 1e999 -1e999 1e-999 0 -0 +0 0.0 -0.0 \
        5e-324 -5e-324 2.2250738585072014e-308 1.7976931348623157e308 -1.7976931348623157e308 \
        1e308 9223372036854775807 -9223372036854775808 9223372036854775808 0x7fffffffffffffff \
        0xff 0o777 0b1011 1_000 1_000.5 6.02e+23 1E-3 1_0r -1_0inf";
    let extremes: Vec<&str> = EXTREMES.split_whitespace().collect();
    prop_oneof![
        prop::sample::select(extremes).prop_map(str::to_string),
        any::<f64>().prop_map(float),
        any::<i64>().prop_map(|i| i.to_string()),
        (-10.0..10.0f64).prop_map(float),
    ]
    .boxed()
}

/// A finite or non-finite float as TOML writes it.
fn float(x: f64) -> String {
    if x.is_nan() {
        "nan".into()
    } else if x.is_infinite() {
        if x > 0.0 { "inf".into() } else { "-inf".into() }
    } else {
        format!("{x:?}")
    }
}

/// A plausible number in `range`, sometimes written as an integer.
fn number(range: std::ops::Range<f64>) -> BoxedStrategy<Node> {
    prop_oneof![
        9 => range.clone().prop_map(|x| Node::Literal(float(x))),
        1 => range.prop_map(|x| {
            let rounded = x.round();
            if rounded.abs() < 1e15 {
                Node::Literal(format!("{}", rounded as i64))
            } else {
                Node::Literal(float(x))
            }
        }),
    ]
    .boxed()
}

fn array(items: Vec<BoxedStrategy<Node>>) -> BoxedStrategy<Node> {
    items.prop_map(Node::Array).boxed()
}

/// A 3-vector within `half` of `centre`.
fn vector(centre: [f64; 3], half: [f64; 3]) -> BoxedStrategy<Node> {
    let item = |k: usize| number(centre[k] - half[k]..centre[k] + half[k] + 1e-12);
    array(vec![item(0), item(1), item(2)])
}

/// Any TOML value: numbers, strings, booleans, dates, arrays, tables.
fn junk() -> BoxedStrategy<Node> {
    let leaf = prop_oneof![
        4 => any_number().prop_map(Node::Literal),
        1 => "[ -~]{0,8}".prop_map(|s| Node::Literal(quoted(&s))),
        1 => any::<String>().prop_map(|s| Node::Literal(quoted(&s))),
        1 => prop::sample::select(&["true", "false", "1979-05-27T07:32:00Z", "07:32:00", "''"][..])
            .prop_map(|s| Node::Literal(s.into())),
    ];
    leaf.prop_recursive(3, 24, 6, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..6).prop_map(Node::Array),
            (prop::collection::vec((key(), inner), 0..4), style())
                .prop_map(|(entries, style)| Node::Table(dedup(entries), style)),
        ]
    })
    .boxed()
}

/// Every key of the schema.
const KEYS: &str = "name gravity platform leg legs home workspace mass com inertia xx yy zz xy \
                    xz yz cylinder rod actuator u_joint stroke viscous coulomb base u_axis \
                    position rpy_deg translation rotation_deg";

fn keys() -> impl Iterator<Item = &'static str> {
    KEYS.split_whitespace()
}

/// A key of the schema, often misspelt, or some other key.
fn key() -> BoxedStrategy<String> {
    prop_oneof![
        3 => prop::sample::select(keys().collect::<Vec<_>>()).prop_map(str::to_string),
        3 => (prop::sample::select(keys().collect::<Vec<_>>()), 0..6u8)
            .prop_map(|(k, how)| misspell(k, how)),
        1 => "[a-z_]{1,8}",
        1 => any::<String>(),
    ]
    .boxed()
}

/// `key` as a person might mistype it.
fn misspell(key: &str, how: u8) -> String {
    match how {
        0 => format!("{key}s"),
        1 => key[..key.len() - 1].to_string(),
        2 => key.to_uppercase(),
        3 => format!("{key} "),
        4 => key.replace('_', "-"),
        _ => format!("{key}_deg"),
    }
}

fn style() -> BoxedStrategy<Style> {
    prop_oneof![3 => Just(Style::Header), 2 => Just(Style::Inline), 1 => Just(Style::Dotted)]
        .boxed()
}

/// Entries with repeated keys dropped (TOML refuses them; nothing to learn).
fn dedup(entries: Vec<(String, Node)>) -> Vec<(String, Node)> {
    let mut seen = Vec::new();
    entries
        .into_iter()
        .filter(|(key, _)| {
            let new = !seen.contains(key);
            seen.push(key.clone());
            new
        })
        .collect()
}

/// A required key of the schema: mostly `good`, sometimes missing, of
/// another type, or misspelt.
fn required(key: &'static str, good: BoxedStrategy<Node>, noise: Noise) -> BoxedStrategy<Entry> {
    field(key, good, noise, 0)
}

/// An optional key: absent 40% of the time even without noise.
fn optional(key: &'static str, good: BoxedStrategy<Node>, noise: Noise) -> BoxedStrategy<Entry> {
    field(key, good, noise, 400)
}

/// `key` with a `good` value, absent `absent`‰ of the time, else spoilt
/// (missing, junk, misspelt) `n`‰ of the time.
fn field(
    key: &'static str,
    good: BoxedStrategy<Node>,
    Noise(n): Noise,
    absent: u32,
) -> BoxedStrategy<Entry> {
    let bad = n.max(3) / 3;
    let present = good
        .clone()
        .prop_map(move |node| Some((key.to_string(), node)));
    let mut choices = vec![
        ((1000 - absent) * (1000 - n) / 1000, present.boxed()),
        (bad + absent, Just(None).boxed()),
        (
            bad,
            junk()
                .prop_map(move |node| Some((key.to_string(), node)))
                .boxed(),
        ),
        (
            bad,
            (good, 0..6u8)
                .prop_map(move |(node, how)| Some((misspell(key, how), node)))
                .boxed(),
        ),
    ];
    choices.retain(|(weight, _)| *weight > 0);
    Union::new_weighted(choices).boxed()
}

/// A key the schema does not have, now and then.
fn stray(Noise(n): Noise) -> BoxedStrategy<Entry> {
    prop_oneof![
        1000 - n / 2 => Just(None),
        n / 2 + 1 => (key(), junk()).prop_map(Some),
    ]
    .boxed()
}

/// A table of `fields` (plus perhaps a stray key) in some style.
fn table(
    mut fields: Vec<BoxedStrategy<Entry>>,
    noise: Noise,
    style: BoxedStrategy<Style>,
) -> BoxedStrategy<Node> {
    fields.push(stray(noise));
    (fields, style)
        .prop_map(|(entries, style)| {
            Node::Table(dedup(entries.into_iter().flatten().collect()), style)
        })
        .boxed()
}

/// A possible inertia tensor (second moments a, b, c >= 0), its products
/// small enough to stay possible most of the time.
fn inertia(noise: Noise) -> BoxedStrategy<Node> {
    let moments = (0.0..0.3f64, 0.0..0.3f64, 0.0..0.3f64);
    let product = || prop::option::of(number(-0.01..0.01));
    (
        moments,
        product(),
        product(),
        product(),
        style(),
        stray(noise),
    )
        .prop_map(|((a, b, c), xy, xz, yz, style, stray)| {
            let moment = |key: &str, x: f64| Some((key.to_string(), Node::Literal(float(x))));
            let named = |key: &str, p: Option<Node>| p.map(|node| (key.to_string(), node));
            let entries = [
                moment("xx", b + c),
                moment("yy", a + c),
                moment("zz", a + b),
                named("xy", xy),
                named("xz", xz),
                named("yz", yz),
                stray,
            ];
            // Inertia tables are inline more often than not in real files.
            let style = if style == Style::Header {
                Style::Inline
            } else {
                style
            };
            Node::Table(dedup(entries.into_iter().flatten().collect()), style)
        })
        .boxed()
}

/// A body table; `all` makes its keys required (the platform, the defaults).
fn body_table(noise: Noise, all: bool) -> BoxedStrategy<Node> {
    let key = if all { required } else { optional };
    table(
        vec![
            key("mass", number(0.0..20.0), noise),
            key("com", vector([0.0; 3], [0.3; 3]), noise),
            field("inertia", inertia(noise), noise, if all { 0 } else { 400 }),
        ],
        noise,
        style(),
    )
}

fn actuator(noise: Noise, stroke_required: bool) -> BoxedStrategy<Node> {
    let stroke = array(vec![number(0.3..0.6), number(0.75..1.2)]);
    table(
        vec![
            optional("inertia", number(0.0..2.0), noise),
            optional("viscous", number(0.0..50.0), noise),
            optional("coulomb", number(0.0..10.0), noise),
            field(
                "stroke",
                stroke,
                noise,
                if stroke_required { 0 } else { 700 },
            ),
        ],
        noise,
        style(),
    )
}

fn u_joint(noise: Noise) -> BoxedStrategy<Node> {
    let viscous = array(vec![number(0.0..2.0), number(0.0..2.0)]);
    table(vec![optional("viscous", viscous, noise)], noise, style())
}

/// The sample's anchors (`A` in F0, `b` in Fp), leg by leg.
const ANCHORS: [([f64; 3], [f64; 3]); 6] = [
    ([0.492404, -0.086824, 0.0], [0.192836, -0.229813, 0.0]),
    ([0.492404, 0.086824, 0.0], [0.192836, 0.229813, 0.0]),
    ([-0.17101, 0.469846, 0.0], [0.102606, 0.281908, 0.0]),
    ([-0.321394, 0.383022, 0.0], [-0.295442, 0.052094, 0.0]),
    ([-0.321394, -0.383022, 0.0], [-0.295442, -0.052094, 0.0]),
    ([-0.17101, -0.469846, 0.0], [0.102606, -0.281908, 0.0]),
];

/// A U axis: random, vertical (the other zero direction) or near it.
fn u_axis() -> BoxedStrategy<Node> {
    let literal = |v: [f64; 3]| Node::Array(v.iter().map(|x| Node::Literal(float(*x))).collect());
    prop_oneof![
        4 => vector([0.0; 3], [1.0; 3]),
        1 => prop::sample::select(&[
            [0.0, 0.0, 1.0],
            [0.0, 0.0, -1.0],
            [1e-7, 0.0, 1.0],
            [2e-6, 0.0, 1.0],
            [0.0, 0.0, 1e-10],
        ][..])
        .prop_map(literal),
    ]
    .boxed()
}

/// `[[legs]]` entry `i` (anchors near the sample's leg `i mod 6`).
fn leg(i: usize, noise: Noise) -> BoxedStrategy<Node> {
    let (base, platform) = ANCHORS[i % 6];
    table(
        vec![
            required("base", vector(base, [0.03; 3]), noise),
            required("platform", vector(platform, [0.03; 3]), noise),
            field("u_axis", u_axis(), noise, 700),
            field("cylinder", body_table(noise, false), noise, 850),
            field("rod", body_table(noise, false), noise, 850),
            field("actuator", actuator(noise, false), noise, 850),
            field("u_joint", u_joint(noise), noise, 850),
        ],
        noise,
        Just(Style::Header).boxed(),
    )
}

/// The `legs` array: six entries mostly, any count from 0 to 9 otherwise,
/// as `[[legs]]` entries or one inline array.
fn legs(noise: Noise) -> BoxedStrategy<Node> {
    let count = prop_oneof![1000 - noise.0 => Just(6usize), noise.0 + 1 => 0..10usize];
    // Built once: building strategies is what costs, not drawing from them.
    let every_leg: Vec<_> = (0..10).map(|i| leg(i, noise)).collect();
    (count, any::<bool>())
        .prop_flat_map(move |(count, headed)| {
            let entries = every_leg[..count].to_vec();
            entries.prop_map(move |entries| {
                let style = if headed { Style::Header } else { Style::Inline };
                let restyle = |node| match node {
                    Node::Table(entries, _) => Node::Table(entries, style),
                    other => other,
                };
                Node::Array(entries.into_iter().map(restyle).collect())
            })
        })
        .boxed()
}

/// A whole geometry file as a tree, `noise`‰ of its fields gone wrong.
fn geometry_tree(noise: Noise) -> BoxedStrategy<Vec<(String, Node)>> {
    let name = prop_oneof![
        18 => "[a-z][a-z0-9_-]{0,10}".prop_map(|s| Node::Literal(quoted(&s))),
        1 => any::<String>().prop_map(|s| Node::Literal(quoted(&s))),
        1 => Just(Node::Literal("\" \"".into())),
    ]
    .boxed();
    let leg_defaults = table(
        vec![
            required("cylinder", body_table(noise, true), noise),
            required("rod", body_table(noise, true), noise),
            required("actuator", actuator(noise, true), noise),
            optional("u_joint", u_joint(noise), noise),
        ],
        noise,
        prop_oneof![Just(Style::Header), Just(Style::Dotted)].boxed(),
    );
    let home = table(
        vec![
            required(
                "position",
                vector([0.0, 0.0, 0.6], [0.05, 0.05, 0.05]),
                noise,
            ),
            required("rpy_deg", vector([0.0; 3], [10.0; 3]), noise),
        ],
        noise,
        style(),
    );
    let workspace = table(
        vec![
            required("translation", vector([0.05; 3], [0.05; 3]), noise),
            required("rotation_deg", vector([7.5; 3], [7.5; 3]), noise),
        ],
        noise,
        style(),
    );
    let fields = vec![
        required("name", name, noise),
        optional("gravity", vector([0.0; 3], [10.0; 3]), noise),
        required("platform", body_table(noise, true), noise),
        required("leg", leg_defaults, noise),
        required("legs", legs(noise), noise),
        required("home", home, noise),
        required("workspace", workspace, noise),
        stray(noise),
    ];
    fields
        .prop_map(|entries| dedup(entries.into_iter().flatten().collect()))
        .boxed()
}

#[test]
fn schema_trees_never_panic_and_accepted_ones_keep_the_promises() {
    // Quiet trees are mostly valid files, loud ones mostly refusals.
    let trees = prop_oneof![
        geometry_tree(Noise(3)),
        geometry_tree(Noise(30)),
        geometry_tree(Noise(300)),
    ];
    let (accepted, total) = run(512, trees, |tree| document(tree));
    // The promises were checked on real geometries, not only on refusals.
    assert!(
        accepted * 10 >= total,
        "only {accepted} of {total} accepted"
    );
    assert!(accepted * 10 <= total * 9, "{accepted} of {total} accepted");
}

/// Every table of `entries` (and below) written in `style`.
fn restyle(entries: &[(String, Node)], style: Style) -> Vec<(String, Node)> {
    fn node(n: &Node, style: Style) -> Node {
        match n {
            Node::Literal(_) => n.clone(),
            Node::Array(items) => Node::Array(items.iter().map(|i| node(i, style)).collect()),
            Node::Table(entries, _) => Node::Table(restyle(entries, style), style),
        }
    }
    entries
        .iter()
        .map(|(key, n)| (key.clone(), node(n, style)))
        .collect()
}

/// How a tree is written (headers, inline tables, dotted keys) changes
/// nothing but lines: the same geometry, or a refusal for the same reason.
#[test]
fn schema_trees_read_the_same_in_every_style() {
    let trees = prop_oneof![geometry_tree(Noise(3)), geometry_tree(Noise(30))];
    let check = |tree: &Vec<(String, Node)>| {
        let mixed = read(&document(tree));
        for style in [Style::Header, Style::Inline, Style::Dotted] {
            let other = read(&document(&restyle(tree, style)));
            match (&mixed, &other) {
                (Ok(a), Ok(b)) => assert_eq!(a, b, "{style:?}"),
                (Err(a), Err(b)) => {
                    // Within one table the first unknown key in file order
                    // is refused, and file order is what styles change.
                    let unknown = |e: &GeometryError| e.message.starts_with("unknown key");
                    if !unknown(a) && !unknown(b) {
                        assert_eq!((&a.key, &a.message), (&b.key, &b.message), "{style:?}");
                    }
                }
                _ => panic!("{style:?}: {mixed:?}\nbut\n{other:?}"),
            }
        }
        mixed.is_ok()
    };
    let (accepted, total) = run_with(192, trees, |tree| document(tree), check);
    assert!(
        accepted * 10 >= total,
        "only {accepted} of {total} accepted"
    );
}

// ------------------------------------------------------------ (c) mutations

/// One edit of a bundled file.
#[derive(Clone, Debug)]
enum Mutation {
    DeleteLine(Index),
    DuplicateLine(Index),
    SwapLines(Index, Index),
    /// The n-th number multiplied by a factor.
    Scale(Index, f64),
    /// The n-th number replaced by another literal.
    Replace(Index, String),
}

fn mutation() -> BoxedStrategy<Mutation> {
    let factor = prop_oneof![
        (0.99..1.01f64),
        prop::sample::select(&[0.0, -1.0, 1e-9, 1e9, 1e300, -1e300, 2.0, 0.5][..]),
    ];
    prop_oneof![
        3 => any::<Index>().prop_map(Mutation::DeleteLine),
        1 => any::<Index>().prop_map(Mutation::DuplicateLine),
        1 => (any::<Index>(), any::<Index>()).prop_map(|(a, b)| Mutation::SwapLines(a, b)),
        6 => (any::<Index>(), factor).prop_map(|(at, f)| Mutation::Scale(at, f)),
        3 => (any::<Index>(), any_number()).prop_map(|(at, n)| Mutation::Replace(at, n)),
    ]
    .boxed()
}

/// Byte ranges of the numbers in `text` (outside comments).
fn numbers(text: &str) -> Vec<std::ops::Range<usize>> {
    let mut found = Vec::new();
    let mut start = 0;
    for line in text.split_inclusive('\n') {
        let code = &line[..line.find('#').unwrap_or(line.len())];
        let bytes = code.as_bytes();
        let mut i = 0;
        while i < bytes.len() {
            let signed =
                matches!(bytes[i], b'-' | b'+') && bytes.get(i + 1).is_some_and(u8::is_ascii_digit);
            let after_word =
                i > 0 && (bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_');
            if (bytes[i].is_ascii_digit() || signed) && !after_word {
                let end = (i + 1..bytes.len())
                    .find(|&j| {
                        !matches!(
                            bytes[j],
                            b'0'..=b'9' | b'.' | b'e' | b'E' | b'-' | b'+' | b'_'
                        )
                    })
                    .unwrap_or(bytes.len());
                found.push(start + i..start + end);
                i = end;
            } else {
                i += 1;
            }
        }
        start += line.len();
    }
    found
}

fn mutate(text: &str, mutations: &[Mutation]) -> String {
    let mut text = text.to_string();
    for m in mutations {
        let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
        let numbers = numbers(&text);
        match m {
            Mutation::DeleteLine(at) if !lines.is_empty() => {
                lines.remove(at.index(lines.len()));
            }
            Mutation::DuplicateLine(at) if !lines.is_empty() => {
                let at = at.index(lines.len());
                lines.insert(at, lines[at].clone());
            }
            Mutation::SwapLines(a, b) if !lines.is_empty() => {
                let n = lines.len();
                lines.swap(a.index(n), b.index(n));
            }
            Mutation::Scale(at, factor) if !numbers.is_empty() => {
                let range = numbers[at.index(numbers.len())].clone();
                if let Ok(x) = text[range.clone()].parse::<f64>() {
                    text.replace_range(range, &float(x * factor));
                }
                continue;
            }
            Mutation::Replace(at, literal) if !numbers.is_empty() => {
                let range = numbers[at.index(numbers.len())].clone();
                text.replace_range(range, literal);
                continue;
            }
            _ => continue,
        }
        text = lines.join("\n") + "\n";
    }
    text
}

#[test]
fn mutated_bundled_geometries_never_panic() {
    let files: Vec<String> = EXAMPLES
        .iter()
        .map(|name| {
            let path = workspace_root().join(format!("geometries/{name}.toml"));
            std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        })
        .collect();
    for text in &files {
        assert!(read(text).is_ok(), "the bundled file itself is valid");
        assert!(numbers(text).len() > 50, "numbers found to mutate");
    }
    let edits = (
        prop::sample::select(files),
        prop::collection::vec(mutation(), 1..5),
    );
    let (accepted, total) = run(768, edits, |(text, mutations)| mutate(text, mutations));
    assert!(
        accepted * 20 >= total,
        "only {accepted} of {total} edits accepted"
    );
    assert!(
        accepted * 10 <= total * 9,
        "{accepted} of {total} edits accepted"
    );
}

// ------------------------------------------------------------ regressions

/// The sample with `u_axis = axis` on its first leg.
fn sample_with_u_axis(axis: [f64; 3]) -> String {
    let path = workspace_root().join("geometries/sample.toml");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let first = "platform = [0.192836, -0.229813, 0.0]\n";
    assert!(text.contains(first), "the sample's first leg");
    let line = format!(
        "u_axis = [{}, {}, {}]\n",
        float(axis[0]),
        float(axis[1]),
        float(axis[2])
    );
    text.replacen(first, &format!("{first}{line}"), 1)
}

/// Found by the schema trees: for an `s` a few 1e-6 from ez, `ez − (ez·s) s`
/// lost its z component to cancellation and `u0` came out 4e-11 off
/// orthogonal to `s`; written as `s × (ez × s)` it is orthogonal to rounding.
#[test]
fn zero_direction_stays_orthogonal_just_outside_the_vertical_band() {
    for offset in [1.01e-6, 2e-6, 5e-6, 1e-5, 1e-4, 1e-3] {
        for axis in [
            [offset, 0.0, 1.0],
            [0.0, -offset, 1.0],
            [offset, offset, -1.0],
        ] {
            let g = read(&sample_with_u_axis(axis)).unwrap_or_else(|e| panic!("{e}"));
            let (s, u0) = (g.legs[0].u_axis, g.legs[0].zero_direction);
            assert!(
                dot(s, u0).abs() < 1e-15,
                "{axis:?}: s . u0 = {:e}",
                dot(s, u0)
            );
            assert!(
                (norm(u0) - 1.0).abs() < 1e-15,
                "{axis:?}: |u0| = {}",
                norm(u0)
            );
            assert!(u0[2] > 0.0, "{axis:?}: u0 = {u0:?} points up");
        }
    }
}

/// Found by a long schema-tree run: an unknown empty key `"" = 1` was
/// refused with the key `` (empty), and a key with a dot or a control
/// character was named ambiguously or printed raw. Unknown keys are now
/// named as TOML writes them.
#[test]
fn unknown_keys_are_named_as_toml_writes_them() {
    let sample = std::fs::read_to_string(workspace_root().join("geometries/sample.toml"))
        .expect("the sample");
    for (written, named) in [
        (r#""""#, r#""""#),
        (r#""a.b""#, r#""a.b""#),
        (r#""mass ""#, r#""mass ""#),
        (r#""esc\u001B[2J""#, r#""esc\u001B[2J""#),
        (r#""quote\"back\\""#, r#""quote\"back\\""#),
        // A literal key comes back as the basic string of the same key.
        ("'tab\there'", r#""tab\u0009here""#),
        ("masse", "masse"),
    ] {
        let text = sample.replacen("mass = 15.0", &format!("mass = 15.0\n{written} = 1"), 1);
        let e = read(&text).expect_err("an unknown key");
        assert_eq!(
            e.key.as_deref(),
            Some(format!("platform.{named}").as_str()),
            "{e}"
        );
        assert_eq!(e.line, Some(9), "{e}");
        assert!(
            e.message
                .starts_with(&format!("unknown key `{named}` in table `platform`")),
            "{e}"
        );
    }
}

/// Found by libFuzzer: toml 1.2 reads `1_0r` (an underscore, then letters
/// or even NUL bytes) as the integer "10r"; it was refused as "out of
/// range", with the NUL bytes printed raw into the message.
#[test]
fn malformed_integers_are_not_valid_integers() {
    let sample = std::fs::read_to_string(workspace_root().join("geometries/sample.toml"))
        .expect("the sample");
    for (written, message) in [
        ("1_0r", "`10r` is not a valid integer"),
        ("-1_0inf", "`-10inf` is not a valid integer"),
        ("1_0\0\0", "`10\\u0000\\u0000` is not a valid integer"),
        (
            "9223372036854775808",
            "integer `9223372036854775808` is out of range",
        ),
        (
            "-9_223_372_036_854_775_809",
            "integer `-9223372036854775809` is out of range",
        ),
    ] {
        let text = sample.replacen("mass = 15.0", &format!("mass = {written}"), 1);
        let e = read(&text).expect_err("a bad integer");
        assert_eq!(e.key.as_deref(), Some("platform.mass"), "{e}");
        assert_eq!(e.line, Some(8), "{e}");
        assert_eq!(e.message, message);
    }
}

// ------------------------------------------------------------ (d) corpus

/// Every input kept in `fuzz/corpus/geometry` (seeds and what cargo-fuzz
/// found) is replayed on every run; the `seed-*` files are valid geometries.
#[test]
fn the_corpus_replays() {
    let dir = workspace_root().join("fuzz/corpus/geometry");
    let mut paths: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|entry| entry.expect("corpus entry").path())
        .collect();
    paths.sort();
    assert!(paths.len() >= 20, "a corpus of {} files", paths.len());
    let mut seeds = 0;
    for path in &paths {
        let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let text = String::from_utf8_lossy(&bytes);
        let outcome = std::panic::catch_unwind(|| read(&text));
        let Ok(outcome) = outcome else {
            panic!("{} panicked", path.display());
        };
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
        if name.starts_with("seed-") {
            seeds += 1;
            if let Err(e) = outcome {
                panic!("{}: a seed is refused: {e}", path.display());
            }
        }
    }
    assert!(seeds >= 2, "{seeds} valid seeds");
}
