use glam::{DAffine3, DVec3};

use super::{conic_arc_bbox, CurveDerivs};
use crate::geom::{Aabb, Interval};
use crate::math::Frame;

/// A circle `c + r (cos t x + sin t y)` in the frame's xy plane; `t` in radians, counter-
/// clockwise about the frame's `z`.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Circle {
    pub frame: Frame,
    pub radius: f64,
}

impl Circle {
    pub fn point(&self, t: f64) -> DVec3 {
        let f = &self.frame;
        f.origin + self.radius * (t.cos() * f.x + t.sin() * f.y)
    }
    pub fn derivs(&self, t: f64) -> CurveDerivs {
        let f = &self.frame;
        let (s, c) = t.sin_cos();
        let r = self.radius;
        CurveDerivs {
            p: f.origin + r * (c * f.x + s * f.y),
            d1: r * (-s * f.x + c * f.y),
            d2: -r * (c * f.x + s * f.y),
        }
    }
    /// The angle of `p` about the axis, in `[0, 2 pi)`.
    pub fn angle_of(&self, p: DVec3) -> f64 {
        let l = self.frame.to_local(p);
        crate::math::wrap(l.y.atan2(l.x), 0.0, std::f64::consts::TAU)
    }
    pub fn closest(&self, p: DVec3, range: Interval) -> (f64, f64) {
        let a = self.angle_of(p);
        let t = periodic_into_range(a, std::f64::consts::TAU, range);
        (t, self.point(t).distance(p))
    }
    pub fn bbox(&self, range: Interval) -> Aabb {
        let f = &self.frame;
        conic_arc_bbox(f.origin, f.x * self.radius, f.y * self.radius, range)
    }
    /// Under a mirror the frame's `z` flips, which would reverse the sense of `t`; we keep the
    /// image of `x` and `y`, so the point at `t` maps to the new point at `t`.
    pub fn transformed(&self, t: &DAffine3) -> Circle {
        Circle {
            frame: self.frame.transformed(t),
            radius: self.radius,
        }
    }
}

/// The representative of the periodic parameter `a` inside `range` if there is one; otherwise
/// the range end nearest (cyclically) to `a`.
pub(crate) fn periodic_into_range(a: f64, period: f64, range: Interval) -> f64 {
    let k = ((range.lo - a) / period).ceil();
    let t = a + k * period;
    if t <= range.hi {
        return t;
    }
    // Outside: pick the nearer end in cyclic distance.
    let dlo = (crate::math::wrap(range.lo - a, -0.5 * period, period)).abs();
    let dhi = (crate::math::wrap(a - range.hi, -0.5 * period, period)).abs();
    if dlo <= dhi {
        range.lo
    } else {
        range.hi
    }
}
