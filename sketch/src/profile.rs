//! Profiles: the solved sketch's closed loops as regions with holes, oriented outward (outer
//! loops counter-clockwise, holes clockwise), each edge a kernel 2D curve with an explicit
//! parameter range.
//!
//! Only non-construction, non-external curves take part. Open curves (lines, arcs, elliptic
//! arcs, B-splines) are joined end to end (ends within the join tolerance); a closed curve
//! (circle, ellipse) is a loop by itself. An end met by one curve is an open profile, by three
//! or more a branching; both are errors naming the entities. Curves that cross are a
//! self-intersection error naming the pair (tested on fine polylines: chord angle
//! [`FLATTEN_STEP`]; touching without crossing is not detected).
//!
//! Edge curve conventions (the extrude/revolve adapter maps them to 3D unchanged): each
//! [`ProfileEdge`] runs in the loop's direction as its parameter increases over `range`.
//! Lines are `origin + t dir` with `dir` unit and `range = [0, length]`; arcs and circles are
//! `Curve2::Circle` with `x` at the edge's start and `y` its counter-clockwise (forward) or
//! clockwise (reversed) perpendicular, `range = [0, sweep]`; ellipses keep their axes
//! (`y` negated when reversed) with `range.lo` in `[0, 2 pi)`; B-splines are
//! `Curve2::Nurbs` (see [`crate::bspline::to_nurbs`]) on `[0, n - 1]`.

use std::f64::consts::{PI, TAU};

use kernel::geom::{Curve2, Interval, NurbsCurve2};
use kernel::math::DVec2;
use serde::Serialize;

use crate::bspline;
use crate::error::ProfileError;
use crate::spec::{EntitySpec, Geometry};

/// Angle step of the polylines used for crossing and containment tests (rad).
pub const FLATTEN_STEP: f64 = PI / 180.0;
/// Polyline segments per B-spline span.
const SPLINE_SEGMENTS: usize = 32;

/// One edge of a loop: the entity it comes from and its curve, running in loop direction.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ProfileEdge {
    pub entity: String,
    pub curve: Curve2,
    pub range: Interval,
    /// Whether the loop runs against the entity's own direction.
    pub reversed: bool,
}

/// A closed loop of edges.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ProfileLoop {
    pub edges: Vec<ProfileEdge>,
    /// Signed area (positive: counter-clockwise), mm^2.
    pub area: f64,
}

/// A region: one counter-clockwise outer loop and its clockwise holes.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Region {
    pub outer: ProfileLoop,
    pub holes: Vec<ProfileLoop>,
}

/// All regions of a sketch, in a deterministic order (by the first entity of the outer loop).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Profile {
    pub regions: Vec<Region>,
}

/// A loop as entity indices with a reversed flag, in traversal order.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct LoopRef {
    pub edges: Vec<(usize, bool)>,
}

fn v(p: [f64; 2]) -> DVec2 {
    DVec2::new(p[0], p[1])
}

fn rot(a: f64) -> DVec2 {
    DVec2::new(a.cos(), a.sin())
}

fn cross(a: DVec2, b: DVec2) -> f64 {
    a.x * b.y - a.y * b.x
}

/// Point on an ellipse at eccentric parameter `t`.
fn ellipse_point(c: DVec2, a: f64, b: f64, r: f64, t: f64) -> DVec2 {
    let (u, w) = (rot(r), rot(r + PI / 2.0));
    c + u * (a * t.cos()) + w * (b * t.sin())
}

/// End points of an open profile curve; `None` for closed curves and points.
fn ends(g: &Geometry) -> Option<(DVec2, DVec2)> {
    match g {
        Geometry::Line { start, end } => Some((v(*start), v(*end))),
        Geometry::Arc {
            center,
            radius,
            start_angle,
            end_angle,
        } => {
            let c = v(*center);
            Some((
                c + rot(*start_angle) * *radius,
                c + rot(*end_angle) * *radius,
            ))
        }
        Geometry::EllipticArc {
            center,
            major,
            minor,
            rotation,
            start_param,
            end_param,
        } => {
            let c = v(*center);
            Some((
                ellipse_point(c, *major, *minor, *rotation, *start_param),
                ellipse_point(c, *major, *minor, *rotation, *end_param),
            ))
        }
        Geometry::Bspline { points } => Some((v(points[0]), v(*points.last()?))),
        _ => None,
    }
}

