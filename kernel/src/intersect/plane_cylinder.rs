//! Plane/cylinder: a circle (plane across the axis), an ellipse (oblique plane), or zero, one
//! (tangent) or two lines (plane parallel to the axis).

use glam::DVec3;

use super::{parallel, SurfaceIntersection};
use crate::geom::{Circle, Curve, Cylinder, Ellipse, Line, Plane};
use crate::math::Frame;
use crate::Tolerance;

/// Exact section of a cylinder by a plane. The circle keeps the cylinder's frame axes, so its
/// parameter equals the cylinder's `u`. The ellipse has semi-axes `r / |cos t|` (along the
/// plane's steepest direction, the frame's `x`) and `r` (perpendicular to the axis, the
/// frame's `y`), where `t` is the angle between the plane normal and the axis.
pub(crate) fn intersect(p: &Plane, c: &Cylinder, tol: &Tolerance) -> SurfaceIntersection {
    let (n, z, r) = (p.frame.z, c.frame.z, c.radius);
    let cos = n.dot(z);
    if parallel(n, z, tol) {
        let t = (p.frame.origin - c.frame.origin).dot(n) / cos;
        let frame = Frame {
            origin: c.frame.origin + z * t,
            ..c.frame
        };
        return SurfaceIntersection::Curves(vec![Curve::Circle(Circle { frame, radius: r })]);
    }
    if cos.abs() <= tol.angular {
        return parallel_lines(p.frame.origin, n, c, tol);
    }
    let centre = c.frame.origin + z * ((p.frame.origin - c.frame.origin).dot(n) / cos);
    let minor_dir = n.cross(z).normalize();
    let major_dir = minor_dir.cross(n);
    let frame = Frame {
        origin: centre,
        x: major_dir,
        y: minor_dir,
        z: n,
    };
    SurfaceIntersection::Curves(vec![Curve::Ellipse(Ellipse {
        frame,
        major: r / cos.abs(),
        minor: r,
    })])
}

/// Lines where the plane through `o` with unit normal `n` (parallel to the cylinder's axis)
/// cuts the cylinder: none, one tangent line, or two.
pub(crate) fn parallel_lines(
    o: DVec3,
    n: DVec3,
    c: &Cylinder,
    tol: &Tolerance,
) -> SurfaceIntersection {
    let s = (c.frame.origin - o).dot(n);
    let foot = c.frame.origin - n * s;
    let z = c.frame.z;
    let gap = s.abs() - c.radius;
    if gap > tol.linear {
        return SurfaceIntersection::Empty;
    }
    if gap.abs() <= tol.linear {
        return SurfaceIntersection::Tangent(vec![Curve::Line(Line {
            origin: foot,
            dir: z,
        })]);
    }
    let half = (c.radius * c.radius - s * s).sqrt();
    let w = n.cross(z).normalize();
    SurfaceIntersection::Curves(vec![
        Curve::Line(Line {
            origin: foot + w * half,
            dir: z,
        }),
        Curve::Line(Line {
            origin: foot - w * half,
            dir: z,
        }),
    ])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Surface;
    use crate::intersect::max_off;
    use std::f64::consts::TAU;

    fn cyl(r: f64) -> Cylinder {
        Cylinder {
            frame: Frame::WORLD,
            radius: r,
        }
    }

    #[test]
    fn oblique_plane_gives_the_closed_form_ellipse() {
        let tol = Tolerance::default();
        let t: f64 = 0.7;
        let n = DVec3::new(t.sin(), 0.0, t.cos());
        let p = Plane {
            frame: Frame::from_z(DVec3::new(0.0, 0.0, 4.0), n).unwrap(),
        };
        let c = cyl(2.5);
        let SurfaceIntersection::Curves(cs) = intersect(&p, &c, &tol) else {
            panic!()
        };
        let Curve::Ellipse(e) = cs[0] else {
            panic!("not an ellipse")
        };
        assert!((e.major - 2.5 / t.cos()).abs() < 1e-14);
        assert!((e.minor - 2.5).abs() < 1e-15);
        assert!(e.frame.origin.distance(DVec3::new(0.0, 0.0, 4.0)) < 1e-14);
        let off = max_off(&Surface::Plane(p), &Surface::Cylinder(c), &cs[0], 0.0, TAU);
        assert!(off <= 1e-12, "{off}");
    }

    #[test]
    fn parallel_plane_gives_two_one_or_no_lines() {
        let tol = Tolerance::default();
        let c = cyl(2.0);
        let at = |x: f64| Plane {
            frame: Frame::from_z(DVec3::new(x, 0.0, 0.0), DVec3::X).unwrap(),
        };
        let SurfaceIntersection::Curves(two) = intersect(&at(1.2), &c, &tol) else {
            panic!()
        };
        assert_eq!(two.len(), 2);
        // Lines at y = +-sqrt(4 - 1.44) = +-1.6.
        for l in &two {
            let Curve::Line(l) = l else { panic!() };
            assert!((l.origin.y.abs() - 1.6).abs() < 1e-14 && (l.origin.x - 1.2).abs() < 1e-15);
        }
        assert!(
            matches!(intersect(&at(2.0), &c, &tol), SurfaceIntersection::Tangent(v) if v.len() == 1)
        );
        assert_eq!(
            intersect(&at(2.0 + 1e-6), &c, &tol),
            SurfaceIntersection::Empty
        );
    }
}
