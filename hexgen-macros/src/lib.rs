//! `hexapod!("geometry.toml")`: the models of a geometry file, generated at compile time.
