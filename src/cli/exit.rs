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

/// Writes `value` as pretty JSON to `path` atomically. On failure prints the reason and
/// returns the exit code to leave with (1 when the value cannot be serialised, 2 on I/O).
pub fn write_json<T: serde::Serialize>(path: &std::path::Path, value: &T) -> Result<(), ExitCode> {
    let text = serde_json::to_string_pretty(value).map_err(|e| {
        eprintln!("error: serialising {}: {e}", path.display());
        code(MODEL_FAILED)
    })? + "\n";
    export::atomic::write_atomic(path, text.as_bytes()).map_err(|e| {
        eprintln!("error: {}: {e}", path.display());
        code(USAGE_OR_IO)
    })
}
