//! Plane/cone: circles (plane across the axis), rays through the apex, and ellipses (a plane
//! no generatrix parallels). Parabolas and hyperbolas have no exact curve kind yet and are
//! left to a later stage (`NotAnalytic`).

use super::{parallel, SurfaceIntersection};
use crate::geom::Plane;
use crate::geom::{Circle, Cone, Curve, Ellipse, Line};
use crate::math::Frame;
use crate::Tolerance;

/// Sections of a single-nappe cone (apex `A`, axis `z`, half angle `a`):
/// - plane across the axis at height `h` above the apex: the circle of radius `h tan a`
///   (`h > 0`), the apex point (`h = 0`) or nothing (`h < 0`);
/// - plane through the apex: the generatrices `g(u) = sin a (cos u x + sin u y) + cos a z`
///   with `n . g(u) = 0`, as rays from the apex (`Line` with origin `A`, valid for `t >= 0`):
///   two rays, one tangent ray, or only the apex;
/// - a plane off the apex that no generatrix parallels: an ellipse (or nothing when it cuts
///   only the other nappe), see [`oblique_ellipse`];
/// - anything else (parabolas, hyperbolas): `NotAnalytic`.
pub(crate) fn intersect(p: &Plane, c: &Cone, tol: &Tolerance) -> SurfaceIntersection {
    let n = p.frame.z;
    let f = &c.frame;
    let apex = c.apex();
    let (sa, ca) = c.half_angle.sin_cos();
    if parallel(n, f.z, tol) {
        let h = (p.frame.origin - apex).dot(f.z);
        if h.abs() <= tol.linear {
            return SurfaceIntersection::Points(vec![apex]);
        }
        if h < 0.0 {
            return SurfaceIntersection::Empty;
        }
        let frame = Frame {
            origin: apex + f.z * h,
            ..*f
        };
        return SurfaceIntersection::Curves(vec![Curve::Circle(Circle {
            frame,
            radius: h * sa / ca,
        })]);
    }
    // n . g(u) = rho sa cos(u - phi) + nz ca with (rho, phi) the polar form of n's x, y parts;
    // |k| > 1 means no generatrix is parallel to the plane.
    let (nx, ny, nz) = (n.dot(f.x), n.dot(f.y), n.dot(f.z));
    let rho = nx.hypot(ny);
    let phi = ny.atan2(nx);
    let k = -nz * ca / (rho * sa);
    if (apex - p.frame.origin).dot(n).abs() > tol.linear {
        if k.abs() - 1.0 > tol.angular {
            return oblique_ellipse(p, c, (nx * f.x + ny * f.y) / rho);
        }
        // Parabola or hyperbola: no exact curve kind for them yet.
        return SurfaceIntersection::NotAnalytic;
    }
    let ray = |u: f64| {
        let dir = (f.x * u.cos() + f.y * u.sin()) * sa + f.z * ca;
        Curve::Line(Line {
            origin: apex,
            dir: dir.normalize(),
        })
    };
    if k.abs() - 1.0 > tol.angular {
        return SurfaceIntersection::Points(vec![apex]);
    }
    if (k.abs() - 1.0).abs() <= tol.angular {
        return SurfaceIntersection::Tangent(vec![ray(phi + k.clamp(-1.0, 1.0).acos())]);
    }
    let w = k.acos();
    SurfaceIntersection::Curves(vec![ray(phi + w), ray(phi - w)])
}

/// The ellipse cut by a plane that meets every generatrix line (no generatrix parallel to it).
/// In the meridian plane spanned by the axis `z` and `e1` (the direction of the plane normal's
/// part across the axis), the generatrices `g± = ±sin a e1 + cos a z` meet the plane at
/// `P± = A + t± g±` with `t± = (o - A).n / g±.n`: the ends of the major axis. Both `t±` have
/// the sign of the plane's height above the apex; negative means the other nappe (empty).
/// The minor semi-axis `b` follows from the centre `Q`: at its height `hq` above the apex the
/// cone has radius `hq tan a`, and `Q` is `dq` from the axis in the meridian plane, so
/// `b = sqrt((hq tan a)^2 - dq^2)`. The frame is `x` along the major axis, `z` the plane normal.
fn oblique_ellipse(p: &Plane, c: &Cone, e1: glam::DVec3) -> SurfaceIntersection {
    let (n, z, apex) = (p.frame.z, c.frame.z, c.apex());
    let (sa, ca) = c.half_angle.sin_cos();
    let lift = (p.frame.origin - apex).dot(n);
    let gp = e1 * sa + z * ca;
    let gm = -e1 * sa + z * ca;
    let (tp, tm) = (lift / gp.dot(n), lift / gm.dot(n));
    if tp <= 0.0 || tm <= 0.0 {
        return SurfaceIntersection::Empty;
    }
    let (pp, pm) = (apex + gp * tp, apex + gm * tm);
    let centre = (pp + pm) * 0.5;
    let major = pp.distance(pm) * 0.5;
    let x = (pp - pm) / (2.0 * major);
    let hq = (centre - apex).dot(z);
    let dq = ((centre - apex) - z * hq).length();
    let cone_r = hq * sa / ca;
    let minor = (cone_r * cone_r - dq * dq).max(0.0).sqrt();
    let frame = Frame {
        origin: centre,
        x,
        y: n.cross(x),
        z: n,
    };
    let (major, minor, frame) = if major >= minor {
        (major, minor, frame)
    } else {
        // Cannot happen for a real section (the major axis lies in the meridian), but keep
        // the Ellipse invariant `major >= minor` if rounding ever says otherwise.
        (
            minor,
            major,
            Frame {
                origin: centre,
                x: frame.y,
                y: -frame.x,
                z: n,
            },
        )
    };
    SurfaceIntersection::Curves(vec![Curve::Ellipse(Ellipse {
        frame,
        major,
        minor,
    })])
}

