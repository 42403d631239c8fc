//! Helpers shared by the integration tests: paths of the real data files.
#![allow(dead_code)]

use std::path::PathBuf;

/// Path of a file in `shared/data/external` (the directory beside the repository).
pub fn external(name: &str) -> PathBuf {
    let here = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    here.join("../../shared/data/external").join(name)
}
