//! What the emitted code may and may not contain, that the same geometry
//! always gives the same bytes, and what the builder writes.
//!
//! The textual checks are a cheap guard on the rendered source (no panic
//! path, no allocation, no run-time indexing, no loop but `fk`'s bounded
//! one); the link-time proof that no panic remains is another test's.

use hexgen::emit::{self, Math, Options, Precision};
use hexgen::{Builder, Geometry};
use hexgen_tests::{EXAMPLES, example, geometry_path};

/// Every combination of options, rendered for every example; the batch
/// functions and chosen outputs, and the run-time parameters, with both
/// maths; the regressor with the default one.
fn renders() -> Vec<(String, String)> {
    let mut out = Vec::new();
    for name in EXAMPLES {
        let geometry = example(name);
        for math in [Math::Libm, Math::Std] {
            for precision in [Precision::F64, Precision::F32, Precision::Both] {
                let options = Options {
                    math,
                    precision,
                    ..Options::default()
                };
                let what = format!("{name} {math:?} {precision:?}");
                out.push((what, emit::render(&geometry, &options)));
            }
            let outputs = emit::Outputs::all()
                .keep("idm", &["forces"])
                .expect("known");
            let options = Options {
                math,
                batch: true,
                outputs,
                ..Options::default()
            };
            let what = format!("{name} {math:?} batch, forces only");
            out.push((what, emit::render(&geometry, &options)));
            let options = Options {
                math,
                parameters: true,
                ..Options::default()
            };
            let what = format!("{name} {math:?} run-time parameters");
            out.push((what, emit::render(&geometry, &options)));
        }
        let options = Options {
            regressor: true,
            ..Options::default()
        };
        let what = format!("{name} {:?} regressor", Math::default());
        out.push((what, emit::render(&geometry, &options)));
    }
    out
}

/// The one `unsafe` the code may hold, in the libm `sqrt` helpers: SSE
/// intrinsics in a block compiled only for AVX (`emit::Math::Libm`).
const SQRT_INTRINSICS: [&str; 2] = [
    "unsafe { _mm_cvtsd_f64(_mm_sqrt_pd(_mm_set_sd(x))) }",
    "unsafe { _mm_cvtss_f32(_mm_sqrt_ps(_mm_set_ss(x))) }",
];

/// The code without its comments (`//`, `///` lines).
fn code(source: &str) -> String {
    source
        .lines()
        .filter(|line| !line.trim_start().starts_with("//"))
        .collect::<Vec<_>>()
        .join("\n")
}

/// Where `code` first indexes: a `[` that follows a name (but `let`), a
/// call or another index. Elsewhere `[` opens an array type, literal or
/// pattern.
fn first_index(code: &str) -> Option<usize> {
    code.match_indices('[').map(|(at, _)| at).find(|&at| {
        let before = code[..at].trim_end();
        let rest = before.trim_end_matches(|c: char| c.is_ascii_alphanumeric() || c == '_');
        let word = &before[rest.len()..];
        (!word.is_empty() && word != "let") || before.ends_with([')', ']'])
    })
}

#[test]
fn the_index_guard_sees_indexing() {
    assert_eq!(
        first_index("let [a, b] = x; let y: [f64; 2] = [a, b];"),
        None
    );
    assert_eq!(first_index("let m = [[a, b], [c, d]];"), None);
    assert!(first_index("let y = x[0];").is_some());
    assert!(first_index("let y = f(x)[1];").is_some());
    assert!(first_index("let y = x[0] [1];").is_some());
}

