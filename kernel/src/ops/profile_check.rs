//! Profile validation: the gate every profile passes before extrude or revolve build topology.
//!
//! [`validate`] checks, in order: the sketch plane is an orthonormal frame; every curve is well
//! formed and finite; no segment has zero length; every loop is closed (each segment ends where
//! the next starts, within `tol.linear`); no two segments meet except adjacent ones at their
//! joint (exact for line/line, line/circle, circle/circle, sampled and refined otherwise, see
//! [`super::profile_intersect`]); no loop encloses zero area; every hole lies inside the outer
//! loop and outside the other holes. It normalises orientation — outer loop counter-clockwise,
//! holes clockwise, by the exact Green's-theorem signed area — so builders may rely on "the
//! region is on the left of every loop". The result is a [`ValidProfile`], which only this module can make.
//!
//! Failures are [`ProfileDefect`]s naming the sketch entity ids at fault; [`validate`] wraps
//! them in [`KernelError::BadProfile`].

use glam::DVec2;
use thiserror::Error;

use super::profile::{Profile, ProfileLoop, ProfileSegment};
use super::profile_geom::{self as pg, cross};
use super::profile_intersect;
use crate::error::KernelError;
use crate::geom::{Curve2, Interval};
use crate::Tolerance;

/// What is wrong with a profile. Entity ids are the segments' `source` strings.
#[derive(Clone, Debug, Error, PartialEq)]
#[non_exhaustive]
pub enum ProfileDefect {
    /// The sketch plane's axes are not orthonormal and right-handed.
    #[error("sketch plane is not an orthonormal right-handed frame")]
    BadPlane,
    /// A loop has no segments (`loop_index` 0 is the outer loop, `k` the hole `k - 1`).
    #[error("loop {loop_index} has no segments")]
    EmptyLoop { loop_index: usize },
    /// A segment's curve is malformed (non-finite, zero radius, axes not orthonormal, bad
    /// knot vector, range outside the curve's domain).
    #[error("segment {source_id} is malformed: {why}")]
    BadCurve {
        source_id: String,
        why: &'static str,
    },
    /// A segment is shorter than the linear tolerance.
    #[error("segment {source_id} has zero length")]
    ZeroLength { source_id: String },
    /// A loop is not closed: `after` ends `gap` mm away from where `before` starts.
    #[error(
        "profile is open: gap of {gap:e} mm between the end of {after} and the start of {before}"
    )]
    Open {
        after: String,
        before: String,
        gap: f64,
    },
    /// A closed segment (a full circle) shares its loop with other segments.
    #[error("closed segment {source_id} must be alone in its loop")]
    ClosedSegmentInChain { source_id: String },
    /// A loop encloses no area.
    #[error("loop {loop_index} encloses zero area")]
    ZeroArea { loop_index: usize },
    /// Two segments (or one segment with itself) cross, touch or overlap away from a joint.
    #[error("profile self-intersects: {a} and {b} meet at ({}, {})", .at.x, .at.y)]
    SelfIntersection { a: String, b: String, at: DVec2 },
    /// A hole (named by its first segment) is not inside the outer loop.
    #[error("hole starting at {hole} is not inside the outer loop")]
    HoleOutside { hole: String },
    /// A hole lies inside another hole.
    #[error("hole starting at {inner} lies inside hole starting at {outer}")]
    NestedHoles { outer: String, inner: String },
}

/// A profile that passed [`validate`], with its orientation normalised (outer loop counter-
/// clockwise about the plane normal, holes clockwise) and its exact loop areas.
#[derive(Clone, Debug, PartialEq)]
pub struct ValidProfile {
    profile: Profile,
    outer_area: f64,
    hole_areas: Vec<f64>,
}

impl ValidProfile {
    /// The normalised profile.
    pub fn profile(&self) -> &Profile {
        &self.profile
    }
    /// Area enclosed by the outer loop (mm², positive).
    pub fn outer_area(&self) -> f64 {
        self.outer_area
    }
    /// Area of each hole (mm², positive), in hole order.
    pub fn hole_areas(&self) -> &[f64] {
        &self.hole_areas
    }
    /// Net area of the region: outer minus holes (mm²).
    pub fn area(&self) -> f64 {
        self.outer_area - self.hole_areas.iter().sum::<f64>()
    }
    /// The normalised profile, by value.
    pub fn into_profile(self) -> Profile {
        self.profile
    }
}

