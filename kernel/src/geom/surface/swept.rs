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
        // `Su = z x (p - o)` built from the meridian point's coordinates across the axis, so
        // its error is relative to the distance from the axis: near a pole (`Su -> 0`) the
        // cross product of the full vector leaves an absolute rounding error along the axis
        // that tilts the normal by up to 1e-8 rad.
        let l = c.p - o;
        let (lx, ly) = (l.dot(self.frame.x), l.dot(self.frame.y));
        let su = rot * (self.frame.y * lx - self.frame.x * ly);
        let suu = rot * (-(self.frame.x * lx + self.frame.y * ly));
        SurfaceDerivs {
            p,
            du: su,
            dv: sv,
            duu: suu,
            duv: a.cross(sv),
            dvv: svv,
        }
    }
    /// Closest `(u, v)` to `p`. The surface point at angle `u'` on the circle of radius `r`
    /// is nearest `p` at `u' = u(p)` (or at `u(p) + pi` with `r` measured the other way), so
    /// inversion reduces exactly to the closest point on the meridian from `p` rotated into
    /// the meridian half-plane, or from its mirror across the axis; the mirror can only win
    /// when the first distance exceeds `p`'s distance to the axis.
    pub fn invert(&self, p: DVec3) -> DVec2 {
        let f = &self.frame;
        let l = f.to_local(p);
        let rho = l.x.hypot(l.y);
        let u = if rho > 0.0 {
            angle_0_tau(l.y, l.x)
        } else {
            0.0
        };
        let dom = self.curve.domain();
        let near = f.origin + f.x * rho + f.z * l.z;
        let (v, d) = self.curve.closest(near, dom);
        if d > rho {
            let far = f.origin - f.x * rho + f.z * l.z;
            let (v2, d2) = self.curve.closest(far, dom);
            // Only when clearly nearer: next to the axis both sides give the same distance to
            // rounding, and the side `p` is actually on holds the true foot point.
            let noise =
                DIST_NOISE_ULPS * (p.abs().max_element() + f.origin.abs().max_element() + d);
            if d2 < d - noise {
                return DVec2::new(
                    crate::math::wrap(u + std::f64::consts::PI, 0.0, std::f64::consts::TAU),
                    v2,
                );
            }
        }
        DVec2::new(u, v)
    }
    pub fn transformed(&self, t: &DAffine3) -> (Revolution, UvMap) {
        let s = Revolution {
            curve: Box::new(self.curve.transformed(t)),
            frame: self.frame.transformed_keep_z(t),
        };
        (s, UvMap::mirror_u_periodic_if(crate::math::is_mirror(t)))
    }
}

/// Rounding noise of a distance, in units of the coordinates' magnitude.
const DIST_NOISE_ULPS: f64 = 16.0 * f64::EPSILON;
/// Below this `1 - |cos|` a curve's plane counts as perpendicular to the extrusion direction
/// (and a line as parallel to it): the closed forms are exact there to rounding.
const PARALLEL_EPS: f64 = 1e-12;
/// Uniform seeds over one turn for an oblique conic's projection (an ellipse has at most four
/// distance extrema, so 32 samples always separate the basins).
const CONIC_SEEDS: usize = 32;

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
    /// Closest `(u, v)` to `p`: the closest point of the curve projected along `dir` onto the
    /// plane perpendicular to it gives `u`, then `v` is the offset along `dir`. Closed form for
    /// a line and for a circle or ellipse in a plane perpendicular to `dir` (the common
    /// extruded profile); numeric otherwise (per knot span seeds for NURBS).
    pub fn invert(&self, p: DVec3) -> DVec2 {
        let d = self.dir;
        let perp = |x: DVec3| x - d * x.dot(d);
        let dom = self.curve.domain();
        let u = match &*self.curve {
            Curve::Line(l) => {
                // Minimise |o + t a + v d - p|^2: the 2x2 normal equations, `a` and `d` unit.
                let q = p - l.origin;
                let ad = l.dir.dot(d);
                let det = 1.0 - ad * ad;
                if det > PARALLEL_EPS {
                    (q.dot(l.dir) - ad * q.dot(d)) / det
                } else {
                    0.0
                }
            }
            Curve::Circle(c) if c.frame.z.dot(d).abs() >= 1.0 - PARALLEL_EPS => c.closest(p, dom).0,
            Curve::Ellipse(e) if e.frame.z.dot(d).abs() >= 1.0 - PARALLEL_EPS => {
                e.closest(p, dom).0
            }
            curve => {
                let f = |u: f64| {
                    let c = curve.derivs(u);
                    [perp(c.p), perp(c.d1), perp(c.d2)]
                };
                let seeds: Vec<f64> = match curve {
                    Curve::Nurbs(n) => {
                        n.seed_params(dom, crate::geom::nurbs::curve3::seeds_per_span(n.degree))
                    }
                    _ => {
                        let dom = if dom.is_finite() {
                            dom
                        } else {
                            Interval::new(-1e6, 1e6)
                        };
                        (0..=CONIC_SEEDS)
                            .map(|i| dom.lerp(i as f64 / CONIC_SEEDS as f64))
                            .collect()
                    }
                };
                project::closest_on_curve_seeded(&f, &seeds, perp(p)).0
            }
        };
        let v = (p - self.curve.point(u)).dot(d);
        DVec2::new(u, v)
    }
    pub fn transformed(&self, t: &DAffine3) -> (Extrusion, UvMap) {
        let s = Extrusion {
            curve: Box::new(self.curve.transformed(t)),
            dir: t.transform_vector3(self.dir).normalize(),
        };
        (s, UvMap::IDENTITY)
    }
}
