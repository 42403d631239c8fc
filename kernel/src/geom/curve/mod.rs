//! 3D curves: line, circle, ellipse, NURBS.

mod circle;
mod ellipse;
mod line;

pub use circle::Circle;
pub use ellipse::Ellipse;
pub use line::Line;

use glam::{DAffine3, DVec3};

use super::{Aabb, Interval, NurbsCurve};

/// Point and first two derivatives of a curve at a parameter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurveDerivs {
    pub p: DVec3,
    pub d1: DVec3,
    pub d2: DVec3,
}

impl CurveDerivs {
    pub fn as_array(&self) -> [DVec3; 3] {
        [self.p, self.d1, self.d2]
    }
}

/// A 3D curve. `==` compares geometry representation exactly (not identity).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Curve {
    Line(Line),
    Circle(Circle),
    Ellipse(Ellipse),
    Nurbs(NurbsCurve),
}

impl Curve {
    pub fn point(&self, t: f64) -> DVec3 {
        match self {
            Curve::Line(c) => c.point(t),
            Curve::Circle(c) => c.point(t),
            Curve::Ellipse(c) => c.point(t),
            Curve::Nurbs(c) => c.point(t),
        }
    }

    pub fn derivs(&self, t: f64) -> CurveDerivs {
        match self {
            Curve::Line(c) => c.derivs(t),
            Curve::Circle(c) => c.derivs(t),
            Curve::Ellipse(c) => c.derivs(t),
            Curve::Nurbs(c) => {
                let d = c.derivs2(t);
                CurveDerivs {
                    p: d[0],
                    d1: d[1],
                    d2: d[2],
                }
            }
        }
    }

    /// Unit tangent at `t` (zero where the curve is singular).
    pub fn tangent(&self, t: f64) -> DVec3 {
        self.derivs(t).d1.normalize_or_zero()
    }

    /// The natural parameter domain (infinite for lines).
    pub fn domain(&self) -> Interval {
        match self {
            Curve::Line(_) => Interval::INFINITE,
            Curve::Circle(_) | Curve::Ellipse(_) => Interval::new(0.0, std::f64::consts::TAU),
            Curve::Nurbs(c) => c.domain(),
        }
    }

    /// The period if the curve is periodic (circles and ellipses: 2 pi).
    pub fn period(&self) -> Option<f64> {
        match self {
            Curve::Circle(_) | Curve::Ellipse(_) => Some(std::f64::consts::TAU),
            _ => None,
        }
    }

    /// Closest parameter to `p` within `range` (a finite sub-range of the domain) and the
    /// distance. Periodic curves return a parameter inside `range` when the closest point lies
    /// in it.
    pub fn closest(&self, p: DVec3, range: Interval) -> (f64, f64) {
        match self {
            Curve::Line(c) => c.closest(p, range),
            Curve::Circle(c) => c.closest(p, range),
            Curve::Ellipse(c) => c.closest(p, range),
            Curve::Nurbs(c) => c.closest(p, range),
        }
    }

    /// A bounding box of the curve over `range` (finite).
    pub fn bbox(&self, range: Interval) -> Aabb {
        match self {
            Curve::Line(c) => Aabb::from_points([c.point(range.lo), c.point(range.hi)]),
            Curve::Circle(c) => c.bbox(range),
            Curve::Ellipse(c) => c.bbox(range),
            Curve::Nurbs(c) => c.bbox(range),
        }
    }

    /// The curve moved by a rigid motion or mirror. The parametrisation is kept: the image of
    /// the point at `t` is the new point at `t`.
    pub fn transformed(&self, t: &DAffine3) -> Curve {
        match self {
            Curve::Line(c) => Curve::Line(c.transformed(t)),
            Curve::Circle(c) => Curve::Circle(c.transformed(t)),
            Curve::Ellipse(c) => Curve::Ellipse(c.transformed(t)),
            Curve::Nurbs(c) => Curve::Nurbs(c.transformed(t)),
        }
    }

    /// Arc length over `range` by adaptive Gauss-Legendre quadrature.
    pub fn length(&self, range: Interval) -> f64 {
        crate::props::quadrature::integrate_1d(
            |t| self.derivs(t).d1.length(),
            range.lo,
            range.hi,
            1e-13,
        )
    }
}

/// Bounding box of a conic arc `c + a cos t X + b sin t Y` over `range`, exact: the extremes
/// are at the ends or where a coordinate's derivative vanishes.
pub(crate) fn conic_arc_bbox(center: DVec3, ax: DVec3, by: DVec3, range: Interval) -> Aabb {
    let f = |t: f64| center + ax * t.cos() + by * t.sin();
    let mut b = Aabb::from_points([f(range.lo), f(range.hi)]);
    for k in 0..3 {
        // d/dt (ax_k cos t + by_k sin t) = 0  ->  t = atan2(by_k, ax_k) + n pi
        let t0 = by[k].atan2(ax[k]);
        let mut t = t0 + ((range.lo - t0) / std::f64::consts::PI).ceil() * std::f64::consts::PI;
        while t <= range.hi {
            b.include(f(t));
            t += std::f64::consts::PI;
        }
    }
    b
}
