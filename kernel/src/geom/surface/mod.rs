//! Surfaces: plane, cylinder, cone, sphere, torus, NURBS, revolution, linear extrusion.

mod analytic;
mod swept;

pub use analytic::{Cone, Cylinder, Plane, Sphere, Torus};
pub use swept::{Extrusion, Revolution};

use glam::{DAffine3, DVec2, DVec3};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

use super::{Aabb, Interval, NurbsSurface};

/// Point and derivatives up to second order at `(u, v)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceDerivs {
    pub p: DVec3,
    pub du: DVec3,
    pub dv: DVec3,
    pub duu: DVec3,
    pub duv: DVec3,
    pub dvv: DVec3,
}

impl SurfaceDerivs {
    pub fn as_array(&self) -> [DVec3; 6] {
        [self.p, self.du, self.dv, self.duu, self.duv, self.dvv]
    }
    pub fn from_array(a: [DVec3; 6]) -> SurfaceDerivs {
        SurfaceDerivs {
            p: a[0],
            du: a[1],
            dv: a[2],
            duu: a[3],
            duv: a[4],
            dvv: a[5],
        }
    }
    /// `Su × Sv` (not normalised; zero at poles).
    pub fn normal_raw(&self) -> DVec3 {
        self.du.cross(self.dv)
    }
}

/// A surface. `==` compares representation exactly (not identity).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Surface {
    Plane(Plane),
    Cylinder(Cylinder),
    Cone(Cone),
    Sphere(Sphere),
    Torus(Torus),
    Nurbs(NurbsSurface),
    Revolution(Revolution),
    Extrusion(Extrusion),
}

impl Surface {
    pub fn derivs(&self, u: f64, v: f64) -> SurfaceDerivs {
        match self {
            Surface::Plane(s) => s.derivs(u, v),
            Surface::Cylinder(s) => s.derivs(u, v),
            Surface::Cone(s) => s.derivs(u, v),
            Surface::Sphere(s) => s.derivs(u, v),
            Surface::Torus(s) => s.derivs(u, v),
            Surface::Nurbs(s) => SurfaceDerivs::from_array(s.derivs(u, v)),
            Surface::Revolution(s) => s.derivs(u, v),
            Surface::Extrusion(s) => s.derivs(u, v),
        }
    }

    pub fn point(&self, u: f64, v: f64) -> DVec3 {
        match self {
            Surface::Plane(s) => s.frame.to_world(u, v, 0.0),
            _ => self.derivs(u, v).p,
        }
    }

    pub fn point_uv(&self, uv: DVec2) -> DVec3 {
        self.point(uv.x, uv.y)
    }

    /// Unit natural normal `Su × Sv`. At a pole (sphere, cone apex) where it vanishes the
    /// limit normal is returned.
    pub fn normal(&self, u: f64, v: f64) -> DVec3 {
        let d = self.derivs(u, v);
        let n = d.normal_raw();
        let len = n.length();
        if len > 1e-14 * (d.du.length_squared() + d.dv.length_squared()).max(1e-300) {
            return n / len;
        }
        // Degenerate: step slightly into the domain along v (poles lie on v boundaries).
        let vr = self.v_domain();
        let h = 1e-7 * if vr.is_finite() { vr.len() } else { 1.0 };
        let v2 = if vr.is_finite() && v + h > vr.hi {
            v - h
        } else {
            v + h
        };
        let d2 = self.derivs(u, v2);
        d2.normal_raw().normalize_or_zero()
    }

    /// The natural `u` domain (one period for periodic directions).
    pub fn u_domain(&self) -> Interval {
        match self {
            Surface::Plane(_) => Interval::INFINITE,
            Surface::Cylinder(_) | Surface::Cone(_) | Surface::Sphere(_) | Surface::Torus(_) => {
                Interval::new(0.0, TAU)
            }
            Surface::Nurbs(s) => s.domain_u(),
            Surface::Revolution(_) => Interval::new(0.0, TAU),
            Surface::Extrusion(s) => s.curve.domain(),
        }
    }

