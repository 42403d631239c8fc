//! A catalogue of test solids with closed-form mass properties, shared by the tests of every
//! crate (tessellation, mass properties, checks, exporters) and by the benchmarks.
//!
//! Each entry's `exact` values are computed from formulas written here independently of the
//! kernel's integrators, so a test comparing `kernel::props` against them has an independent
//! truth.

use std::f64::consts::PI;

use glam::DVec3;

use crate::math::Frame;
use crate::ops;
use crate::{Body, Tolerance};

/// Closed-form mass properties of a fixture.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Exact {
    pub volume: f64,
    pub area: f64,
    pub centroid: DVec3,
}

/// A named test solid and its exact properties.
#[derive(Clone, Debug)]
pub struct Fixture {
    pub name: &'static str,
    pub body: Body,
    pub exact: Exact,
}

/// Every fixture. Building them must not fail; a failure is a kernel bug, reported as an error.
pub fn catalogue() -> Result<Vec<Fixture>, crate::KernelError> {
    let tol = Tolerance::default();
    let mut out = Vec::new();

    let (a, b, c) = (10.0, 20.0, 30.0);
    let corner = DVec3::new(-1.0, 2.0, 3.0);
    out.push(Fixture {
        name: "box",
        body: ops::make_box("box1", corner, DVec3::new(a, b, c), &tol)?.0,
        exact: Exact {
            volume: a * b * c,
            area: 2.0 * (a * b + b * c + a * c),
            centroid: corner + 0.5 * DVec3::new(a, b, c),
        },
    });

    let (r, h) = (4.0, 12.0);
    let frame = Frame::from_z_x(DVec3::new(1.0, -2.0, 0.5), DVec3::new(1.0, 1.0, 2.0), DVec3::X)
        .ok_or_else(|| crate::KernelError::Internal("fixture frame".into()))?;
    out.push(Fixture {
        name: "cylinder_tilted",
        body: ops::make_cylinder("cyl1", frame, r, h, &tol)?.0,
        exact: Exact {
            volume: PI * r * r * h,
            area: 2.0 * PI * r * (r + h),
            centroid: frame.origin + frame.z * (0.5 * h),
        },
    });
    extrude_fixtures(&tol, &mut out)?;
    Ok(out)
}

// ---- extrude and transform fixtures (engineer: extrude) ----

