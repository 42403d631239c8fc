//! Elementary surfaces with closed-form evaluation and inversion.

use glam::{DAffine3, DVec2, DVec3};
use std::f64::consts::FRAC_PI_2;

use super::{angle_0_tau, SurfaceDerivs, UvMap};
use crate::geom::Interval;
use crate::math::Frame;

/// A plane `o + u x + v y`; natural normal `z`.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Plane {
    pub frame: Frame,
}

impl Plane {
    pub fn derivs(&self, u: f64, v: f64) -> SurfaceDerivs {
        let f = &self.frame;
        SurfaceDerivs {
            p: f.to_world(u, v, 0.0),
            du: f.x,
            dv: f.y,
            duu: DVec3::ZERO,
            duv: DVec3::ZERO,
            dvv: DVec3::ZERO,
        }
    }
    pub fn invert(&self, p: DVec3) -> DVec2 {
        let l = self.frame.to_local(p);
        DVec2::new(l.x, l.y)
    }
    pub fn signed_distance(&self, p: DVec3) -> f64 {
        (p - self.frame.origin).dot(self.frame.z)
    }
    pub fn transformed(&self, t: &DAffine3) -> (Plane, UvMap) {
        (
            Plane {
                frame: self.frame.transformed_keep_z(t),
            },
            UvMap::mirror_v_if(crate::math::is_mirror(t)),
        )
    }
}

/// A circular cylinder `o + r (cos u x + sin u y) + v z`; natural normal outward.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Cylinder {
    pub frame: Frame,
    pub radius: f64,
}

impl Cylinder {
    pub fn derivs(&self, u: f64, v: f64) -> SurfaceDerivs {
        let f = &self.frame;
        let (s, c) = u.sin_cos();
        let r = self.radius;
        let radial = c * f.x + s * f.y;
        SurfaceDerivs {
            p: f.origin + r * radial + v * f.z,
            du: r * (-s * f.x + c * f.y),
            dv: f.z,
            duu: -r * radial,
            duv: DVec3::ZERO,
            dvv: DVec3::ZERO,
        }
    }
    pub fn invert(&self, p: DVec3) -> DVec2 {
        let l = self.frame.to_local(p);
        DVec2::new(angle_0_tau(l.y, l.x), l.z)
    }
    pub fn transformed(&self, t: &DAffine3) -> (Cylinder, UvMap) {
        (
            Cylinder {
                frame: self.frame.transformed_keep_z(t),
                radius: self.radius,
            },
            UvMap::mirror_u_periodic_if(crate::math::is_mirror(t)),
        )
    }
}

/// A cone `o + (r0 + v sin a)(cos u x + sin u y) + v cos a z`, `0 < a < pi/2`, `r0 >= 0`:
/// it widens along `+z`; the apex is at `v = -r0 / sin a`.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Cone {
    pub frame: Frame,
    pub radius: f64,
    pub half_angle: f64,
}

impl Cone {
    pub fn apex_v(&self) -> f64 {
        -self.radius / self.half_angle.sin()
    }
    pub fn apex(&self) -> DVec3 {
        let v = self.apex_v();
        self.frame.origin + self.frame.z * (v * self.half_angle.cos())
    }
    /// The nappe that starts at the apex.
    pub fn v_domain(&self) -> Interval {
        Interval::new(self.apex_v(), f64::INFINITY)
    }
    pub fn derivs(&self, u: f64, v: f64) -> SurfaceDerivs {
        let f = &self.frame;
        let (s, c) = u.sin_cos();
        let (sa, ca) = self.half_angle.sin_cos();
        let rho = self.radius + v * sa;
        let radial = c * f.x + s * f.y;
        let tang = -s * f.x + c * f.y;
        SurfaceDerivs {
            p: f.origin + rho * radial + v * ca * f.z,
            du: rho * tang,
            dv: sa * radial + ca * f.z,
            duu: -rho * radial,
            duv: sa * tang,
            dvv: DVec3::ZERO,
        }
    }
    pub fn invert(&self, p: DVec3) -> DVec2 {
        let l = self.frame.to_local(p);
        let (sa, ca) = self.half_angle.sin_cos();
        let rho = (l.x * l.x + l.y * l.y).sqrt();
        let u = angle_0_tau(l.y, l.x);
        // Closest point on the generatrix (r0 + v sa, v ca) in the meridian half-plane, clamped
        // to the nappe; compare with the opposite generatrix for points near the axis.
        let v_apex = self.apex_v();
        let v1 = ((rho - self.radius) * sa + l.z * ca).max(v_apex);
        let d1 = (self.radius + v1 * sa - rho).hypot(v1 * ca - l.z);
        let v2 = ((-rho - self.radius) * sa + l.z * ca).max(v_apex);
        let d2 = (self.radius + v2 * sa + rho).hypot(v2 * ca - l.z);
        if d2 < d1 {
            DVec2::new(angle_0_tau(-l.y, -l.x), v2)
        } else {
            DVec2::new(u, v1)
        }
    }
    pub fn transformed(&self, t: &DAffine3) -> (Cone, UvMap) {
        (
            Cone {
                frame: self.frame.transformed_keep_z(t),
                ..*self
            },
            UvMap::mirror_u_periodic_if(crate::math::is_mirror(t)),
        )
    }
}