    /// The natural `v` domain.
    pub fn v_domain(&self) -> Interval {
        match self {
            Surface::Plane(_) | Surface::Cylinder(_) | Surface::Extrusion(_) => Interval::INFINITE,
            Surface::Cone(c) => c.v_domain(),
            Surface::Sphere(_) => Interval::new(-FRAC_PI_2, FRAC_PI_2),
            Surface::Torus(_) => Interval::new(0.0, TAU),
            Surface::Nurbs(s) => s.domain_v(),
            Surface::Revolution(s) => s.curve.domain(),
        }
    }

    pub fn u_period(&self) -> Option<f64> {
        match self {
            Surface::Cylinder(_) | Surface::Cone(_) | Surface::Sphere(_) | Surface::Torus(_) => {
                Some(TAU)
            }
            Surface::Revolution(_) => Some(TAU),
            Surface::Extrusion(s) => s.curve.period(),
            Surface::Plane(_) | Surface::Nurbs(_) => None,
        }
    }

    pub fn v_period(&self) -> Option<f64> {
        match self {
            Surface::Torus(_) => Some(TAU),
            Surface::Revolution(s) => s.curve.period(),
            _ => None,
        }
    }

    /// The parameters of the point of the surface closest to `p`, periodic parameters in their
    /// natural domain. Closed form for analytic kinds.
    pub fn invert(&self, p: DVec3) -> DVec2 {
        match self {
            Surface::Plane(s) => s.invert(p),
            Surface::Cylinder(s) => s.invert(p),
            Surface::Cone(s) => s.invert(p),
            Surface::Sphere(s) => s.invert(p),
            Surface::Torus(s) => s.invert(p),
            Surface::Nurbs(s) => s.closest(p),
            Surface::Revolution(s) => s.invert(p),
            Surface::Extrusion(s) => s.invert(p),
        }
    }

    /// Like [`Surface::invert`], with periodic parameters shifted by whole periods to lie
    /// nearest `hint`, and at a pole (where `u` is arbitrary) `u` taken from `hint`. This is
    /// what builders and tessellation use to stay on one side of a seam.
    pub fn invert_near(&self, p: DVec3, hint: DVec2) -> DVec2 {
        let mut uv = self.invert(p);
        if let Some(per) = self.u_period() {
            uv.x += ((hint.x - uv.x) / per).round() * per;
        }
        if let Some(per) = self.v_period() {
            uv.y += ((hint.y - uv.y) / per).round() * per;
        }
        if self.is_pole(uv) {
            uv.x = hint.x;
        }
        uv
    }

    /// Whether `Su` vanishes at `uv` (a sphere pole, a cone apex, a revolution's axis point).
    pub fn is_pole(&self, uv: DVec2) -> bool {
        let d = self.derivs(uv.x, uv.y);
        let scale = d.dv.length().max(1.0);
        d.du.length() <= 1e-12 * scale
    }

    /// Distance from `p` to the surface.
    pub fn distance(&self, p: DVec3) -> f64 {
        self.point_uv(self.invert(p)).distance(p)
    }

    /// A conservative bounding box of the patch `u_range x v_range` (finite ranges).
    pub fn bbox(&self, u_range: Interval, v_range: Interval) -> Aabb {
        const N: usize = 16;
        let mut b = Aabb::EMPTY;
        let mut bend: f64 = 0.0;
        let hu = u_range.len() / N as f64;
        let hv = v_range.len() / N as f64;
        for i in 0..=N {
            for j in 0..=N {
                let d = self.derivs(
                    u_range.lerp(i as f64 / N as f64),
                    v_range.lerp(j as f64 / N as f64),
                );
                b.include(d.p);
                let s = d.duu.length() * hu * hu
                    + 2.0 * d.duv.length() * hu * hv
                    + d.dvv.length() * hv * hv;
                bend = bend.max(s);
            }
        }
        // Sagitta bound of a grid cell, doubled for safety between samples.
        b.inflated(bend * 0.25)
    }

