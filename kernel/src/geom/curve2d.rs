//! 2D curves in a surface's `(u, v)` parameter space (pcurves) and on sketch planes.
//!
//! A coedge's pcurve is parametrised like its edge's 3D curve ("same parameter"): the pcurve at
//! `t` maps through the surface to the 3D curve at `t`. Constructive operations build pcurves
//! that satisfy this exactly; `check` verifies it.

use glam::DVec2;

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
        match self {
            Curve2::Line { origin, dir } => Curve2::Line {
                origin: *origin + d,
                dir: *dir,
            },
            Curve2::Circle {
                center,
                x,
                y,
                radius,
            } => Curve2::Circle {
                center: *center + d,
                x: *x,
                y: *y,
                radius: *radius,
            },
            Curve2::Ellipse {
                center,
                x,
                y,
                major,
                minor,
            } => Curve2::Ellipse {
                center: *center + d,
                x: *x,
                y: *y,
                major: *major,
                minor: *minor,
            },
            Curve2::Nurbs(n) => Curve2::Nurbs(n.translated(d)),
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
