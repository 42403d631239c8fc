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
    let frame = Frame::from_z_x(
        DVec3::new(1.0, -2.0, 0.5),
        DVec3::new(1.0, 1.0, 2.0),
        DVec3::X,
    )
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
    revolve_fixtures(&tol, &mut out)?;
    Ok(out)
}

// ---- extrude and transform fixtures (engineer: extrude) ----

/// Extruded and transformed fixtures: a plate with two round holes and a slot on a tilted
/// sketch plane, an extruded ellipse, a symmetric extrusion of an arc-bounded (rounded
/// rectangle) profile, and a mirrored box. Exact values from area/perimeter/centroid formulas.
fn extrude_fixtures(tol: &Tolerance, out: &mut Vec<Fixture>) -> Result<(), crate::KernelError> {
    use crate::geom::Plane;
    use crate::geom::{Curve2, Interval};
    use crate::ops::{Extent, Profile, ProfileLoop, ProfileSegment};
    use glam::DVec2;

    let bad_frame = || crate::KernelError::Internal("fixture frame".into());
    let seg = |src: &str, curve: Curve2, lo: f64, hi: f64| ProfileSegment {
        source: src.into(),
        curve,
        range: Interval::new(lo, hi),
    };
    let line = |src: &str, a: DVec2, b: DVec2| seg(src, Curve2::line(a, b - a), 0.0, 1.0);
    let arc =
        |src: &str, c: DVec2, r: f64, a0: f64, a1: f64| seg(src, Curve2::circle_ccw(c, r), a0, a1);

    // Plate W x H x T with holes of radius r at (10, 10), (10, 30) and a slot (centres (25, 20)
    // and (25 + L, 20), radius rs), on a tilted plane.
    let (w, h, t, r, l, rs) = (60.0, 40.0, 8.0, 3.0, 15.0, 4.0);
    let plane = Frame::from_z_x(
        DVec3::new(5.0, -3.0, 2.0),
        DVec3::new(0.2, -0.3, 1.0),
        DVec3::X,
    )
    .ok_or_else(bad_frame)?;
    let v = DVec2::new;
    let outer = ProfileLoop {
        segments: vec![
            line("sk1.l1", v(0.0, 0.0), v(w, 0.0)),
            line("sk1.l2", v(w, 0.0), v(w, h)),
            line("sk1.l3", v(w, h), v(0.0, h)),
            line("sk1.l4", v(0.0, h), v(0.0, 0.0)),
        ],
    };
    let hole = |src: &str, c: DVec2| ProfileLoop {
        segments: vec![arc(src, c, r, 0.0, 2.0 * PI)],
    };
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
    let profile = Profile {
        id: "sk1".into(),
        plane,
        outer,
        holes: vec![hole("sk1.c1", c1), hole("sk1.c2", c2), slot],
    };
    let a_rect = w * h;
    let a_hole = PI * r * r;
    let a_slot = 2.0 * rs * l + PI * rs * rs;
    let area2d = a_rect - 2.0 * a_hole - a_slot;
    let cen2d =
        (v(w / 2.0, h / 2.0) * a_rect - (c1 + c2) * a_hole - (s0 + s1) * 0.5 * a_slot) / area2d;
    let perimeter = 2.0 * (w + h) + 2.0 * 2.0 * PI * r + 2.0 * l + 2.0 * PI * rs;
    out.push(Fixture {
        name: "plate_holes_slot",
        body: ops::extrude("pad1", &profile, Extent::Distance(t), tol)?.0,
        exact: Exact {
            volume: area2d * t,
            area: 2.0 * area2d + perimeter * t,
            centroid: plane.to_world(cen2d.x, cen2d.y, 0.5 * t),
        },
    });

    // An ellipse (semi-axes a, b, rotated axes) extruded by hz. Perimeter by the Gauss-Kummer
    // series pi (a + b) sum_n binom(1/2, n)^2 q^n, q = ((a - b) / (a + b))^2, summed to
    // convergence.
    let (ea, eb, hz) = (5.0, 2.0, 7.0);
    let centre = v(1.0, 2.0);
    let ex = v(0.6, 0.8);
    let ellipse = seg(
        "sk2.e1",
        Curve2::Ellipse {
            center: centre,
            x: ex,
            y: ex.perp(),
            major: ea,
            minor: eb,
        },
        0.0,
        2.0 * PI,
    );
    let profile = Profile {
        id: "sk2".into(),
        plane: Frame::WORLD,
        outer: ProfileLoop {
            segments: vec![ellipse],
        },
        holes: vec![],
    };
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
    let plane3 = Frame::from_z_x(
        DVec3::new(-2.0, 1.0, 4.0),
        DVec3::new(1.0, 0.5, 0.0),
        DVec3::Z,
    )
    .ok_or_else(bad_frame)?;
    let profile = Profile {
        id: "sk3".into(),
        plane: plane3,
        outer: rounded,
        holes: vec![],
    };
    let a3 = rw * rh - (4.0 - PI) * rc * rc;
    let p3 = 2.0 * (rw + rh) - 8.0 * rc + 2.0 * PI * rc;
    out.push(Fixture {
        name: "rounded_rect_symmetric",
        body: ops::extrude("pad3", &profile, Extent::Symmetric(total), tol)?.0,
        exact: Exact {
            volume: a3 * total,
            area: 2.0 * a3 + p3 * total,
            centroid: plane3.to_world(rw / 2.0, rh / 2.0, 0.0),
        },
    });

    // A box mirrored in a slanted plane.
    let (bx, by, bz) = (3.0, 4.0, 5.0);
    let corner = DVec3::new(1.0, 2.0, 3.0);
    let (boxb, _) = ops::make_box("box2", corner, DVec3::new(bx, by, bz), tol)?;
    let mplane = Plane {
        frame: Frame::from_z(DVec3::new(0.5, 0.0, 0.0), DVec3::new(1.0, 1.0, 0.0))
            .ok_or_else(bad_frame)?,
    };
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

// ---- round primitive and revolve fixtures (engineer: revolve) ----

/// Exact properties of a polygon in the meridian half-plane `(rho, h)` of frame `g` (axis
/// `g.z`, sweep from `g.x` towards `g.y`) revolved by `a` radians, by Pappus and Guldinus:
/// `V = a ∫∫ rho dA`, lateral area = sum of edge length x mid radius x `a` (plus the two caps
/// for a partial turn), centroid `(∫∫rho² dA sin a, ∫∫rho² dA (1 - cos a), a ∫∫rho h dA) / V`
/// (zero off-axis components for a full turn). Area integrals by the polygon vertex formulas.
fn pappus_polygon(g: &Frame, pts: &[(f64, f64)], a: f64) -> Exact {
    let n = pts.len();
    let (mut area, mut i_rho, mut i_rho2, mut i_rho_h, mut lateral) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for i in 0..n {
        let (x0, y0) = pts[i];
        let (x1, y1) = pts[(i + 1) % n];
        let c = x0 * y1 - x1 * y0;
        area += c / 2.0;
        i_rho += c * (x0 + x1) / 6.0;
        i_rho2 += c * (x0 * x0 + x0 * x1 + x1 * x1) / 12.0;
        i_rho_h += c * (x0 * y1 + 2.0 * x0 * y0 + 2.0 * x1 * y1 + x1 * y0) / 24.0;
        lateral += (x1 - x0).hypot(y1 - y0) * 0.5 * (x0 + x1) * a;
    }
    let full = (a - std::f64::consts::TAU).abs() < 1e-15;
    let volume = i_rho * a;
    let local = if full {
        DVec3::new(0.0, 0.0, i_rho_h * a / volume)
    } else {
        DVec3::new(
            i_rho2 * a.sin() / volume,
            i_rho2 * (1.0 - a.cos()) / volume,
            i_rho_h * a / volume,
        )
    };
    let caps = if full { 0.0 } else { 2.0 * area };
    Exact {
        volume,
        area: lateral + caps,
        centroid: g.to_world(local.x, local.y, local.z),
    }
}

/// A counter-clockwise polygon in the meridian half-plane of `g` as a profile on the plane
/// `(g.x, g.z)`, with segment sources `{id}.l1`, `{id}.l2`, ...
fn meridian_polygon(id: &str, g: &Frame, pts: &[(f64, f64)]) -> crate::ops::Profile {
    use crate::geom::{Curve2, Interval};
    use crate::ops::{Profile, ProfileLoop, ProfileSegment};
    use glam::DVec2;
    let n = pts.len();
    let segments = (0..n)
        .map(|i| {
            let a = DVec2::new(pts[i].0, pts[i].1);
            let b = DVec2::new(pts[(i + 1) % n].0, pts[(i + 1) % n].1);
            ProfileSegment {
                source: format!("{id}.l{}", i + 1),
                curve: Curve2::line(a, b - a),
                range: Interval::new(0.0, 1.0),
            }
        })
        .collect();
    let plane = Frame {
        origin: g.origin,
        x: g.x,
        y: g.z,
        z: g.x.cross(g.z),
    };
    Profile {
        id: id.into(),
        plane,
        outer: ProfileLoop { segments },
        holes: vec![],
    }
}

/// Cone frustum, cone with apex, sphere, torus (closed forms), a 120-degree revolve of a
/// rectangle and a full revolve of a flange half-section (bore, plate, raised hub with a
/// chamfer), both by Pappus/Guldinus.
fn revolve_fixtures(tol: &Tolerance, out: &mut Vec<Fixture>) -> Result<(), crate::KernelError> {
    use crate::ops::{Angle, Axis};
    let bad_frame = || crate::KernelError::Internal("fixture frame".into());
    let tilted = Frame::from_z_x(
        DVec3::new(-3.0, 1.0, 2.0),
        DVec3::new(0.2, -1.0, 0.6),
        DVec3::new(1.0, 0.3, 0.0),
    )
    .ok_or_else(bad_frame)?;

    let (r1, r2, h): (f64, f64, f64) = (5.0, 2.0, 7.0);
    let slant = (h * h + (r1 - r2) * (r1 - r2)).sqrt();
    let zc = h * (r1 * r1 + 2.0 * r1 * r2 + 3.0 * r2 * r2) / (4.0 * (r1 * r1 + r1 * r2 + r2 * r2));
    out.push(Fixture {
        name: "cone_frustum",
        body: ops::make_cone("cone1", tilted, r1, r2, h, tol)?.0,
        exact: Exact {
            volume: PI * h * (r1 * r1 + r1 * r2 + r2 * r2) / 3.0,
            area: PI * (r1 + r2) * slant + PI * (r1 * r1 + r2 * r2),
            centroid: tilted.origin + tilted.z * zc,
        },
    });

    let (r, h): (f64, f64) = (3.0, 8.0);
    out.push(Fixture {
        name: "cone_apex",
        body: ops::make_cone("cone2", Frame::WORLD, r, 0.0, h, tol)?.0,
        exact: Exact {
            volume: PI * r * r * h / 3.0,
            area: PI * r * r + PI * r * (r * r + h * h).sqrt(),
            centroid: DVec3::new(0.0, 0.0, h / 4.0),
        },
    });

    let r = 4.25;
    let centre = Frame {
        origin: DVec3::new(2.0, -1.0, 3.0),
        ..Frame::WORLD
    };
    out.push(Fixture {
        name: "sphere",
        body: ops::make_sphere("sph1", centre, r, tol)?.0,
        exact: Exact {
            volume: 4.0 / 3.0 * PI * r * r * r,
            area: 4.0 * PI * r * r,
            centroid: centre.origin,
        },
    });

    let (big, small) = (7.0, 2.0);
    out.push(Fixture {
        name: "torus",
        body: ops::make_torus("tor1", tilted, big, small, tol)?.0,
        exact: Exact {
            volume: 2.0 * PI * PI * big * small * small,
            area: 4.0 * PI * PI * big * small,
            centroid: tilted.origin,
        },
    });

    // A rectangle [2, 5] x [1, 4] revolved by 120 degrees about the world z axis through
    // (1, 2, -3).
    let g = Frame {
        origin: DVec3::new(1.0, 2.0, -3.0),
        ..Frame::WORLD
    };
    let rect = [(2.0, 1.0), (5.0, 1.0), (5.0, 4.0), (2.0, 4.0)];
    let a = 120f64.to_radians();
    let profile = meridian_polygon("sk_rev1", &g, &rect);
    out.push(Fixture {
        name: "revolve_rect_120",
        body: ops::revolve(
            "rev1",
            &profile,
            Axis {
                origin: g.origin,
                dir: g.z,
            },
            Angle::Partial(a),
            tol,
        )?
        .0,
        exact: pappus_polygon(&g, &rect, a),
    });

    // Flange half-section: bore 10, plate radius 40 x 6 thick, hub radius 20 rising 12 above
    // the plate with a 2 mm 45-degree chamfer on its top outer edge.
    let (bore, plate_r, plate_t, hub_r, hub_h, ch) = (10.0, 40.0, 6.0, 20.0, 12.0, 2.0);
    let top = plate_t + hub_h;
    let flange = [
        (bore, 0.0),
        (plate_r, 0.0),
        (plate_r, plate_t),
        (hub_r, plate_t),
        (hub_r, top - ch),
        (hub_r - ch, top),
        (bore, top),
    ];
    let profile = meridian_polygon("sk_rev2", &tilted, &flange);
    out.push(Fixture {
        name: "revolve_flange",
        body: ops::revolve(
            "rev2",
            &profile,
            Axis {
                origin: tilted.origin,
                dir: tilted.z,
            },
            Angle::Full,
            tol,
        )?
        .0,
        exact: pappus_polygon(&tilted, &flange, std::f64::consts::TAU),
    });
    Ok(())
}
// ---- end of round primitive and revolve fixtures ----
