//! Plane/sphere: a circle, one tangent point, or nothing.

use super::SurfaceIntersection;
use crate::geom::{Circle, Curve, Plane, Sphere};
use crate::math::Frame;
use crate::{KernelError, Tolerance};

/// A plane at distance `d` from the centre cuts a sphere of radius `r > d` in the circle of
/// radius `sqrt(r^2 - d^2)` about the foot of the centre; `|d| = r` within `tol.linear` is a
/// tangent point. The circle's frame has the plane's normal as `z`.
pub(crate) fn intersect(
    p: &Plane,
    s: &Sphere,
    tol: &Tolerance,
) -> Result<SurfaceIntersection, KernelError> {
    let n = p.frame.z;
    let d = (s.frame.origin - p.frame.origin).dot(n);
    let foot = s.frame.origin - n * d;
    let gap = d.abs() - s.radius;
    if gap > tol.linear {
        return Ok(SurfaceIntersection::Empty);
    }
    if gap.abs() <= tol.linear {
        return Ok(SurfaceIntersection::Points(vec![foot]));
    }
    let frame = Frame::from_z_x(foot, n, p.frame.x)
        .ok_or_else(|| KernelError::Degenerate(format!("plane frame {:?}", p.frame)))?;
    let radius = (s.radius * s.radius - d * d).sqrt();
    Ok(SurfaceIntersection::Curves(vec![Curve::Circle(Circle {
        frame,
        radius,
    })]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Surface;
    use crate::intersect::max_off;
    use glam::DVec3;
    use std::f64::consts::TAU;

    #[test]
    fn circle_radius_is_pythagoras_and_tangent_is_a_point() {
        let tol = Tolerance::default();
        let s = Sphere {
            frame: Frame::from_z(DVec3::new(1.0, 2.0, 3.0), DVec3::Z).unwrap(),
            radius: 5.0,
        };
        let at = |z: f64| Plane {
            frame: Frame::from_z(DVec3::new(0.0, 0.0, z), DVec3::Z).unwrap(),
        };
        let SurfaceIntersection::Curves(cs) = intersect(&at(6.0), &s, &tol).unwrap() else {
            panic!()
        };
        let Curve::Circle(c) = cs[0] else { panic!() };
        assert!((c.radius - 4.0).abs() < 1e-14, "{}", c.radius); // 3-4-5
        assert!(c.frame.origin.distance(DVec3::new(1.0, 2.0, 6.0)) < 1e-14);
        let off = max_off(
            &Surface::Plane(at(6.0)),
            &Surface::Sphere(s),
            &cs[0],
            0.0,
            TAU,
        );
        assert!(off <= 1e-12, "{off}");
        let SurfaceIntersection::Points(pts) = intersect(&at(8.0), &s, &tol).unwrap() else {
            panic!()
        };
        assert!(pts[0].distance(DVec3::new(1.0, 2.0, 8.0)) < 1e-14);
        assert_eq!(
            intersect(&at(-2.1), &s, &tol).unwrap(),
            SurfaceIntersection::Empty
        );
    }
}
