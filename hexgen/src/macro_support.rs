//! The work of `hexgen_macros::hexapod!`, on `proc_macro2` tokens so that it
//! is tested outside a macro.
//!
//! `hexapod!("path/to/geometry.toml")`, with optional `math = libm | std`,
//! `precision = f64 | f32 | both` (a firmware crate asks for `f32`
//! only), `joint_idm = true` (also the joint-space IDM), `parameters =
//! true` (also the forces with run-time base parameters) and, per model,
//! the outputs it computes (`idm = [forces]`;
//! [`emit::Outputs`]): the path is relative to the calling crate's `CARGO_MANIFEST_DIR`. The
//! expansion is the module of [`emit::models`] (named after the geometry),
//! with `const _: &[u8] = include_bytes!("<absolute path>");` inside so that
//! editing the file rebuilds the crate. A refused geometry is a
//! `compile_error!` at the path, quoting the refusal (file, line, key).

use std::path::Path;

use proc_macro2::TokenStream;
use syn::parse::{ParseStream, Parser};
use syn::punctuated::Punctuated;
use syn::{Ident, LitStr, Token, bracketed};

use crate::emit::{self, Math, Options, Outputs, Precision};
use crate::geometry::{Geometry, GeometryError};

/// The macro's arguments.
struct Arguments {
    path: LitStr,
    math: Math,
    precision: Precision,
    outputs: Outputs,
    joint_idm: bool,
    parameters: bool,
    regressor: bool,
}

fn arguments(input: ParseStream<'_>) -> syn::Result<Arguments> {
    let path: LitStr = input.parse()?;
    let mut math = Math::default();
    let mut precision = Precision::default();
    let mut outputs = Outputs::all();
    let mut joint_idm = false;
    let mut parameters = false;
    let mut regressor = false;
    while !input.is_empty() {
        input.parse::<Token![,]>()?;
        if input.is_empty() {
            break;
        }
        let key: Ident = input.parse()?;
        input.parse::<Token![=]>()?;
        if input.peek(syn::token::Bracket) {
            // `idm = [forces, …]`: the outputs of model `idm`.
            let list;
            let bracket = bracketed!(list in input);
            let kept = Punctuated::<Ident, Token![,]>::parse_terminated(&list)?;
            let kept: Vec<String> = kept.iter().map(Ident::to_string).collect();
            let kept: Vec<&str> = kept.iter().map(String::as_str).collect();
            outputs = outputs
                .keep(&key.to_string(), &kept)
                .map_err(|e| syn::Error::new(bracket.span.join(), e.to_string()))?;
            continue;
        }
        if key == "joint_idm" {
            joint_idm = input.parse::<syn::LitBool>()?.value;
            continue;
        }
        if key == "parameters" {
            parameters = input.parse::<syn::LitBool>()?.value;
            continue;
        }
        if key == "regressor" {
            regressor = input.parse::<syn::LitBool>()?.value;
            continue;
        }
        let value: Ident = input.parse()?;
        let unexpected = |what: &str| Err(syn::Error::new(value.span(), what));
        match (key.to_string().as_str(), value.to_string().as_str()) {
            ("math", "libm") => math = Math::Libm,
            ("math", "std") => math = Math::Std,
            ("math", _) => return unexpected("expected `libm` or `std`"),
            ("precision", "f64") => precision = Precision::F64,
            ("precision", "f32") => precision = Precision::F32,
            ("precision", "both") => precision = Precision::Both,
            ("precision", _) => return unexpected("expected `f64`, `f32` or `both`"),
            _ => {
                return Err(syn::Error::new(
                    key.span(),
                    "expected `math = libm | std`, `precision = f64 | f32 | both`, \
                     `joint_idm = true | false`, `parameters = true | false`, \
                     `regressor = true | false` or `MODEL = [OUTPUT, …]`",
                ));
            }
        }
    }
    if let Err(e) = outputs.emitted(joint_idm) {
        return Err(syn::Error::new(path.span(), e.to_string()));
    }
    Ok(Arguments {
        path,
        math,
        precision,
        outputs,
        joint_idm,
        parameters,
        regressor,
    })
}

