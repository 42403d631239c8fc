//! Loops do not cross themselves or each other in `(u, v)`. Each loop is sampled into a closed
//! polyline (a line pcurve is one segment, a conic one segment per [`ARC_STEP`] of its angle,
//! a NURBS pcurve [`NURBS_SEGMENTS`] segments) and every pair of non-adjacent segments of the
//! face's loops is tested for a proper crossing (each segment's ends strictly on both sides of
//! the other, beyond a relative epsilon). Touching and collinear overlaps are not reported:
//! sampling cannot tell them from tangent contact between the true curves.

use glam::DVec2;

use super::{Ctx, Entity, Finding, FindingKind, Severity};
use crate::geom::Curve2;
use crate::topo::{FaceId, LoopId};

/// Angle per polyline segment on conic pcurves (rad): the chord sagitta is below 0.2 % of the
/// radius, far smaller than any gap between distinct boundary curves of a valid face.
pub const ARC_STEP: f64 = std::f64::consts::PI / 16.0;
/// Segments per NURBS pcurve.
pub const NURBS_SEGMENTS: usize = 32;

/// A crossing in `(u, v)`.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub enum SelfIntersectionFinding {
    /// The loop crosses itself near `at`.
    WithinLoop { at: [f64; 2] },
    /// The loop crosses `other` (of the same face) near `at`.
    BetweenLoops { other: LoopId, at: [f64; 2] },
}

/// The closed polyline of a loop, in traversal order (last point = first point).
fn polyline(ctx: &Ctx, l: LoopId) -> Vec<DVec2> {
    let b = ctx.body;
    let mut pts = Vec::new();
    for &c in &b.topo.lp(l).coedges {
        let ce = b.topo.coedge(c);
        let r = b.edge_geom(ce.edge).range;
        let pc = b.pcurve(c);
        let n = match pc {
            Curve2::Line { .. } => 1,
            Curve2::Circle { .. } | Curve2::Ellipse { .. } => {
                ((r.len() / ARC_STEP).ceil() as usize).clamp(2, 4096)
            }
            Curve2::Nurbs(_) => NURBS_SEGMENTS,
        };
        for k in 0..n {
            let s = k as f64 / n as f64;
            let t = if ce.reversed {
                r.lerp(1.0 - s)
            } else {
                r.lerp(s)
            };
            pts.push(pc.point(t));
        }
    }
    if let Some(&p) = pts.first() {
        pts.push(p);
    }
    pts
}

fn cross(o: DVec2, a: DVec2, b: DVec2) -> f64 {
    (a - o).perp_dot(b - o)
}

/// Whether segments `pq` and `rs` cross properly (beyond `eps` in the orientation tests).
fn crosses(p: DVec2, q: DVec2, r: DVec2, s: DVec2, eps: f64) -> Option<DVec2> {
    let d1 = cross(r, s, p);
    let d2 = cross(r, s, q);
    let d3 = cross(p, q, r);
    let d4 = cross(p, q, s);
    let strictly = |a: f64, b: f64| (a > eps && b < -eps) || (a < -eps && b > eps);
    if strictly(d1, d2) && strictly(d3, d4) {
        let t = d1 / (d1 - d2);
        Some(p + (q - p) * t)
    } else {
        None
    }
}

