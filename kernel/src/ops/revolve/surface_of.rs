//! Stage 2 of revolve: the surface a profile segment sweeps and the exact map from the sweep
//! angle `theta` and the segment parameter `t` to the surface's `(u, v)`.
//!
//! Every swept (non-planar) surface is placed on a frame whose `z` is the axis (or its
//! opposite, for a cone narrowing along the axis) and whose `x` is the revolve frame's `x`, so
//! `u = u_off + sigma * theta` with `sigma = ±1`, and `v` depends on `t` only: the meridian's
//! pcurve is a vertical line in `(u, v)` and every circle is a horizontal one.
//!
//! - line parallel to the axis: cylinder, `v` = height;
//! - line perpendicular to the axis: plane (handled by the builder: its pcurves are
//!   projections);
//! - oblique line: cone widening along its frame's `+z`, `v` = distance from the narrow end;
//! - circular arc centred on the axis: sphere, `v` = latitude;
//! - circular arc centred off the axis at distance `R > r`: ring torus, `v` = angle about the
//!   tube centre; a spindle or horn arc (`R <= r`) is not a ring torus and becomes a surface
//!   of revolution;
//! - ellipse or B-spline: surface of revolution of the segment's own 3D curve, `v = t`.

use std::f64::consts::TAU;

use glam::DVec2;

use super::meridian::Meridian;
use crate::geom::{Cone, Curve, Curve2, Cylinder, Revolution, Sphere, Surface, Torus};
use crate::math::Frame;
use crate::Tolerance;

/// A non-planar surface swept by a segment, with its `(theta, t) -> (u, v)` map.
#[derive(Clone, Debug)]
pub(super) struct Swept {
    pub surface: Surface,
    /// `u = u_off + sigma * theta`.
    pub sigma: f64,
    pub u_off: f64,
    /// The pcurve of the meridian edge at `theta = 0`, parametrised like the edge.
    pub meridian: Curve2,
    /// `v` at the segment's start and end.
    pub v: [f64; 2],
}

impl Swept {
    /// The pcurve of the meridian turned by `theta`.
    pub fn meridian_at(&self, theta: f64) -> Curve2 {
        self.meridian
            .translated(DVec2::new(self.sigma * theta, 0.0))
    }
    /// The pcurve of a circle (or pole) edge at the segment's end `k` (0 start, 1 end),
    /// parametrised by `theta`.
    pub fn circle(&self, k: usize) -> Curve2 {
        Curve2::line(
            DVec2::new(self.u_off, self.v[k]),
            DVec2::new(self.sigma, 0.0),
        )
    }
}

/// What a segment generates.
#[derive(Clone, Debug)]
pub(super) enum Kind {
    /// On the axis: no face.
    OnAxis,
    /// Perpendicular to the axis: a planar face at height `h`.
    Plane {
        h: f64,
    },
    Swept(Swept),
}

/// Chooses the surface for segment `m` revolved in `frame`.
pub(super) fn classify(m: &Meridian, frame: &Frame, tol: &Tolerance) -> Kind {
    if m.on_axis {
        return Kind::OnAxis;
    }
    let same_axes = |surface: Surface, meridian: Curve2, v: [f64; 2]| Swept {
        surface,
        sigma: 1.0,
        u_off: 0.0,
        meridian,
        v,
    };
    let at_height = |h: f64| Frame {
        origin: frame.origin + frame.z * h,
        ..*frame
    };
    match &m.curve {
        Curve::Line(line) => {
            let (dr, dh) = (m.rho[1] - m.rho[0], m.h[1] - m.h[0]);
            if dr.abs() <= tol.linear {
                // Cylinder on the revolve frame: u = theta, v = height above the axis origin.
                let dz = line.dir.dot(frame.z);
                let s = Surface::Cylinder(Cylinder {
                    frame: *frame,
                    radius: m.rho[0],
                });
                let len = m.range.hi;
                Kind::Swept(same_axes(
                    s,
                    Curve2::line(DVec2::new(0.0, m.h[0]), DVec2::new(0.0, dz)),
                    [m.h[0], m.h[0] + dz * len],
                ))
            } else if dh.abs() <= tol.linear {
                Kind::Plane { h: m.h[0] }
            } else {
                Kind::Swept(cone(m, frame, tol))
            }
        }
        Curve::Circle(c) => {
            let (rc, hc) = {
                let l = frame.to_local(c.frame.origin);
                (l.x, l.z)
            };
            let r = c.radius;
            let lat = latitude_map(c, frame);
            if rc.abs() <= tol.linear {
                // v = latitude, within [-pi/2, pi/2] since the arc stays on the material side.
                let (a0, eps) = lat;
                let mid = m.range.mid();
                let a0 =
                    a0 + TAU * ((vertical_angle(c, frame, mid) - (a0 + eps * mid)) / TAU).round();
                let s = Surface::Sphere(Sphere {
                    frame: at_height(hc),
                    radius: r,
                });
                Kind::Swept(same_axes(
                    s,
                    Curve2::line(DVec2::new(0.0, a0), DVec2::new(0.0, eps)),
                    ends(a0, eps, m),
                ))
            } else if rc > r + tol.linear {
                let (a0, eps) = lat;
                // Put v at the start into [0, 2 pi).
                let v_lo = a0 + eps * m.range.lo;
                let a0 = a0 - TAU * (v_lo / TAU).floor();
                let s = Surface::Torus(Torus {
                    frame: at_height(hc),
                    major: rc,
                    minor: r,
                });
                Kind::Swept(same_axes(
                    s,
                    Curve2::line(DVec2::new(0.0, a0), DVec2::new(0.0, eps)),
                    ends(a0, eps, m),
                ))
            } else {
                Kind::Swept(revolution(m, frame))
            }
        }
        Curve::Ellipse(_) | Curve::Nurbs(_) => Kind::Swept(revolution(m, frame)),
    }
}

