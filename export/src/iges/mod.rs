//! IGES 5.3 writer (being written).
use crate::error::Result;
use crate::options::{ExportOptions, Part};
use std::path::Path;
/// Writes IGES.
pub fn write_iges(_parts: &[Part], _path: &Path, _opts: &ExportOptions) -> Result<()> {
    Err(crate::ExportError::UnsupportedGeometry {
        format: "IGES",
        what: "anything yet".into(),
    })
}