#[test]
fn emitted_code_has_no_panic_allocation_or_indexing() {
    let forbidden = [
        "unwrap",
        "expect(",
        "panic!",
        "unreachable!",
        "todo!",
        "unimplemented!",
        "assert",
        "alloc",
        "Vec",
        "Box",
        "String",
        "format!",
        "unsafe",
        "as usize",
        "get(",
        "static ",
    ];
    for (what, source) in renders() {
        let code = code(&source);
        let code = SQRT_INTRINSICS
            .iter()
            .fold(code.to_string(), |code, allowed| {
                code.replace(allowed, "/* sqrt */")
            });
        let code = code.as_str();
        for word in forbidden {
            assert!(
                !code.contains(word),
                "{what}: emitted code contains `{word}`"
            );
        }
        // Straight-line but for the forward kinematics' search: one
        // bounded `for`, in each `fk` function and nowhere else.
        let searches = code.matches("pub fn fk(").count() + code.matches("pub fn fk_f32(").count();
        let mut bounded = 0;
        for line in code.lines().map(str::trim_start) {
            if line == "for iterations in 0..=FK_MAX_ITERATIONS {" {
                bounded += 1;
                continue;
            }
            let looping = ["for ", "while ", "loop ", "loop{"]
                .iter()
                .any(|l| line.starts_with(l));
            assert!(!looping, "{what}: a loop: {line}");
        }
        assert!(searches > 0, "{what}: no fk");
        assert_eq!(bounded, searches, "{what}: one bounded loop per fk");
        if let Some(at) = first_index(code) {
            panic!(
                "{what}: indexing at `{}`",
                &code[at.saturating_sub(30)..at + 5]
            );
        }
        if what.contains("Libm") {
            assert!(
                !code.contains("std::"),
                "{what}: libm math must not name std"
            );
            assert!(code.contains("::libm::"), "{what}");
        } else {
            assert!(
                !code.contains("libm"),
                "{what}: std math must not need libm"
            );
        }
        // Only the lints that straight-line code over constants trips.
        let allowed = [
            "clippy::cast_possible_truncation",
            "clippy::approx_constant",
            "clippy::excessive_precision",
            "clippy::unreadable_literal",
            "clippy::similar_names",
            "clippy::too_many_lines",
            // The batch functions' `lanes` module: what a model does not use.
            "dead_code",
        ];
        for (at, _) in code.match_indices("#[allow(") {
            let end = at + code[at..].find(")]").expect("a closed attribute");
            for lint in code[at + 8..end]
                .split(',')
                .map(str::trim)
                .filter(|l| !l.is_empty())
            {
                assert!(allowed.contains(&lint), "{what}: unexpected allow({lint})");
            }
        }
    }
}

/// The methods called with an argument: `.name(` then something but `)`.
fn methods_with_arguments(code: &str) -> Vec<&str> {
    code.match_indices('(')
        .filter(|&(at, _)| !code[at + 1..].starts_with(')'))
        .filter_map(|(at, _)| {
            let before = &code[..at];
            let rest = before.trim_end_matches(|c: char| c.is_ascii_alphanumeric() || c == '_');
            let name = &before[rest.len()..];
            (rest.ends_with('.') && !name.is_empty()).then_some(name)
        })
        .collect()
}

#[test]
fn the_method_guard_sees_methods_with_arguments() {
    assert_eq!(
        methods_with_arguments("let x = a.max(b).sqrt(); f64::min(a, b)"),
        ["max"]
    );
}

/// Two-operand float operations are function calls (`f64::max(a, b)`),
/// not methods: clippy's `unwrap_or_default` lint asks of every
/// one-argument method call whether its receiver's type is certain, and
/// answers for a `let` by asking again of its initializer, exponentially
/// in the depth of straight-line code (a rotary module kept `cargo clippy`
/// busy for more than half an hour; CI timed out).
#[test]
fn float_operations_of_two_operands_are_not_method_calls() {
    // The checks' range tests and the `Display` and rotation-check helpers.
    let allowed = ["contains", "all", "filter", "try_for_each", "write_str"];
    for (what, source) in renders() {
        for name in methods_with_arguments(&code(&source)) {
            assert!(
                allowed.contains(&name),
                "{what}: a method call `.{name}(…)`"
            );
        }
    }
}

