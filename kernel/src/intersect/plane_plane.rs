//! Plane/plane: a line, nothing (parallel), or the same plane (same-domain faces).

use super::{parallel, Sense, SurfaceIntersection};
use crate::geom::{Curve, Line, Plane};
use crate::Tolerance;

/// Two planes meet in a line unless their normals are parallel within `tol.angular`; parallel
/// planes closer than `tol.linear` coincide, with the sense given by their normals.
pub(crate) fn intersect(a: &Plane, b: &Plane, tol: &Tolerance) -> SurfaceIntersection {
    let (n1, n2) = (a.frame.z, b.frame.z);
    if parallel(n1, n2, tol) {
        let gap = (b.frame.origin - a.frame.origin).dot(n1);
        if gap.abs() > tol.linear {
            return SurfaceIntersection::Empty;
        }
        let sense = if n1.dot(n2) > 0.0 {
            Sense::Same
        } else {
            Sense::Opposite
        };
        return SurfaceIntersection::Coincident(sense);
    }
    let c = n1.cross(n2);
    // Work relative to a's origin: the point o1 + s with n1.s = 0 and n2.s = d2, taken
    // perpendicular to the line, is d2 (c x n1) / |c|^2.
    let d2 = n2.dot(b.frame.origin - a.frame.origin);
    let origin = a.frame.origin + c.cross(n1) * (d2 / c.length_squared());
    SurfaceIntersection::Curves(vec![Curve::Line(Line {
        origin,
        dir: c.normalize(),
    })])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Surface;
    use crate::intersect::max_off;
    use crate::math::Frame;
    use glam::DVec3;

    #[test]
    fn orthogonal_planes_meet_on_the_known_line() {
        let tol = Tolerance::default();
        let a = Plane {
            frame: Frame::from_z(DVec3::new(0.0, 0.0, 2.0), DVec3::Z).unwrap(),
        };
        let b = Plane {
            frame: Frame::from_z(DVec3::new(3.0, 0.0, 0.0), DVec3::X).unwrap(),
        };
        let SurfaceIntersection::Curves(cs) = intersect(&a, &b, &tol) else {
            panic!("no line")
        };
        let Curve::Line(l) = cs[0] else {
            panic!("not a line")
        };
        // The line x = 3, z = 2, along y.
        assert!(l.dir.cross(DVec3::Y).length() < 1e-15);
        assert!((l.origin.x - 3.0).abs() < 1e-15 && (l.origin.z - 2.0).abs() < 1e-15);
        let off = max_off(&Surface::Plane(a), &Surface::Plane(b), &cs[0], -50.0, 50.0);
        assert!(off <= 1e-12, "{off}");
    }

    #[test]
    fn parallel_and_coplanar_planes() {
        let tol = Tolerance::default();
        let a = Plane {
            frame: Frame::WORLD,
        };
        let up = Plane {
            frame: Frame::from_z(DVec3::new(1.0, 2.0, 1e-3), DVec3::Z).unwrap(),
        };
        let flipped = Plane {
            frame: Frame::from_z(DVec3::new(5.0, 1.0, 0.0), -DVec3::Z).unwrap(),
        };
        assert_eq!(intersect(&a, &up, &tol), SurfaceIntersection::Empty);
        assert_eq!(
            intersect(&a, &a, &tol),
            SurfaceIntersection::Coincident(Sense::Same)
        );
        assert_eq!(
            intersect(&a, &flipped, &tol),
            SurfaceIntersection::Coincident(Sense::Opposite)
        );
    }
}
