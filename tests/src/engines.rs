//! Every engine available to the physics checks, built for one geometry.

use hexgen::expand::Interpreted;
use hexgen::reference::Reference;
use hexgen::{Engine, Geometry};

use crate::second_formulation::SecondFormulation;

/// `(name, engine)` for each engine that implements [`Engine`] on this branch.
pub fn all(geometry: &Geometry) -> Vec<(&'static str, Box<dyn Engine>)> {
    let mut engines: Vec<(&'static str, Box<dyn Engine>)> = vec![
        (
            "second formulation",
            Box::new(SecondFormulation::new(geometry.clone())),
        ),
        ("reference", Box::new(Reference::new(geometry.clone()))),
        ("symbolic", Box::new(Interpreted::new(geometry.clone()))),
    ];
    engines.extend(crate::generated::engines(geometry));
    engines
}
