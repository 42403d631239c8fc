//! Plane/cone: the cases whose section is a circle or lines through the apex. Oblique planes
//! not through the apex cut conics (ellipse, parabola, hyperbola) and are left to a later
//! stage (`NotAnalytic`).

use super::{parallel, SurfaceIntersection};
use crate::geom::Plane;
use crate::geom::{Circle, Cone, Curve, Line};
use crate::math::Frame;
use crate::Tolerance;

/// Sections of a single-nappe cone (apex `A`, axis `z`, half angle `a`):
/// - plane across the axis at height `h` above the apex: the circle of radius `h tan a`
///   (`h > 0`), the apex point (`h = 0`) or nothing (`h < 0`);
/// - plane through the apex: the generatrices `g(u) = sin a (cos u x + sin u y) + cos a z`
///   with `n . g(u) = 0`, as rays from the apex (`Line` with origin `A`, valid for `t >= 0`):
///   two rays, one tangent ray, or only the apex;
/// - anything else: `NotAnalytic`.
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
    if (apex - p.frame.origin).dot(n).abs() > tol.linear {
        return SurfaceIntersection::NotAnalytic;
    }
    // n . g(u) = rho sa cos(u - phi) + nz ca with (rho, phi) the polar form of n's x, y parts.
    let (nx, ny, nz) = (n.dot(f.x), n.dot(f.y), n.dot(f.z));
    let rho = nx.hypot(ny);
    let phi = ny.atan2(nx);
    let k = -nz * ca / (rho * sa);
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
}
