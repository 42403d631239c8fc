//! Swept surfaces: revolution of a meridian curve and linear extrusion of a curve.

use glam::{DAffine3, DQuat, DVec2, DVec3};

use super::{angle_0_tau, SurfaceDerivs, UvMap};
use crate::geom::{project, Curve, Interval};
use crate::math::Frame;

/// The curve `c(v)` rotated by `u` about the frame's `z` axis through its origin.
///
/// Invariant used by inversion: the meridian curve lies in the frame's half-plane
/// `{y = 0, x >= 0}` (as every revolved sketch profile does).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Revolution {
    pub curve: Box<Curve>,
    pub frame: Frame,
}

impl Revolution {
    pub fn derivs(&self, u: f64, v: f64) -> SurfaceDerivs {
        let o = self.frame.origin;
        let a = self.frame.z;
        let rot = DQuat::from_axis_angle(a, u);
        let c = self.curve.derivs(v);
        let p = o + rot * (c.p - o);
        let sv = rot * c.d1;
        let svv = rot * c.d2;
        let su = a.cross(p - o);
        SurfaceDerivs { p, du: su, dv: sv, duu: a.cross(su), duv: a.cross(sv), dvv: svv }
    }
    pub fn invert(&self, p: DVec3) -> DVec2 {
        let l = self.frame.to_local(p);
        let u = if l.x.hypot(l.y) > 0.0 { angle_0_tau(l.y, l.x) } else { 0.0 };
        // Rotate p back into the meridian half-plane and find the closest meridian point.
        let back = DQuat::from_axis_angle(self.frame.z, -u) * (p - self.frame.origin) + self.frame.origin;
        let dom = self.curve.domain();
        let (v, _) = self.curve.closest(back, dom);
        DVec2::new(u, v)
    }
    pub fn transformed(&self, t: &DAffine3) -> (Revolution, UvMap) {
        let s = Revolution { curve: Box::new(self.curve.transformed(t)), frame: self.frame.transformed_keep_z(t) };
        (s, UvMap::mirror_u_periodic_if(crate::math::is_mirror(t)))
    }
}

/// The curve `c(u)` swept along the unit direction `dir`: `c(u) + v dir`.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Extrusion {
    pub curve: Box<Curve>,
    pub dir: DVec3,
}

impl Extrusion {
    pub fn derivs(&self, u: f64, v: f64) -> SurfaceDerivs {
        let c = self.curve.derivs(u);
        SurfaceDerivs {
            p: c.p + v * self.dir,
            du: c.d1,
            dv: self.dir,
            duu: c.d2,
            duv: DVec3::ZERO,
            dvv: DVec3::ZERO,
        }
    }
    pub fn invert(&self, p: DVec3) -> DVec2 {
        let d = self.dir;
        let perp = |x: DVec3| x - d * x.dot(d);
        let dom = self.curve.domain();
        let dom = if dom.is_finite() { dom } else { Interval::new(-1e6, 1e6) };
        let pp = perp(p);
        let f = |u: f64| {
            let c = self.curve.derivs(u);
            [perp(c.p), perp(c.d1), perp(c.d2)]
        };
        let (u, _) = project::closest_on_curve(f, dom, 64, pp);
        let v = (p - self.curve.point(u)).dot(d);
        DVec2::new(u, v)
    }
    pub fn transformed(&self, t: &DAffine3) -> (Extrusion, UvMap) {
        let s = Extrusion { curve: Box::new(self.curve.transformed(t)), dir: t.transform_vector3(self.dir).normalize() };
        (s, UvMap::IDENTITY)
    }
}
