//! The generic numeric reference: nalgebra, f64, any geometry at run time.
