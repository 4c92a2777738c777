//! Every engine available to the physics checks, built for one geometry.

use hexgen::expand::Interpreted;
use hexgen::reference::Reference;
use hexgen::{Engine, Geometry};

use crate::generated::same_models;
use crate::physics::statics::massless_legs;
use crate::second_formulation::SecondFormulation;
use crate::{EXAMPLES, LEG_KIND_EXAMPLES, example};

/// `(name, engine)` for each engine that implements [`Engine`] on this branch.
///
/// The generated code is among them when `geometry` has the models of a
/// compiled module. For an example of [`EXAMPLES`] or
/// [`LEG_KIND_EXAMPLES`] (or one of [`EXAMPLES`] with massless legs) there
/// must be one: that is asserted, so that no check on the examples silently runs
/// without the generated code.
///
/// Every engine computes every leg kind of `legs.md` (U-P-S, R-U-S, P-U-S,
/// mixed in one file): the second formulation, the reference, the symbolic
/// interpreter, and the generated code.
pub fn all(geometry: &Geometry) -> Vec<(&'static str, Box<dyn Engine>)> {
    let generated = crate::generated::engines(geometry);
    if let Some(example) = example_of(geometry) {
        assert!(
            !generated.is_empty(),
            "{example} has no generated engine: its module is not compiled into the tests"
        );
    }
    let mut engines: Vec<(&'static str, Box<dyn Engine>)> = vec![(
        "second formulation",
        Box::new(SecondFormulation::new(geometry.clone())),
    )];
    engines.push(("reference", Box::new(Reference::new(geometry.clone()))));
    engines.push(("symbolic", Box::new(Interpreted::new(geometry.clone()))));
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

/// The example whose models `geometry` has: as it, or (a U-P-S example,
/// whose massless variant is compiled too) with massless legs.
fn example_of(geometry: &Geometry) -> Option<String> {
    let itself = EXAMPLES
        .iter()
        .chain(&LEG_KIND_EXAMPLES)
        .find(|&&name| same_models(&example(name), geometry));
    if let Some(name) = itself {
        return Some((*name).to_owned());
    }
    EXAMPLES
        .iter()
        .find(|&&name| same_models(&massless_legs(&example(name)), geometry))
        .map(|name| format!("{name} with massless legs"))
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
