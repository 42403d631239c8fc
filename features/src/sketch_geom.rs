//! Sketch entities with explicit geometry -> kernel profiles.
//!
//! Entities are evaluated (parameters, degrees -> radians), construction geometry is set aside,
//! closed entities (circles, ellipses) are loops of their own, and open entities are chained end
//! to end into loops. The largest loop is the outer boundary; the others must lie inside it and
//! become holes. Orientation, self-intersection and closure within tolerance are then checked
//! by the kernel's profile validation in extrude/revolve.
//!
//! Once constraints arrive, the solved sketch replaces the explicit geometry; the chaining here
//! stays the same.

use std::f64::consts::TAU;

use kernel::geom::{Curve2, Interval};
use kernel::math::{DVec2, DVec3, Frame};
use kernel::ops::{Profile, ProfileLoop, ProfileSegment};

use crate::error::ModelErrorKind;
use crate::model::{EntitySpec, PlaneSpec, Point2Spec, Point3Spec, SketchSpec};
use crate::params::Params;

/// Largest gap (mm) between two entity ends that still counts as joined. Sketch coordinates in
/// the file are written to a few decimals; anything wider is an open profile.
pub const JOIN_TOLERANCE: f64 = 1e-6;

/// An evaluated sketch: its plane and its segments (construction geometry kept apart).
#[derive(Clone, Debug)]
pub struct EvaluatedSketch {
    pub id: String,
    pub plane: Frame,
    pub segments: Vec<(ProfileSegment, bool)>,
    pub construction: Vec<ProfileSegment>,
}

fn p2(params: &Params, p: &Point2Spec) -> Result<DVec2, ModelErrorKind> {
    Ok(DVec2::new(params.eval(&p[0])?, params.eval(&p[1])?))
}

fn p3(params: &Params, p: &Point3Spec) -> Result<DVec3, ModelErrorKind> {
    Ok(DVec3::new(params.eval(&p[0])?, params.eval(&p[1])?, params.eval(&p[2])?))
}

/// The frame of a sketch plane.
pub fn plane_frame(params: &Params, spec: &PlaneSpec) -> Result<Frame, ModelErrorKind> {
    match spec {
        PlaneSpec::Named(n) => match n.to_ascii_uppercase().as_str() {
            "XY" => Ok(Frame::WORLD),
            "XZ" => Ok(Frame { origin: DVec3::ZERO, x: DVec3::X, y: DVec3::Z, z: -DVec3::Y }),
            "YZ" => Ok(Frame { origin: DVec3::ZERO, x: DVec3::Y, y: DVec3::Z, z: DVec3::X }),
            _ => Err(ModelErrorKind::UnknownName { what: "plane (XY, XZ, YZ or a table)", name: n.clone() }),
        },
        PlaneSpec::Custom { origin, normal, x_dir } => {
            let (o, n, x) = (p3(params, origin)?, p3(params, normal)?, p3(params, x_dir)?);
            Frame::from_z_x(o, n, x).ok_or_else(|| ModelErrorKind::InvalidValue {
                what: "sketch plane".into(),
                value: format!("normal {n} and x_dir {x} must be non-zero and not parallel"),
            })
        }
    }
}

fn positive(what: &str, id: &str, v: f64) -> Result<f64, ModelErrorKind> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(ModelErrorKind::InvalidValue { what: format!("{what} of '{id}'"), value: format!("{v}") })
    }
}

