//! Intersections of two profile segments, for profile validation.
//!
//! Line/line, line/circle and circle/circle are solved in closed form, including collinear and
//! co-circular overlaps. Every other pair (ellipses, B-splines) is found robustly: both curves
//! are sampled into polylines with a per-edge chord deviation bound, edge pairs closer than the
//! bounds are refined by damped Gauss-Newton on `A(s) - B(t) = 0`, and refined points closer
//! than the tolerance are hits. Near-tangent contact converges too (Gauss-Newton is linear at a
//! double root), which is what profiles with tangent joints need.

use glam::DVec2;

use super::profile::ProfileSegment;
use super::profile_geom::{circle_param_in, cross, length, spans};
use crate::geom::{Curve2, Interval};

/// One contact of two segments: parameters on each and the point (on `a`). `overlap` marks a
/// point in the middle of a shared stretch (collinear lines, co-circular arcs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    pub ta: f64,
    pub tb: f64,
    pub p: DVec2,
    pub overlap: bool,
}

/// Samples per full turn of a conic when sampling for the robust intersection.
const CONIC_SAMPLES: f64 = 96.0;
/// Samples per knot span of a B-spline.
const SPAN_SAMPLES: usize = 24;
/// Gauss-Newton iterations when refining a candidate.
const REFINE_ITERS: usize = 100;

/// Every contact of `a` and `b` within `tol` (mm).
pub fn intersect(a: &ProfileSegment, b: &ProfileSegment, tol: f64) -> Vec<Hit> {
    match (&a.curve, &b.curve) {
        (Curve2::Line { .. }, Curve2::Line { .. }) => line_line(a, b, tol),
        (Curve2::Line { .. }, Curve2::Circle { .. }) => line_circle(a, b, tol),
        (Curve2::Circle { .. }, Curve2::Line { .. }) => swap(line_circle(b, a, tol), a),
        (Curve2::Circle { .. }, Curve2::Circle { .. }) => circle_circle(a, b, tol),
        _ => sampled(a, b, tol),
    }
}

fn swap(hits: Vec<Hit>, a: &ProfileSegment) -> Vec<Hit> {
    hits.into_iter()
        .map(|h| Hit {
            ta: h.tb,
            tb: h.ta,
            p: a.curve.point(h.tb),
            overlap: h.overlap,
        })
        .collect()
}

fn in_range(t: f64, r: Interval, slack: f64) -> bool {
    t >= r.lo - slack && t <= r.hi + slack
}

fn line_parts(s: &ProfileSegment) -> (DVec2, DVec2) {
    match s.curve {
        Curve2::Line { origin, dir } => (origin, dir),
        _ => unreachable!("line_parts on a line"),
    }
}

fn circle_parts(s: &ProfileSegment) -> (DVec2, DVec2, DVec2, f64) {
    match s.curve {
        Curve2::Circle {
            center,
            x,
            y,
            radius,
        } => (center, x, y, radius),
        _ => unreachable!("circle_parts on a circle"),
    }
}

/// The parameter of the point `p` projected on the line `o + t d`.
fn line_param(o: DVec2, d: DVec2, p: DVec2) -> f64 {
    (p - o).dot(d) / d.length_squared()
}

