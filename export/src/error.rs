//! The export crate's error type, shared by every writer (STL, IGES, STEP). Variants carry the
//! offending part, name, path or entity so a message says exactly what to fix. Additive only:
//! it is `#[non_exhaustive]` so writers can add variants without breaking callers.

use std::path::PathBuf;

use thiserror::Error;

/// An error from an exporter.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ExportError {
    /// The body failed validity checks; nothing was written.
    #[error("part '{part}' is not a valid solid, refusing to export: {findings}")]
    InvalidSolid { part: String, findings: String },
    /// Nothing to write (no parts, or a part without faces).
    #[error("nothing to export: {0}")]
    Empty(String),
    /// A name holds characters the target format cannot represent.
    #[error("{format} cannot hold the name {name:?}: {reason}")]
    UnrepresentableName {
        format: &'static str,
        name: String,
        reason: String,
    },
    /// Geometry the writer cannot express in the target format.
    #[error("{format} writer cannot express {what}")]
    UnsupportedGeometry { format: &'static str, what: String },
    /// A coordinate or parameter is NaN or infinite.
    #[error("non-finite value in {what}")]
    NonFinite { what: String },
    /// A mesh handed to a mesh writer (STL) is inconsistent: an index out of range, or more
    /// triangles than the format can count.
    #[error("invalid mesh: {0}")]
    InvalidMesh(String),
    /// The file extension does not name a format we write.
    #[error("unknown export format for {path:?} (want .step, .stp, .igs, .iges or .stl)")]
    UnknownFormat { path: PathBuf },
    /// Reading or writing a file failed.
    #[error("cannot write {path:?}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// A kernel operation needed for export (tessellation, checks) failed.
    #[error(transparent)]
    Kernel(#[from] kernel::KernelError),
}

/// Shorthand for export results.
pub type Result<T, E = ExportError> = std::result::Result<T, E>;
