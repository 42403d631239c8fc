//! Benchmark (not a test): microseconds per solid of `kernel::props::mass_properties` for
//! every fixture of the shared catalogue, with the default options (order 12 with an order-8
//! error estimate) and without the estimate, plus `kernel::check` for comparison.
//!
//! Run: `cargo run --release -p recad-kernel --example bench_props`.

use std::time::{Duration, Instant};

use kernel::check::check;
use kernel::fixtures::catalogue;
use kernel::props::{mass_properties, PropsOptions};
use kernel::Tolerance;

/// Repeats `f` until at least this long has passed, for a stable mean.
const MIN_TIME: Duration = Duration::from_millis(300);

fn micros_per_call(mut f: impl FnMut()) -> f64 {
    f(); // warm up
    let start = Instant::now();
    let mut n = 0u32;
    while start.elapsed() < MIN_TIME || n < 3 {
        f();
        n += 1;
    }
    start.elapsed().as_secs_f64() * 1e6 / n as f64
}

fn main() -> Result<(), kernel::KernelError> {
    let fixtures = catalogue()?;
    let default = PropsOptions::default();
    let fast = PropsOptions {
        reference_order: None,
        ..PropsOptions::default()
    };
    let tol = Tolerance::default();
    println!(
        "{:28} {:>6} {:>14} {:>14} {:>12} {:>10} {:>12}",
        "fixture", "faces", "props us", "no-est us", "check us", "estimate", "vol rel err"
    );
    for fx in &fixtures {
        let m = mass_properties(&fx.body, &default)?;
        let t_default = micros_per_call(|| {
            std::hint::black_box(mass_properties(&fx.body, &default).ok());
        });
        let t_fast = micros_per_call(|| {
            std::hint::black_box(mass_properties(&fx.body, &fast).ok());
        });
        let t_check = micros_per_call(|| {
            std::hint::black_box(check(&fx.body, &tol));
        });
        println!(
            "{:28} {:>6} {:>14.1} {:>14.1} {:>12.1} {:>10.1e} {:>12.1e}",
            fx.name,
            fx.body.face_count(),
            t_default,
            t_fast,
            t_check,
            m.rel_error_estimate.unwrap_or(f64::NAN),
            ((m.volume - fx.exact.volume) / fx.exact.volume).abs()
        );
    }
    Ok(())
}
