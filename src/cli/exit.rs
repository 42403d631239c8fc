//! Documented exit codes.

use std::process::ExitCode;

/// Success.
pub const OK: u8 = 0;
/// The model failed: a feature, a sketch, or the result's validity.
pub const MODEL_FAILED: u8 = 1;
/// Usage or I/O error.
pub const USAGE_OR_IO: u8 = 2;

pub fn code(c: u8) -> ExitCode {
    ExitCode::from(c)
}