fn is_profile_curve(e: &EntitySpec) -> bool {
    !e.construction && !e.external && !matches!(e.geometry, Geometry::Point { .. })
}

/// Joins the profile curves into loops.
pub(crate) fn trace_loops(entities: &[EntitySpec], tol: f64) -> Result<Vec<LoopRef>, ProfileError> {
    let mut loops = Vec::new();
    let mut open: Vec<(usize, DVec2, DVec2)> = Vec::new();
    for (i, e) in entities
        .iter()
        .enumerate()
        .filter(|(_, e)| is_profile_curve(e))
    {
        match ends(&e.geometry) {
            Some((a, b)) => open.push((i, a, b)),
            None => loops.push(LoopRef {
                edges: vec![(i, false)],
            }),
        }
    }
    // Endpoint k = 2 * edge + (0 start, 1 end); cluster by distance (union-find).
    let pts: Vec<DVec2> = open.iter().flat_map(|(_, a, b)| [*a, *b]).collect();
    let mut parent: Vec<usize> = (0..pts.len()).collect();
    fn find(p: &mut [usize], mut i: usize) -> usize {
        while p[i] != i {
            p[i] = p[p[i]];
            i = p[i];
        }
        i
    }
    for i in 0..pts.len() {
        for j in i + 1..pts.len() {
            if pts[i].distance(pts[j]) <= tol {
                let (a, b) = (find(&mut parent, i), find(&mut parent, j));
                parent[a.max(b)] = a.min(b);
            }
        }
    }
    let root: Vec<usize> = (0..pts.len()).map(|i| find(&mut parent, i)).collect();
    let mut members: std::collections::BTreeMap<usize, Vec<usize>> =
        std::collections::BTreeMap::new();
    for (k, r) in root.iter().enumerate() {
        members.entry(*r).or_default().push(k);
    }
    let name = |k: usize| entities[open[k / 2].0].id.clone();
    let mut dangling = Vec::new();
    let mut branching = Vec::new();
    for m in members.values() {
        match m.len() {
            2 => {}
            1 => dangling.push(name(m[0])),
            _ => branching.extend(m.iter().map(|&k| name(k))),
        }
    }
    if !dangling.is_empty() {
        dangling.sort();
        dangling.dedup();
        return Err(ProfileError::Open { entities: dangling });
    }
    if !branching.is_empty() {
        branching.sort();
        branching.dedup();
        return Err(ProfileError::Branching {
            entities: branching,
        });
    }
    let partner = |k: usize| -> usize {
        let m = &members[&root[k]];
        if m[0] == k {
            m[1]
        } else {
            m[0]
        }
    };
    let mut used = vec![false; open.len()];
    for first in 0..open.len() {
        if used[first] {
            continue;
        }
        let mut l = LoopRef::default();
        let (mut edge, mut reversed) = (first, false);
        loop {
            used[edge] = true;
            l.edges.push((open[edge].0, reversed));
            let exit = 2 * edge + if reversed { 0 } else { 1 };
            let next = partner(exit);
            let (ne, nrev) = (next / 2, next % 2 == 1);
            if ne == first {
                break;
            }
            edge = ne;
            reversed = nrev;
        }
        loops.push(l);
    }
    Ok(loops)
}