/// A sphere `o + r cos v (cos u x + sin u y) + r sin v z`; poles at `v = ±pi/2`.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Sphere {
    pub frame: Frame,
    pub radius: f64,
}

impl Sphere {
    pub fn derivs(&self, u: f64, v: f64) -> SurfaceDerivs {
        let f = &self.frame;
        let (su, cu) = u.sin_cos();
        let (sv, cv) = v.sin_cos();
        let r = self.radius;
        let radial = cu * f.x + su * f.y;
        let tang = -su * f.x + cu * f.y;
        SurfaceDerivs {
            p: f.origin + r * cv * radial + r * sv * f.z,
            du: r * cv * tang,
            dv: -r * sv * radial + r * cv * f.z,
            duu: -r * cv * radial,
            duv: -r * sv * tang,
            dvv: -r * cv * radial - r * sv * f.z,
        }
    }
    pub fn invert(&self, p: DVec3) -> DVec2 {
        let l = self.frame.to_local(p);
        let rho = (l.x * l.x + l.y * l.y).sqrt();
        let u = if rho > 0.0 {
            angle_0_tau(l.y, l.x)
        } else {
            0.0
        };
        let v = if rho > 0.0 || l.z != 0.0 {
            l.z.atan2(rho)
        } else {
            0.0
        };
        DVec2::new(u, v.clamp(-FRAC_PI_2, FRAC_PI_2))
    }
    pub fn transformed(&self, t: &DAffine3) -> (Sphere, UvMap) {
        (
            Sphere {
                frame: self.frame.transformed_keep_z(t),
                radius: self.radius,
            },
            UvMap::mirror_u_periodic_if(crate::math::is_mirror(t)),
        )
    }
}

/// A torus `o + (R + r cos v)(cos u x + sin u y) + r sin v z`, `R > r > 0` (ring torus).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Torus {
    pub frame: Frame,
    pub major: f64,
    pub minor: f64,
}

impl Torus {
    pub fn derivs(&self, u: f64, v: f64) -> SurfaceDerivs {
        let f = &self.frame;
        let (su, cu) = u.sin_cos();
        let (sv, cv) = v.sin_cos();
        let (big, r) = (self.major, self.minor);
        let rho = big + r * cv;
        let radial = cu * f.x + su * f.y;
        let tang = -su * f.x + cu * f.y;
        SurfaceDerivs {
            p: f.origin + rho * radial + r * sv * f.z,
            du: rho * tang,
            dv: -r * sv * radial + r * cv * f.z,
            duu: -rho * radial,
            duv: -r * sv * tang,
            dvv: -r * cv * radial - r * sv * f.z,
        }
    }
    pub fn invert(&self, p: DVec3) -> DVec2 {
        let l = self.frame.to_local(p);
        let rho = (l.x * l.x + l.y * l.y).sqrt();
        let u = if rho > 0.0 {
            angle_0_tau(l.y, l.x)
        } else {
            0.0
        };
        DVec2::new(u, angle_0_tau(l.z, rho - self.major))
    }
    pub fn transformed(&self, t: &DAffine3) -> (Torus, UvMap) {
        (
            Torus {
                frame: self.frame.transformed_keep_z(t),
                ..*self
            },
            UvMap::mirror_u_periodic_if(crate::math::is_mirror(t)),
        )
    }
}
