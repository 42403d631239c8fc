//! Numeric point inversion shared by every curve and surface kind that has no closed form.
//!
//! Strategy (robust first, then fast): sample the parameter range (uniformly, or per knot span
//! for NURBS) to find the basins of the distance function, keep the few best discrete local
//! minima, and polish each by a safeguarded Newton iteration on the first-order condition
//! `(c(t) - p) · c'(t) = 0` (surfaces: `(S - p) · Su = (S - p) · Sv = 0`). Safeguards: steps
//! are clamped to the bracket, a step that increases the distance is halved (backtracking), a
//! Hessian that is not positive definite falls back to the Gauss-Newton metric, and on a bound
//! the search continues along the bound. Golden-section search is kept only as a last resort
//! for a curve iteration that did not converge.

use glam::{DVec2, DVec3};

use super::Interval;

/// Relative parameter step at which Newton iterations stop.
const PARAM_EPS: f64 = 1e-15;
/// Newton iteration cap; from a seed in the right basin convergence takes a handful.
const MAX_NEWTON: usize = 40;
/// Halvings of a Newton step that increased the distance before giving up on it.
const MAX_BACKTRACK: usize = 30;
/// How many discrete local minima of the sampled distance are polished.
const CANDIDATES: usize = 3;
/// Relative slack on a squared distance: an increase smaller than this is rounding noise, not
/// a bad step (so the iteration does not stall at machine precision).
const DIST_SLACK: f64 = 1e-14;

/// Closest parameter on a curve `f(t) -> (c, c', c'')` over the finite range `range` to `p`,
/// using `samples` uniform seeds. Returns `(t, distance)`.
pub fn closest_on_curve<F>(f: F, range: Interval, samples: usize, p: DVec3) -> (f64, f64)
where
    F: Fn(f64) -> [DVec3; 3],
{
    let n = samples.max(2);
    let seeds: Vec<f64> = (0..=n).map(|i| range.lerp(i as f64 / n as f64)).collect();
    closest_on_curve_seeded(&f, &seeds, p)
}

/// Closest parameter on a curve to `p` from increasing seed parameters `seeds` (the first and
/// last are the ends of the search range). The best few discrete local minima of the sampled
/// distance are refined, each inside the bracket of its neighbouring seeds. Returns
/// `(t, distance)`.
pub fn closest_on_curve_seeded<F>(f: &F, seeds: &[f64], p: DVec3) -> (f64, f64)
where
    F: Fn(f64) -> [DVec3; 3],
{
    match seeds.len() {
        0 => return (f64::NAN, f64::NAN),
        1 => return (seeds[0], f(seeds[0])[0].distance(p)),
        _ => {}
    }
    let d: Vec<f64> = seeds.iter().map(|&t| f(t)[0].distance_squared(p)).collect();
    let mut minima: Vec<usize> = (0..seeds.len())
        .filter(|&i| (i == 0 || d[i] <= d[i - 1]) && (i + 1 == seeds.len() || d[i] <= d[i + 1]))
        .collect();
    minima.sort_by(|&a, &b| d[a].total_cmp(&d[b]));
    minima.truncate(CANDIDATES);
    let mut best = (seeds[0], f64::INFINITY);
    for &i in &minima {
        let lo = seeds[i.saturating_sub(1)];
        let hi = seeds[(i + 1).min(seeds.len() - 1)];
        let t = refine_curve(f, seeds[i], Interval::new(lo, hi), p);
        let dt = f(t)[0].distance_squared(p);
        if dt < best.1 {
            best = (t, dt);
        }
    }
    (best.0, best.1.sqrt())
}