/// Validates `profile` and normalises its orientation.
///
/// # Errors
/// [`KernelError::BadProfile`] with the profile id and the [`ProfileDefect`] as the reason;
/// use [`check`] to get the typed defect.
pub fn validate(profile: &Profile, tol: &Tolerance) -> Result<ValidProfile, KernelError> {
    check(profile, tol).map_err(|d| KernelError::BadProfile {
        profile: profile.id.clone(),
        reason: d.to_string(),
    })
}

/// Like [`validate`], returning the typed defect.
///
/// # Errors
/// The first [`ProfileDefect`] found, in the order listed in the module docs.
pub fn check(profile: &Profile, tol: &Tolerance) -> Result<ValidProfile, ProfileDefect> {
    check_plane(profile, tol)?;
    let loops: Vec<&ProfileLoop> = std::iter::once(&profile.outer)
        .chain(profile.holes.iter())
        .collect();
    for (k, lp) in loops.iter().enumerate() {
        if lp.segments.is_empty() {
            return Err(ProfileDefect::EmptyLoop { loop_index: k });
        }
        for s in &lp.segments {
            check_curve(s, tol)?;
        }
    }
    for lp in &loops {
        check_closed(lp, tol)?;
    }
    // Contacts do not depend on orientation; checked first so a figure eight (zero net area)
    // is reported as the crossing it is.
    let owned: Vec<ProfileLoop> = loops.iter().map(|l| (*l).clone()).collect();
    check_intersections(&owned, tol)?;
    // Orientation by exact signed area.
    let mut normalised = Vec::with_capacity(loops.len());
    let mut areas = Vec::with_capacity(loops.len());
    for (k, lp) in loops.iter().enumerate() {
        let a: f64 = lp.segments.iter().map(pg::green_area).sum();
        if a.abs() <= tol.linear * tol.linear {
            return Err(ProfileDefect::ZeroArea { loop_index: k });
        }
        let want_ccw = k == 0;
        let l = if (a > 0.0) == want_ccw {
            (*lp).clone()
        } else {
            lp.reversed()
        };
        normalised.push(l);
        areas.push(a.abs());
    }
    check_nesting(&normalised)?;
    let mut it = normalised.into_iter();
    let outer = it
        .next()
        .ok_or(ProfileDefect::EmptyLoop { loop_index: 0 })?;
    Ok(ValidProfile {
        profile: Profile {
            id: profile.id.clone(),
            plane: profile.plane,
            outer,
            holes: it.collect(),
        },
        outer_area: areas[0],
        hole_areas: areas[1..].to_vec(),
    })
}

fn check_plane(profile: &Profile, tol: &Tolerance) -> Result<(), ProfileDefect> {
    let f = &profile.plane;
    let e = tol.linear;
    let ok = f.origin.is_finite()
        && (f.x.length() - 1.0).abs() <= e
        && (f.y.length() - 1.0).abs() <= e
        && f.x.dot(f.y).abs() <= e
        && f.z.distance(f.x.cross(f.y)) <= e;
    if ok {
        Ok(())
    } else {
        Err(ProfileDefect::BadPlane)
    }
}

