//! Discretising every edge once, before any face is meshed.
//!
//! Both faces of an edge take its points from here (mapped through their own pcurves), so the
//! two sides of every edge agree point for point and the mesh is watertight by construction.
//! Refinement never splits these segments, so each must already meet the chord and angle
//! tolerances against the exact 3D curve.

use glam::DVec3;

use super::error::TessError;
use super::options::TessOptions;
use crate::geom::{Curve, Interval};
use crate::Body;

/// Initial number of spans of the adaptive subdivision (ellipses, NURBS), so a curve that
/// wiggles between the ends of its range is sampled before the tolerance tests run.
const INITIAL_SPANS: usize = 8;
/// Bisection depth limit of the adaptive subdivision: 2^24 spans per initial span is far past
/// any real tolerance, so reaching it means the curve is not smooth there.
const MAX_DEPTH: u32 = 24;
/// Fractions of a span where the adaptive test samples the curve.
const SAMPLES: [f64; 3] = [0.25, 0.5, 0.75];
/// Slack when rounding a segment count up, so an exact multiple does not gain a segment by
/// rounding noise.
const COUNT_SLACK: f64 = 1e-9;
/// Minimum segments of a closed edge (start vertex == end vertex): fewer cannot bound a face.
const MIN_CLOSED_SEGMENTS: usize = 3;

/// The polyline of one non-degenerate edge: increasing parameters over the edge's range and
/// the global mesh index of the point at each (the end vertices at both ends).
#[derive(Clone, Debug, PartialEq)]
pub struct EdgePolyline {
    pub params: Vec<f64>,
    pub ids: Vec<u32>,
}

/// Discretises every non-degenerate edge of `body`, appending interior edge points to
/// `positions` (which already holds the body's vertices). Degenerate edges get `None`: they
/// have one 3D point and are sampled by the face that uses them.
///
/// # Errors
/// [`TessError::BadEdge`] for an edge without a curve or with an unusable range.
pub fn discretize_edges(
    body: &Body,
    opts: &TessOptions,
    positions: &mut Vec<DVec3>,
) -> Result<Vec<Option<EdgePolyline>>, TessError> {
    let mut out = Vec::with_capacity(body.edge_count());
    for e in body.topo.edge_ids() {
        let et = body.topo.edge(e);
        if et.degenerate {
            out.push(None);
            continue;
        }
        let eg = body.edge_geom(e);
        let name = || {
            body.names
                .edges
                .get(e.index())
                .map(|n| n.to_string())
                .unwrap_or_else(|| format!("#{}", e.index()))
        };
        let curve = eg.curve.as_ref().ok_or_else(|| TessError::BadEdge {
            edge: name(),
            reason: "no 3D curve on a non-degenerate edge".into(),
        })?;
        let r = eg.range;
        if !(r.is_finite() && r.hi > r.lo) {
            return Err(TessError::BadEdge {
                edge: name(),
                reason: format!(
                    "parameter range {}..{} is not finite and increasing",
                    r.lo, r.hi
                ),
            });
        }
        let params = curve_params(curve, r, et.start == et.end, opts);
        let mut ids = Vec::with_capacity(params.len());
        ids.push(et.start.index() as u32);
        for &t in &params[1..params.len() - 1] {
            let p = curve.point(t);
            if !p.is_finite() {
                return Err(TessError::BadEdge {
                    edge: name(),
                    reason: format!("curve is not finite at t = {t}"),
                });
            }
            ids.push(positions.len() as u32);
            positions.push(p);
        }
        ids.push(et.end.index() as u32);
        out.push(Some(EdgePolyline { params, ids }));
    }
    Ok(out)
}

/// The parameters (increasing, both ends included) of the polyline of `curve` over `range`.
/// `closed` edges (one vertex at both ends) get at least [`MIN_CLOSED_SEGMENTS`] segments.
pub fn curve_params(curve: &Curve, range: Interval, closed: bool, opts: &TessOptions) -> Vec<f64> {
    let min_n = if closed { MIN_CLOSED_SEGMENTS } else { 1 };
    match curve {
        Curve::Line(l) => {
            let len = l.dir.length() * range.len();
            uniform(
                range,
                count(len, opts.max_edge_len.unwrap_or(f64::INFINITY)).max(min_n),
            )
        }
        Curve::Circle(c) => {
            let len = c.radius * range.len();
            uniform(range, count(len, opts.arc_step(1.0 / c.radius)).max(min_n))
        }
        _ => {
            let mut out = vec![range.lo];
            let n0 = INITIAL_SPANS.max(min_n);
            for k in 0..n0 {
                let a = range.lerp(k as f64 / n0 as f64);
                let b = if k + 1 == n0 {
                    range.hi
                } else {
                    range.lerp((k + 1) as f64 / n0 as f64)
                };
                subdivide(curve, a, b, 0, opts, &mut out);
            }
            out
        }
    }
}

/// The number of equal steps of at most `step` that cover `len` (at least one).
fn count(len: f64, step: f64) -> usize {
    if !(step.is_finite() && step > 0.0) {
        return 1;
    }
    ((len / step - COUNT_SLACK).ceil().max(1.0)) as usize
}

