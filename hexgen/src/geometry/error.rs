//! A refused geometry file: which key, where, and why.

use std::fmt;

/// Why a geometry file was refused. `key` is the dotted path of the offending
/// key (`legs[2].rod.mass`, 1-based leg numbers as a person counts them in the
/// file); `line` is 1-based where the parser knows it.
#[derive(Clone, Debug, PartialEq)]
pub struct GeometryError {
    pub origin: String,
    pub key: Option<String>,
    pub line: Option<usize>,
    pub message: String,
}

impl GeometryError {
    pub fn new(
        origin: &str,
        key: Option<String>,
        line: Option<usize>,
        message: impl Into<String>,
    ) -> Self {
        GeometryError {
            origin: origin.to_string(),
            key,
            line,
            message: message.into(),
        }
    }

    pub fn io(origin: &str, error: &std::io::Error) -> Self {
        GeometryError::new(
            origin,
            None,
            None,
            format!("cannot read the geometry file: {error}"),
        )
    }
}

impl fmt::Display for GeometryError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.origin)?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
        }
        if let Some(key) = &self.key {
            write!(f, ": `{key}`")?;
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for GeometryError {}