/// `1/2 * integral of (x dy - y dx)` along one curve in its own direction.
fn edge_area(g: &Geometry) -> f64 {
    match g {
        Geometry::Point { .. } => 0.0,
        Geometry::Line { start, end } => 0.5 * cross(v(*start), v(*end)),
        Geometry::Circle { radius, .. } => PI * radius * radius,
        Geometry::Ellipse { major, minor, .. } => PI * major * minor,
        Geometry::Arc {
            center,
            radius,
            start_angle,
            end_angle,
        } => {
            let c = v(*center);
            let q = |t: f64| rot(t) * *radius;
            0.5 * (cross(c, q(*end_angle) - q(*start_angle))
                + radius * radius * (end_angle - start_angle))
        }
        Geometry::EllipticArc {
            center,
            major,
            minor,
            rotation,
            start_param,
            end_param,
        } => {
            let c = v(*center);
            let q = |t: f64| ellipse_point(DVec2::ZERO, *major, *minor, *rotation, t);
            0.5 * (cross(c, q(*end_param) - q(*start_param))
                + major * minor * (end_param - start_param))
        }
        Geometry::Bspline { points } => {
            let p: Vec<DVec2> = points.iter().map(|a| v(*a)).collect();
            // The integrand is a degree-5 polynomial per span: 3-point Gauss-Legendre is exact.
            let (x, w) = (
                [-(0.6f64).sqrt(), 0.0, (0.6f64).sqrt()],
                [5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0],
            );
            bspline::bezier_spans(&p)
                .iter()
                .map(|b| {
                    (0..3)
                        .map(|k| {
                            let (pt, d) = bspline::bezier_eval(b, 0.5 * (x[k] + 1.0));
                            0.5 * w[k] * 0.5 * cross(pt, d)
                        })
                        .sum::<f64>()
                })
                .sum()
        }
    }
}

/// Signed area of a loop (positive: counter-clockwise).
pub(crate) fn loop_area(entities: &[EntitySpec], l: &LoopRef) -> f64 {
    l.edges
        .iter()
        .map(|&(i, rev)| {
            if rev {
                -edge_area(&entities[i].geometry)
            } else {
                edge_area(&entities[i].geometry)
            }
        })
        .sum()
}

/// A polyline along a curve in its own direction.
pub(crate) fn flatten(g: &Geometry) -> Vec<DVec2> {
    let steps = |sweep: f64| ((sweep.abs() / FLATTEN_STEP).ceil() as usize).max(2);
    match g {
        Geometry::Point { at } => vec![v(*at)],
        Geometry::Line { start, end } => vec![v(*start), v(*end)],
        Geometry::Circle { center, radius } => {
            let n = steps(TAU);
            (0..=n)
                .map(|k| v(*center) + rot(TAU * k as f64 / n as f64) * *radius)
                .collect()
        }
        Geometry::Arc {
            center,
            radius,
            start_angle,
            end_angle,
        } => {
            let n = steps(end_angle - start_angle);
            (0..=n)
                .map(|k| {
                    v(*center)
                        + rot(start_angle + (end_angle - start_angle) * k as f64 / n as f64)
                            * *radius
                })
                .collect()
        }
        Geometry::Ellipse {
            center,
            major,
            minor,
            rotation,
        } => {
            let n = steps(TAU);
            (0..=n)
                .map(|k| {
                    ellipse_point(
                        v(*center),
                        *major,
                        *minor,
                        *rotation,
                        TAU * k as f64 / n as f64,
                    )
                })
                .collect()
        }
        Geometry::EllipticArc {
            center,
            major,
            minor,
            rotation,
            start_param,
            end_param,
        } => {
            let n = steps(end_param - start_param);
            (0..=n)
                .map(|k| {
                    ellipse_point(
                        v(*center),
                        *major,
                        *minor,
                        *rotation,
                        start_param + (end_param - start_param) * k as f64 / n as f64,
                    )
                })
                .collect()
        }
        Geometry::Bspline { points } => {
            let p: Vec<DVec2> = points.iter().map(|a| v(*a)).collect();
            let mut out = vec![p[0]];
            for b in bspline::bezier_spans(&p) {
                for k in 1..=SPLINE_SEGMENTS {
                    out.push(bspline::bezier_eval(&b, k as f64 / SPLINE_SEGMENTS as f64).0);
                }
            }
            out
        }
    }
}

/// Whether segments `ab` and `cd` meet (crossing, or touching at a point or along a part).
fn meets(a: DVec2, b: DVec2, c: DVec2, d: DVec2) -> bool {
    let o = |p: DVec2, q: DVec2, r: DVec2| cross(q - p, r - p);
    let (d1, d2, d3, d4) = (o(a, b, c), o(a, b, d), o(c, d, a), o(c, d, b));
    if d1 == 0.0 && d2 == 0.0 {
        // Collinear: overlap of the projections.
        let u = b - a;
        let (t0, t1) = ((c - a).dot(u), (d - a).dot(u));
        return t0.max(t1) >= 0.0 && t0.min(t1) <= u.dot(u);
    }
    d1 * d2 <= 0.0 && d3 * d4 <= 0.0
}