fn line_line(a: &ProfileSegment, b: &ProfileSegment, tol: f64) -> Vec<Hit> {
    let (p, d) = line_parts(a);
    let (q, e) = line_parts(b);
    let (sa, sb) = (tol / d.length(), tol / e.length());
    let dist_to_a = |x: DVec2| cross(x - p, d).abs() / d.length();
    let (b0, b1) = (b.curve.point(b.range.lo), b.curve.point(b.range.hi));
    if dist_to_a(b0) <= tol && dist_to_a(b1) <= tol {
        // Collinear: overlap of the parameter intervals, in a's parameter.
        let (u0, u1) = (line_param(p, d, b0), line_param(p, d, b1));
        let lo = a.range.lo.max(u0.min(u1));
        let hi = a.range.hi.min(u0.max(u1));
        if hi < lo - sa {
            return Vec::new();
        }
        let overlap = (hi - lo) * d.length() > tol;
        let ta = 0.5 * (lo + hi);
        let pt = a.curve.point(ta);
        return vec![Hit {
            ta,
            tb: line_param(q, e, pt),
            p: pt,
            overlap,
        }];
    }
    let den = cross(d, e);
    if den == 0.0 {
        return Vec::new();
    }
    let w = q - p;
    let s = cross(w, e) / den;
    let t = cross(w, d) / den;
    if in_range(s, a.range, sa) && in_range(t, b.range, sb) {
        vec![Hit {
            ta: s,
            tb: t,
            p: a.curve.point(s),
            overlap: false,
        }]
    } else {
        Vec::new()
    }
}

fn line_circle(a: &ProfileSegment, b: &ProfileSegment, tol: f64) -> Vec<Hit> {
    let (p, d) = line_parts(a);
    let (c, x, y, r) = circle_parts(b);
    let w = p - c;
    let dd = d.length_squared();
    let h = cross(w, d).abs() / dd.sqrt();
    let foot = -w.dot(d) / dd;
    let roots: Vec<f64> = if h > r + tol {
        Vec::new()
    } else if h >= r - tol {
        vec![foot]
    } else {
        let half = (r * r - h * h).sqrt() / dd.sqrt();
        vec![foot - half, foot + half]
    };
    let sa = tol / dd.sqrt();
    roots
        .into_iter()
        .filter(|&s| in_range(s, a.range, sa))
        .filter_map(|s| {
            let pt = a.curve.point(s);
            let t = circle_param_in(c, x, y, pt, b.range, tol / r)?;
            Some(Hit {
                ta: s,
                tb: t,
                p: pt,
                overlap: false,
            })
        })
        .collect()
}

/// Measure of the overlap of `[a0, a1]` with `[b0, b1]` taken modulo 2 pi, and a parameter
/// (in a's range) in the middle of the first overlapping piece.
fn periodic_overlap(a: Interval, b: Interval) -> (f64, Option<f64>) {
    let tau = std::f64::consts::TAU;
    let mut total = 0.0;
    let mut mid = None;
    for k in -3..=3 {
        let off = k as f64 * tau;
        let lo = a.lo.max(b.lo + off);
        let hi = a.hi.min(b.hi + off);
        if hi > lo {
            total += hi - lo;
            mid.get_or_insert(0.5 * (lo + hi));
        }
    }
    (total, mid)
}

fn circle_circle(a: &ProfileSegment, b: &ProfileSegment, tol: f64) -> Vec<Hit> {
    let (c1, x1, y1, r1) = circle_parts(a);
    let (c2, x2, y2, r2) = circle_parts(b);
    let dv = c2 - c1;
    let dd = dv.length();
    let mut hits = Vec::new();
    let push = |pt: DVec2, hits: &mut Vec<Hit>, overlap: bool| {
        if let (Some(ta), Some(tb)) = (
            circle_param_in(c1, x1, y1, pt, a.range, tol / r1),
            circle_param_in(c2, x2, y2, pt, b.range, tol / r2),
        ) {
            hits.push(Hit {
                ta,
                tb,
                p: a.curve.point(ta),
                overlap,
            });
        }
    };
    if dd <= tol && (r1 - r2).abs() <= tol {
        // Co-circular: b's range expressed in a's parameter.
        let b0 = b.curve.point(b.range.lo);
        let th0 = {
            let q = b0 - c1;
            q.dot(y1).atan2(q.dot(x1))
        };
        let same = cross(x1, y1) * cross(x2, y2) > 0.0;
        let lb = b.range.len();
        let bi = if same {
            Interval::new(th0, th0 + lb)
        } else {
            Interval::new(th0 - lb, th0)
        };
        let (meas, mid) = periodic_overlap(a.range, bi);
        if meas * r1 > tol {
            if let Some(ta) = mid {
                push(a.curve.point(ta), &mut hits, true);
            }
            return hits;
        }
        for pt in [
            b0,
            b.curve.point(b.range.hi),
            a.curve.point(a.range.lo),
            a.curve.point(a.range.hi),
        ] {
            push(pt, &mut hits, false);
        }
        return hits;
    }
    if dd <= tol || dd > r1 + r2 + tol || dd < (r1 - r2).abs() - tol {
        return hits;
    }
    let u = dv / dd;
    let n = u.perp();
    let along = (dd * dd + r1 * r1 - r2 * r2) / (2.0 * dd);
    if (dd - (r1 + r2)).abs() <= tol || (dd - (r1 - r2).abs()).abs() <= tol {
        push(c1 + u * along.clamp(-r1, r1), &mut hits, false);
    } else {
        let h = (r1 * r1 - along * along).max(0.0).sqrt();
        push(c1 + u * along + n * h, &mut hits, false);
        push(c1 + u * along - n * h, &mut hits, false);
    }
    hits
}

