//! The tessellation error: which option, edge or face failed and why.

use thiserror::Error;

/// An error from [`super::tessellate`]. Entities are named by their persistent names.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum TessError {
    /// An option is out of range (see [`super::TessOptions`]).
    #[error("invalid tessellation option {what}: {value}")]
    InvalidOption { what: &'static str, value: f64 },
    /// A non-degenerate edge has no 3D curve, or its parameter range is not finite and increasing.
    #[error("edge {edge}: {reason}")]
    BadEdge { edge: String, reason: String },
    /// A loop does not close in `(u, v)`: the end of one coedge's pcurve is not the start of
    /// the next one.
    #[error("face {face}: loop {index} is open in (u, v) (gap {gap:e})")]
    OpenLoop {
        face: String,
        index: usize,
        gap: f64,
    },
    /// The face's boundary polygon crosses itself in `(u, v)`, or two different boundary
    /// points land on the same `(u, v)`.
    #[error("face {face}: boundary {reason} in (u, v)")]
    BadBoundary { face: String, reason: String },
    /// A face would need more points than the safety limit (tolerance too small for its size).
    #[error("face {face}: needs more than {limit} mesh points at this tolerance")]
    TooManyPoints { face: String, limit: usize },
    /// A surface or curve evaluated to a non-finite value or spade refused a point.
    #[error("face {face}: triangulation failed: {reason}")]
    Triangulation { face: String, reason: String },
    /// A bug: an internal invariant did not hold.
    #[error("internal tessellation error: {0}")]
    Internal(String),
}

impl From<TessError> for crate::KernelError {
    fn from(e: TessError) -> Self {
        crate::KernelError::Tess(e.to_string())
    }
}
