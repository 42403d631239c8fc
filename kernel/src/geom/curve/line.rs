use glam::{DAffine3, DVec3};

use super::CurveDerivs;
use crate::geom::Interval;

/// A line `origin + t * dir` with unit `dir`, so `t` is arc length (mm).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Line {
    pub origin: DVec3,
    pub dir: DVec3,
}

impl Line {
    /// The line through `a` and `b`, parametrised so that `t = 0` at `a` and `t = |b - a|` at
    /// `b`. `None` when the points coincide.
    pub fn through(a: DVec3, b: DVec3) -> Option<Line> {
        Some(Line {
            origin: a,
            dir: (b - a).try_normalize()?,
        })
    }
    pub fn point(&self, t: f64) -> DVec3 {
        self.origin + self.dir * t
    }
    pub fn derivs(&self, t: f64) -> CurveDerivs {
        CurveDerivs {
            p: self.point(t),
            d1: self.dir,
            d2: DVec3::ZERO,
        }
    }
    pub fn closest(&self, p: DVec3, range: Interval) -> (f64, f64) {
        let t = range.clamp((p - self.origin).dot(self.dir));
        (t, self.point(t).distance(p))
    }
    pub fn transformed(&self, t: &DAffine3) -> Line {
        Line {
            origin: t.transform_point3(self.origin),
            dir: t.transform_vector3(self.dir).normalize(),
        }
    }
}
