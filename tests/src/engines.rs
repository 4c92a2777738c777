//! Every engine available to the physics checks, built for one geometry.

use hexgen::expand::Interpreted;
use hexgen::geometry::LegKind;
use hexgen::reference::Reference;
use hexgen::{Engine, Geometry};

use crate::generated::same_models;
use crate::physics::statics::massless_legs;
use crate::second_formulation::SecondFormulation;
use crate::{EXAMPLES, example};

/// `(name, engine)` for each engine that implements [`Engine`] on this branch.
///
/// The generated code is among them when `geometry` has the models of a
/// compiled module. For an example of [`EXAMPLES`] (or the example with
/// massless legs) there must be one: that is asserted, so that no check
/// on the examples silently runs without the generated code.
///
/// A geometry with a leg of another kind than U-P-S (`legs.md`) gets the
/// engines that compute it: the reference, the symbolic interpreter, and
/// the generated code where its module is compiled in (the second
/// formulation knows U-P-S legs only).
pub fn all(geometry: &Geometry) -> Vec<(&'static str, Box<dyn Engine>)> {
    let ups = geometry
        .legs
        .iter()
        .all(|leg| matches!(leg.kind, LegKind::Ups));
    if !ups {
        let mut engines: Vec<(&'static str, Box<dyn Engine>)> = vec![
            ("reference", Box::new(Reference::new(geometry.clone()))),
            ("symbolic", Box::new(Interpreted::new(geometry.clone()))),
        ];
        engines.extend(crate::generated::engines(geometry));
        return engines;
    }
    let mut engines: Vec<(&'static str, Box<dyn Engine>)> = vec![
        (
            "second formulation",
            Box::new(SecondFormulation::new(geometry.clone())),
        ),
        ("reference", Box::new(Reference::new(geometry.clone()))),
        ("symbolic", Box::new(Interpreted::new(geometry.clone()))),
    ];
    let generated = crate::generated::engines(geometry);
    if let Some(example) = example_of(geometry) {
        assert!(
            !generated.is_empty(),
            "{example} has no generated engine: its module is not compiled into the tests"
        );
    }
    engines.extend(generated);
    engines
}

/// The engines of [`all`] that compute the forward kinematics: every one
/// but the second formulation (a check of the dynamics alone). For an
/// example the reference, the symbolic interpreter and generated code are
/// among them (asserted).
pub fn fk(geometry: &Geometry) -> Vec<(&'static str, Box<dyn Engine>)> {
    let engines: Vec<_> = all(geometry)
        .into_iter()
        .filter(|(name, _)| *name != "second formulation")
        .collect();
    if example_of(geometry).is_some() {
        let names: Vec<&str> = engines.iter().map(|(name, _)| *name).collect();
        assert!(
            ["reference", "symbolic", "generated"]
                .iter()
                .all(|want| names.iter().any(|name| name.starts_with(want))),
            "{names:?}"
        );
    }
    engines
}

/// The example whose models `geometry` has, as it or with massless legs.
fn example_of(geometry: &Geometry) -> Option<String> {
    EXAMPLES.iter().find_map(|&name| {
        let example = example(name);
        if same_models(&example, geometry) {
            Some(name.to_owned())
        } else if same_models(&massless_legs(&example), geometry) {
            Some(format!("{name} with massless legs"))
        } else {
            None
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_example_gets_its_generated_engines() {
        let generated = |g: &Geometry| {
            all(g)
                .iter()
                .filter(|(n, _)| n.starts_with("generated"))
                .count()
        };
        for name in EXAMPLES {
            let example = example(name);
            assert_eq!(example_of(&example).as_deref(), Some(name));
            assert!(generated(&example) > 0, "{name}");
            let massless = massless_legs(&example);
            assert!(example_of(&massless).is_some(), "{name} massless");
            assert!(generated(&massless) > 0, "{name} massless");
        }
        // A geometry no module was generated from has none, and is no example.
        let mut other = example("sample");
        other.platform.mass *= 2.0;
        assert_eq!(example_of(&other), None);
        assert_eq!(generated(&other), 0);
    }
}