fn check_face(ctx: &Ctx, f: FaceId, out: &mut Vec<Finding>) {
    let loops = &ctx.body.topo.face(f).loops;
    let polys: Vec<Vec<DVec2>> = loops.iter().map(|&l| polyline(ctx, l)).collect();
    let ext = polys
        .iter()
        .flatten()
        .fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(*p), hi.max(*p))
        });
    let size = (ext.1 - ext.0).max_element().max(1e-300);
    let eps = 1e-10 * size * size;
    // Sweep over segments sorted by their smallest u: only segments whose u ranges overlap
    // are tested, so large faces (many holes) stay near n log n.
    struct Seg {
        lp: usize,
        k: usize,
        a: DVec2,
        b: DVec2,
        lo: f64,
        hi: f64,
    }
    let mut segs: Vec<Seg> = Vec::new();
    for (lp, pl) in polys.iter().enumerate() {
        for k in 0..pl.len().saturating_sub(1) {
            let (a, b) = (pl[k], pl[k + 1]);
            segs.push(Seg {
                lp,
                k,
                a,
                b,
                lo: a.x.min(b.x),
                hi: a.x.max(b.x),
            });
        }
    }
    segs.sort_by(|x, y| x.lo.total_cmp(&y.lo));
    let seg_count: Vec<usize> = polys.iter().map(|p| p.len().saturating_sub(1)).collect();
    let adjacent = |x: &Seg, y: &Seg| {
        if x.lp != y.lp {
            return false;
        }
        let n = seg_count[x.lp];
        let d = x.k.abs_diff(y.k);
        d <= 1 || d == n - 1
    };
    // The first crossing per (loop, loop) pair, keyed in order for a deterministic report.
    let mut found: std::collections::BTreeMap<(usize, usize), DVec2> = Default::default();
    for (i, x) in segs.iter().enumerate() {
        for y in &segs[i + 1..] {
            if y.lo > x.hi {
                break;
            }
            if adjacent(x, y) {
                continue;
            }
            let key = (x.lp.min(y.lp), x.lp.max(y.lp));
            if found.contains_key(&key) {
                continue;
            }
            if let Some(at) = crosses(x.a, x.b, y.a, y.b, eps) {
                found.insert(key, at);
            }
        }
    }
    for ((i, j), at) in found {
        let kind = if i == j {
            SelfIntersectionFinding::WithinLoop { at: at.to_array() }
        } else {
            SelfIntersectionFinding::BetweenLoops {
                other: loops[j],
                at: at.to_array(),
            }
        };
        let msg = if i == j {
            format!("loop crosses itself near ({}, {})", at.x, at.y)
        } else {
            format!(
                "loop crosses {} near ({}, {})",
                ctx.name(Entity::Loop(loops[j])),
                at.x,
                at.y
            )
        };
        out.push(ctx.finding(
            FindingKind::SelfIntersection(kind),
            Severity::Error,
            Entity::Loop(loops[i]),
            msg,
        ));
    }
}

pub fn check(ctx: &Ctx, out: &mut Vec<Finding>) {
    for f in ctx.body.topo.face_ids() {
        check_face(ctx, f, out);
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_bodies::{cube, cylinder, run};
    use super::*;

    #[test]
    fn primitive_loops_are_simple() {
        assert!(run(&cube(), check).is_empty());
        assert!(run(&cylinder(), check).is_empty());
    }

    #[test]
    fn bow_tie_is_found() {
        // zmin runs (0,0) -> (2,0) -> (2,1) -> (0,1) in its (u, v). Move the second coedge's
        // pcurve up by 3: the sampled loop becomes (0,0) -> (2,3) -> (2,1) -> (0,1), whose first
        // segment crosses the third at (2/3, 1).
        let mut b = cube();
        let lp = b.topo.loops[4].coedges.clone();
        b.pcurves[lp[1].index()] = b.pcurves[lp[1].index()].translated(DVec2::new(0.0, 3.0));
        let f = run(&b, check);
        assert_eq!(f.len(), 1, "{f:?}");
        let FindingKind::SelfIntersection(SelfIntersectionFinding::WithinLoop { at }) = f[0].kind
        else {
            panic!()
        };
        assert!(
            (at[0] - 2.0 / 3.0).abs() < 1e-12 && (at[1] - 1.0).abs() < 1e-12,
            "{at:?}"
        );
    }

    #[test]
    fn hole_crossing_the_outer_loop_is_found() {
        // Give the cylinder's top face a hole: a copy of its circle moved by half a radius,
        // traversed clockwise. The two circles cross.
        let mut b = cylinder();
        let top = FaceId::new(2);
        let c0 = b.topo.lp(b.topo.face(top).loops[0]).coedges[0];
        let e = b.topo.coedge(c0).edge;
        let pc = b.pcurves[c0.index()].translated(DVec2::new(1.0, 0.0));
        let hole = b.add_loop(top, vec![(e, true, pc)]);
        let f = run(&b, check);
        assert_eq!(f.len(), 1, "{f:?}");
        assert!(
            matches!(f[0].kind, FindingKind::SelfIntersection(SelfIntersectionFinding::BetweenLoops { other, .. }) if other == hole)
        );
    }

    #[test]
    fn crossing_test_is_strict() {
        let p = |x, y| DVec2::new(x, y);
        assert!(crosses(p(0., 0.), p(2., 2.), p(0., 2.), p(2., 0.), 1e-12).is_some());
        // Touching at an end point is not a crossing.
        assert!(crosses(p(0., 0.), p(1., 1.), p(1., 1.), p(2., 0.), 1e-12).is_none());
        assert!(crosses(p(0., 0.), p(1., 0.), p(2., 0.), p(3., 0.), 1e-12).is_none());
    }
}