/// Expands `hexapod!(input)` for a crate whose manifest directory is
/// `manifest_dir` (`None` when Cargo did not say).
pub fn hexapod(input: TokenStream, manifest_dir: Option<&Path>) -> TokenStream {
    match expand(input, manifest_dir) {
        Ok(tokens) => tokens,
        Err(error) => error.to_compile_error(),
    }
}

fn expand(input: TokenStream, manifest_dir: Option<&Path>) -> syn::Result<TokenStream> {
    let Arguments {
        path,
        math,
        precision,
        outputs,
        joint_idm,
        parameters,
        regressor,
    } = arguments.parse2(input)?;
    let Some(manifest_dir) = manifest_dir else {
        return Err(syn::Error::new(
            path.span(),
            "CARGO_MANIFEST_DIR is not set: hexapod! resolves its path against it",
        ));
    };
    let written = path.value();
    let file = manifest_dir.join(&written);
    let geometry = std::fs::read_to_string(&file)
        .map_err(|e| GeometryError::io(&written, &e))
        .and_then(|src| Geometry::from_toml_str(&src, &written))
        .map_err(|e| syn::Error::new(path.span(), e.to_string()))?;
    let options = Options {
        math,
        precision,
        source: Some(written),
        track: Some(file),
        outputs,
        joint_idm,
        parameters,
        regressor,
        ..Options::default()
    };
    Ok(emit::models(&geometry, &options))
}

#[cfg(test)]
mod tests {
    use std::path::PathBuf;

    use quote::quote;

    use super::*;

