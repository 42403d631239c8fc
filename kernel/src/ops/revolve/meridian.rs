//! Stage 1 of revolve: lift the profile to 3D in the revolve frame and validate it against the
//! axis. A profile must lie on one side of the axis (touching it is fine); which side fixes
//! the frame's `x`. Each loop's orientation in the meridian half-plane tells on which side of
//! every segment the material lies, which later orients the faces.

use glam::DVec3;

use super::Axis;
use crate::error::{KernelError, Result};
use crate::geom::nurbs::NurbsCurveG;
use crate::geom::{Circle, Curve, Curve2, Ellipse, Interval, Line};
use crate::math::Frame;
use crate::ops::profile::{Profile, ProfileLoop, ProfileSegment};
use crate::Tolerance;

/// Samples per curved segment for the side test and the orientation (area sign) of a loop.
/// Conics also get their exact extreme points, so this only matters for B-splines.
const SAMPLES: usize = 64;

/// A profile segment as a 3D curve, with its end points in the revolve frame.
#[derive(Clone, Debug)]
pub(super) struct Meridian {
    /// The 3D curve; lines are re-parametrised by arc length from the start (`range = [0, L]`).
    pub curve: Curve,
    pub range: Interval,
    /// Distance from the axis and height along it of the start and end points.
    pub rho: [f64; 2],
    pub h: [f64; 2],
    /// The whole segment lies on the axis (it makes no face).
    pub on_axis: bool,
}

/// One profile loop lifted to 3D.
#[derive(Clone, Debug)]
pub(super) struct MeridianLoop {
    pub segments: Vec<Meridian>,
    /// The material lies on the left of the segments in the meridian half-plane's `(rho, h)`
    /// coordinates (counter-clockwise outer loop, clockwise hole).
    pub material_left: bool,
}

/// The lifted profile and the revolve frame (origin on the axis, `z` along it, `x` towards the
/// material).
#[derive(Clone, Debug)]
pub(super) struct Lifted {
    pub frame: Frame,
    /// The outer loop first, then holes.
    pub loops: Vec<MeridianLoop>,
}

fn bad(profile: &Profile, reason: String) -> KernelError {
    KernelError::BadProfile {
        profile: profile.id.clone(),
        reason,
    }
}