/// Extruded and transformed fixtures: a plate with two round holes and a slot on a tilted
/// sketch plane, an extruded ellipse, a symmetric extrusion of an arc-bounded (rounded
/// rectangle) profile, and a mirrored box. Exact values from area/perimeter/centroid formulas.
fn extrude_fixtures(tol: &Tolerance, out: &mut Vec<Fixture>) -> Result<(), crate::KernelError> {
    use crate::geom::{Curve2, Interval};
    use crate::geom::Plane;
    use crate::ops::{Extent, Profile, ProfileLoop, ProfileSegment};
    use glam::DVec2;

    let bad_frame = || crate::KernelError::Internal("fixture frame".into());
    let seg = |src: &str, curve: Curve2, lo: f64, hi: f64| ProfileSegment { source: src.into(), curve, range: Interval::new(lo, hi) };
    let line = |src: &str, a: DVec2, b: DVec2| seg(src, Curve2::line(a, b - a), 0.0, 1.0);
    let arc = |src: &str, c: DVec2, r: f64, a0: f64, a1: f64| seg(src, Curve2::circle_ccw(c, r), a0, a1);

    // Plate W x H x T with holes of radius r at (10, 10), (10, 30) and a slot (centres (25, 20)
    // and (25 + L, 20), radius rs), on a tilted plane.
    let (w, h, t, r, l, rs) = (60.0, 40.0, 8.0, 3.0, 15.0, 4.0);
    let plane = Frame::from_z_x(DVec3::new(5.0, -3.0, 2.0), DVec3::new(0.2, -0.3, 1.0), DVec3::X).ok_or_else(bad_frame)?;
    let v = DVec2::new;
    let outer = ProfileLoop {
        segments: vec![
            line("sk1.l1", v(0.0, 0.0), v(w, 0.0)),
            line("sk1.l2", v(w, 0.0), v(w, h)),
            line("sk1.l3", v(w, h), v(0.0, h)),
            line("sk1.l4", v(0.0, h), v(0.0, 0.0)),
        ],
    };
    let hole = |src: &str, c: DVec2| ProfileLoop { segments: vec![arc(src, c, r, 0.0, 2.0 * PI)] };
    let (s0, s1) = (v(25.0, 20.0), v(25.0 + l, 20.0));
    let slot = ProfileLoop {
        segments: vec![
            line("sk1.s1", s0 - v(0.0, rs), s1 - v(0.0, rs)),
            arc("sk1.s2", s1, rs, -0.5 * PI, 0.5 * PI),
            line("sk1.s3", s1 + v(0.0, rs), s0 + v(0.0, rs)),
            arc("sk1.s4", s0, rs, 0.5 * PI, 1.5 * PI),
        ],
    };
    let (c1, c2) = (v(10.0, 10.0), v(10.0, 30.0));
    let profile = Profile { id: "sk1".into(), plane, outer, holes: vec![hole("sk1.c1", c1), hole("sk1.c2", c2), slot] };
    let a_rect = w * h;
    let a_hole = PI * r * r;
    let a_slot = 2.0 * rs * l + PI * rs * rs;
    let area2d = a_rect - 2.0 * a_hole - a_slot;
    let cen2d = (v(w / 2.0, h / 2.0) * a_rect - (c1 + c2) * a_hole - (s0 + s1) * 0.5 * a_slot) / area2d;
    let perimeter = 2.0 * (w + h) + 2.0 * 2.0 * PI * r + 2.0 * l + 2.0 * PI * rs;
    out.push(Fixture {
        name: "plate_holes_slot",
        body: ops::extrude("pad1", &profile, Extent::Distance(t), tol)?.0,
        exact: Exact { volume: area2d * t, area: 2.0 * area2d + perimeter * t, centroid: plane.to_world(cen2d.x, cen2d.y, 0.5 * t) },
    });

    // An ellipse (semi-axes a, b, rotated axes) extruded by hz. Perimeter by the Gauss-Kummer
    // series pi (a + b) sum_n binom(1/2, n)^2 q^n, q = ((a - b) / (a + b))^2, summed to
    // convergence.
    let (ea, eb, hz) = (5.0, 2.0, 7.0);
    let centre = v(1.0, 2.0);
    let ex = v(0.6, 0.8);
    let ellipse = seg("sk2.e1", Curve2::Ellipse { center: centre, x: ex, y: ex.perp(), major: ea, minor: eb }, 0.0, 2.0 * PI);
    let profile = Profile { id: "sk2".into(), plane: Frame::WORLD, outer: ProfileLoop { segments: vec![ellipse] }, holes: vec![] };
    let q = ((ea - eb) / (ea + eb)).powi(2);
    let (mut sum, mut coef, mut qn) = (1.0, 1.0, 1.0);
    for n in 1..60 {
        coef *= (0.5 - (n - 1) as f64) / n as f64; // binom(1/2, n)
        qn *= q;
        sum += coef * coef * qn;
    }
    let perim = PI * (ea + eb) * sum;
    out.push(Fixture {
        name: "ellipse_extruded",
        body: ops::extrude("pad2", &profile, Extent::Distance(hz), tol)?.0,
        exact: Exact {
            volume: PI * ea * eb * hz,
            area: 2.0 * PI * ea * eb + perim * hz,
            centroid: DVec3::new(centre.x, centre.y, 0.5 * hz),
        },
    });

    // A rounded rectangle (4 lines, 4 quarter arcs of radius rc) extruded symmetrically.
    let (rw, rh, rc, total) = (12.0, 8.0, 2.0, 6.0);
    let k = |x: f64, y: f64| v(x, y);
    let rounded = ProfileLoop {
        segments: vec![
            line("sk3.l1", k(rc, 0.0), k(rw - rc, 0.0)),
            arc("sk3.a1", k(rw - rc, rc), rc, -0.5 * PI, 0.0),
            line("sk3.l2", k(rw, rc), k(rw, rh - rc)),
            arc("sk3.a2", k(rw - rc, rh - rc), rc, 0.0, 0.5 * PI),
            line("sk3.l3", k(rw - rc, rh), k(rc, rh)),
            arc("sk3.a3", k(rc, rh - rc), rc, 0.5 * PI, PI),
            line("sk3.l4", k(0.0, rh - rc), k(0.0, rc)),
            arc("sk3.a4", k(rc, rc), rc, PI, 1.5 * PI),
        ],
    };
    let plane3 = Frame::from_z_x(DVec3::new(-2.0, 1.0, 4.0), DVec3::new(1.0, 0.5, 0.0), DVec3::Z).ok_or_else(bad_frame)?;
    let profile = Profile { id: "sk3".into(), plane: plane3, outer: rounded, holes: vec![] };
    let a3 = rw * rh - (4.0 - PI) * rc * rc;
    let p3 = 2.0 * (rw + rh) - 8.0 * rc + 2.0 * PI * rc;
    out.push(Fixture {
        name: "rounded_rect_symmetric",
        body: ops::extrude("pad3", &profile, Extent::Symmetric(total), tol)?.0,
        exact: Exact { volume: a3 * total, area: 2.0 * a3 + p3 * total, centroid: plane3.to_world(rw / 2.0, rh / 2.0, 0.0) },
    });

    // A box mirrored in a slanted plane.
    let (bx, by, bz) = (3.0, 4.0, 5.0);
    let corner = DVec3::new(1.0, 2.0, 3.0);
    let (boxb, _) = ops::make_box("box2", corner, DVec3::new(bx, by, bz), tol)?;
    let mplane = Plane { frame: Frame::from_z(DVec3::new(0.5, 0.0, 0.0), DVec3::new(1.0, 1.0, 0.0)).ok_or_else(bad_frame)? };
    let n = mplane.frame.z;
    let c = corner + 0.5 * DVec3::new(bx, by, bz);
    out.push(Fixture {
        name: "box_mirrored",
        body: ops::mirror(&boxb, &mplane, tol)?,
        exact: Exact {
            volume: bx * by * bz,
            area: 2.0 * (bx * by + by * bz + bx * bz),
            centroid: c - 2.0 * (c - mplane.frame.origin).dot(n) * n,
        },
    });
    Ok(())
}
// ---- end of extrude and transform fixtures ----