fn check_curve(s: &ProfileSegment, tol: &Tolerance) -> Result<(), ProfileDefect> {
    let bad = |why| {
        Err(ProfileDefect::BadCurve {
            source_id: s.source.clone(),
            why,
        })
    };
    let r = s.range;
    if !(r.lo.is_finite() && r.hi.is_finite()) || r.hi <= r.lo {
        return bad("range is empty or not finite");
    }
    let ortho = |x: DVec2, y: DVec2| {
        (x.length() - 1.0).abs() <= tol.linear
            && (y.length() - 1.0).abs() <= tol.linear
            && x.dot(y).abs() <= tol.linear
    };
    let tau = std::f64::consts::TAU;
    match &s.curve {
        Curve2::Line { origin, dir } => {
            if !origin.is_finite() || !dir.is_finite() {
                return bad("line is not finite");
            }
        }
        Curve2::Circle {
            center,
            x,
            y,
            radius,
        } => {
            if !center.is_finite() || !radius.is_finite() || *radius <= tol.linear {
                return bad("circle radius is not positive");
            }
            if !ortho(*x, *y) {
                return bad("circle axes are not orthonormal");
            }
            if r.len() * radius > tau * radius + tol.linear {
                return Err(ProfileDefect::SelfIntersection {
                    a: s.source.clone(),
                    b: s.source.clone(),
                    at: s.start(),
                });
            }
        }
        Curve2::Ellipse {
            center,
            x,
            y,
            major,
            minor,
        } => {
            if !(center.is_finite() && major.is_finite() && minor.is_finite())
                || *major <= tol.linear
                || *minor <= tol.linear
            {
                return bad("ellipse radii are not positive");
            }
            if !ortho(*x, *y) {
                return bad("ellipse axes are not orthonormal");
            }
            if r.len() * major.max(*minor) > tau * major.max(*minor) + tol.linear {
                return Err(ProfileDefect::SelfIntersection {
                    a: s.source.clone(),
                    b: s.source.clone(),
                    at: s.start(),
                });
            }
        }
        Curve2::Nurbs(n) => {
            if n.degree == 0
                || n.ctrl.len() <= n.degree
                || n.knots.len() != n.ctrl.len() + n.degree + 1
            {
                return bad("knot vector length does not match control points and degree");
            }
            if n.knots.iter().any(|k| !k.is_finite()) || n.knots.windows(2).any(|w| w[1] < w[0]) {
                return bad("knots are not finite and non-decreasing");
            }
            if n.ctrl.iter().any(|p| !p.is_finite()) {
                return bad("control points are not finite");
            }
            if let Some(w) = &n.weights {
                if w.len() != n.ctrl.len() || w.iter().any(|w| !(w.is_finite() && *w > 0.0)) {
                    return bad("weights must be positive, one per control point");
                }
            }
            let d = n.domain();
            if r.lo < d.lo || r.hi > d.hi {
                return bad("range lies outside the knot domain");
            }
        }
    }
    if pg::length(s) <= tol.linear {
        return Err(ProfileDefect::ZeroLength {
            source_id: s.source.clone(),
        });
    }
    Ok(())
}

fn check_closed(lp: &ProfileLoop, tol: &Tolerance) -> Result<(), ProfileDefect> {
    let n = lp.segments.len();
    if n > 1 {
        for s in &lp.segments {
            if s.start().distance(s.end()) <= tol.linear {
                return Err(ProfileDefect::ClosedSegmentInChain {
                    source_id: s.source.clone(),
                });
            }
        }
    }
    for i in 0..n {
        let (a, b) = (&lp.segments[i], &lp.segments[(i + 1) % n]);
        let gap = a.end().distance(b.start());
        if gap > tol.linear {
            return Err(ProfileDefect::Open {
                after: a.source.clone(),
                before: b.source.clone(),
                gap,
            });
        }
    }
    Ok(())
}

/// A piece of a segment checked for intersections: B-splines are cut at knots (and halved
/// per span, at least four pieces) so that a self-crossing B-spline shows up as two
/// non-adjacent pieces meeting.
struct Piece {
    lp: usize,
    pos: usize,
    seg: ProfileSegment,
}

/// Fewest pieces a B-spline segment is cut into for its self-intersection test.
const MIN_SPLINE_PIECES: usize = 4;

fn pieces(loops: &[ProfileLoop]) -> Vec<Piece> {
    let mut out = Vec::new();
    for (l, lp) in loops.iter().enumerate() {
        let mut pos = 0;
        for s in &lp.segments {
            let cuts: Vec<f64> = match &s.curve {
                Curve2::Nurbs(n) => {
                    let b = pg::spans(&n.knots, s.range);
                    let per = MIN_SPLINE_PIECES.div_ceil(b.len() - 1).max(2);
                    let mut c = Vec::new();
                    for w in b.windows(2) {
                        let iv = Interval::new(w[0], w[1]);
                        c.extend((0..per).map(|i| iv.lerp(i as f64 / per as f64)));
                    }
                    c.push(s.range.hi);
                    c
                }
                _ => vec![s.range.lo, s.range.hi],
            };
            for w in cuts.windows(2) {
                out.push(Piece {
                    lp: l,
                    pos,
                    seg: ProfileSegment {
                        source: s.source.clone(),
                        curve: s.curve.clone(),
                        range: Interval::new(w[0], w[1]),
                    },
                });
                pos += 1;
            }
        }
    }
    out
}