fn ends(a0: f64, eps: f64, m: &Meridian) -> [f64; 2] {
    [a0 + eps * m.range.lo, a0 + eps * m.range.hi]
}

/// The surface of revolution of the segment's own curve on the revolve frame: `u = theta`,
/// `v = t`.
fn revolution(m: &Meridian, frame: &Frame) -> Swept {
    let s = Surface::Revolution(Revolution {
        curve: Box::new(m.curve.clone()),
        frame: *frame,
    });
    Swept {
        surface: s,
        sigma: 1.0,
        u_off: 0.0,
        meridian: Curve2::line(DVec2::ZERO, DVec2::Y),
        v: [m.range.lo, m.range.hi],
    }
}

/// A circle's point direction `cos t X + sin t Y` seen in the meridian `(rho, h)` plane has
/// angle `a0 + eps t`: returns `(a0, eps)`.
fn latitude_map(c: &crate::geom::Circle, frame: &Frame) -> (f64, f64) {
    let (xr, xh) = (c.frame.x.dot(frame.x), c.frame.x.dot(frame.z));
    let (yr, yh) = (c.frame.y.dot(frame.x), c.frame.y.dot(frame.z));
    let eps = if xr * yh - xh * yr >= 0.0 { 1.0 } else { -1.0 };
    (xh.atan2(xr), eps)
}

/// The angle in `(-pi, pi]` of the circle's radius direction at `t` in the `(rho, h)` plane.
fn vertical_angle(c: &crate::geom::Circle, frame: &Frame, t: f64) -> f64 {
    let d = c.point(t) - c.frame.origin;
    d.dot(frame.z).atan2(d.dot(frame.x))
}

