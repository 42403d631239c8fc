//! One small helper for the CLI integration tests: run `recad`, read its report.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Output;

pub fn recad(args: &[&str]) -> Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_recad"))
        .args(args)
        .output()
        .expect("spawn recad")
}

pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

pub fn example(name: &str) -> String {
    repo()
        .join("examples")
        .join(name)
        .join(format!("{name}.toml"))
        .display()
        .to_string()
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

pub fn read_json(p: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(p).expect("read report")).expect("report is JSON")
}

/// Writes `text` as a model file in `dir` and returns its path.
pub fn model_file(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).expect("write model");
    p.display().to_string()
}