fn check_intersections(loops: &[ProfileLoop], tol: &Tolerance) -> Result<(), ProfileDefect> {
    let ps = pieces(loops);
    let count = |l: usize| ps.iter().filter(|p| p.lp == l).count();
    let counts: Vec<usize> = (0..loops.len()).map(count).collect();
    // Contacts of adjacent pieces count as their joint within this radius: tangent joints
    // (arc into line, B-spline pieces) are double roots, located only to about
    // sqrt(tol * size) along the common tangent.
    let size = loops
        .iter()
        .flat_map(|l| l.segments.iter())
        .map(pg::length)
        .fold(0.0, f64::max);
    let joint_radius = (10.0 * tol.linear).max((tol.linear * size).sqrt());
    // Bounding boxes to skip far pairs (sampled, inflated by the chord bound).
    let boxes: Vec<(DVec2, DVec2)> = ps.iter().map(|p| seg_box(&p.seg)).collect();
    for i in 0..ps.len() {
        for j in i + 1..ps.len() {
            let (a, b) = (&ps[i], &ps[j]);
            let (bi, bj) = (boxes[i], boxes[j]);
            let reach = tol.linear;
            if (bi.0 - bj.1).max_element() > reach || (bj.0 - bi.1).max_element() > reach {
                continue;
            }
            let mut joints = Vec::new();
            if a.lp == b.lp {
                let m = counts[a.lp];
                if b.pos == a.pos + 1 {
                    joints.push(a.seg.end());
                }
                if m > 1 && a.pos == 0 && b.pos == m - 1 {
                    joints.push(a.seg.start());
                }
            }
            for h in profile_intersect::intersect(&a.seg, &b.seg, tol.linear) {
                let at_joint = !h.overlap && joints.iter().any(|j| j.distance(h.p) <= joint_radius);
                if !at_joint {
                    return Err(ProfileDefect::SelfIntersection {
                        a: a.seg.source.clone(),
                        b: b.seg.source.clone(),
                        at: h.p,
                    });
                }
            }
        }
    }
    Ok(())
}

/// A box around a segment: exact for lines, sampled and inflated by the sampling's chord
/// deviation bound otherwise.
fn seg_box(s: &ProfileSegment) -> (DVec2, DVec2) {
    const N: usize = 64;
    let mut lo = DVec2::splat(f64::INFINITY);
    let mut hi = DVec2::splat(f64::NEG_INFINITY);
    let mut dev: f64 = 0.0;
    let steps = if matches!(s.curve, Curve2::Line { .. }) {
        1
    } else {
        N
    };
    let mut prev = s.start();
    for i in 0..=steps {
        let t = s.range.lerp(i as f64 / steps as f64);
        let p = s.curve.point(t);
        lo = lo.min(p);
        hi = hi.max(p);
        if i > 0 {
            let m = s.curve.point(s.range.lerp((i as f64 - 0.5) / steps as f64));
            dev = dev.max(2.0 * m.distance(0.5 * (prev + p)));
        }
        prev = p;
    }
    (lo - DVec2::splat(dev), hi + DVec2::splat(dev))
}

/// Winding number of the closed loop `lp` about `p` (not on the loop), by summing the angle
/// swept along each segment with adaptive subdivision.
pub fn winding_number(lp: &ProfileLoop, p: DVec2) -> i64 {
    fn sweep(
        s: &ProfileSegment,
        p: DVec2,
        t0: f64,
        t1: f64,
        a0: DVec2,
        a1: DVec2,
        depth: u32,
    ) -> f64 {
        let whole = cross(a0, a1).atan2(a0.dot(a1));
        let tm = 0.5 * (t0 + t1);
        let am = s.curve.point(tm) - p;
        let left = cross(a0, am).atan2(a0.dot(am));
        let right = cross(am, a1).atan2(am.dot(a1));
        if depth >= 40 || (whole.abs() < 0.5 && (left + right - whole).abs() < 1e-9) {
            return left + right;
        }
        sweep(s, p, t0, tm, a0, am, depth + 1) + sweep(s, p, tm, t1, am, a1, depth + 1)
    }
    let mut total = 0.0;
    for s in &lp.segments {
        const START: usize = 8;
        for i in 0..START {
            let t0 = s.range.lerp(i as f64 / START as f64);
            let t1 = s.range.lerp((i + 1) as f64 / START as f64);
            total += sweep(
                s,
                p,
                t0,
                t1,
                s.curve.point(t0) - p,
                s.curve.point(t1) - p,
                0,
            );
        }
    }
    (total / std::f64::consts::TAU).round() as i64
}

