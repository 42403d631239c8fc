//! Export speed: STEP and IGES (186) time per 1,000 faces for a file of many catalogue solids,
//! beside OpenCascade's own writers on the same shape (our STEP read back by OpenCascade, then
//! written by STEPControl_Writer and IGESControl_Writer in brep mode) in the same run, as a
//! ratio. Needs the oracle venv (scripts/setup-oracle.sh or RECAD_ORACLE_PYTHON).
//!
//! `cargo run --release -p recad-export --example bench_export [copies]`

use std::io::Write;
use std::process::{Command, Stdio};
use std::time::Instant;

use export::{ExportOptions, Part};

const REPEATS: usize = 5;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let copies: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(20);
    let cat = kernel::fixtures::catalogue()?;
    let names: Vec<String> = (0..copies)
        .flat_map(|k| cat.iter().map(move |f| format!("{}_{k}", f.name)))
        .collect();
    let bodies: Vec<&kernel::Body> = (0..copies)
        .flat_map(|_| cat.iter().map(|f| &f.body))
        .collect();
    let parts: Vec<Part> = names
        .iter()
        .zip(&bodies)
        .map(|(n, b)| Part::new(n.clone(), b))
        .collect();
    let faces: usize = bodies.iter().map(|b| b.face_count()).sum();
    let dir = tempfile::tempdir()?;
    let opts = ExportOptions::default();
    let time = |f: &dyn Fn() -> export::Result<()>| -> Result<f64, export::ExportError> {
        f()?;
        let t = Instant::now();
        for _ in 0..REPEATS {
            f()?;
        }
        Ok(t.elapsed().as_secs_f64() / REPEATS as f64)
    };
    let step_path = dir.path().join("bench.step");
    let igs_path = dir.path().join("bench.igs");
    let ours_step = time(&|| export::write_step(&parts, &step_path, &opts))?;
    let ours_iges = time(&|| export::write_iges(&parts, &igs_path, &opts))?;

    let py = std::env::var("RECAD_ORACLE_PYTHON").unwrap_or_else(|_| {
        format!(
            "{}/.cache/recad/oracle-venv/bin/python",
            std::env::var("HOME").unwrap_or_default()
        )
    });
    let script = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../tests/oracle/occ_writers.py"
    );
    let req = serde_json::json!({"rewrite": [{"path": step_path, "repeats": REPEATS, "out": dir.path().join("occ").to_string_lossy()}]});
    let mut child = Command::new(py)
        .arg(script)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()?;
    child
        .stdin
        .take()
        .ok_or("stdin")?
        .write_all(req.to_string().as_bytes())?;
    let out = child.wait_with_output()?;
    let text = String::from_utf8_lossy(&out.stdout);
    let line = text
        .lines()
        .find_map(|l| l.strip_prefix("RESULT "))
        .ok_or("occ_writers.py gave no result")?;
    let occ: serde_json::Value = serde_json::from_str(line)?;
    let (occ_step, occ_iges) = (
        occ["step_seconds"].as_f64().unwrap_or(f64::NAN),
        occ["iges_seconds"].as_f64().unwrap_or(f64::NAN),
    );
    let per_k = |s: f64, n: f64| 1000.0 * s / n;
    let occ_faces = occ["faces"].as_f64().unwrap_or(f64::NAN);
    println!(
        "parts {}, faces {faces} (OpenCascade read back {occ_faces})",
        parts.len()
    );
    println!(
        "STEP  ours {:.3} ms / 1000 faces, OpenCascade {:.3} ms / 1000 faces, ratio ours/OCC {:.3}",
        per_k(ours_step, faces as f64) * 1e3,
        per_k(occ_step, occ_faces) * 1e3,
        ours_step / occ_step
    );
    println!(
        "IGES  ours {:.3} ms / 1000 faces, OpenCascade {:.3} ms / 1000 faces, ratio ours/OCC {:.3}",
        per_k(ours_iges, faces as f64) * 1e3,
        per_k(occ_iges, occ_faces) * 1e3,
        ours_iges / occ_iges
    );
    println!(
        "sizes: STEP ours {} B vs OpenCascade {} B; IGES ours {} B vs OpenCascade {} B",
        std::fs::metadata(&step_path)?.len(),
        occ["step_bytes"],
        std::fs::metadata(&igs_path)?.len(),
        occ["iges_bytes"]
    );
    Ok(())
}
