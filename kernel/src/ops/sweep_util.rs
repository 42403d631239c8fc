//! Helpers shared by the sweeps (extrude, revolve): lifting a profile segment onto its sketch
//! plane as an exact 3D curve, and translating 3D curves exactly.

use glam::{DVec2, DVec3};

use super::profile::ProfileSegment;
use crate::geom::nurbs::NurbsCurveG;
use crate::geom::{Circle, Curve, Curve2, Ellipse, Interval, Line};
use crate::math::Frame;

/// A profile direction in 2D plane coordinates as a 3D vector.
#[inline]
pub fn plane_vector(f: &Frame, v: DVec2) -> DVec3 {
    f.x * v.x + f.y * v.y
}

/// A profile point in 2D plane coordinates as a 3D point.
#[inline]
pub fn plane_point(f: &Frame, p: DVec2) -> DVec3 {
    f.origin + plane_vector(f, p)
}

/// The exact 3D curve of a profile segment on its plane and the 3D curve's parameter range.
/// Lines are re-parametrised by arc length from the segment's start (`[0, length]`); conics
/// and B-splines keep the segment's parameter and range, so the 3D curve at `t` is the profile
/// point at `t`. Returns `None` for a line of zero length (validation rejects those first).
pub fn lift(f: &Frame, seg: &ProfileSegment) -> Option<(Curve, Interval)> {
    let r = seg.range;
    Some(match &seg.curve {
        Curve2::Line { .. } => {
            let a = plane_point(f, seg.curve.point(r.lo));
            let b = plane_point(f, seg.curve.point(r.hi));
            (
                Curve::Line(Line::through(a, b)?),
                Interval::new(0.0, a.distance(b)),
            )
        }
        Curve2::Circle {
            center,
            x,
            y,
            radius,
        } => {
            let (x3, y3) = (plane_vector(f, *x), plane_vector(f, *y));
            let frame = Frame {
                origin: plane_point(f, *center),
                x: x3,
                y: y3,
                z: x3.cross(y3),
            };
            (
                Curve::Circle(Circle {
                    frame,
                    radius: *radius,
                }),
                r,
            )
        }
        Curve2::Ellipse {
            center,
            x,
            y,
            major,
            minor,
        } => {
            let (x3, y3) = (plane_vector(f, *x), plane_vector(f, *y));
            let frame = Frame {
                origin: plane_point(f, *center),
                x: x3,
                y: y3,
                z: x3.cross(y3),
            };
            (
                Curve::Ellipse(Ellipse {
                    frame,
                    major: *major,
                    minor: *minor,
                }),
                r,
            )
        }
        Curve2::Nurbs(n) => (
            Curve::Nurbs(NurbsCurveG {
                degree: n.degree,
                knots: n.knots.clone(),
                ctrl: n.ctrl.iter().map(|&p| plane_point(f, p)).collect(),
                weights: n.weights.clone(),
            }),
            r,
        ),
    })
}

/// The curve translated by `d`, exactly and keeping its parametrisation.
pub fn translated(c: &Curve, d: DVec3) -> Curve {
    match c {
        Curve::Line(l) => Curve::Line(Line {
            origin: l.origin + d,
            dir: l.dir,
        }),
        Curve::Circle(k) => Curve::Circle(Circle {
            frame: Frame {
                origin: k.frame.origin + d,
                ..k.frame
            },
            radius: k.radius,
        }),
        Curve::Ellipse(e) => Curve::Ellipse(Ellipse {
            frame: Frame {
                origin: e.frame.origin + d,
                ..e.frame
            },
            ..*e
        }),
        Curve::Nurbs(n) => Curve::Nurbs(NurbsCurveG {
            degree: n.degree,
            knots: n.knots.clone(),
            ctrl: n.ctrl.iter().map(|&p| p + d).collect(),
            weights: n.weights.clone(),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lifted_conic_keeps_the_parameter() {
        let f = Frame::from_z_x(
            DVec3::new(1.0, 2.0, 3.0),
            DVec3::new(0.3, -0.2, 1.0),
            DVec3::X,
        )
        .unwrap();
        let seg = ProfileSegment {
            source: "s.a".into(),
            curve: Curve2::Circle {
                center: DVec2::new(1.0, -2.0),
                x: DVec2::Y,
                y: DVec2::X,
                radius: 1.5,
            },
            range: Interval::new(0.2, 2.0),
        };
        let (c, r) = lift(&f, &seg).unwrap();
        assert_eq!(r, seg.range);
        for k in 0..=6 {
            let t = r.lerp(k as f64 / 6.0);
            assert!(c.point(t).distance(plane_point(&f, seg.curve.point(t))) < 1e-13);
        }
        let d = DVec3::new(0.5, 1.0, -2.0);
        let ct = translated(&c, d);
        assert!(ct.point(1.0).distance(c.point(1.0) + d) < 1e-13);
    }
}
