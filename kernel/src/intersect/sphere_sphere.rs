//! Sphere/sphere: a circle, a tangent point (outside or inside), nothing, or the same sphere.

use super::{Sense, SurfaceIntersection};
use crate::geom::{Circle, Curve, Sphere};
use crate::math::Frame;
use crate::{KernelError, Tolerance};

/// Two spheres with centres `d` apart meet in the circle at distance
/// `a = (d^2 + r1^2 - r2^2) / 2d` from the first centre along the line of centres, radius
/// `sqrt(r1^2 - a^2)`; `d = r1 + r2` or `d = |r1 - r2|` (within `tol.linear`) is a tangent
/// point. Equal concentric spheres coincide; both natural normals point outward, so the sense
/// is always [`Sense::Same`].
pub(crate) fn intersect(
    s: &Sphere,
    t: &Sphere,
    tol: &Tolerance,
) -> Result<SurfaceIntersection, KernelError> {
    let (c1, c2, r1, r2) = (s.frame.origin, t.frame.origin, s.radius, t.radius);
    let d = c1.distance(c2);
    if d <= tol.linear {
        return Ok(if (r1 - r2).abs() <= tol.linear {
            SurfaceIntersection::Coincident(Sense::Same)
        } else {
            SurfaceIntersection::Empty
        });
    }
    let e = (c2 - c1) / d;
    let outer = d - (r1 + r2);
    let inner = (r1 - r2).abs() - d;
    if outer > tol.linear || inner > tol.linear {
        return Ok(SurfaceIntersection::Empty);
    }
    if outer.abs() <= tol.linear {
        return Ok(SurfaceIntersection::Points(vec![c1 + e * r1]));
    }
    if inner.abs() <= tol.linear {
        // Internal tangency: seen from the larger sphere's centre, the contact lies towards
        // the smaller one; so along e from c1 when the first is larger, else against e.
        let p = if r1 >= r2 { c1 + e * r1 } else { c1 - e * r1 };
        return Ok(SurfaceIntersection::Points(vec![p]));
    }
    let a = (d * d + r1 * r1 - r2 * r2) / (2.0 * d);
    let radius = (r1 * r1 - a * a).max(0.0).sqrt();
    let frame = Frame::from_z(c1 + e * a, e)
        .ok_or_else(|| KernelError::Degenerate(format!("sphere centres {c1} {c2}")))?;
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

    fn sph(x: f64, r: f64) -> Sphere {
        Sphere {
            frame: Frame::from_z(DVec3::new(x, 0.0, 0.0), DVec3::Z).unwrap(),
            radius: r,
        }
    }

    #[test]
    fn crossing_touching_nested_and_equal_spheres() {
        let tol = Tolerance::default();
        // A 3-4-5 layout: r1 = r2 = 5, centres 6 apart -> circle of radius 4 at x = 3.
        let SurfaceIntersection::Curves(cs) =
            intersect(&sph(0.0, 5.0), &sph(6.0, 5.0), &tol).unwrap()
        else {
            panic!()
        };
        let Curve::Circle(c) = cs[0] else { panic!() };
        assert!((c.radius - 4.0).abs() < 1e-14 && (c.frame.origin.x - 3.0).abs() < 1e-14);
        let off = max_off(
            &Surface::Sphere(sph(0.0, 5.0)),
            &Surface::Sphere(sph(6.0, 5.0)),
            &cs[0],
            0.0,
            TAU,
        );
        assert!(off <= 1e-12, "{off}");
        let out = intersect(&sph(0.0, 2.0), &sph(5.0, 3.0), &tol).unwrap();
        assert_eq!(
            out,
            SurfaceIntersection::Points(vec![DVec3::new(2.0, 0.0, 0.0)])
        );
        let inside = intersect(&sph(0.0, 1.0), &sph(2.0, 3.0), &tol).unwrap();
        assert_eq!(
            inside,
            SurfaceIntersection::Points(vec![DVec3::new(-1.0, 0.0, 0.0)])
        );
        assert_eq!(
            intersect(&sph(0.0, 1.0), &sph(0.5, 3.0), &tol).unwrap(),
            SurfaceIntersection::Empty
        );
        assert_eq!(
            intersect(&sph(0.0, 1.0), &sph(3.0, 1.0), &tol).unwrap(),
            SurfaceIntersection::Empty
        );
        assert_eq!(
            intersect(&sph(0.0, 2.0), &sph(0.0, 2.0), &tol).unwrap(),
            SurfaceIntersection::Coincident(Sense::Same)
        );
    }
}