    fn root() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
    }

    #[test]
    fn a_geometry_expands_to_its_module() {
        let tokens = hexapod(quote!("geometries/sample.toml"), Some(&root()));
        let file: syn::File = syn::parse2(tokens).expect("a module");
        let [syn::Item::Mod(module)] = &file.items[..] else {
            panic!("one module, got {:?}", file.items.len());
        };
        assert_eq!(module.ident, "sample");
        let code = quote!(#module).to_string();
        assert!(code.contains("include_bytes"), "tracks the geometry file");
        assert!(code.contains("geometries/sample.toml"));
        assert!(code.contains(":: libm :: sqrt"), "libm by default");
    }

    #[test]
    fn math_std_uses_the_methods() {
        let tokens = hexapod(quote!("geometries/sample.toml", math = std,), Some(&root()));
        let code = tokens.to_string();
        assert!(!code.contains("libm"), "no libm with math = std");
        assert!(code.contains(". sqrt ()"));
    }

    #[test]
    fn precision_f32_emits_only_the_f32_functions() {
        let tokens = hexapod(
            quote!("geometries/sample.toml", precision = f32, math = std),
            Some(&root()),
        );
        let code = tokens.to_string();
        assert!(code.contains("fn idm_f32") && code.contains("fn ddm_f32"));
        assert!(
            !code.contains("fn idm (") && !code.contains("fn ddm ("),
            "no f64 functions"
        );
        let both = hexapod(quote!("geometries/sample.toml"), Some(&root())).to_string();
        assert!(both.contains("fn idm (") && both.contains("fn idm_f32"));
    }

    #[test]
    fn parameters_true_adds_the_run_time_parameters() {
        let plain = hexapod(quote!("geometries/sample.toml"), Some(&root())).to_string();
        assert!(!plain.contains("fn idm_with_parameters"), "opt-in");
        let with = hexapod(
            quote!("geometries/sample.toml", parameters = true, precision = f32),
            Some(&root()),
        )
        .to_string();
        assert!(
            with.contains("fn idm_with_parameters_f32 (") && with.contains("struct Parameters")
        );
        assert!(with.contains("PARAMETERS_F32") && !with.contains("fn idm_with_parameters ("));
        assert!(with.contains("fn ddm_with_parameters_f32 (") && !with.contains("fn regressor"));
    }

    #[test]
    fn regressor_true_adds_the_base_regressor_alone() {
        let with = hexapod(
            quote!("geometries/sample.toml", regressor = true, precision = f64),
            Some(&root()),
        )
        .to_string();
        assert!(with.contains("fn regressor (") && with.contains("PARAMETER_NAMES"));
        assert!(
            !with.contains("fn idm_with_parameters"),
            "run-time parameters are their own"
        );
    }

    #[test]
    fn joint_idm_true_adds_the_joint_space_idm() {
        let plain = hexapod(quote!("geometries/sample.toml"), Some(&root())).to_string();
        assert!(!plain.contains("fn joint_idm"), "opt-in");
        let joint = hexapod(
            quote!("geometries/sample.toml", joint_idm = true),
            Some(&root()),
        )
        .to_string();
        assert!(joint.contains("fn joint_idm (") && joint.contains("fn joint_idm_f32 ("));
        assert!(joint.contains("pub struct JointIdmInput"));
    }

    #[test]
    fn outputs_on_demand_leave_only_the_chosen_fields() {
        let tokens = hexapod(
            quote!("geometries/sample.toml", idm = [forces], math = std),
            Some(&root()),
        );
        let code = tokens.to_string();
        let idm_output = code
            .split("pub struct IdmOutput")
            .nth(1)
            .and_then(|rest| rest.split("pub struct").next())
            .expect("the IDM's output struct");
        assert!(idm_output.contains("pub forces"), "{idm_output}");
        assert!(!idm_output.contains("joint_positions"), "{idm_output}");
        // `f64::atan2(y, x)` in the tokens' spacing.
        let atan2 = "f64 :: atan2 (";
        assert!(!code.contains(atan2), "no joint angle is computed");
        let full = hexapod(quote!("geometries/sample.toml", math = std), Some(&root()));
        assert!(full.to_string().contains(atan2), "the full IDM has them");
        assert!(code.contains("pub joint_accelerations"), "the DDM's stay");
        let unknown = hexapod(
            quote!("geometries/sample.toml", idm = [force]),
            Some(&root()),
        )
        .to_string();
        assert!(
            unknown.contains("compile_error") && unknown.contains("no output `force`"),
            "{unknown}"
        );
    }

    #[test]
    fn a_refused_geometry_is_a_compile_error_naming_file_line_and_key() {
        let dir = std::env::temp_dir().join(format!("hexgen-macro-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let good = std::fs::read_to_string(root().join("geometries/sample.toml")).unwrap();
        let bad = good.replacen("mass = 15.0", "mass = -15.0", 1);
        std::fs::write(dir.join("bad.toml"), &bad).unwrap();
        let code = hexapod(quote!("bad.toml"), Some(&dir)).to_string();
        std::fs::remove_dir_all(&dir).unwrap();
        let line = bad.lines().position(|l| l == "mass = -15.0").unwrap() + 1;
        assert!(code.starts_with(":: core :: compile_error !"), "{code}");
        assert!(
            code.contains(&format!("bad.toml:{line}: `platform.mass`")),
            "{code}"
        );
    }

    #[test]
    fn a_missing_file_and_bad_arguments_are_compile_errors() {
        let missing = hexapod(quote!("no/such.toml"), Some(&root())).to_string();
        assert!(
            missing.contains("no/such.toml: cannot read the geometry file"),
            "{missing}"
        );
        for input in [
            quote!(),
            quote!(sample),
            quote!("g.toml", math = fast),
            quote!("g.toml", speed = std),
            quote!("g.toml", precision = f16),
            quote!("g.toml", joint_idm = yes),
        ] {
            let code = hexapod(input.clone(), Some(&root())).to_string();
            assert!(code.contains("compile_error"), "{input}: {code}");
        }
        let unset = hexapod(quote!("geometries/sample.toml"), None).to_string();
        assert!(unset.contains("CARGO_MANIFEST_DIR"), "{unset}");
    }
}
