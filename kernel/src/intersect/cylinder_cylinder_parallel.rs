//! Cylinders with parallel, distinct axes: their cross-sections are two circles in one plane,
//! so they meet in zero, one (tangent) or two lines parallel to the axes.

use super::SurfaceIntersection;
use crate::geom::{Curve, Cylinder, Line};
use crate::Tolerance;

/// Circle/circle intersection of the cross-sections, lifted to lines along the axis: centres
/// `D` apart meet at distance `a = (D^2 + r1^2 - r2^2) / 2D` from the first axis, half-chord
/// `sqrt(r1^2 - a^2)`. `D = r1 + r2` or `D = |r1 - r2|` within `tol.linear` is tangent contact
/// along one line.
pub(crate) fn intersect(c: &Cylinder, d: &Cylinder, tol: &Tolerance) -> SurfaceIntersection {
    let z = c.frame.z;
    let off = d.frame.origin - c.frame.origin;
    let delta = off - z * off.dot(z);
    let dist = delta.length();
    let (r1, r2) = (c.radius, d.radius);
    // Callers route coaxial pairs elsewhere, but guard the division anyway.
    if dist <= tol.linear {
        return SurfaceIntersection::NotAnalytic;
    }
    let e = delta / dist;
    let line = |origin| Curve::Line(Line { origin, dir: z });
    let outer = dist - (r1 + r2);
    let inner = (r1 - r2).abs() - dist;
    if outer > tol.linear || inner > tol.linear {
        return SurfaceIntersection::Empty;
    }
    if outer.abs() <= tol.linear {
        return SurfaceIntersection::Tangent(vec![line(c.frame.origin + e * r1)]);
    }
    if inner.abs() <= tol.linear {
        let sign = if r1 >= r2 { 1.0 } else { -1.0 };
        return SurfaceIntersection::Tangent(vec![line(c.frame.origin + e * (sign * r1))]);
    }
    let a = (dist * dist + r1 * r1 - r2 * r2) / (2.0 * dist);
    let h = (r1 * r1 - a * a).max(0.0).sqrt();
    let w = z.cross(e);
    let mid = c.frame.origin + e * a;
    SurfaceIntersection::Curves(vec![line(mid + w * h), line(mid - w * h)])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Surface;
    use crate::intersect::max_off;
    use crate::math::Frame;
    use glam::DVec3;

    fn cyl(x: f64, r: f64) -> Cylinder {
        Cylinder {
            frame: Frame::from_z(DVec3::new(x, 0.0, 1.0), DVec3::Z).unwrap(),
            radius: r,
        }
    }

    #[test]
    fn crossing_touching_and_missing_parallel_cylinders() {
        let tol = Tolerance::default();
        // 3-4-5: radii 5 and 5, axes 6 apart -> lines at x = 3, y = +-4.
        let SurfaceIntersection::Curves(cs) = intersect(&cyl(0.0, 5.0), &cyl(6.0, 5.0), &tol)
        else {
            panic!()
        };
        assert_eq!(cs.len(), 2);
        for c in &cs {
            let Curve::Line(l) = c else { panic!() };
            assert!((l.origin.x - 3.0).abs() < 1e-14 && (l.origin.y.abs() - 4.0).abs() < 1e-14);
            let off = max_off(
                &Surface::Cylinder(cyl(0.0, 5.0)),
                &Surface::Cylinder(cyl(6.0, 5.0)),
                c,
                -30.0,
                30.0,
            );
            assert!(off <= 1e-12, "{off}");
        }
        assert!(matches!(
            intersect(&cyl(0.0, 2.0), &cyl(5.0, 3.0), &tol),
            SurfaceIntersection::Tangent(_)
        ));
        let SurfaceIntersection::Tangent(inner) = intersect(&cyl(0.0, 1.0), &cyl(2.0, 3.0), &tol)
        else {
            panic!()
        };
        let Curve::Line(l) = inner[0] else { panic!() };
        assert!((l.origin.x + 1.0).abs() < 1e-15);
        assert_eq!(
            intersect(&cyl(0.0, 1.0), &cyl(3.0, 1.0), &tol),
            SurfaceIntersection::Empty
        );
        assert_eq!(
            intersect(&cyl(0.0, 1.0), &cyl(0.5, 3.0), &tol),
            SurfaceIntersection::Empty
        );
    }
}
