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

/// Relative parameter step at which a (true) Newton iteration stops: convergence is quadratic,
/// so after a step this small the remaining error is of order its square, far below rounding.
/// (Waiting for smaller steps is useless: at machine precision the iterate bounces by a few
/// ulps forever.)
const NEWTON_STOP: f64 = 1e-11;
/// Relative step at which a Gauss-Newton or gradient iteration (linear convergence) stops.
const PARAM_EPS: f64 = 1e-15;
/// The same two stopping rules measured in space, relative to the size of the coordinates:
/// a parameter with a tiny metric (next to a pole) can wander by large parameter steps that
/// move the point by nothing, so the point's own movement decides too.
const NEWTON_STOP_SPACE: f64 = 1e-13;
const SPACE_EPS: f64 = 1e-16;

/// Whether a step that moved the point from `a` to `b` is below `rel` of the coordinates' size.
#[inline]
fn point_settled(a: DVec3, b: DVec3, p: DVec3, rel: f64) -> bool {
    a.distance(b) <= rel * (1.0 + a.abs().max_element() + p.abs().max_element())
}
/// Newton iteration cap; from a seed in the right basin convergence takes a handful.
const MAX_NEWTON: usize = 40;
/// Halvings of a Newton step that increased the distance before giving up on it.
const MAX_BACKTRACK: usize = 30;
/// How many discrete local minima of the sampled distance are polished.
const CANDIDATES: usize = 3;
/// Rounding-noise factor on a squared distance (a few ulps of the coordinates): an increase
/// smaller than [`dist2_noise`] is noise, not a bad step, so the iteration does not stall
/// short of the foot point because one evaluation happened to round low.
const NOISE_ULPS: f64 = 8.0 * f64::EPSILON;

/// The rounding noise of `|c - p|^2` when `c` is computed to a few ulps of its coordinates:
/// `2 |r| delta + delta^2` with `delta ~ NOISE_ULPS (|c| + |p|)`.
#[inline]
fn dist2_noise(c: DVec3, p: DVec3, dist2: f64) -> f64 {
    let m = c.abs().max_element() + p.abs().max_element();
    let delta = NOISE_ULPS * m;
    2.0 * dist2.sqrt() * delta + delta * delta
}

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
    let mut best = Candidate {
        param: seeds[0],
        dist2: f64::INFINITY,
        noise: 0.0,
        slope: f64::INFINITY,
    };
    for &i in &minima {
        let lo = seeds[i.saturating_sub(1)];
        let hi = seeds[(i + 1).min(seeds.len() - 1)];
        let t = refine_curve(f, seeds[i], Interval::new(lo, hi), p);
        let [c, d1, _] = f(t);
        let r = c - p;
        let d2 = r.length_squared();
        let cand = Candidate {
            param: t,
            dist2: d2,
            noise: dist2_noise(c, p, d2),
            slope: cosine(r, d1),
        };
        if cand.beats(&best) {
            best = cand;
        }
    }
    (best.param, best.dist2.sqrt())
}

/// Relative difference of squared distances below which two polished candidates count as
/// equally near: the distance is flat at a minimum, so it cannot tell a foot point from a
/// point 1e-9 away on the other side of a seam; the first-order condition can.
const TIE_REL: f64 = 1e-12;

/// A polished candidate: its parameter, squared distance, and how far it is from stationary
/// (the cosine between `S - p` and the tangent(s); zero at an interior foot point).
#[derive(Clone, Copy)]
struct Candidate<T> {
    param: T,
    dist2: f64,
    /// Rounding noise of `dist2`.
    noise: f64,
    slope: f64,
}

impl<T> Candidate<T> {
    /// Nearer wins; on a tie within rounding, the more nearly stationary one wins (an interior
    /// foot point beats the same point approached from a clamped seam or a bound).
    fn beats(&self, o: &Candidate<T>) -> bool {
        let tie = (self.dist2 - o.dist2).abs()
            <= TIE_REL * self.dist2.max(o.dist2) + self.noise.max(o.noise);
        if tie {
            self.slope < o.slope
        } else {
            self.dist2 < o.dist2
        }
    }
}