#[test]
fn emitted_code_names_its_source_version_and_says_do_not_edit() {
    let geometry = example("sample");
    let options = Options {
        source: Some("geometries/sample.toml".into()),
        ..Options::default()
    };
    let source = emit::render(&geometry, &options);
    let first = source.lines().next().unwrap_or_default();
    let version = env!("CARGO_PKG_VERSION");
    assert_eq!(
        first,
        format!("// @generated by hexgen {version} from geometries/sample.toml. Do not edit.")
    );
    assert!(source.contains("/// The dynamic models of the hexapod `sample`"));
    assert!(source.contains("Do not edit"));
    for function in [
        "pub fn idm(input: &IdmInput<f64>) -> Result<IdmOutput<f64>, Error>",
        "pub fn ddm(input: &DdmInput<f64>) -> Result<DdmOutput<f64>, Error>",
        "pub fn idm_f32(input: &IdmInput<f32>) -> Result<IdmOutput<f32>, Error>",
        "pub fn ddm_f32(input: &DdmInput<f32>) -> Result<DdmOutput<f32>, Error>",
        "pub fn fk(input: &FkInput<f64>) -> Result<FkOutput<f64>, Error>",
        "pub fn fk_f32(input: &FkInput<f32>) -> Result<FkOutput<f32>, Error>",
        "pub fn fk_rates(input: &FkRatesInput<f64>) -> Result<FkRatesOutput<f64>, Error>",
        "pub fn fk_rates_f32(input: &FkRatesInput<f32>) -> Result<FkRatesOutput<f32>, Error>",
    ] {
        assert!(source.contains(function), "missing `{function}`");
    }
    // The thresholds come from hexgen::limits.
    let limit = format!(
        "pub const U_JOINT_MIN_SINE: f64 = {:?};",
        hexgen::limits::U_JOINT_MIN_SINE
    );
    assert!(source.contains(&limit), "{limit}");
    for constant in [
        format!(
            "pub const FK_TOLERANCE: f64 = {:?};",
            hexgen::limits::FK_TOLERANCE
        ),
        format!(
            "pub const FK_MAX_ITERATIONS: usize = {};",
            hexgen::limits::FK_MAX_ITERATIONS
        ),
    ] {
        assert!(source.contains(&constant), "{constant}");
    }
}

#[test]
fn the_same_geometry_gives_the_same_bytes() {
    // Each render expands the graphs anew, in hash maps with fresh random
    // keys: only a deterministic order gives identical bytes.
    for name in EXAMPLES {
        let from_file = |_| Geometry::from_path(geometry_path(name)).expect("valid");
        let [a, b] = [0, 1].map(from_file);
        let options = Options::default();
        assert!(
            emit::render(&a, &options) == emit::render(&b, &options),
            "{name}"
        );
        assert_eq!(
            emit::models(&a, &options).to_string(),
            emit::models(&b, &options).to_string()
        );
    }
}

#[test]
fn options_choose_the_module_name_and_the_functions() {
    let mut geometry = example("sample");
    geometry.name = "Sample Payload-2".into();
    let code = emit::render(&geometry, &Options::default());
    assert!(code.contains("pub mod sample_payload_2 {"));
    let options = Options {
        module_name: Some("arm".into()),
        precision: Precision::F32,
        ..Options::default()
    };
    let code = emit::render(&geometry, &options);
    assert!(code.contains("pub mod arm {"));
    assert!(code.contains("pub fn idm_f32(") && !code.contains("pub fn idm("));
}

#[test]
fn the_builder_writes_one_module_per_geometry() {
    let dir = std::env::temp_dir().join(format!("hexgen-builder-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    let result = Builder::new()
        .geometry(geometry_path("sample"))
        .geometry(geometry_path("asymmetric"))
        .math(Math::Std)
        .out_dir(&dir)
        .compile();
    assert!(result.is_ok(), "{result:?}");
    for name in EXAMPLES {
        let written = std::fs::read_to_string(dir.join(format!("{name}.rs"))).expect("written");
        // The doc names the path relative to the package being built
        // (this test's, `tests/`), not where the workspace sits.
        let options = Options {
            math: Math::Std,
            source: Some(format!("../geometries/{name}.toml")),
            ..Options::default()
        };
        assert!(
            written == emit::render(&example(name), &options),
            "{name}.rs"
        );
    }
    std::fs::remove_dir_all(&dir).expect("cleaned up");
}

#[test]
fn the_builder_names_the_file_and_key_of_a_refused_geometry() {
    let dir = std::env::temp_dir().join(format!("hexgen-builder-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    let bad = dir.join("bad.toml");
    let good = std::fs::read_to_string(geometry_path("sample")).expect("readable");
    std::fs::write(&bad, good.replacen("mass = 15.0", "mass = -15.0", 1)).expect("written");
    let error = Builder::new()
        .geometry(&bad)
        .out_dir(&dir)
        .compile()
        .expect_err("a negative mass is refused");
    let message = error.to_string();
    assert!(message.contains("bad.toml:8: `platform.mass`"), "{message}");
    assert!(!dir.join("sample.rs").exists(), "nothing written");
    let twice = Builder::new()
        .geometry(geometry_path("sample"))
        .geometry(geometry_path("sample"))
        .out_dir(&dir)
        .compile()
        .expect_err("two geometries, one module");
    assert!(twice.to_string().contains("module `sample`"), "{twice}");
    std::fs::remove_dir_all(&dir).expect("cleaned up");
}