/// Segment pairs of two polylines that meet, ignoring the end segments at their shared
/// joints (ends within `tol`).
fn polylines_meet(pa: &[DVec2], pb: &[DVec2], closed_a: bool, closed_b: bool, tol: f64) -> bool {
    let (na, nb) = (pa.len() - 1, pb.len() - 1);
    let mut skip: Vec<(usize, usize)> = Vec::new();
    if !closed_a && !closed_b {
        for (ia, qa) in [(0, pa[0]), (na - 1, pa[na])] {
            for (ib, qb) in [(0, pb[0]), (nb - 1, pb[nb])] {
                if qa.distance(qb) <= tol {
                    skip.push((ia, ib));
                }
            }
        }
    }
    for i in 0..na {
        for j in 0..nb {
            if !skip.contains(&(i, j)) && meets(pa[i], pa[i + 1], pb[j], pb[j + 1]) {
                return true;
            }
        }
    }
    false
}

/// Whether `p` is inside the closed polygon `poly` (crossing number).
fn inside(p: DVec2, poly: &[DVec2]) -> bool {
    let mut c = false;
    for w in poly.windows(2) {
        let (a, b) = (w[0], w[1]);
        if (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y) {
            c = !c;
        }
    }
    c
}

/// The kernel curve of one edge, running in loop direction.
fn edge_curve(g: &Geometry, reversed: bool) -> (Curve2, Interval) {
    let norm_lo = |lo: f64, hi: f64| {
        let w = lo.rem_euclid(TAU);
        Interval::new(w, hi + (w - lo))
    };
    match g {
        Geometry::Line { start, end } => {
            let (a, b) = if reversed {
                (v(*end), v(*start))
            } else {
                (v(*start), v(*end))
            };
            let len = a.distance(b);
            (Curve2::line(a, (b - a) / len), Interval::new(0.0, len))
        }
        Geometry::Arc {
            center,
            radius,
            start_angle,
            end_angle,
        } => {
            let sweep = end_angle - start_angle;
            let (x, y) = if reversed {
                let x = rot(*end_angle);
                (x, DVec2::new(x.y, -x.x))
            } else {
                let x = rot(*start_angle);
                (x, DVec2::new(-x.y, x.x))
            };
            (
                Curve2::Circle {
                    center: v(*center),
                    x,
                    y,
                    radius: *radius,
                },
                Interval::new(0.0, sweep),
            )
        }
        Geometry::Circle { center, radius } => {
            let y = if reversed {
                DVec2::new(0.0, -1.0)
            } else {
                DVec2::Y
            };
            (
                Curve2::Circle {
                    center: v(*center),
                    x: DVec2::X,
                    y,
                    radius: *radius,
                },
                Interval::new(0.0, TAU),
            )
        }
        Geometry::Ellipse {
            center,
            major,
            minor,
            rotation,
        } => {
            let (x, y) = (rot(*rotation), rot(rotation + PI / 2.0));
            let y = if reversed { -y } else { y };
            (
                Curve2::Ellipse {
                    center: v(*center),
                    x,
                    y,
                    major: *major,
                    minor: *minor,
                },
                Interval::new(0.0, TAU),
            )
        }
        Geometry::EllipticArc {
            center,
            major,
            minor,
            rotation,
            start_param,
            end_param,
        } => {
            let (x, y) = (rot(*rotation), rot(rotation + PI / 2.0));
            let (y, range) = if reversed {
                (-y, norm_lo(-end_param, -start_param))
            } else {
                (y, norm_lo(*start_param, *end_param))
            };
            (
                Curve2::Ellipse {
                    center: v(*center),
                    x,
                    y,
                    major: *major,
                    minor: *minor,
                },
                range,
            )
        }
        Geometry::Bspline { points } => {
            let mut p: Vec<DVec2> = points.iter().map(|a| v(*a)).collect();
            if reversed {
                // The spline through reversed points is the reversed spline (the construction
                // is symmetric under t -> n - 1 - t).
                p.reverse();
            }
            let n: NurbsCurve2 = bspline::to_nurbs(&p);
            (Curve2::Nurbs(n), Interval::new(0.0, (p.len() - 1) as f64))
        }
        Geometry::Point { .. } => (Curve2::line(DVec2::ZERO, DVec2::X), Interval::new(0.0, 0.0)),
    }
}