fn uniform(range: Interval, n: usize) -> Vec<f64> {
    (0..=n)
        .map(|k| {
            if k == n {
                range.hi
            } else {
                range.lerp(k as f64 / n as f64)
            }
        })
        .collect()
}

/// Appends the accepted parameters of `[a, b]` (excluding `a`, including `b`) to `out`.
fn subdivide(curve: &Curve, a: f64, b: f64, depth: u32, opts: &TessOptions, out: &mut Vec<f64>) {
    if depth >= MAX_DEPTH || span_ok(curve, a, b, opts) {
        out.push(b);
        return;
    }
    let m = 0.5 * (a + b);
    subdivide(curve, a, m, depth + 1, opts, out);
    subdivide(curve, m, b, depth + 1, opts, out);
}

/// Whether the chord from `a` to `b` stays within the tolerances of the curve between them.
fn span_ok(curve: &Curve, a: f64, b: f64, opts: &TessOptions) -> bool {
    let pa = curve.point(a);
    let pb = curve.point(b);
    if let Some(l) = opts.max_edge_len {
        if pa.distance(pb) > l {
            return false;
        }
    }
    for s in SAMPLES {
        let q = curve.point(a + s * (b - a));
        if point_segment_distance(q, pa, pb) > opts.chord_tol {
            return false;
        }
    }
    // Total turning of the tangent, summed over the sample points.
    let mut turning = 0.0;
    let mut prev = curve.tangent(a);
    for s in SAMPLES.iter().copied().chain([1.0]) {
        let t = curve.tangent(a + s * (b - a));
        turning += angle_between(prev, t);
        prev = t;
    }
    turning <= opts.angle_tol
}

/// The angle between two unit (or zero) vectors; zero if either is zero.
pub(crate) fn angle_between(a: DVec3, b: DVec3) -> f64 {
    if a == DVec3::ZERO || b == DVec3::ZERO {
        return 0.0;
    }
    // atan2 of |a x b| and a . b is accurate for small and large angles alike.
    a.cross(b).length().atan2(a.dot(b))
}

/// Distance from `q` to the segment `[a, b]`.
pub(crate) fn point_segment_distance(q: DVec3, a: DVec3, b: DVec3) -> f64 {
    let d = b - a;
    let l2 = d.length_squared();
    let s = if l2 > 0.0 {
        ((q - a).dot(d) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    q.distance(a + s * d)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::{Circle, Ellipse, Line};
    use crate::math::Frame;
    use std::f64::consts::TAU;

    #[test]
    fn circle_segments_meet_both_tolerances() {
        let o = TessOptions::default();
        let c = Curve::Circle(Circle {
            frame: Frame::WORLD,
            radius: 4.0,
        });
        let ts = curve_params(&c, Interval::new(0.0, TAU), true, &o);
        let n = ts.len() - 1;
        // Independent truth: sagitta r (1 - cos(pi / n)) <= tol, and n - 1 segments would not be.
        let sag = |n: f64| 4.0 * (1.0 - (std::f64::consts::PI / n).cos());
        assert!(
            sag(n as f64) <= 0.01 && sag(n as f64 - 1.0) > 0.01,
            "n = {n}"
        );
        assert!(TAU / n as f64 <= o.angle_tol);
        assert_eq!((ts[0], ts[n]), (0.0, TAU));
    }

    #[test]
    fn lines_keep_their_ends_unless_bounded() {
        let l = Curve::Line(Line {
            origin: DVec3::ZERO,
            dir: DVec3::X,
        });
        let r = Interval::new(0.0, 10.0);
        assert_eq!(
            curve_params(&l, r, false, &TessOptions::default()),
            vec![0.0, 10.0]
        );
        let o = TessOptions {
            max_edge_len: Some(3.0),
            ..Default::default()
        };
        assert_eq!(curve_params(&l, r, false, &o).len(), 5);
    }

    #[test]
    fn ellipse_adaptive_meets_chord_tolerance_everywhere() {
        let o = TessOptions::with_chord_tol(0.001);
        let e = Curve::Ellipse(Ellipse {
            frame: Frame::WORLD,
            major: 10.0,
            minor: 2.0,
        });
        let ts = curve_params(&e, Interval::new(0.0, TAU), true, &o);
        for w in ts.windows(2) {
            let (pa, pb) = (e.point(w[0]), e.point(w[1]));
            for k in 1..20 {
                let q = e.point(w[0] + (w[1] - w[0]) * k as f64 / 20.0);
                assert!(point_segment_distance(q, pa, pb) <= 0.001 * 1.05);
            }
        }
        // The flat sides need fewer points than the tight ends: spans are not uniform.
        let spans: Vec<f64> = ts.windows(2).map(|w| w[1] - w[0]).collect();
        let (mn, mx) = spans
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(a, b), &s| (a.min(s), b.max(s)));
        assert!(mx > 1.9 * mn);
    }
}
