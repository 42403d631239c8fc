//! Tessellation benchmark: for every fixture of the shared catalogue, microseconds per solid
//! and triangles per second at the default options (0.01 mm, 15 degrees) and at 0.001 mm.
//!
//! Run with `cargo run --release -p recad-kernel --example bench_tess`. Wall times are
//! printed, never asserted; the OpenCascade comparison (BRepMesh through build123d) is added
//! beside these numbers by the benchmark script.

use std::time::{Duration, Instant};

use kernel::fixtures::catalogue;
use kernel::tess::{tessellate, TessOptions};

/// Each measurement repeats the tessellation until at least this much time has passed, so
/// small solids are timed over many runs.
const MIN_TIME: Duration = Duration::from_millis(300);

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let fixtures = catalogue()?;
    println!(
        "{:<24} {:>8} {:>10} {:>12} {:>14}",
        "fixture", "chord", "triangles", "us/solid", "triangles/s"
    );
    for chord in [0.01, 0.001] {
        let opts = TessOptions::with_chord_tol(chord);
        let mut total_tris = 0usize;
        let mut total_time = Duration::ZERO;
        for f in &fixtures {
            let mesh = tessellate(&f.body, &opts)?;
            let start = Instant::now();
            let mut runs = 0u32;
            while start.elapsed() < MIN_TIME || runs < 3 {
                std::hint::black_box(tessellate(std::hint::black_box(&f.body), &opts)?);
                runs += 1;
            }
            let per = start.elapsed() / runs;
            let tris = mesh.triangle_count();
            total_tris += tris;
            total_time += per;
            println!(
                "{:<24} {:>8} {:>10} {:>12.1} {:>14.0}",
                f.name,
                chord,
                tris,
                per.as_secs_f64() * 1e6,
                tris as f64 / per.as_secs_f64()
            );
        }
        println!(
            "{:<24} {:>8} {:>10} {:>12.1} {:>14.0}",
            "all",
            chord,
            total_tris,
            total_time.as_secs_f64() * 1e6,
            total_tris as f64 / total_time.as_secs_f64()
        );
    }
    Ok(())
}