/// Lifts and validates `profile` against `axis`.
pub(super) fn lift(profile: &Profile, axis: Axis, tol: &Tolerance) -> Result<Lifted> {
    let pl = &profile.plane;
    let dir = axis
        .dir
        .try_normalize()
        .filter(|d| d.is_finite())
        .ok_or_else(|| KernelError::InvalidParameter {
            what: "revolve axis direction",
            value: format!("{}", axis.dir),
        })?;
    if !axis.origin.is_finite() {
        return Err(KernelError::InvalidParameter {
            what: "revolve axis origin",
            value: format!("{}", axis.origin),
        });
    }
    // Lift every loop to 3D curves first (closure and degeneracy checks).
    let raw: Vec<Vec<(String, Curve, Interval)>> = std::iter::once(&profile.outer)
        .chain(profile.holes.iter())
        .map(|lp| lift_loop(profile, lp, tol))
        .collect::<Result<_>>()?;

    // The axis must lie in the profile plane over the profile's extent: its points nearest to
    // every profile vertex are within the linear tolerance of the plane.
    let off_plane = |q: DVec3| (q - pl.origin).dot(pl.z).abs();
    let mut worst = off_plane(axis.origin);
    for (_, c, r) in raw.iter().flatten() {
        let p = c.point(r.lo);
        let q = axis.origin + dir * (p - axis.origin).dot(dir);
        worst = worst.max(off_plane(q));
    }
    if worst > tol.linear {
        return Err(KernelError::InvalidParameter {
            what: "revolve axis (must lie in the profile plane)",
            value: format!(
                "origin {} dir {} is {worst:e} mm off the plane of {}",
                axis.origin, axis.dir, profile.id
            ),
        });
    }

    // Side of the axis: signed distance along a fixed in-plane perpendicular.
    let x0 = pl.z.cross(dir).normalize();
    let mut extremes = Vec::new(); // per segment (min, max)
    for (_, c, r) in raw.iter().flatten() {
        let (lo, hi) = extreme_distances(c, *r, axis.origin, x0);
        extremes.push((lo, hi));
    }
    let (gmin, gmax) = extremes
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |a, e| {
            (a.0.min(e.0), a.1.max(e.1))
        });
    if gmax <= tol.linear && gmin >= -tol.linear {
        return Err(bad(profile, "the profile lies on the revolve axis".into()));
    }
    let sign = if gmax.abs() >= gmin.abs() { 1.0 } else { -1.0 };
    if gmax > tol.linear && gmin < -tol.linear {
        let names: Vec<&str> = raw.iter().flatten().map(|s| s.0.as_str()).collect();
        // Name a segment that itself has material on both sides, else the first one on the
        // minority side (the profile passes through the axis at a vertex).
        let crossing = extremes
            .iter()
            .position(|e| e.0 < -tol.linear && e.1 > tol.linear);
        let minority = extremes.iter().position(|e| {
            if sign > 0.0 {
                e.0 < -tol.linear
            } else {
                e.1 > tol.linear
            }
        });
        let i = crossing.or(minority).unwrap_or(0);
        let how = if crossing.is_some() {
            "crosses"
        } else {
            "lies on the other side of"
        };
        return Err(bad(
            profile,
            format!(
                "segment {} {how} the revolve axis (material on both sides of the axis)",
                names[i]
            ),
        ));
    }
    let x = x0 * sign;
    let frame = Frame {
        origin: axis.origin,
        x,
        y: dir.cross(x),
        z: dir,
    };

    let mut loops = Vec::with_capacity(raw.len());
    for (li, segs) in raw.into_iter().enumerate() {
        let mut out = Vec::with_capacity(segs.len());
        let mut area = 0.0;
        for (_source, curve, range) in segs {
            let pts = samples(&curve, range);
            for w in pts.windows(2) {
                let a = frame.to_local(w[0]);
                let b = frame.to_local(w[1]);
                area += 0.5 * (a.x * b.z - b.x * a.z);
            }
            let ends = [curve.point(range.lo), curve.point(range.hi)];
            let l = ends.map(|p| frame.to_local(p));
            let rho = [l[0].x.max(0.0), l[1].x.max(0.0)];
            let h = [l[0].z, l[1].z];
            let on_axis =
                matches!(curve, Curve::Line(_)) && rho[0] <= tol.linear && rho[1] <= tol.linear;
            out.push(Meridian {
                curve,
                range,
                rho,
                h,
                on_axis,
            });
        }
        if area.abs() <= tol.linear * tol.linear {
            return Err(bad(profile, format!("loop {li} encloses no area")));
        }
        let is_outer = li == 0;
        loops.push(MeridianLoop {
            segments: out,
            material_left: (area > 0.0) == is_outer,
        });
    }
    Ok(Lifted { frame, loops })
}

/// Lifts one loop, checking that each segment is finite and non-degenerate and that the loop
/// closes within the linear tolerance.
fn lift_loop(
    profile: &Profile,
    lp: &ProfileLoop,
    tol: &Tolerance,
) -> Result<Vec<(String, Curve, Interval)>> {
    if lp.segments.is_empty() {
        return Err(bad(profile, "a loop has no segments".into()));
    }
    let pl = &profile.plane;
    let mut out = Vec::with_capacity(lp.segments.len());
    for seg in &lp.segments {
        out.push(lift_segment(profile, pl, seg, tol)?);
    }
    let n = out.len();
    for i in 0..n {
        let (src, c, r) = &out[i];
        let (nsrc, nc, nr) = &out[(i + 1) % n];
        let gap = c.point(r.hi).distance(nc.point(nr.lo));
        if gap > tol.linear {
            return Err(bad(
                profile,
                format!("the loop is open between segments {src} and {nsrc} (gap {gap:e} mm)"),
            ));
        }
    }
    Ok(out)
}