/// A cone through an oblique line: origin on the axis level with the narrow end, `z` the
/// direction in which it widens, `x` the revolve frame's `x`, `v` = distance from the narrow
/// end along the generatrix. When `z` opposes the axis, `y` opposes the revolve frame's `y`
/// and `u = 2 pi - theta`.
fn cone(m: &Meridian, frame: &Frame, tol: &Tolerance) -> Swept {
    let narrow = if m.rho[0] <= m.rho[1] { 0 } else { 1 };
    let wide = 1 - narrow;
    let (dr, dh) = (m.rho[wide] - m.rho[narrow], m.h[wide] - m.h[narrow]);
    let half_angle = dr.atan2(dh.abs());
    let z = if dh > 0.0 { frame.z } else { -frame.z };
    let cf = Frame {
        origin: frame.origin + frame.z * m.h[narrow],
        x: frame.x,
        y: z.cross(frame.x),
        z,
    };
    let r0 = if m.rho[narrow] <= tol.linear {
        0.0
    } else {
        m.rho[narrow]
    };
    let s = Surface::Cone(Cone {
        frame: cf,
        radius: r0,
        half_angle,
    });
    let (sigma, u_off) = if dh > 0.0 { (1.0, 0.0) } else { (-1.0, TAU) };
    let len = m.range.hi;
    let (meridian, v) = if narrow == 0 {
        (Curve2::line(DVec2::new(u_off, 0.0), DVec2::Y), [0.0, len])
    } else {
        (Curve2::line(DVec2::new(u_off, len), -DVec2::Y), [len, 0.0])
    };
    Swept {
        surface: s,
        sigma,
        u_off,
        meridian,
        v,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::{Circle, Ellipse, Interval, Line};
    use glam::{DAffine3, DVec3};

    fn frame() -> Frame {
        Frame::from_z_x(
            DVec3::new(1.0, 2.0, -1.0),
            DVec3::new(0.2, 0.4, 1.0),
            DVec3::new(1.0, -0.3, 0.0),
        )
        .unwrap()
    }

    fn meridian(f: &Frame, curve: Curve, range: Interval) -> Meridian {
        let l = [curve.point(range.lo), curve.point(range.hi)].map(|p| f.to_local(p));
        Meridian {
            curve,
            range,
            rho: [l[0].x, l[1].x],
            h: [l[0].z, l[1].z],
            on_axis: false,
        }
    }

    fn line(f: &Frame, a: (f64, f64), b: (f64, f64)) -> Meridian {
        let (pa, pb) = (f.to_world(a.0, 0.0, a.1), f.to_world(b.0, 0.0, b.1));
        meridian(
            f,
            Curve::Line(Line::through(pa, pb).unwrap()),
            Interval::new(0.0, pa.distance(pb)),
        )
    }

    /// The law every swept surface obeys: the point at `(u_off + sigma theta, v(t))` is the
    /// meridian's point at `t` turned by `theta` about the axis.
    fn assert_sweep_map(f: &Frame, m: &Meridian, kind: &str) {
        let Kind::Swept(s) = classify(m, f, &Tolerance::default()) else {
            panic!("not swept")
        };
        assert_eq!(s.surface.kind_name(), kind);
        for th in [0.0, 0.4, 2.0, 5.9] {
            let rot = DAffine3::from_translation(f.origin)
                * DAffine3::from_axis_angle(f.z, th)
                * DAffine3::from_translation(-f.origin);
            let pc = s.meridian_at(th);
            for k in 0..=8 {
                let t = m.range.lerp(k as f64 / 8.0);
                let want = rot.transform_point3(m.curve.point(t));
                let got = s.surface.point_uv(pc.point(t));
                assert!(
                    want.distance(got) < 1e-12,
                    "{kind} theta {th} t {t}: {want} vs {got}"
                );
            }
            for (k, t) in [m.range.lo, m.range.hi].into_iter().enumerate() {
                let want = rot.transform_point3(m.curve.point(t));
                let got = s.surface.point_uv(s.circle(k).point(th));
                assert!(
                    want.distance(got) < 1e-12,
                    "{kind} circle {k} at theta {th}"
                );
            }
        }
    }

    #[test]
    fn lines_map_exactly_for_every_direction() {
        let f = frame();
        assert_sweep_map(&f, &line(&f, (2.0, 0.0), (2.0, 5.0)), "cylinder");
        assert_sweep_map(&f, &line(&f, (2.0, 5.0), (2.0, -1.0)), "cylinder");
        // Cones from either end, widening along the axis or against it, with and without apex.
        assert_sweep_map(&f, &line(&f, (1.0, 0.0), (3.0, 4.0)), "cone");
        assert_sweep_map(&f, &line(&f, (3.0, 4.0), (1.0, 0.0)), "cone");
        assert_sweep_map(&f, &line(&f, (1.0, 4.0), (3.0, 0.0)), "cone");
        assert_sweep_map(&f, &line(&f, (3.0, 0.0), (0.0, 4.0)), "cone");
        assert_sweep_map(&f, &line(&f, (0.0, 0.0), (3.0, 4.0)), "cone");
        assert!(matches!(
            classify(&line(&f, (1.0, 2.0), (4.0, 2.0)), &f, &Tolerance::default()),
            Kind::Plane { .. }
        ));
    }

    #[test]
    fn arcs_and_ellipses_map_exactly() {
        let f = frame();
        let circle = |c: (f64, f64), r: f64, ccw: bool| {
            let y = if ccw { f.z } else { -f.z };
            Circle {
                frame: Frame {
                    origin: f.to_world(c.0, 0.0, c.1),
                    x: f.x,
                    y,
                    z: f.x.cross(y),
                },
                radius: r,
            }
        };
        let pi = std::f64::consts::PI;
        for ccw in [true, false] {
            // The right half circle, traversed upwards (ccw) or downwards.
            let range = Interval::new(-0.5 * pi, 0.5 * pi);
            assert_sweep_map(
                &f,
                &meridian(&f, Curve::Circle(circle((0.0, 1.0), 2.0, ccw)), range),
                "sphere",
            );
            assert_sweep_map(
                &f,
                &meridian(
                    &f,
                    Curve::Circle(circle((5.0, 1.0), 2.0, ccw)),
                    Interval::new(0.3, 6.0),
                ),
                "torus",
            );
            assert_sweep_map(
                &f,
                &meridian(
                    &f,
                    Curve::Circle(circle((5.0, 1.0), 2.0, ccw)),
                    Interval::new(-3.0, 2.0),
                ),
                "torus",
            );
            assert_sweep_map(
                &f,
                &meridian(
                    &f,
                    Curve::Circle(circle((1.0, 1.0), 2.0, ccw)),
                    Interval::new(-1.0, 1.0),
                ),
                "revolution",
            );
        }
        let e = Ellipse {
            frame: Frame {
                origin: f.to_world(4.0, 0.0, 0.0),
                x: f.z,
                y: -f.x,
                z: f.z.cross(-f.x),
            },
            major: 3.0,
            minor: 1.5,
        };
        assert_sweep_map(
            &f,
            &meridian(&f, Curve::Ellipse(e), Interval::new(0.2, 3.0)),
            "revolution",
        );
    }
}
