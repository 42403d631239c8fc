//! The kernel's error type. Big modules have their own error (`TessError`, ...) converted here.

use thiserror::Error;

/// An error from a kernel operation. Variants carry the bad value or the entity at fault.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum KernelError {
    /// An input value is out of range or not finite.
    #[error("invalid {what}: {value}")]
    InvalidParameter { what: &'static str, value: String },
    /// Input geometry is degenerate (zero length, zero radius, parallel axes...).
    #[error("degenerate geometry: {0}")]
    Degenerate(String),
    /// A profile handed to extrude or revolve is not usable.
    #[error("profile {profile}: {reason}")]
    BadProfile { profile: String, reason: String },
    /// An iterative method failed to converge.
    #[error("{what} did not converge (residual {residual:e})")]
    DidNotConverge { what: &'static str, residual: f64 },
    /// The result failed validity checks; carries the findings as text.
    #[error("invalid result: {0}")]
    InvalidResult(String),
    /// Tessellation failed.
    #[error("tessellation: {0}")]
    Tess(String),
    /// A bug: an internal invariant did not hold.
    #[error("internal error: {0}")]
    Internal(String),
}

/// Shorthand for kernel results.
pub type Result<T, E = KernelError> = std::result::Result<T, E>;