/// Sample parameters of a segment for the robust intersection.
fn sample_params(s: &ProfileSegment) -> Vec<f64> {
    let r = s.range;
    let mut out = Vec::new();
    match &s.curve {
        Curve2::Line { .. } => out.extend([r.lo, r.hi]),
        Curve2::Circle { .. } | Curve2::Ellipse { .. } => {
            let n = ((r.len() / std::f64::consts::TAU) * CONIC_SAMPLES)
                .ceil()
                .max(8.0) as usize;
            out.extend((0..=n).map(|i| r.lerp(i as f64 / n as f64)));
        }
        Curve2::Nurbs(nc) => {
            let b = spans(&nc.knots, r);
            for w in b.windows(2) {
                let iv = Interval::new(w[0], w[1]);
                out.extend((0..SPAN_SAMPLES).map(|i| iv.lerp(i as f64 / SPAN_SAMPLES as f64)));
            }
            out.push(r.hi);
        }
    }
    out
}

/// A polyline approximation: parameters, points and, per edge, a bound on the distance of the
/// curve from the chord (twice the midpoint deviation, which bounds it for arcs that do not
/// turn by more than a quarter turn per edge).
struct Poly {
    t: Vec<f64>,
    p: Vec<DVec2>,
    dev: Vec<f64>,
}

fn polyline(s: &ProfileSegment) -> Poly {
    let t = sample_params(s);
    let p: Vec<DVec2> = t.iter().map(|&u| s.curve.point(u)).collect();
    let dev = (0..t.len() - 1)
        .map(|i| {
            let m = s.curve.point(0.5 * (t[i] + t[i + 1]));
            2.0 * m.distance(0.5 * (p[i] + p[i + 1]))
        })
        .collect();
    Poly { t, p, dev }
}

/// Closest points of two 2D segments `[p0, p1]`, `[q0, q1]`: `(s, t, distance)` with `s, t`
/// in `[0, 1]`.
fn seg_seg(p0: DVec2, p1: DVec2, q0: DVec2, q1: DVec2) -> (f64, f64, f64) {
    let d1 = p1 - p0;
    let d2 = q1 - q0;
    let den = cross(d1, d2);
    if den != 0.0 {
        let w = q0 - p0;
        let s = cross(w, d2) / den;
        let t = cross(w, d1) / den;
        if (0.0..=1.0).contains(&s) && (0.0..=1.0).contains(&t) {
            return (s, t, 0.0);
        }
    }
    let clamp01 = |x: f64| x.clamp(0.0, 1.0);
    let proj = |a: DVec2, o: DVec2, d: DVec2| {
        if d.length_squared() > 0.0 {
            clamp01((a - o).dot(d) / d.length_squared())
        } else {
            0.0
        }
    };
    let cands = [
        (0.0, proj(p0, q0, d2)),
        (1.0, proj(p1, q0, d2)),
        (proj(q0, p0, d1), 0.0),
        (proj(q1, p0, d1), 1.0),
    ];
    let mut best = (0.0, 0.0, f64::INFINITY);
    for (s, t) in cands {
        let dist = (p0 + d1 * s).distance(q0 + d2 * t);
        if dist < best.2 {
            best = (s, t, dist);
        }
    }
    best
}

