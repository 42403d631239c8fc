//! Round primitives (cone, sphere, torus), built by revolving a profile in the plane of the
//! frame's `x` and `z` axes about `frame.z`, so they share every convention of
//! [`super::revolve`]: the seam lies in the frame's `x`-`z` half-plane (`u = 0`), poles are
//! degenerate edges. Faces are named `feature.side`, `feature.bottom`, `feature.top`.

use std::f64::consts::FRAC_PI_2;

use glam::DVec2;

use super::profile::{Profile, ProfileLoop, ProfileSegment};
use super::revolve::{revolve_named, Angle, Axis};
use crate::body::Body;
use crate::error::{KernelError, Result};
use crate::geom::{Curve2, Interval};
use crate::math::Frame;
use crate::name::{FaceName, History};
use crate::Tolerance;

fn check(what: &'static str, v: f64, ok: bool) -> Result<()> {
    if !v.is_finite() || !ok {
        return Err(KernelError::InvalidParameter {
            what,
            value: format!("{v}"),
        });
    }
    Ok(())
}

/// The profile plane: `(rho, h)` coordinates along the frame's `x` and `z`.
fn meridian_plane(frame: &Frame) -> Frame {
    Frame {
        origin: frame.origin,
        x: frame.x,
        y: frame.z,
        z: frame.x.cross(frame.z),
    }
}

fn line(source: &str, a: DVec2, b: DVec2) -> ProfileSegment {
    ProfileSegment {
        source: source.into(),
        curve: Curve2::line(a, b - a),
        range: Interval::new(0.0, 1.0),
    }
}

fn round(
    feature: &str,
    frame: Frame,
    segments: Vec<ProfileSegment>,
    tol: &Tolerance,
) -> Result<(Body, History)> {
    let profile = Profile {
        id: feature.to_string(),
        plane: meridian_plane(&frame),
        outer: ProfileLoop { segments },
        holes: Vec::new(),
    };
    let axis = Axis {
        origin: frame.origin,
        dir: frame.z,
    };
    let mut namer = |s: &ProfileSegment| FaceName::new(feature, &s.source);
    let caps = [
        FaceName::new(feature, "cap_start"),
        FaceName::new(feature, "cap_end"),
    ];
    revolve_named(&profile, axis, Angle::Full, &mut namer, caps, tol)
}

/// A cone frustum on `frame`: base circle of radius `r1` at the origin, top circle of radius
/// `r2` at `height` along `frame.z`. Either radius may be zero (an apex, a pole of the side
/// face), not both; equal radii give a cylindrical side. Faces `feature.side`,
/// `feature.bottom` (if `r1 > 0`), `feature.top` (if `r2 > 0`).
///
/// # Errors
/// `InvalidParameter` when a radius is negative or not finite, both are zero, or the height
/// is not positive.
pub fn make_cone(
    feature: &str,
    frame: Frame,
    r1: f64,
    r2: f64,
    height: f64,
    tol: &Tolerance,
) -> Result<(Body, History)> {
    let z = tol.linear;
    check("cone bottom radius", r1, r1 >= 0.0)?;
    check("cone top radius", r2, r2 >= 0.0)?;
    check("cone height", height, height > z)?;
    if r1 <= z && r2 <= z {
        return Err(KernelError::InvalidParameter {
            what: "cone radii (both zero)",
            value: format!("{r1}, {r2}"),
        });
    }
    let (r1, r2) = (
        if r1 <= z { 0.0 } else { r1 },
        if r2 <= z { 0.0 } else { r2 },
    );
    let p = [
        DVec2::ZERO,
        DVec2::new(r1, 0.0),
        DVec2::new(r2, height),
        DVec2::new(0.0, height),
    ];
    let mut segs = Vec::new();
    if r1 > 0.0 {
        segs.push(line("bottom", p[0], p[1]));
    }
    segs.push(line("side", p[1], p[2]));
    if r2 > 0.0 {
        segs.push(line("top", p[2], p[3]));
    }
    segs.push(line("axis", p[3], p[0]));
    round(feature, frame, segs, tol)
}

/// A sphere of `radius` centred at the frame's origin, poles on `frame.z`. One face
/// `feature.side` bounded by its seam and two pole edges.
///
/// # Errors
/// `InvalidParameter` when the radius is not finite or not positive.
pub fn make_sphere(
    feature: &str,
    frame: Frame,
    radius: f64,
    tol: &Tolerance,
) -> Result<(Body, History)> {
    check("sphere radius", radius, radius > tol.linear)?;
    let arc = ProfileSegment {
        source: "side".into(),
        curve: Curve2::circle_ccw(DVec2::ZERO, radius),
        range: Interval::new(-FRAC_PI_2, FRAC_PI_2),
    };
    let axis = line("axis", DVec2::new(0.0, radius), DVec2::new(0.0, -radius));
    round(feature, frame, vec![arc, axis], tol)
}

/// A ring torus about `frame.z` through the frame's origin: tube centre circle of radius
/// `major` in the frame's `x`-`y` plane, tube radius `minor`. One face `feature.side`, closed
/// in both directions (two seams).
///
/// # Errors
/// `InvalidParameter` unless `major > minor > 0` (finite).
pub fn make_torus(
    feature: &str,
    frame: Frame,
    major: f64,
    minor: f64,
    tol: &Tolerance,
) -> Result<(Body, History)> {
    check("torus minor radius", minor, minor > tol.linear)?;
    check(
        "torus major radius (must exceed the minor radius)",
        major,
        major > minor + tol.linear,
    )?;
    let tube = ProfileSegment {
        source: "side".into(),
        curve: Curve2::circle_ccw(DVec2::new(major, 0.0), minor),
        range: Interval::new(0.0, std::f64::consts::TAU),
    };
    round(feature, frame, vec![tube], tol)
}
