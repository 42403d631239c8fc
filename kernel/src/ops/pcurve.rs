//! Exact pcurves for curves that lie on a surface, built without approximation.

use glam::DVec2;

use crate::geom::nurbs::NurbsCurveG;
use crate::geom::{Curve, Curve2, Plane};

/// The pcurve of a 3D curve lying in `plane`: its orthogonal projection onto the plane's
/// (u, v) coordinates, which is exact and keeps the curve's parametrisation.
pub fn on_plane(plane: &Plane, curve: &Curve) -> Curve2 {
    let f = &plane.frame;
    let uv = |p: glam::DVec3| {
        let d = p - f.origin;
        DVec2::new(d.dot(f.x), d.dot(f.y))
    };
    let vec = |d: glam::DVec3| DVec2::new(d.dot(f.x), d.dot(f.y));
    match curve {
        Curve::Line(l) => Curve2::Line {
            origin: uv(l.origin),
            dir: vec(l.dir),
        },
        Curve::Circle(c) => Curve2::Circle {
            center: uv(c.frame.origin),
            x: vec(c.frame.x),
            y: vec(c.frame.y),
            radius: c.radius,
        },
        Curve::Ellipse(e) => Curve2::Ellipse {
            center: uv(e.frame.origin),
            x: vec(e.frame.x),
            y: vec(e.frame.y),
            major: e.major,
            minor: e.minor,
        },
        Curve::Nurbs(n) => Curve2::Nurbs(NurbsCurveG {
            degree: n.degree,
            knots: n.knots.clone(),
            ctrl: n.ctrl.iter().map(|&p| uv(p)).collect(),
            weights: n.weights.clone(),
        }),
    }
}