/// Newton refinement of a curve parameter inside the bracket `br`, safeguarded so the result
/// never leaves the bracket and never ends farther from `p` than the seed.
pub fn refine_curve<F>(f: &F, t0: f64, br: Interval, p: DVec3) -> f64
where
    F: Fn(f64) -> [DVec3; 3],
{
    let scale = br.len().abs().max(t0.abs()).max(1e-300);
    let mut t = br.clamp(t0);
    let mut cur = f(t);
    let mut dist = cur[0].distance_squared(p);
    let mut converged = false;
    for _ in 0..MAX_NEWTON {
        let [c, d1, d2] = cur;
        let r = c - p;
        let g = r.dot(d1);
        let mut h = d1.dot(d1) + r.dot(d2);
        if !(h > 0.0) {
            // Not locally convex: the Gauss-Newton curvature still gives a descent step.
            h = d1.dot(d1);
        }
        if !(h > 0.0) || !g.is_finite() {
            break;
        }
        let mut step = -g / h;
        let mut accepted = false;
        for _ in 0..MAX_BACKTRACK {
            let tn = br.clamp(t + step);
            if tn == t {
                break;
            }
            let next = f(tn);
            let dn = next[0].distance_squared(p);
            if dn <= dist * (1.0 + DIST_SLACK) {
                let moved = (tn - t).abs();
                t = tn;
                cur = next;
                dist = dn;
                accepted = true;
                if moved <= PARAM_EPS * scale {
                    converged = true;
                }
                break;
            }
            step *= 0.5;
        }
        if !accepted {
            // No descent step changes `t` measurably: at the minimum to rounding, or on a
            // bound the gradient pushes against.
            converged = true;
            break;
        }
        if converged {
            break;
        }
    }
    if converged {
        return t;
    }
    // Last resort: golden-section search on the bracket, if it does better.
    let tg = golden(|s| f(s)[0].distance_squared(p), br);
    if f(tg)[0].distance_squared(p) < dist {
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
    for _ in 0..80 {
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

/// The Newton step `-H^-1 g` for the 2x2 symmetric `H = [[a, b], [b, c]]` when `H` is positive
/// definite, else `None`.
#[inline]
fn newton_step_2(a: f64, b: f64, c: f64, g: DVec2) -> Option<DVec2> {
    let det = a * c - b * b;
    if a > 0.0 && c > 0.0 && det > 1e-14 * a * c {
        Some(DVec2::new(
            -(c * g.x - b * g.y) / det,
            -(a * g.y - b * g.x) / det,
        ))
    } else {
        None
    }
}

/// Newton refinement of a surface parameter `(u, v)` inside `[ur] x [vr]` for the point `p`.
/// `f(u, v)` returns `[S, Su, Sv, Suu, Suv, Svv]`. The result is never farther from `p` than
/// the seed.
pub fn refine_surface<F>(f: &F, uv0: DVec2, ur: Interval, vr: Interval, p: DVec3) -> DVec2
where
    F: Fn(f64, f64) -> [DVec3; 6],
{
    let clamp = |q: DVec2| DVec2::new(ur.clamp(q.x), vr.clamp(q.y));
    let scale = DVec2::new(
        if ur.is_finite() {
            ur.len().max(uv0.x.abs())
        } else {
            1.0 + uv0.x.abs()
        },
        if vr.is_finite() {
            vr.len().max(uv0.y.abs())
        } else {
            1.0 + uv0.y.abs()
        },
    );
    let mut uv = clamp(uv0);
    let mut cur = f(uv.x, uv.y);
    let mut dist = cur[0].distance_squared(p);
    for _ in 0..MAX_NEWTON {
        let [s, su, sv, suu, suv, svv] = cur;
        let r = s - p;
        let g = DVec2::new(r.dot(su), r.dot(sv));
        if !(g.is_finite()) {
            break;
        }
        let (ea, eb, ec) = (su.dot(su), su.dot(sv), sv.dot(sv));
        let (a, b, c) = (ea + r.dot(suu), eb + r.dot(suv), ec + r.dot(svv));
        // Bounds that block the descent direction are active: search along them only.
        let at_lo_u = uv.x <= ur.lo && g.x > 0.0;
        let at_hi_u = uv.x >= ur.hi && g.x < 0.0;
        let at_lo_v = uv.y <= vr.lo && g.y > 0.0;
        let at_hi_v = uv.y >= vr.hi && g.y < 0.0;
        let fix_u = at_lo_u || at_hi_u;
        let fix_v = at_lo_v || at_hi_v;
        let one_d = |gg: f64, hh: f64, ee: f64| -> f64 {
            if hh > 0.0 {
                -gg / hh
            } else if ee > 0.0 {
                -gg / ee
            } else {
                0.0
            }
        };
        let mut step = match (fix_u, fix_v) {
            (true, true) => break,
            (true, false) => DVec2::new(0.0, one_d(g.y, c, ec)),
            (false, true) => DVec2::new(one_d(g.x, a, ea), 0.0),
            (false, false) => newton_step_2(a, b, c, g)
                .or_else(|| newton_step_2(ea, eb, ec, g))
                .unwrap_or_else(|| {
                    // Degenerate metric (a pole, where Su = 0): diagonal steps.
                    DVec2::new(
                        one_d(g.x, a.abs().max(ea), ea),
                        one_d(g.y, c.abs().max(ec), ec),
                    )
                }),
        };
        let mut accepted = false;
        let mut small = false;
        for _ in 0..MAX_BACKTRACK {
            let next_uv = clamp(uv + step);
            if next_uv == uv {
                small = true;
                break;
            }
            let next = f(next_uv.x, next_uv.y);
            let dn = next[0].distance_squared(p);
            if dn <= dist * (1.0 + DIST_SLACK) {
                let moved = (next_uv - uv).abs();
                small = moved.x <= PARAM_EPS * scale.x && moved.y <= PARAM_EPS * scale.y;
                uv = next_uv;
                cur = next;
                dist = dn;
                accepted = true;
                break;
            }
            step *= 0.5;
        }
        if !accepted || small {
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
    let us: Vec<f64> = (0..=n).map(|i| ur.lerp(i as f64 / n as f64)).collect();
    let vs: Vec<f64> = (0..=n).map(|i| vr.lerp(i as f64 / n as f64)).collect();
    closest_on_surface_grid(&f, |u, v| f(u, v)[0], &us, &vs, ur, vr, p)
}

/// Closest `(u, v)` on a surface over `[ur] x [vr]` seeded by the grid `us x vs` (increasing
/// parameters). `point(u, v)` is the cheap point-only evaluation used on the grid; the best
/// few discrete local minima are polished with [`refine_surface`] over the whole rectangle.
pub fn closest_on_surface_grid<F, G>(
    f: &F,
    point: G,
    us: &[f64],
    vs: &[f64],
    ur: Interval,
    vr: Interval,
    p: DVec3,
) -> DVec2
where
    F: Fn(f64, f64) -> [DVec3; 6],
    G: Fn(f64, f64) -> DVec3,
{
    let (nu, nv) = (us.len(), vs.len());
    if nu == 0 || nv == 0 {
        return DVec2::new(ur.lo, vr.lo);
    }
    let mut d = vec![0.0; nu * nv];
    for (i, &u) in us.iter().enumerate() {
        for (j, &v) in vs.iter().enumerate() {
            d[i * nv + j] = point(u, v).distance_squared(p);
        }
    }
    let is_min = |i: usize, j: usize| {
        let x = d[i * nv + j];
        (i == 0 || x <= d[(i - 1) * nv + j])
            && (i + 1 == nu || x <= d[(i + 1) * nv + j])
            && (j == 0 || x <= d[i * nv + j - 1])
            && (j + 1 == nv || x <= d[i * nv + j + 1])
    };
    let mut minima: Vec<(usize, usize)> = (0..nu)
        .flat_map(|i| (0..nv).map(move |j| (i, j)))
        .filter(|&(i, j)| is_min(i, j))
        .collect();
    minima.sort_by(|a, b| d[a.0 * nv + a.1].total_cmp(&d[b.0 * nv + b.1]));
    minima.truncate(CANDIDATES);
    let mut best = (DVec2::new(us[0], vs[0]), f64::INFINITY);
    for &(i, j) in &minima {
        let uv = refine_surface(f, DVec2::new(us[i], vs[j]), ur, vr, p);
        let dd = point(uv.x, uv.y).distance_squared(p);
        if dd < best.1 {
            best = (uv, dd);
        }
    }
    best.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn curve_newton_finds_interior_and_end_minima() {
        // Parabola (t, t^2, 0); the closest point to (0, 1, 0)... is symmetric: t = ±sqrt(1/2).
        let f = |t: f64| {
            [
                DVec3::new(t, t * t, 0.0),
                DVec3::new(1.0, 2.0 * t, 0.0),
                DVec3::new(0.0, 2.0, 0.0),
            ]
        };
        let (t, d) = closest_on_curve(f, Interval::new(0.1, 2.0), 8, DVec3::new(0.0, 1.0, 0.0));
        assert!((t - 0.5f64.sqrt()).abs() < 1e-12, "t = {t}");
        assert!((d - (0.5f64 + 0.25).sqrt()).abs() < 1e-12);
        // Outside the range: the end wins.
        let (t, _) = closest_on_curve(f, Interval::new(1.0, 2.0), 8, DVec3::new(0.0, 1.0, 0.0));
        assert_eq!(t, 1.0);
    }

    #[test]
    fn surface_newton_slides_along_a_bound() {
        // Paraboloid z = u^2 + v^2 over [0.5, 1] x [-1, 1]; p above the origin: closest has u = 0.5.
        let f = |u: f64, v: f64| {
            [
                DVec3::new(u, v, u * u + v * v),
                DVec3::new(1.0, 0.0, 2.0 * u),
                DVec3::new(0.0, 1.0, 2.0 * v),
                DVec3::new(0.0, 0.0, 2.0),
                DVec3::ZERO,
                DVec3::new(0.0, 0.0, 2.0),
            ]
        };
        let uv = closest_on_surface(
            f,
            Interval::new(0.5, 1.0),
            Interval::new(-1.0, 1.0),
            4,
            DVec3::new(0.0, 0.3, 0.1),
        );
        assert_eq!(uv.x, 0.5);
        // On u = 0.5 the distance to (0, 0.3, 0.1) is minimised where d/dv = 0.
        let g = |v: f64| (v - 0.3) + (0.25 + v * v - 0.1) * 2.0 * v;
        assert!(g(uv.y).abs() < 1e-12, "v = {}", uv.y);
    }
}