/// Options of [`profile`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProfileOptions {
    /// Ends closer than this join (mm). Default: the kernel's linear tolerance.
    pub join_tolerance: f64,
}

impl Default for ProfileOptions {
    fn default() -> Self {
        ProfileOptions {
            join_tolerance: kernel::Tolerance::default().linear,
        }
    }
}

/// Builds the regions of a solved sketch.
///
/// # Errors
/// [`ProfileError::Open`], [`ProfileError::Branching`], [`ProfileError::SelfIntersection`]
/// naming the entities, or [`ProfileError::Empty`].
pub fn profile(entities: &[EntitySpec], opts: &ProfileOptions) -> Result<Profile, ProfileError> {
    let loops = trace_loops(entities, opts.join_tolerance)?;
    if loops.is_empty() {
        return Err(ProfileError::Empty);
    }
    // Crossing test between every pair of curves of all loops.
    let curves: Vec<(usize, Vec<DVec2>, bool)> = loops
        .iter()
        .flat_map(|l| l.edges.iter())
        .map(|&(i, _)| {
            (
                i,
                flatten(&entities[i].geometry),
                ends(&entities[i].geometry).is_none(),
            )
        })
        .collect();
    for a in 0..curves.len() {
        for b in a + 1..curves.len() {
            let ((ia, pa, ca), (ib, pb, cb)) = (&curves[a], &curves[b]);
            if polylines_meet(pa, pb, *ca, *cb, opts.join_tolerance) {
                let (x, y) = (&entities[*ia].id, &entities[*ib].id);
                let (x, y) = if x <= y { (x, y) } else { (y, x) };
                return Err(ProfileError::SelfIntersection {
                    a: x.clone(),
                    b: y.clone(),
                });
            }
        }
    }
    // Loop polygons for nesting.
    let polys: Vec<Vec<DVec2>> = loops
        .iter()
        .map(|l| {
            let mut poly = Vec::new();
            for &(i, rev) in &l.edges {
                let mut f = flatten(&entities[i].geometry);
                if rev {
                    f.reverse();
                }
                poly.extend(f);
            }
            if let Some(&p0) = poly.first() {
                poly.push(p0);
            }
            poly
        })
        .collect();
    let n = loops.len();
    let contains = |outer: usize, inner: usize| -> bool {
        outer != inner && inside(polys[inner][0], &polys[outer])
    };
    let depth: Vec<usize> = (0..n)
        .map(|i| (0..n).filter(|&j| contains(j, i)).count())
        .collect();
    let mut oriented: Vec<ProfileLoop> = Vec::with_capacity(n);
    for (k, l) in loops.iter().enumerate() {
        let area = loop_area(entities, l);
        let want_ccw = depth[k].is_multiple_of(2);
        let flip = (area > 0.0) != want_ccw;
        let order: Vec<(usize, bool)> = if flip {
            l.edges.iter().rev().map(|&(i, r)| (i, !r)).collect()
        } else {
            l.edges.clone()
        };
        let edges = order
            .into_iter()
            .map(|(i, rev)| {
                let (curve, range) = edge_curve(&entities[i].geometry, rev);
                ProfileEdge {
                    entity: entities[i].id.clone(),
                    curve,
                    range,
                    reversed: rev,
                }
            })
            .collect();
        oriented.push(ProfileLoop {
            edges,
            area: if flip { -area } else { area },
        });
    }
    let mut regions: Vec<(usize, Region)> = Vec::new();
    for k in (0..n).filter(|&k| depth[k].is_multiple_of(2)) {
        let holes = (0..n)
            .filter(|&h| depth[h] == depth[k] + 1 && contains(k, h))
            .map(|h| oriented[h].clone())
            .collect();
        regions.push((
            k,
            Region {
                outer: oriented[k].clone(),
                holes,
            },
        ));
    }
    regions.sort_by_key(|(k, _)| loops[*k].edges.iter().map(|e| e.0).min());
    Ok(Profile {
        regions: regions.into_iter().map(|(_, r)| r).collect(),
    })
}