    /// The surface moved by a rigid motion or mirror, and the map from old to new `(u, v)`:
    /// the image of the point at `uv` is the new surface's point at `map.apply(uv)`. Rigid
    /// motions keep the parametrisation (identity map). Under a mirror, surfaces placed by a
    /// frame keep their axis direction and reverse `u` (or `v` for a plane); the new natural
    /// normal equals the image of the old one iff `det(map) * det(t) > 0`, see
    /// [`UvMap::flips_normal`].
    pub fn transformed(&self, t: &DAffine3) -> (Surface, UvMap) {
        match self {
            Surface::Plane(s) => {
                let (s, m) = s.transformed(t);
                (Surface::Plane(s), m)
            }
            Surface::Cylinder(s) => {
                let (s, m) = s.transformed(t);
                (Surface::Cylinder(s), m)
            }
            Surface::Cone(s) => {
                let (s, m) = s.transformed(t);
                (Surface::Cone(s), m)
            }
            Surface::Sphere(s) => {
                let (s, m) = s.transformed(t);
                (Surface::Sphere(s), m)
            }
            Surface::Torus(s) => {
                let (s, m) = s.transformed(t);
                (Surface::Torus(s), m)
            }
            Surface::Nurbs(s) => (Surface::Nurbs(s.transformed(t)), UvMap::IDENTITY),
            Surface::Revolution(s) => {
                let (s, m) = s.transformed(t);
                (Surface::Revolution(s), m)
            }
            Surface::Extrusion(s) => {
                let (s, m) = s.transformed(t);
                (Surface::Extrusion(s), m)
            }
        }
    }

    /// A short type name (`"plane"`, `"cylinder"`...) for reports and histograms.
    pub fn kind_name(&self) -> &'static str {
        match self {
            Surface::Plane(_) => "plane",
            Surface::Cylinder(_) => "cylinder",
            Surface::Cone(_) => "cone",
            Surface::Sphere(_) => "sphere",
            Surface::Torus(_) => "torus",
            Surface::Nurbs(_) => "nurbs",
            Surface::Revolution(_) => "revolution",
            Surface::Extrusion(_) => "extrusion",
        }
    }
}

/// A diagonal affine map of parameter space, `uv -> scale * uv + offset` (`scale` entries ±1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UvMap {
    pub scale: DVec2,
    pub offset: DVec2,
}

impl UvMap {
    pub const IDENTITY: UvMap = UvMap {
        scale: DVec2::ONE,
        offset: DVec2::ZERO,
    };

    /// `(u, v) -> (2 pi - u, v)` when `mirror`, else identity.
    pub fn mirror_u_periodic_if(mirror: bool) -> UvMap {
        if mirror {
            UvMap {
                scale: DVec2::new(-1.0, 1.0),
                offset: DVec2::new(TAU, 0.0),
            }
        } else {
            UvMap::IDENTITY
        }
    }

    /// `(u, v) -> (u, -v)` when `mirror`, else identity.
    pub fn mirror_v_if(mirror: bool) -> UvMap {
        if mirror {
            UvMap {
                scale: DVec2::new(1.0, -1.0),
                offset: DVec2::ZERO,
            }
        } else {
            UvMap::IDENTITY
        }
    }

    pub fn apply(&self, uv: DVec2) -> DVec2 {
        self.scale * uv + self.offset
    }

    /// Maps a direction (a derivative) in parameter space.
    pub fn apply_vector(&self, d: DVec2) -> DVec2 {
        self.scale * d
    }

    pub fn is_identity(&self) -> bool {
        *self == UvMap::IDENTITY
    }

    /// Whether a face on the transformed surface must flip its sense to keep its outward
    /// normal, given whether the motion was a mirror.
    pub fn flips_normal(&self, mirror: bool) -> bool {
        let det_map = self.scale.x * self.scale.y;
        (det_map < 0.0) != mirror
    }
}

/// `atan2(y, x)` wrapped into `[0, 2 pi)`.
#[inline]
pub(crate) fn angle_0_tau(y: f64, x: f64) -> f64 {
    let a = y.atan2(x);
    if a < 0.0 {
        a + TAU
    } else if a >= TAU {
        a - TAU
    } else {
        a
    }
}

#[allow(dead_code)]
pub(crate) const HALF_TURN: f64 = PI;