/// Damped Gauss-Newton on `A(s) - B(t) = 0` from `(s, t)`, clamped to the ranges.
fn refine(a: &ProfileSegment, b: &ProfileSegment, mut s: f64, mut t: f64) -> (f64, f64, f64) {
    for _ in 0..REFINE_ITERS {
        let da = a.curve.derivs(s);
        let db = b.curve.derivs(t);
        let f = da.p - db.p;
        // J = [A'(s), -B'(t)]; solve (J^T J + mu I) x = -J^T f.
        let (ja, jb) = (da.d1, -db.d1);
        let (g11, g12, g22) = (ja.dot(ja), ja.dot(jb), jb.dot(jb));
        let mu = 1e-12 * (g11 + g22);
        let (r1, r2) = (-ja.dot(f), -jb.dot(f));
        let det = (g11 + mu) * (g22 + mu) - g12 * g12;
        if det == 0.0 || !det.is_finite() {
            break;
        }
        let ds = (r1 * (g22 + mu) - g12 * r2) / det;
        let dt = ((g11 + mu) * r2 - g12 * r1) / det;
        let ns = a.range.clamp(s + ds);
        let nt = b.range.clamp(t + dt);
        let moved = (ns - s).abs() + (nt - t).abs();
        s = ns;
        t = nt;
        if moved <= 1e-16 * (1.0 + s.abs() + t.abs()) {
            break;
        }
    }
    (s, t, a.curve.point(s).distance(b.curve.point(t)))
}

fn sampled(a: &ProfileSegment, b: &ProfileSegment, tol: f64) -> Vec<Hit> {
    let pa = polyline(a);
    let pb = polyline(b);
    let mut hits: Vec<Hit> = Vec::new();
    // Scale for deduplication: distinct hits closer than this are the same contact.
    let merge = tol.max(1e-9 * (length(a) + length(b)));
    for i in 0..pa.p.len() - 1 {
        for j in 0..pb.p.len() - 1 {
            let reach = pa.dev[i] + pb.dev[j] + tol;
            // Cheap box rejection before the exact segment distance.
            let (amin, amax) = (pa.p[i].min(pa.p[i + 1]), pa.p[i].max(pa.p[i + 1]));
            let (bmin, bmax) = (pb.p[j].min(pb.p[j + 1]), pb.p[j].max(pb.p[j + 1]));
            if (amin - bmax).max_element() > reach || (bmin - amax).max_element() > reach {
                continue;
            }
            let (s, t, dist) = seg_seg(pa.p[i], pa.p[i + 1], pb.p[j], pb.p[j + 1]);
            if dist > reach {
                continue;
            }
            let s0 = pa.t[i] + s * (pa.t[i + 1] - pa.t[i]);
            let t0 = pb.t[j] + t * (pb.t[j + 1] - pb.t[j]);
            let (s1, t1, d) = refine(a, b, s0, t0);
            if d <= tol {
                let p = a.curve.point(s1);
                if hits.iter().all(|h| h.p.distance(p) > merge) {
                    hits.push(Hit {
                        ta: s1,
                        tb: t1,
                        p,
                        overlap: false,
                    });
                }
            }
        }
    }
    hits
}

#[cfg(test)]
mod tests {
    use super::*;

