use glam::{DAffine3, DVec3};

use super::{conic_arc_bbox, CurveDerivs};
use crate::geom::{project, Aabb, Interval};
use crate::math::Frame;

/// An ellipse `c + a cos t x + b sin t y` (`a` the semi-axis along the frame's `x`).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Ellipse {
    pub frame: Frame,
    pub major: f64,
    pub minor: f64,
}

impl Ellipse {
    pub fn point(&self, t: f64) -> DVec3 {
        let f = &self.frame;
        f.origin + self.major * t.cos() * f.x + self.minor * t.sin() * f.y
    }
    pub fn derivs(&self, t: f64) -> CurveDerivs {
        let f = &self.frame;
        let (s, c) = t.sin_cos();
        let (a, b) = (self.major, self.minor);
        CurveDerivs {
            p: f.origin + a * c * f.x + b * s * f.y,
            d1: -a * s * f.x + b * c * f.y,
            d2: -a * c * f.x - b * s * f.y,
        }
    }
    pub fn closest(&self, p: DVec3, range: Interval) -> (f64, f64) {
        // Seed from the eccentric angle of the projected point, then Newton on the full
        // periodic range, then bring into `range`.
        let l = self.frame.to_local(p);
        let seed = (l.y * self.major).atan2(l.x * self.minor);
        let full = Interval::new(seed - std::f64::consts::PI, seed + std::f64::consts::PI);
        let f = |t: f64| self.derivs(t).as_array();
        let t = project::refine_curve(&f, seed, full, p);
        let t = super::circle::periodic_into_range(t, std::f64::consts::TAU, range);
        let t = if range.contains(t) {
            t
        } else {
            project::closest_on_curve(f, range, 64, p).0
        };
        (t, self.point(t).distance(p))
    }
    pub fn bbox(&self, range: Interval) -> Aabb {
        let f = &self.frame;
        conic_arc_bbox(f.origin, f.x * self.major, f.y * self.minor, range)
    }
    pub fn transformed(&self, t: &DAffine3) -> Ellipse {
        Ellipse {
            frame: self.frame.transformed(t),
            ..*self
        }
    }
}