/// The generatrix direction at `u` (test support).
#[cfg(test)]
fn generatrix(c: &Cone, u: f64) -> glam::DVec3 {
    let (sa, ca) = c.half_angle.sin_cos();
    (c.frame.x * u.cos() + c.frame.y * u.sin()) * sa + c.frame.z * ca
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Surface;
    use crate::intersect::max_off;
    use glam::DVec3;
    use std::f64::consts::{FRAC_PI_4, TAU};

    fn cone() -> Cone {
        // Radius 1 at the frame origin, 45 degrees: apex at z = -1.
        Cone {
            frame: Frame::WORLD,
            radius: 1.0,
            half_angle: FRAC_PI_4,
        }
    }

    #[test]
    fn perpendicular_plane_circle_and_apex_point() {
        let tol = Tolerance::default();
        let at = |z: f64| Plane {
            frame: Frame::from_z(DVec3::new(0.3, 0.0, z), DVec3::Z).unwrap(),
        };
        let SurfaceIntersection::Curves(cs) = intersect(&at(2.0), &cone(), &tol) else {
            panic!()
        };
        let Curve::Circle(ci) = cs[0] else { panic!() };
        assert!((ci.radius - 3.0).abs() < 1e-14, "{}", ci.radius);
        let off = max_off(
            &Surface::Plane(at(2.0)),
            &Surface::Cone(cone()),
            &cs[0],
            0.0,
            TAU,
        );
        assert!(off <= 1e-12, "{off}");
        assert_eq!(
            intersect(&at(-1.0), &cone(), &tol),
            SurfaceIntersection::Points(vec![cone().apex()])
        );
        assert_eq!(
            intersect(&at(-1.5), &cone(), &tol),
            SurfaceIntersection::Empty
        );
    }

    #[test]
    fn plane_through_axis_gives_two_rays_at_the_half_angle() {
        let tol = Tolerance::default();
        let p = Plane {
            frame: Frame::from_z(DVec3::new(0.0, 0.0, 5.0), DVec3::Y).unwrap(),
        };
        let SurfaceIntersection::Curves(cs) = intersect(&p, &cone(), &tol) else {
            panic!()
        };
        assert_eq!(cs.len(), 2);
        for c in &cs {
            let Curve::Line(l) = c else { panic!() };
            assert!((l.dir.dot(DVec3::Z) - FRAC_PI_4.cos()).abs() < 1e-15);
            let off = max_off(&Surface::Plane(p), &Surface::Cone(cone()), c, 0.0, 20.0);
            assert!(off <= 1e-12, "{off}");
        }
        // A plane through the apex steeper than the cone is tangent along one generatrix.
        let g = generatrix(&cone(), 0.4);
        let tangent_n = g.cross(DVec3::new(-0.4f64.sin(), 0.4f64.cos(), 0.0));
        let tp = Plane {
            frame: Frame::from_z(cone().apex(), tangent_n).unwrap(),
        };
        let SurfaceIntersection::Tangent(ts) = intersect(
            &tp,
            &cone(),
            &Tolerance {
                angular: 1e-9,
                ..tol
            },
        ) else {
            panic!("{:?}", intersect(&tp, &cone(), &tol))
        };
        let Curve::Line(l) = ts[0] else { panic!() };
        assert!(l.dir.distance(g) < 1e-7, "{} vs {}", l.dir, g);
        // A plane through the apex flatter than the cone meets it only there.
        let flat = Plane {
            frame: Frame::from_z(cone().apex(), DVec3::new(0.2, 0.0, 1.0)).unwrap(),
        };
        assert_eq!(
            intersect(&flat, &cone(), &tol),
            SurfaceIntersection::Points(vec![cone().apex()])
        );
    }

    #[test]
    fn tilted_plane_cuts_the_meridian_closed_form_ellipse() {
        // 45 degree cone, plane tilted 30 degrees crossing the axis 1 above the apex:
        // D = cos^2 30 - sin^2 45 = 1/4, major = sin 45 cos 45 cos 30 / D = sqrt 3,
        // minor = sin 45 cos 30 / sqrt D = sqrt(3/2).
        let tol = Tolerance::default();
        let k = cone();
        let b = std::f64::consts::FRAC_PI_6;
        let p = Plane {
            frame: Frame::from_z(k.apex() + DVec3::Z, DVec3::new(b.sin(), 0.0, b.cos())).unwrap(),
        };
        let SurfaceIntersection::Curves(cs) = intersect(&p, &k, &tol) else {
            panic!()
        };
        let Curve::Ellipse(e) = cs[0] else {
            panic!("{cs:?}")
        };
        assert!((e.major - 3f64.sqrt()).abs() < 1e-14, "{}", e.major);
        assert!((e.minor - 1.5f64.sqrt()).abs() < 1e-14, "{}", e.minor);
        let off = max_off(&Surface::Plane(p), &Surface::Cone(k), &cs[0], 0.0, TAU);
        assert!(off <= 1e-12, "{off}");
    }
}
