//! 2D curves in a surface's `(u, v)` parameter space (pcurves) and on sketch planes.
//!
//! A coedge's pcurve is parametrised like its edge's 3D curve ("same parameter"): the pcurve at
//! `t` maps through the surface to the 3D curve at `t`. Constructive operations build pcurves
//! that satisfy this exactly; `check` verifies it.

use glam::DVec2;

use super::surface::UvMap;
use super::{Interval, NurbsCurve2};

/// Point and first two derivatives of a 2D curve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Curve2Derivs {
    pub p: DVec2,
    pub d1: DVec2,
    pub d2: DVec2,
}

/// A 2D curve. Circles and ellipses carry both axes, so a clockwise arc is a circle whose
/// `y` axis is the clockwise perpendicular of `x`.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Curve2 {
    /// `origin + t * dir` (`dir` need not be unit: it matches the 3D edge's speed).
    Line {
        origin: DVec2,
        dir: DVec2,
    },
    /// `center + r (cos t x + sin t y)`, `x` and `y` orthonormal.
    Circle {
        center: DVec2,
        x: DVec2,
        y: DVec2,
        radius: f64,
    },
    /// `center + a cos t x + b sin t y`.
    Ellipse {
        center: DVec2,
        x: DVec2,
        y: DVec2,
        major: f64,
        minor: f64,
    },
    Nurbs(NurbsCurve2),
}

impl Curve2 {
    pub fn line(origin: DVec2, dir: DVec2) -> Curve2 {
        Curve2::Line { origin, dir }
    }

    /// A counter-clockwise circle with `x` along `(1, 0)`.
    pub fn circle_ccw(center: DVec2, radius: f64) -> Curve2 {
        Curve2::Circle {
            center,
            x: DVec2::X,
            y: DVec2::Y,
            radius,
        }
    }

    pub fn point(&self, t: f64) -> DVec2 {
        self.derivs(t).p
    }

    pub fn derivs(&self, t: f64) -> Curve2Derivs {
        match self {
            Curve2::Line { origin, dir } => Curve2Derivs {
                p: *origin + *dir * t,
                d1: *dir,
                d2: DVec2::ZERO,
            },
            Curve2::Circle {
                center,
                x,
                y,
                radius,
            } => {
                let (s, c) = t.sin_cos();
                Curve2Derivs {
                    p: *center + *radius * (c * *x + s * *y),
                    d1: *radius * (-s * *x + c * *y),
                    d2: -*radius * (c * *x + s * *y),
                }
            }
            Curve2::Ellipse {
                center,
                x,
                y,
                major,
                minor,
            } => {
                let (s, c) = t.sin_cos();
                Curve2Derivs {
                    p: *center + *major * c * *x + *minor * s * *y,
                    d1: -*major * s * *x + *minor * c * *y,
                    d2: -*major * c * *x - *minor * s * *y,
                }
            }
            Curve2::Nurbs(n) => {
                let d = n.derivs2(t);
                Curve2Derivs {
                    p: d[0],
                    d1: d[1],
                    d2: d[2],
                }
            }
        }
    }

    /// The curve translated by `d` (used to shift pcurves by a period across a seam).
    pub fn translated(&self, d: DVec2) -> Curve2 {
        self.mapped(&UvMap {
            scale: DVec2::ONE,
            offset: d,
        })
    }

    /// The curve `m ∘ c` under a change of surface parametrisation: its point at `t` is
    /// `m.apply(c(t))`, so a pcurve stays "same parameter" with its edge. The map is diagonal
    /// with `±1` scales, so conic axes stay orthonormal (possibly changing handedness) and
    /// B-spline control points map as points (affine invariance): exact for every kind.
    pub fn mapped(&self, m: &UvMap) -> Curve2 {
        match self {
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
            Curve2::Nurbs(n) => Curve2::Nurbs(super::nurbs::NurbsCurveG {
                degree: n.degree,
                knots: n.knots.clone(),
                ctrl: n.ctrl.iter().map(|&p| m.apply(p)).collect(),
                weights: n.weights.clone(),
            }),
        }
    }

    /// The natural domain (infinite for lines, one turn for conics).
    pub fn domain(&self) -> Interval {
        match self {
            Curve2::Line { .. } => Interval::INFINITE,
            Curve2::Circle { .. } | Curve2::Ellipse { .. } => {
                Interval::new(0.0, std::f64::consts::TAU)
            }
            Curve2::Nurbs(n) => n.domain(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mapped_curves_commute_with_the_map() {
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
        let shift = UvMap {
            scale: DVec2::ONE,
            offset: DVec2::new(0.25, -4.0),
        };
        for c in &cs {
            for (mc, map) in [(c.mapped(&m), m), (c.translated(shift.offset), shift)] {
                for k in 0..10 {
                    let t = 0.37 * k as f64;
                    assert!(mc.point(t).distance(map.apply(c.point(t))) < 1e-13);
                }
            }
        }
    }
}