/// Evaluates one entity into a segment; `true` when it is closed on its own.
pub fn evaluate_entity(sketch: &str, params: &Params, e: &EntitySpec) -> Result<(ProfileSegment, bool), ModelErrorKind> {
    let source = format!("{sketch}.{}", e.id());
    let seg = |curve, range| ProfileSegment { source: source.clone(), curve, range };
    Ok(match e {
        EntitySpec::Line { id, from, to, .. } => {
            let (a, b) = (p2(params, from)?, p2(params, to)?);
            let len = a.distance(b);
            if !(len > JOIN_TOLERANCE) {
                return Err(ModelErrorKind::InvalidValue { what: format!("length of line '{id}'"), value: format!("{len}") });
            }
            (seg(Curve2::line(a, (b - a) / len), Interval::new(0.0, len)), false)
        }
        EntitySpec::Arc { id, center, radius, start_deg, end_deg, .. } => {
            let c = p2(params, center)?;
            let r = positive("radius", id, params.eval(radius)?)?;
            let a0 = params.eval(start_deg)?.to_radians();
            let mut a1 = params.eval(end_deg)?.to_radians();
            while a1 <= a0 {
                a1 += TAU;
            }
            if a1 - a0 > TAU + 1e-12 {
                a1 -= TAU;
            }
            (seg(Curve2::circle_ccw(c, r), Interval::new(a0, a1)), false)
        }
        EntitySpec::Circle { id, center, radius, .. } => {
            let c = p2(params, center)?;
            let r = positive("radius", id, params.eval(radius)?)?;
            (seg(Curve2::circle_ccw(c, r), Interval::new(0.0, TAU)), true)
        }
        EntitySpec::Ellipse { id, center, major, minor, angle_deg, .. } => {
            let c = p2(params, center)?;
            let a = positive("major radius", id, params.eval(major)?)?;
            let b = positive("minor radius", id, params.eval(minor)?)?;
            if b > a {
                return Err(ModelErrorKind::InvalidValue {
                    what: format!("ellipse '{id}'"),
                    value: format!("minor radius {b} exceeds major radius {a}"),
                });
            }
            let ang = match angle_deg {
                Some(v) => params.eval(v)?.to_radians(),
                None => 0.0,
            };
            let x = DVec2::new(ang.cos(), ang.sin());
            let curve = Curve2::Ellipse { center: c, x, y: x.perp(), major: a, minor: b };
            (seg(curve, Interval::new(0.0, TAU)), true)
        }
        EntitySpec::Bspline { id, points, degree, .. } => {
            let pts: Vec<DVec2> = points.iter().map(|p| p2(params, p)).collect::<Result<_, _>>()?;
            let deg = degree.unwrap_or(3);
            let curve = interpolate_bspline(&pts, deg).map_err(|e| ModelErrorKind::InvalidValue {
                what: format!("B-spline '{id}'"),
                value: e,
            })?;
            let range = curve.domain();
            let closed = pts.len() > 2 && pts[0].distance(pts[pts.len() - 1]) <= JOIN_TOLERANCE;
            (seg(Curve2::Nurbs(curve), range), closed)
        }
    })
}

/// A B-spline of `degree` through `points` (chord-length parameters).
fn interpolate_bspline(points: &[DVec2], degree: usize) -> Result<kernel::geom::NurbsCurve2, String> {
    let opts = kernel::geom::nurbs::InterpolateOptions { degree, ..Default::default() };
    kernel::geom::NurbsCurve2::interpolate(points, &opts).map_err(|e| e.to_string())
}

/// Evaluates every entity of a sketch.
pub fn evaluate_sketch(spec: &SketchSpec, params: &Params) -> Result<EvaluatedSketch, (Option<String>, ModelErrorKind)> {
    let plane = plane_frame(params, &spec.plane).map_err(|k| (None, k))?;
    let mut segments = Vec::new();
    let mut construction = Vec::new();
    for e in &spec.entities {
        let e = e.get_ref();
        let (seg, closed) = evaluate_entity(&spec.id, params, e).map_err(|k| (Some(e.id().to_string()), k))?;
        if e.construction() {
            construction.push(seg);
        } else {
            segments.push((seg, closed));
        }
    }
    Ok(EvaluatedSketch { id: spec.id.clone(), plane, segments, construction })
}

