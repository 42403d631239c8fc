//! Numeric point inversion shared by every curve and surface kind that has no closed form.
//!
//! Strategy (robust first, then fast): sample the parameter range coarsely to find the basin of
//! the global minimum, then Newton on the first-order condition `(c(t) - p) · c'(t) = 0`, clamped
//! to the range, falling back to golden-section search when Newton leaves its bracket.

use glam::{DVec2, DVec3};

use super::Interval;

/// Relative parameter step at which Newton iterations stop.
const PARAM_EPS: f64 = 1e-15;
/// Newton iteration cap; the seed is close enough that 30 is never reached on smooth input.
const MAX_NEWTON: usize = 40;

/// Closest parameter on a curve `f(t) -> (c, c', c'')` over the finite range `range` to `p`,
/// using `samples` coarse seeds. Returns `(t, distance)`.
pub fn closest_on_curve<F>(f: F, range: Interval, samples: usize, p: DVec3) -> (f64, f64)
where
    F: Fn(f64) -> [DVec3; 3],
{
    let n = samples.max(2);
    let mut best_t = range.lo;
    let mut best_d = f64::INFINITY;
    for i in 0..=n {
        let t = range.lerp(i as f64 / n as f64);
        let d = f(t)[0].distance_squared(p);
        if d < best_d {
            best_d = d;
            best_t = t;
        }
    }
    let h = range.len() / n as f64;
    let lo = (best_t - h).max(range.lo);
    let hi = (best_t + h).min(range.hi);
    let t = refine_curve(&f, best_t, Interval::new(lo, hi), p);
    (t, f(t)[0].distance(p))
}

/// Newton refinement of a curve parameter inside the bracket `br`, with a bisection-style
/// fallback so the result never leaves the bracket.
pub fn refine_curve<F>(f: &F, t0: f64, br: Interval, p: DVec3) -> f64
where
    F: Fn(f64) -> [DVec3; 3],
{
    let mut t = t0;
    let scale = br.len().abs().max(1e-300);
    for _ in 0..MAX_NEWTON {
        let [c, d1, d2] = f(t);
        let r = c - p;
        let g = r.dot(d1);
        let h = d1.dot(d1) + r.dot(d2);
        if h <= 0.0 || !h.is_finite() {
            break;
        }
        let mut tn = t - g / h;
        if tn < br.lo || tn > br.hi {
            tn = br.clamp(tn);
        }
        let step = (tn - t).abs();
        t = tn;
        if step <= PARAM_EPS * scale.max(t.abs()) {
            break;
        }
    }
    // Golden-section polish guards against a Newton stall at an inflection.
    let d_newton = f(t)[0].distance_squared(p);
    let tg = golden(|s| f(s)[0].distance_squared(p), br);
    if f(tg)[0].distance_squared(p) < d_newton {
        tg
    } else {
        t
    }
}

fn golden<G: Fn(f64) -> f64>(g: G, br: Interval) -> f64 {
    let phi = 0.5 * (5f64.sqrt() - 1.0);
    let (mut a, mut b) = (br.lo, br.hi);
    let mut c = b - phi * (b - a);
    let mut d = a + phi * (b - a);
    let (mut fc, mut fd) = (g(c), g(d));
    for _ in 0..60 {
        if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - phi * (b - a);
            fc = g(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + phi * (b - a);
            fd = g(d);
        }
    }
    0.5 * (a + b)
}

/// Newton refinement of a surface parameter `(u, v)` inside `[ur] x [vr]` for the point `p`.
/// `f(u, v)` returns `[S, Su, Sv, Suu, Suv, Svv]`.
pub fn refine_surface<F>(f: &F, uv0: DVec2, ur: Interval, vr: Interval, p: DVec3) -> DVec2
where
    F: Fn(f64, f64) -> [DVec3; 6],
{
    let mut uv = uv0;
    for _ in 0..MAX_NEWTON {
        let [s, su, sv, suu, suv, svv] = f(uv.x, uv.y);
        let r = s - p;
        let g = DVec2::new(r.dot(su), r.dot(sv));
        let a = su.dot(su) + r.dot(suu);
        let b = su.dot(sv) + r.dot(suv);
        let c = sv.dot(sv) + r.dot(svv);
        let det = a * c - b * b;
        let step = if det.abs() > 1e-300 && a > 0.0 && det > 0.0 {
            DVec2::new((c * g.x - b * g.y) / det, (a * g.y - b * g.x) / det)
        } else {
            // Gradient step on a degenerate metric (poles): fall back to the diagonal.
            DVec2::new(
                if a.abs() > 1e-300 { g.x / a.abs() } else { 0.0 },
                if c.abs() > 1e-300 { g.y / c.abs() } else { 0.0 },
            )
        };
        let next = DVec2::new(ur.clamp(uv.x - step.x), vr.clamp(uv.y - step.y));
        let moved = (next - uv).abs();
        uv = next;
        if moved.x <= PARAM_EPS * (1.0 + uv.x.abs()) && moved.y <= PARAM_EPS * (1.0 + uv.y.abs()) {
            break;
        }
    }
    uv
}

/// Closest `(u, v)` on a surface over a finite rectangle, seeded by an `n x n` grid.
pub fn closest_on_surface<F>(f: F, ur: Interval, vr: Interval, n: usize, p: DVec3) -> DVec2
where
    F: Fn(f64, f64) -> [DVec3; 6],
{
    let n = n.max(2);
    let mut best = DVec2::new(ur.lo, vr.lo);
    let mut best_d = f64::INFINITY;
    for i in 0..=n {
        for j in 0..=n {
            let u = ur.lerp(i as f64 / n as f64);
            let v = vr.lerp(j as f64 / n as f64);
            let d = f(u, v)[0].distance_squared(p);
            if d < best_d {
                best_d = d;
                best = DVec2::new(u, v);
            }
        }
    }
    refine_surface(&f, best, ur, vr, p)
}