fn check_nesting(loops: &[ProfileLoop]) -> Result<(), ProfileDefect> {
    let first = |l: &ProfileLoop| l.segments[0].source.clone();
    let probe = |l: &ProfileLoop| {
        let s = &l.segments[0];
        s.curve.point(s.range.mid())
    };
    for k in 1..loops.len() {
        if winding_number(&loops[0], probe(&loops[k])) == 0 {
            return Err(ProfileDefect::HoleOutside {
                hole: first(&loops[k]),
            });
        }
        for j in 1..loops.len() {
            if j != k && winding_number(&loops[j], probe(&loops[k])) != 0 {
                return Err(ProfileDefect::NestedHoles {
                    outer: first(&loops[j]),
                    inner: first(&loops[k]),
                });
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Frame;

    fn line(src: &str, a: DVec2, b: DVec2) -> ProfileSegment {
        ProfileSegment {
            source: src.into(),
            curve: Curve2::line(a, b - a),
            range: Interval::new(0.0, 1.0),
        }
    }

    #[test]
    fn orientation_is_normalised_and_sources_kept() {
        // Outer given clockwise, hole given counter-clockwise: both must be flipped.
        let v = DVec2::new;
        let outer = ProfileLoop {
            segments: vec![
                line("o1", v(0.0, 0.0), v(0.0, 4.0)),
                line("o2", v(0.0, 4.0), v(5.0, 4.0)),
                line("o3", v(5.0, 4.0), v(5.0, 0.0)),
                line("o4", v(5.0, 0.0), v(0.0, 0.0)),
            ],
        };
        let hole = ProfileLoop {
            segments: vec![ProfileSegment {
                source: "h1".into(),
                curve: Curve2::circle_ccw(v(2.5, 2.0), 1.0),
                range: Interval::new(0.0, std::f64::consts::TAU),
            }],
        };
        let p = Profile {
            id: "p".into(),
            plane: Frame::WORLD,
            outer,
            holes: vec![hole],
        };
        let vp = validate(&p, &Tolerance::default()).unwrap();
        let n = vp.profile();
        let signed = |l: &ProfileLoop| l.segments.iter().map(pg::green_area).sum::<f64>();
        assert!((signed(&n.outer) - 20.0).abs() < 1e-12);
        assert!((signed(&n.holes[0]) + std::f64::consts::PI).abs() < 1e-12);
        let sources: Vec<&str> = n.outer.segments.iter().map(|s| s.source.as_str()).collect();
        assert_eq!(sources, ["o4", "o3", "o2", "o1"]);
        assert!((vp.area() - (20.0 - std::f64::consts::PI)).abs() < 1e-12);
        // The chain still closes after reversal.
        for i in 0..4 {
            assert!(
                n.outer.segments[i]
                    .end()
                    .distance(n.outer.segments[(i + 1) % 4].start())
                    < 1e-12
            );
        }
    }

    #[test]
    fn winding_number_of_a_circle() {
        let lp = ProfileLoop {
            segments: vec![ProfileSegment {
                source: "c".into(),
                curve: Curve2::circle_ccw(DVec2::ZERO, 1.0),
                range: Interval::new(0.0, std::f64::consts::TAU),
            }],
        };
        assert_eq!(winding_number(&lp, DVec2::new(0.999, 0.0)), 1);
        assert_eq!(winding_number(&lp, DVec2::new(1.001, 0.0)), 0);
        assert_eq!(winding_number(&lp.reversed(), DVec2::new(0.0, 0.5)), -1);
    }
}
