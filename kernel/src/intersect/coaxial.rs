//! Coaxial quadrics: surfaces of revolution about one axis meet in circles about that axis
//! (or coincide, or miss). Handled: cylinder/cylinder and sphere/cylinder with the sphere's
//! centre on the axis.

use super::{Sense, SurfaceIntersection};
use crate::geom::{Circle, Curve, Cylinder, Sphere};
use crate::math::Frame;
use crate::Tolerance;

/// Two coaxial cylinders coincide when their radii agree within `tol.linear` (both natural
/// normals point away from the axis, so the sense is [`Sense::Same`]); otherwise they are
/// disjoint.
pub(crate) fn cylinder_cylinder(
    c: &Cylinder,
    d: &Cylinder,
    tol: &Tolerance,
) -> SurfaceIntersection {
    if (c.radius - d.radius).abs() <= tol.linear {
        SurfaceIntersection::Coincident(Sense::Same)
    } else {
        SurfaceIntersection::Empty
    }
}

/// A sphere of radius `R` centred on the axis of a cylinder of radius `r < R` meets it in two
/// circles of radius `r` at `±sqrt(R^2 - r^2)` along the axis from the centre; `r = R` (within
/// `tol.linear`) is tangent contact along the equator; `r > R` misses. Circles keep the
/// cylinder's frame axes (their parameter is the cylinder's `u`).
pub(crate) fn sphere_cylinder(s: &Sphere, c: &Cylinder, tol: &Tolerance) -> SurfaceIntersection {
    let (big, r) = (s.radius, c.radius);
    let z = c.frame.z;
    let centre = c.frame.origin + z * (s.frame.origin - c.frame.origin).dot(z);
    let circle = |h: f64| {
        Curve::Circle(Circle {
            frame: Frame {
                origin: centre + z * h,
                ..c.frame
            },
            radius: r,
        })
    };
    let gap = r - big;
    if gap > tol.linear {
        return SurfaceIntersection::Empty;
    }
    if gap.abs() <= tol.linear {
        return SurfaceIntersection::Tangent(vec![circle(0.0)]);
    }
    let h = (big * big - r * r).sqrt();
    SurfaceIntersection::Curves(vec![circle(-h), circle(h)])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Surface;
    use crate::intersect::max_off;
    use glam::DVec3;
    use std::f64::consts::TAU;

    #[test]
    fn sphere_on_cylinder_axis_gives_two_circles_at_pythagoras_height() {
        let tol = Tolerance::default();
        let s = Sphere {
            frame: Frame::from_z(DVec3::new(0.0, 0.0, 7.0), DVec3::X).unwrap(),
            radius: 5.0,
        };
        let c = Cylinder {
            frame: Frame::WORLD,
            radius: 3.0,
        };
        let SurfaceIntersection::Curves(cs) = sphere_cylinder(&s, &c, &tol) else {
            panic!()
        };
        let zs: Vec<f64> = cs
            .iter()
            .map(|c| match c {
                Curve::Circle(ci) => ci.frame.origin.z,
                _ => f64::NAN,
            })
            .collect();
        assert!(
            (zs[0] - 3.0).abs() < 1e-14 && (zs[1] - 11.0).abs() < 1e-14,
            "{zs:?}"
        );
        for cu in &cs {
            let off = max_off(&Surface::Sphere(s), &Surface::Cylinder(c), cu, 0.0, TAU);
            assert!(off <= 1e-12, "{off}");
        }
        let eq = Cylinder { radius: 5.0, ..c };
        assert!(
            matches!(sphere_cylinder(&s, &eq, &tol), SurfaceIntersection::Tangent(v) if v.len() == 1)
        );
        let wide = Cylinder { radius: 5.1, ..c };
        assert_eq!(sphere_cylinder(&s, &wide, &tol), SurfaceIntersection::Empty);
    }

    #[test]
    fn coaxial_cylinders_coincide_or_miss() {
        let tol = Tolerance::default();
        let c = Cylinder {
            frame: Frame::WORLD,
            radius: 3.0,
        };
        let flipped = Cylinder {
            frame: Frame::from_z(DVec3::new(0.0, 0.0, 4.0), -DVec3::Z).unwrap(),
            radius: 3.0,
        };
        assert_eq!(
            cylinder_cylinder(&c, &flipped, &tol),
            SurfaceIntersection::Coincident(Sense::Same)
        );
        let thin = Cylinder {
            radius: 2.0,
            ..flipped
        };
        assert_eq!(
            cylinder_cylinder(&c, &thin, &tol),
            SurfaceIntersection::Empty
        );
    }
}