/// Chains an evaluated sketch's segments into a profile (outer loop plus holes).
///
/// # Errors
/// `Profile` errors naming the entities: an open end, a branch (three entities meeting at a
/// point), no closed loop, several separate regions, or a loop inside a hole.
pub fn build_profile(sk: &EvaluatedSketch) -> Result<Profile, ModelErrorKind> {
    let mut loops: Vec<ProfileLoop> = Vec::new();
    let mut open: Vec<ProfileSegment> = Vec::new();
    for (s, closed) in &sk.segments {
        if *closed {
            loops.push(ProfileLoop { segments: vec![s.clone()] });
        } else {
            open.push(s.clone());
        }
    }
    let mut used = vec![false; open.len()];
    let near = |a: DVec2, b: DVec2| a.distance(b) <= JOIN_TOLERANCE;
    for first in 0..open.len() {
        if used[first] {
            continue;
        }
        used[first] = true;
        let start = open[first].start();
        let mut chain = vec![open[first].clone()];
        loop {
            let end = chain.last().map(|s| s.end()).unwrap_or(start);
            if near(end, start) {
                break;
            }
            let cands: Vec<(usize, bool)> = (0..open.len())
                .filter(|&j| !used[j])
                .filter_map(|j| {
                    if near(open[j].start(), end) {
                        Some((j, false))
                    } else if near(open[j].end(), end) {
                        Some((j, true))
                    } else {
                        None
                    }
                })
                .collect();
            match cands.as_slice() {
                [] => {
                    let last = chain.last().map(|s| s.source.clone()).unwrap_or_default();
                    return Err(ModelErrorKind::Profile(format!(
                        "open profile in sketch '{}': the end of '{}' at ({:.6}, {:.6}) meets no other entity",
                        sk.id, last, end.x, end.y
                    )));
                }
                [(j, rev)] => {
                    used[*j] = true;
                    chain.push(if *rev { open[*j].reversed() } else { open[*j].clone() });
                }
                many => {
                    let names: Vec<&str> = many.iter().map(|(j, _)| open[*j].source.as_str()).collect();
                    return Err(ModelErrorKind::Profile(format!(
                        "sketch '{}' branches at ({:.6}, {:.6}): '{}' meets {}",
                        sk.id,
                        end.x,
                        end.y,
                        chain.last().map(|s| s.source.as_str()).unwrap_or(""),
                        names.join(", ")
                    )));
                }
            }
        }
        loops.push(ProfileLoop { segments: chain });
    }
    if loops.is_empty() {
        return Err(ModelErrorKind::Profile(format!("sketch '{}' has no closed profile", sk.id)));
    }
    // The outer loop is the one enclosing the largest area.
    let polys: Vec<Vec<DVec2>> = loops.iter().map(sample_loop).collect();
    let areas: Vec<f64> = polys.iter().map(|p| signed_area(p).abs()).collect();
    let outer_i = (0..loops.len()).max_by(|&a, &b| areas[a].total_cmp(&areas[b])).unwrap_or(0);
    let mut holes = Vec::new();
    for (i, l) in loops.iter().enumerate() {
        if i == outer_i {
            continue;
        }
        if !inside(&polys[outer_i], polys[i][0]) {
            return Err(ModelErrorKind::Profile(format!(
                "sketch '{}' has separate regions: the loop through '{}' lies outside the loop through '{}' (one feature takes one region)",
                sk.id, l.segments[0].source, loops[outer_i].segments[0].source
            )));
        }
        for (j, o) in loops.iter().enumerate() {
            if j != i && j != outer_i && inside(&polys[j], polys[i][0]) {
                return Err(ModelErrorKind::Profile(format!(
                    "sketch '{}': the loop through '{}' lies inside the hole through '{}' (islands need a second feature)",
                    sk.id, l.segments[0].source, o.segments[0].source
                )));
            }
        }
        holes.push(l.clone());
    }
    Ok(Profile { id: sk.id.clone(), plane: sk.plane, outer: loops[outer_i].clone(), holes })
}

/// A polygon through points of the loop (for classification only, never for geometry).
fn sample_loop(l: &ProfileLoop) -> Vec<DVec2> {
    const PER_SEGMENT: usize = 32;
    let mut pts = Vec::new();
    for s in &l.segments {
        for k in 0..PER_SEGMENT {
            pts.push(s.curve.point(s.range.lerp(k as f64 / PER_SEGMENT as f64)));
        }
    }
    pts
}

fn signed_area(p: &[DVec2]) -> f64 {
    let n = p.len();
    (0..n).map(|i| p[i].perp_dot(p[(i + 1) % n])).sum::<f64>() * 0.5
}

fn inside(poly: &[DVec2], q: DVec2) -> bool {
    let mut c = false;
    let n = poly.len();
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        if (a.y > q.y) != (b.y > q.y) && q.x < a.x + (q.y - a.y) * (b.x - a.x) / (b.y - a.y) {
            c = !c;
        }
    }
    c
}