fn lift_segment(
    profile: &Profile,
    pl: &Frame,
    seg: &ProfileSegment,
    tol: &Tolerance,
) -> Result<(String, Curve, Interval)> {
    let r = seg.range;
    if !(r.lo.is_finite() && r.hi.is_finite() && r.hi > r.lo) {
        return Err(bad(
            profile,
            format!(
                "segment {} has an invalid range [{}, {}]",
                seg.source, r.lo, r.hi
            ),
        ));
    }
    let pt = |p: glam::DVec2| pl.to_world(p.x, p.y, 0.0);
    let vec = |v: glam::DVec2| pl.x * v.x + pl.y * v.y;
    let curve = match &seg.curve {
        Curve2::Line { origin, dir } => {
            let a = pt(*origin + *dir * r.lo);
            let b = pt(*origin + *dir * r.hi);
            let len = a.distance(b);
            if !(len > tol.linear) {
                return Err(bad(
                    profile,
                    format!("segment {} has zero length", seg.source),
                ));
            }
            let line = Line::through(a, b)
                .ok_or_else(|| bad(profile, format!("segment {} has zero length", seg.source)))?;
            return Ok((
                seg.source.clone(),
                Curve::Line(line),
                Interval::new(0.0, len),
            ));
        }
        Curve2::Circle {
            center,
            x,
            y,
            radius,
        } => {
            if !(*radius > tol.linear) {
                return Err(bad(
                    profile,
                    format!("arc {} has radius {radius}", seg.source),
                ));
            }
            let (x3, y3) = (vec(*x), vec(*y));
            Curve::Circle(Circle {
                frame: Frame {
                    origin: pt(*center),
                    x: x3,
                    y: y3,
                    z: x3.cross(y3),
                },
                radius: *radius,
            })
        }
        Curve2::Ellipse {
            center,
            x,
            y,
            major,
            minor,
        } => {
            if !(*major > tol.linear && *minor > tol.linear) {
                return Err(bad(
                    profile,
                    format!("ellipse {} has radii {major}, {minor}", seg.source),
                ));
            }
            let (x3, y3) = (vec(*x), vec(*y));
            Curve::Ellipse(Ellipse {
                frame: Frame {
                    origin: pt(*center),
                    x: x3,
                    y: y3,
                    z: x3.cross(y3),
                },
                major: *major,
                minor: *minor,
            })
        }
        Curve2::Nurbs(n) => Curve::Nurbs(NurbsCurveG {
            degree: n.degree,
            knots: n.knots.clone(),
            ctrl: n.ctrl.iter().map(|&p| pt(p)).collect(),
            weights: n.weights.clone(),
        }),
    };
    Ok((seg.source.clone(), curve, r))
}

/// Points along a curve for the area sign: the end points for a line, `SAMPLES + 1` points
/// otherwise.
fn samples(c: &Curve, r: Interval) -> Vec<DVec3> {
    match c {
        Curve::Line(_) => vec![c.point(r.lo), c.point(r.hi)],
        _ => (0..=SAMPLES)
            .map(|i| c.point(r.lerp(i as f64 / SAMPLES as f64)))
            .collect(),
    }
}

/// The smallest and largest signed distance `(p - o) . x0` over the curve: exact for lines and
/// conics (ends plus stationary points), sampled for B-splines.
fn extreme_distances(c: &Curve, r: Interval, o: DVec3, x0: DVec3) -> (f64, f64) {
    let s = |p: DVec3| (p - o).dot(x0);
    let mut vals = vec![s(c.point(r.lo)), s(c.point(r.hi))];
    let conic = match c {
        Curve::Circle(k) => Some((k.frame, k.radius, k.radius)),
        Curve::Ellipse(e) => Some((e.frame, e.major, e.minor)),
        _ => None,
    };
    match conic {
        Some((f, a, b)) => {
            // s(t) = s_c + a cos t (x.x0) + b sin t (y.x0): stationary at atan2(B, A) + k pi.
            let (ca, cb) = (a * f.x.dot(x0), b * f.y.dot(x0));
            let t0 = cb.atan2(ca);
            let pi = std::f64::consts::PI;
            let mut t = t0 + ((r.lo - t0) / pi).ceil() * pi;
            while t <= r.hi {
                vals.push(s(c.point(t)));
                t += pi;
            }
        }
        None => {
            if !matches!(c, Curve::Line(_)) {
                vals.extend((1..SAMPLES).map(|i| s(c.point(r.lerp(i as f64 / SAMPLES as f64)))));
            }
        }
    }
    vals.iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |a, &v| {
            (a.0.min(v), a.1.max(v))
        })
}
