//! The refusals of `geometry.md` that a well-typed file can still deserve.

use super::{Geometry, GeometryError};

pub(super) fn validate(
    _geometry: &Geometry,
    _src: &str,
    _origin: &str,
) -> Result<(), GeometryError> {
    Ok(())
}