/// `|r · d| / (|r| |d|)`, zero when `r` or `d` vanish.
#[inline]
fn cosine(r: DVec3, d: DVec3) -> f64 {
    let den = r.length() * d.length();
    if den > 0.0 {
        (r.dot(d) / den).abs()
    } else {
        0.0
    }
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
        let (mut stop, mut stop_space) = (NEWTON_STOP, NEWTON_STOP_SPACE);
        if !(h > 0.0) {
            // Not locally convex: the Gauss-Newton curvature still gives a descent step.
            h = d1.dot(d1);
            (stop, stop_space) = (PARAM_EPS, SPACE_EPS);
        }
        if !(h > 0.0) || !g.is_finite() {
            break;
        }
        if g.abs() <= NOISE_ULPS * r.length() * d1.length() {
            // The first-order condition holds to rounding.
            converged = true;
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
            if dn <= dist + dist2_noise(next[0], p, dist) {
                let moved = (tn - t).abs();
                if moved <= stop * scale || point_settled(cur[0], next[0], p, stop_space) {
                    converged = true;
                }
                t = tn;
                cur = next;
                dist = dn;
                accepted = true;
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
    // Last resort: golden-section search on the bracket, if it does clearly better (golden
    // section locates a minimum only to about the square root of the rounding error).
    let tg = golden(|s| f(s)[0].distance_squared(p), br);
    let cg = f(tg)[0];
    if cg.distance_squared(p) < dist * (1.0 - TIE_REL) - dist2_noise(cg, p, dist) {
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
    let mut aligned = false;
    for _ in 0..MAX_NEWTON {
        let [s, su, sv, suu, suv, svv] = cur;
        let r = s - p;
        let g = DVec2::new(r.dot(su), r.dot(sv));
        if !(g.is_finite()) {
            break;
        }
        let (ea, eb, ec) = (su.dot(su), su.dot(sv), sv.dot(sv));
        // At a pole one parameter has no effect on the point, so Newton cannot choose it; pick
        // it once by probing just off the pole, then Newton leaves the pole along it.
        if !aligned && dist > 0.0 && (ea <= POLE_REL * ec || ec <= POLE_REL * ea) {
            aligned = true;
            let along_u = ea <= POLE_REL * ec;
            if let Some(w) = align_at_pole(f, uv, ur, vr, along_u, p) {
                uv = if along_u {
                    DVec2::new(w, uv.y)
                } else {
                    DVec2::new(uv.x, w)
                };
                cur = f(uv.x, uv.y);
                dist = cur[0].distance_squared(p);
                continue;
            }
        }
        let (a, b, c) = (ea + r.dot(suu), eb + r.dot(suv), ec + r.dot(svv));
        // Bounds that block the descent direction are active: search along them only.
        let at_lo_u = uv.x <= ur.lo && g.x > 0.0;
        let at_hi_u = uv.x >= ur.hi && g.x < 0.0;
        let at_lo_v = uv.y <= vr.lo && g.y > 0.0;
        let at_hi_v = uv.y >= vr.hi && g.y < 0.0;
        // On a pole the parameter that does not move the point is held (its Newton "step" is
        // rounding noise divided by a vanishing curvature).
        let pole_u = ea <= POLE_REL * ec;
        let pole_v = ec <= POLE_REL * ea;
        // A gradient component below its rounding noise (the derivatives' absolute error
        // projected on the residual) carries no information: that parameter is as converged
        // as it can be. Near a pole this stops Newton from wandering around the pole on noise.
        let gnoise = NOISE_ULPS * r.length() * (su.length() + sv.length());
        let quiet_u = ea <= NEAR_POLE_REL * ec && g.x.abs() <= gnoise;
        let quiet_v = ec <= NEAR_POLE_REL * ea && g.y.abs() <= gnoise;
        let fix_u = at_lo_u || at_hi_u || pole_u || quiet_u;
        let fix_v = at_lo_v || at_hi_v || pole_v || quiet_v;
        let one_d = |gg: f64, hh: f64, ee: f64| -> f64 {
            if hh > 0.0 {
                -gg / hh
            } else if ee > 0.0 {
                -gg / ee
            } else {
                0.0
            }
        };
        let (mut stop, mut stop_space) = (NEWTON_STOP, NEWTON_STOP_SPACE);
        let mut step = match (fix_u, fix_v) {
            (true, true) => break,
            (true, false) => DVec2::new(0.0, one_d(g.y, c, ec)),
            (false, true) => DVec2::new(one_d(g.x, a, ea), 0.0),
            (false, false) => newton_step_2(a, b, c, g)
                .or_else(|| {
                    (stop, stop_space) = (PARAM_EPS, SPACE_EPS);
                    newton_step_2(ea, eb, ec, g)
                })
                .unwrap_or_else(|| {
                    // Degenerate metric: diagonal steps.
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
            if dn <= dist + dist2_noise(next[0], p, dist) {
                let moved = (next_uv - uv).abs();
                small = (moved.x <= stop * scale.x && moved.y <= stop * scale.y)
                    || point_settled(cur[0], next[0], p, stop_space);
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

/// `|Su|^2 <= POLE_REL |Sv|^2` (or the other way round) marks a pole.
const POLE_REL: f64 = 1e-24;
/// `|Su|^2 <= NEAR_POLE_REL |Sv|^2` marks the neighbourhood of a pole where the `u` gradient
/// can drown in the rounding noise of the derivatives.
const NEAR_POLE_REL: f64 = 1e-8;
/// Offset of the probe line from a pole, relative to the parameter range: far enough that
/// distances along it resolve the direction towards the query point above rounding noise.
const POLE_PROBE: f64 = 1e-3;
/// Samples along the probe line.
const POLE_SAMPLES: usize = 32;

/// At a pole where `u` (`along_u`) or `v` does not move the point, the value of that parameter
/// whose iso-curve leaves the pole towards `p`: the best of a few samples on the line just off
/// the pole. `None` when the range is unbounded or the probe leaves the rectangle.
fn align_at_pole<F>(
    f: &F,
    uv: DVec2,
    ur: Interval,
    vr: Interval,
    along_u: bool,
    p: DVec3,
) -> Option<f64>
where
    F: Fn(f64, f64) -> [DVec3; 6],
{
    let (free, other, w0) = if along_u {
        (ur, vr, uv.y)
    } else {
        (vr, ur, uv.x)
    };
    if !free.is_finite() {
        return None;
    }
    let eta = POLE_PROBE
        * if other.is_finite() {
            other.len()
        } else {
            1.0 + w0.abs()
        };
    let w = if w0 + eta <= other.hi {
        w0 + eta
    } else {
        w0 - eta
    };
    if !other.contains(w) {
        return None;
    }
    // Sample the probe line; then polish around the best sample and around any sample tied
    // with it (on a closed surface both ends of the range are the same line and the minimum
    // may lie just inside either end). Ties go to the value nearest the current one, so a
    // candidate keeps its side of a seam.
    let w_cur = if along_u { uv.x } else { uv.y };
    let eval = |t: f64| if along_u { f(t, w)[0] } else { f(w, t)[0] };
    let samples: Vec<(f64, f64)> = (0..=POLE_SAMPLES)
        .map(|k| {
            let t = free.lerp(k as f64 / POLE_SAMPLES as f64);
            (t, eval(t).distance_squared(p))
        })
        .collect();
    let dmin = samples.iter().map(|s| s.1).fold(f64::INFINITY, f64::min);
    let h = free.len() / POLE_SAMPLES as f64;
    let mut best: Option<(f64, f64)> = None;
    for &(t, d) in &samples {
        let q = eval(t);
        if d > dmin + dist2_noise(q, p, d) {
            continue;
        }
        let br = Interval::new(free.clamp(t - h), free.clamp(t + h));
        let tg = golden(|x| eval(x).distance_squared(p), br);
        let (tp, dp) = {
            let dg = eval(tg).distance_squared(p);
            if dg < d {
                (tg, dg)
            } else {
                (t, d)
            }
        };
        best = match best {
            None => Some((tp, dp)),
            Some((bt, bd)) => {
                let noise = dist2_noise(q, p, dp.min(bd));
                if dp < bd - noise || (dp <= bd + noise && (tp - w_cur).abs() < (bt - w_cur).abs())
                {
                    Some((tp, dp))
                } else {
                    Some((bt, bd))
                }
            }
        };
    }
    best.map(|b| b.0)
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
    let pts: Vec<DVec3> = us
        .iter()
        .flat_map(|&u| vs.iter().map(move |&v| (u, v)))
        .map(|(u, v)| point(u, v))
        .collect();
    closest_on_surface_points(f, us, vs, &pts, ur, vr, p)
}

/// As [`closest_on_surface_grid`] with the grid points already evaluated: `pts[i * vs.len() +
/// j]` is the point at `(us[i], vs[j])` (a surface can evaluate a whole grid much faster than
/// point by point).
#[allow(clippy::too_many_arguments)]
pub fn closest_on_surface_points<F>(
    f: &F,
    us: &[f64],
    vs: &[f64],
    pts: &[DVec3],
    ur: Interval,
    vr: Interval,
    p: DVec3,
) -> DVec2
where
    F: Fn(f64, f64) -> [DVec3; 6],
{
    let (nu, nv) = (us.len(), vs.len());
    if nu == 0 || nv == 0 || pts.len() != nu * nv {
        return DVec2::new(ur.lo, vr.lo);
    }
    let d: Vec<f64> = pts.iter().map(|q| q.distance_squared(p)).collect();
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
    let mut best = Candidate {
        param: DVec2::new(us[0], vs[0]),
        dist2: f64::INFINITY,
        noise: 0.0,
        slope: f64::INFINITY,
    };
    for &(i, j) in &minima {
        let uv = refine_surface(f, DVec2::new(us[i], vs[j]), ur, vr, p);
        let [s, su, sv, ..] = f(uv.x, uv.y);
        let r = s - p;
        let d2 = r.length_squared();
        let cand = Candidate {
            param: uv,
            dist2: d2,
            noise: dist2_noise(s, p, d2),
            slope: cosine(r, su).max(cosine(r, sv)),
        };
        if cand.beats(&best) {
            best = cand;
        }
    }
    best.param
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