    fn seg(curve: Curve2, lo: f64, hi: f64) -> ProfileSegment {
        ProfileSegment {
            source: "s".into(),
            curve,
            range: Interval::new(lo, hi),
        }
    }
    fn line(a: DVec2, b: DVec2) -> ProfileSegment {
        seg(Curve2::line(a, b - a), 0.0, 1.0)
    }
    const TOL: f64 = 1e-7;

    #[test]
    fn crossing_lines_meet_at_the_solved_point() {
        let h = intersect(
            &line(DVec2::new(0.0, 0.0), DVec2::new(2.0, 2.0)),
            &line(DVec2::new(0.0, 2.0), DVec2::new(2.0, 0.0)),
            TOL,
        );
        assert_eq!(h.len(), 1);
        assert!(h[0].p.distance(DVec2::new(1.0, 1.0)) < 1e-14);
    }

    #[test]
    fn collinear_overlap_is_flagged() {
        let h = intersect(
            &line(DVec2::ZERO, DVec2::new(2.0, 0.0)),
            &line(DVec2::new(3.0, 0.0), DVec2::new(1.0, 0.0)),
            TOL,
        );
        assert_eq!(h.len(), 1);
        assert!(h[0].overlap);
        assert!((h[0].p.x - 1.5).abs() < 1e-14);
    }

    #[test]
    fn line_through_circle_two_points() {
        let c = seg(
            Curve2::circle_ccw(DVec2::ZERO, 1.0),
            0.0,
            std::f64::consts::TAU,
        );
        let h = intersect(&line(DVec2::new(-2.0, 0.5), DVec2::new(2.0, 0.5)), &c, TOL);
        assert_eq!(h.len(), 2);
        for x in h {
            assert!((x.p.length() - 1.0).abs() < 1e-14 && (x.p.y - 0.5).abs() < 1e-14);
            assert!(c.curve.point(x.tb).distance(x.p) < 1e-12);
        }
    }

    #[test]
    fn circles_and_sampled_ellipse_agree_with_closed_form() {
        // Circle (r = 2 at origin) and circle (r = 2 at (2, 0)) meet at (1, ±sqrt 3).
        let a = seg(
            Curve2::circle_ccw(DVec2::ZERO, 2.0),
            0.0,
            std::f64::consts::TAU,
        );
        let b = seg(
            Curve2::circle_ccw(DVec2::new(2.0, 0.0), 2.0),
            0.0,
            std::f64::consts::TAU,
        );
        let h = intersect(&a, &b, TOL);
        assert_eq!(h.len(), 2);
        for x in &h {
            assert!((x.p.x - 1.0).abs() < 1e-13 && (x.p.y.abs() - 3f64.sqrt()).abs() < 1e-13);
        }
        // The same second circle written as an ellipse with equal radii goes the sampled way.
        let e = seg(
            Curve2::Ellipse {
                center: DVec2::new(2.0, 0.0),
                x: DVec2::X,
                y: DVec2::Y,
                major: 2.0,
                minor: 2.0,
            },
            0.0,
            std::f64::consts::TAU,
        );
        let hs = intersect(&a, &e, TOL);
        assert_eq!(hs.len(), 2, "{hs:?}");
        for x in &hs {
            assert!((x.p.x - 1.0).abs() < 1e-9 && (x.p.y.abs() - 3f64.sqrt()).abs() < 1e-9);
        }
    }

    #[test]
    fn tangent_ellipse_touch_is_found() {
        // Ellipse x^2/9 + y^2 = 1 touches the line y = 1 at (0, 1).
        let e = seg(
            Curve2::Ellipse {
                center: DVec2::ZERO,
                x: DVec2::X,
                y: DVec2::Y,
                major: 3.0,
                minor: 1.0,
            },
            0.0,
            std::f64::consts::TAU,
        );
        let h = intersect(&e, &line(DVec2::new(-4.0, 1.0), DVec2::new(4.0, 1.0)), TOL);
        assert!(!h.is_empty());
        assert!(h.iter().all(|x| x.p.distance(DVec2::new(0.0, 1.0)) < 1e-3));
    }
}
