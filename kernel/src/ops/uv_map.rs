//! Pcurves carried through a change of surface parametrisation (a [`UvMap`]), exactly: the map
//! is a diagonal affine map with `±1` scales, so every pcurve kind keeps its own form.

use crate::geom::nurbs::NurbsCurveG;
use crate::geom::surface::UvMap;
use crate::geom::Curve2;

/// The pcurve `m ∘ c`: its point at `t` is `m.apply(c(t))`, so it stays "same parameter" with
/// its edge. Conic axes are mapped as directions (they stay orthonormal, possibly changing
/// handedness); B-spline control points are mapped as points (affine invariance).
pub fn mapped(c: &Curve2, m: &UvMap) -> Curve2 {
    match c {
        Curve2::Line { origin, dir } => Curve2::Line {
            origin: m.apply(*origin),
            dir: m.apply_vector(*dir),
        },
        Curve2::Circle {
            center,
            x,
            y,
            radius,
        } => Curve2::Circle {
            center: m.apply(*center),
            x: m.apply_vector(*x),
            y: m.apply_vector(*y),
            radius: *radius,
        },
        Curve2::Ellipse {
            center,
            x,
            y,
            major,
            minor,
        } => Curve2::Ellipse {
            center: m.apply(*center),
            x: m.apply_vector(*x),
            y: m.apply_vector(*y),
            major: *major,
            minor: *minor,
        },
        Curve2::Nurbs(n) => Curve2::Nurbs(NurbsCurveG {
            degree: n.degree,
            knots: n.knots.clone(),
            ctrl: n.ctrl.iter().map(|&p| m.apply(p)).collect(),
            weights: n.weights.clone(),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;

    #[test]
    fn mapped_conics_commute_with_the_map() {
        let m = UvMap {
            scale: DVec2::new(-1.0, 1.0),
            offset: DVec2::new(std::f64::consts::TAU, 0.5),
        };
        let cs = [
            Curve2::line(DVec2::new(1.0, 2.0), DVec2::new(0.3, -0.7)),
            Curve2::circle_ccw(DVec2::new(-1.0, 0.5), 2.0),
            Curve2::Ellipse {
                center: DVec2::new(0.2, 0.1),
                x: DVec2::Y,
                y: -DVec2::X,
                major: 3.0,
                minor: 1.0,
            },
        ];
        for c in &cs {
            let mc = mapped(c, &m);
            for k in 0..10 {
                let t = 0.37 * k as f64;
                assert!(mc.point(t).distance(m.apply(c.point(t))) < 1e-13);
            }
        }
    }
}
