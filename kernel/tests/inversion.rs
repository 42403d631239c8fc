//! Point inversion acceptance tests (issue 2): for every surface and curve kind, 10,000
//! seeded random parameters, a share of them within 1e-9 of seams, poles and the cone apex,
//! round-trip through `invert` / `closest`; points pushed off along the normal must come back
//! to the same foot point. Points are compared, not parameters (at a pole or on a seam the
//! parameter is not unique). Measured worst errors are printed.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use glam::{DQuat, DVec2, DVec3};
use kernel::geom::nurbs::InterpolateOptions;
use kernel::geom::{
    Circle, Cone, Curve, Cylinder, Ellipse, Extrusion, Interval, Line, NurbsCurve, NurbsCurve2,
    NurbsSurface, Plane, Revolution, Sphere, Surface, Torus,
};
use kernel::math::Frame;

/// Required agreement of recovered and original points (mm).
const TOL: f64 = 1e-9;
/// Random parameters per kind.
const N: usize = 10_000;
/// Distance of "near seam / pole" parameters from the seam or pole.
const NEAR: f64 = 1e-9;

/// Tiny deterministic xorshift64* generator.
struct Rng(u64);
impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn f(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.f()
    }
    fn pick(&mut self, vals: &[f64]) -> f64 {
        vals[(self.next_u64() % vals.len() as u64) as usize]
    }
}

fn tilted(origin: DVec3) -> Frame {
    let q = DQuat::from_euler(glam::EulerRot::XYZ, 0.4, -0.3, 0.9);
    Frame {
        origin,
        x: q * DVec3::X,
        y: q * DVec3::Y,
        z: q * DVec3::Z,
    }
}

/// A parameter in `r`, or (one time in four each) within `NEAR` of one of `special`.
fn sample(rng: &mut Rng, r: Interval, special: &[f64]) -> f64 {
    let k = rng.next_u64() % 4;
    if special.is_empty() || k >= 2 {
        return rng.range(r.lo, r.hi);
    }
    let s = rng.pick(special);
    // Exactly on it, or just inside the range on either side.
    let off = match rng.next_u64() % 3 {
        0 => 0.0,
        1 => NEAR * rng.f(),
        _ => -NEAR * rng.f(),
    };
    r.clamp(s + off)
}

/// Largest absolute principal curvature at `(u, v)`, or `None` where the metric degenerates
/// (a pole).
fn max_curvature(s: &Surface, u: f64, v: f64) -> Option<f64> {
    let d = s.derivs(u, v);
    let n = d.normal_raw();
    let (e, f, g) = (d.du.dot(d.du), d.du.dot(d.dv), d.dv.dot(d.dv));
    let det = e * g - f * f;
    if !(n.length_squared() > 1e-16 * (e * g).max(1e-300)) || det <= 0.0 {
        return None;
    }
    let n = n.normalize();
    let (l, m, nn) = (d.duu.dot(n), d.duv.dot(n), d.dvv.dot(n));
    // det(II - k I) = 0: det k^2 - (e nn - 2 f m + g l) k + (l nn - m^2) = 0.
    let b = e * nn - 2.0 * f * m + g * l;
    let c = l * nn - m * m;
    let disc = (b * b - 4.0 * det * c).max(0.0).sqrt();
    Some(((b.abs() + disc) / (2.0 * det)).abs())
}

struct SurfCase {
    name: &'static str,
    surf: Surface,
    ur: Interval,
    vr: Interval,
    /// Seam values of `u` to sample near.
    u_special: Vec<f64>,
    /// Pole / apex / seam values of `v` to sample near.
    v_special: Vec<f64>,
    /// Cap on the off-surface distance (a fraction of the reach: the smallest radius of
    /// curvature or half the narrowest gap, so the foot point stays unique).
    max_offset: f64,
}

/// Runs the round trips; returns `(worst on-surface error, worst foot error)`.
fn check_surface(c: &SurfCase, rng: &mut Rng) -> (f64, f64) {
    let (mut on, mut off) = (0.0f64, 0.0f64);
    for i in 0..N {
        let u = sample(rng, c.ur, &c.u_special);
        let v = sample(rng, c.vr, &c.v_special);
        let p = c.surf.point(u, v);
        let q = c.surf.point_uv(c.surf.invert(p));
        let e = q.distance(p);
        assert!(
            e <= TOL,
            "{}: on-surface round trip at ({u:e}, {v:e}): error {e:e}",
            c.name
        );
        on = on.max(e);
        let delta = match max_curvature(&c.surf, u, v) {
            Some(k) => 0.3 * (1.0 / k).min(c.max_offset),
            None => 0.0,
        };
        if delta > 0.0 {
            // The exact normal from the derivatives (at a pole `Su` is tiny but its direction
            // is still exact, so this is the limit normal).
            let n = c.surf.derivs(u, v).normal_raw().normalize();
            let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
            let x = p + n * (sign * delta);
            let foot = c.surf.point_uv(c.surf.invert(x));
            let e = foot.distance(p);
            assert!(
                e <= TOL,
                "{}: foot of ({u:e}, {v:e}) offset {:e}: error {e:e}",
                c.name,
                sign * delta
            );
            off = off.max(e);
        }
    }
    (on, off)
}

fn nurbs_sphere(r: f64, center: DVec3) -> NurbsSurface {
    // The NURBS revolution construction (P&T A8.1): circle in u times semicircle meridian in v.
    let circle = NurbsCurve::from_circle_arc(
        &Circle {
            frame: Frame::WORLD,
            radius: 1.0,
        },
        Interval::new(0.0, TAU),
    )
    .unwrap();
    let mframe = Frame {
        origin: DVec3::ZERO,
        x: DVec3::X,
        y: DVec3::Z,
        z: -DVec3::Y,
    };
    let mer = NurbsCurve::from_circle_arc(
        &Circle {
            frame: mframe,
            radius: r,
        },
        Interval::new(-FRAC_PI_2, FRAC_PI_2),
    )
    .unwrap();
    let (wc, wm) = (
        circle.weights.clone().unwrap(),
        mer.weights.clone().unwrap(),
    );
    let mut ctrl = Vec::new();
    let mut w = Vec::new();
    for (i, c) in circle.ctrl.iter().enumerate() {
        for (j, m) in mer.ctrl.iter().enumerate() {
            ctrl.push(center + DVec3::new(c.x * m.x, c.y * m.x, m.z));
            w.push(wc[i] * wm[j]);
        }
    }
    NurbsSurface::new(
        2,
        2,
        circle.knots.clone(),
        mer.knots.clone(),
        circle.ctrl.len(),
        mer.ctrl.len(),
        ctrl,
        Some(w),
    )
    .unwrap()
}

fn nurbs_bump() -> NurbsSurface {
    // A rational bicubic x quadratic patch with a gentle bump and uneven knots.
    let (nu, nv) = (6, 5);
    let mut ctrl = Vec::new();
    let mut w = Vec::new();
    for i in 0..nu {
        for j in 0..nv {
            let (x, y) = (i as f64 * 4.0, j as f64 * 3.0);
            let z = 2.0 * ((i as f64 * 0.9).sin() * (j as f64 * 0.7).cos());
            ctrl.push(DVec3::new(x, y, z));
            w.push(1.0 + 0.3 * ((i + 2 * j) % 3) as f64);
        }
    }
    let ku = vec![0.0, 0.0, 0.0, 0.0, 0.4, 1.1, 2.0, 2.0, 2.0, 2.0];
    let kv = vec![-1.0, -1.0, -1.0, 0.2, 0.5, 1.0, 1.0, 1.0];
    NurbsSurface::new(3, 2, ku, kv, nu, nv, ctrl, Some(w)).unwrap()
}

/// A meridian profile in the frame's xz half-plane (x > 0): a vase, interpolated.
fn vase_meridian(frame: &Frame) -> NurbsCurve {
    let pts: Vec<DVec3> = [
        (3.0, 0.0),
        (4.0, 1.5),
        (2.5, 3.5),
        (2.0, 5.0),
        (3.5, 7.0),
        (3.0, 8.0),
    ]
    .iter()
    .map(|&(x, z)| frame.to_world(x, 0.0, z))
    .collect();
    NurbsCurve::interpolate(&pts, &InterpolateOptions::default()).unwrap()
}

/// A meridian that starts on the axis (a pole) and leaves it at a right angle: an interpolated
/// dome profile.
fn dome_meridian(frame: &Frame) -> NurbsCurve {
    let pts: Vec<DVec3> = [(0.0, 4.0), (1.5, 3.8), (3.0, 2.9), (3.9, 1.4), (4.2, 0.0)]
        .iter()
        .map(|&(x, z)| frame.to_world(x, 0.0, z))
        .collect();
    let opts = InterpolateOptions {
        start_tangent: Some(frame.x),
        ..InterpolateOptions::default()
    };
    NurbsCurve::interpolate(&pts, &opts).unwrap()
}

fn surface_cases() -> Vec<SurfCase> {
    let f = tilted(DVec3::new(1.0, -2.0, 3.0));
    let cone = Cone {
        frame: f,
        radius: 1.5,
        half_angle: 0.5,
    };
    let apex = cone.apex_v();
    let seam = vec![0.0, TAU];
    let mut cases = vec![
        SurfCase {
            name: "plane",
            surf: Surface::Plane(Plane { frame: f }),
            ur: Interval::new(-50.0, 50.0),
            vr: Interval::new(-50.0, 50.0),
            u_special: vec![],
            v_special: vec![],
            max_offset: 10.0,
        },
        SurfCase {
            name: "cylinder",
            surf: Surface::Cylinder(Cylinder {
                frame: f,
                radius: 4.0,
            }),
            ur: Interval::new(0.0, TAU),
            vr: Interval::new(-10.0, 10.0),
            u_special: seam.clone(),
            v_special: vec![],
            max_offset: 4.0,
        },
        SurfCase {
            name: "cone",
            surf: Surface::Cone(cone),
            ur: Interval::new(0.0, TAU),
            vr: Interval::new(apex, apex + 12.0),
            u_special: seam.clone(),
            v_special: vec![apex],
            max_offset: 10.0,
        },
        SurfCase {
            name: "sphere",
            surf: Surface::Sphere(Sphere {
                frame: f,
                radius: 5.0,
            }),
            ur: Interval::new(0.0, TAU),
            vr: Interval::new(-FRAC_PI_2, FRAC_PI_2),
            u_special: seam.clone(),
            v_special: vec![-FRAC_PI_2, FRAC_PI_2, 0.0],
            max_offset: 5.0,
        },
        SurfCase {
            name: "torus",
            surf: Surface::Torus(Torus {
                frame: f,
                major: 6.0,
                minor: 2.0,
            }),
            ur: Interval::new(0.0, TAU),
            vr: Interval::new(0.0, TAU),
            u_special: seam.clone(),
            v_special: vec![0.0, TAU, PI],
            max_offset: 2.0,
        },
    ];
    let bump = nurbs_bump();
    cases.push(SurfCase {
        name: "nurbs (rational bump)",
        ur: bump.domain_u(),
        vr: bump.domain_v(),
        u_special: vec![bump.domain_u().lo, bump.domain_u().hi, 0.4],
        v_special: vec![bump.domain_v().lo, bump.domain_v().hi],
        surf: Surface::Nurbs(bump),
        max_offset: 5.0,
    });
    let ns = nurbs_sphere(3.0, DVec3::new(0.5, 1.0, -1.0));
    cases.push(SurfCase {
        name: "nurbs (rational sphere: seam and poles)",
        ur: ns.domain_u(),
        vr: ns.domain_v(),
        u_special: vec![0.0, TAU, FRAC_PI_2],
        v_special: vec![-FRAC_PI_2, FRAC_PI_2, 0.0],
        surf: Surface::Nurbs(ns),
        max_offset: 3.0,
    });
    // Revolutions: line meridian (a cone frustum), arc meridians (torus-like, sphere-like with
    // poles), NURBS meridians (a vase; a dome with a pole).
    let g = f;
    let line = Line::through(g.to_world(2.0, 0.0, 0.0), g.to_world(4.0, 0.0, 5.0)).unwrap();
    cases.push(SurfCase {
        name: "revolution (line meridian)",
        surf: Surface::Revolution(Revolution {
            curve: Box::new(Curve::Line(line)),
            frame: g,
        }),
        ur: Interval::new(0.0, TAU),
        vr: Interval::new(0.0, 29f64.sqrt()),
        u_special: seam.clone(),
        v_special: vec![0.0],
        max_offset: 2.0,
    });
    let mer_frame = Frame {
        origin: g.to_world(5.0, 0.0, 1.0),
        x: g.x,
        y: g.z,
        z: -g.y,
    };
    let arc = Circle {
        frame: mer_frame,
        radius: 1.5,
    };
    cases.push(SurfCase {
        name: "revolution (arc meridian, full circle)",
        surf: Surface::Revolution(Revolution {
            curve: Box::new(Curve::Circle(arc)),
            frame: g,
        }),
        ur: Interval::new(0.0, TAU),
        vr: Interval::new(0.0, TAU),
        u_special: seam.clone(),
        v_special: vec![0.0, TAU],
        max_offset: 1.5,
    });
    let on_axis = Frame {
        origin: g.origin,
        x: g.x,
        y: g.z,
        z: -g.y,
    };
    let half = Circle {
        frame: on_axis,
        radius: 2.5,
    };
    cases.push(SurfCase {
        name: "revolution (arc meridian with poles)",
        surf: Surface::Revolution(Revolution {
            curve: Box::new(Curve::Circle(half)),
            frame: g,
        }),
        ur: Interval::new(0.0, TAU),
        vr: Interval::new(-FRAC_PI_2, FRAC_PI_2),
        u_special: seam.clone(),
        v_special: vec![-FRAC_PI_2, FRAC_PI_2],
        max_offset: 2.5,
    });
    let vase = vase_meridian(&g);
    cases.push(SurfCase {
        name: "revolution (NURBS meridian)",
        vr: vase.domain(),
        v_special: vec![vase.domain().lo, vase.domain().hi],
        surf: Surface::Revolution(Revolution {
            curve: Box::new(Curve::Nurbs(vase)),
            frame: g,
        }),
        ur: Interval::new(0.0, TAU),
        u_special: seam.clone(),
        max_offset: 1.0,
    });
    let dome = dome_meridian(&g);
    cases.push(SurfCase {
        name: "revolution (NURBS meridian with a pole)",
        vr: dome.domain(),
        v_special: vec![dome.domain().lo],
        surf: Surface::Revolution(Revolution {
            curve: Box::new(Curve::Nurbs(dome)),
            frame: g,
        }),
        ur: Interval::new(0.0, TAU),
        u_special: seam.clone(),
        max_offset: 1.0,
    });
    // Extrusions: a circle and an ellipse perpendicular to the direction, an oblique circle, a
    // NURBS profile.
    cases.push(SurfCase {
        name: "extrusion (circle)",
        surf: Surface::Extrusion(Extrusion {
            curve: Box::new(Curve::Circle(Circle {
                frame: g,
                radius: 3.0,
            })),
            dir: g.z,
        }),
        ur: Interval::new(0.0, TAU),
        vr: Interval::new(-5.0, 5.0),
        u_special: seam.clone(),
        v_special: vec![],
        max_offset: 3.0,
    });
    let ell = Ellipse {
        frame: g,
        major: 4.0,
        minor: 1.5,
    };
    cases.push(SurfCase {
        name: "extrusion (ellipse)",
        surf: Surface::Extrusion(Extrusion {
            curve: Box::new(Curve::Ellipse(ell)),
            dir: -g.z,
        }),
        ur: Interval::new(0.0, TAU),
        vr: Interval::new(-5.0, 5.0),
        u_special: seam.clone(),
        v_special: vec![],
        max_offset: 1.5 * 1.5 / 4.0,
    });
    cases.push(SurfCase {
        name: "extrusion (oblique circle)",
        surf: Surface::Extrusion(Extrusion {
            curve: Box::new(Curve::Circle(Circle {
                frame: g,
                radius: 3.0,
            })),
            dir: (g.z + 0.6 * g.x).normalize(),
        }),
        ur: Interval::new(0.0, TAU),
        vr: Interval::new(-5.0, 5.0),
        u_special: seam.clone(),
        v_special: vec![],
        max_offset: 2.0,
    });
    let prof: Vec<DVec3> = [(0.0, 0.0), (3.0, 1.0), (5.0, -1.0), (8.0, 0.5), (10.0, 2.0)]
        .iter()
        .map(|&(x, y)| g.to_world(x, y, 0.0))
        .collect();
    let pc = NurbsCurve::interpolate(&prof, &InterpolateOptions::default()).unwrap();
    cases.push(SurfCase {
        name: "extrusion (NURBS)",
        ur: pc.domain(),
        u_special: vec![pc.domain().lo, pc.domain().hi],
        surf: Surface::Extrusion(Extrusion {
            curve: Box::new(Curve::Nurbs(pc)),
            dir: g.z,
        }),
        vr: Interval::new(-4.0, 4.0),
        v_special: vec![],
        max_offset: 1.0,
    });
    cases
}

#[test]
fn surface_inversion_round_trips_for_every_kind() {
    let mut rng = Rng(0x5eed_1234_abcd_0001);
    let mut kinds = std::collections::BTreeSet::new();
    for c in surface_cases() {
        let (on, off) = check_surface(&c, &mut rng);
        kinds.insert(c.surf.kind_name());
        println!(
            "{:<42} worst on-surface {on:.2e} mm, worst foot {off:.2e} mm",
            c.name
        );
    }
    // Every kind of the enum was exercised.
    assert_eq!(kinds.len(), 8, "{kinds:?}");
}

#[test]
fn points_beyond_the_cone_apex_and_on_axes_invert_to_the_apex_or_pole() {
    let f = tilted(DVec3::new(1.0, -2.0, 3.0));
    let cone = Cone {
        frame: f,
        radius: 1.5,
        half_angle: 0.5,
    };
    let s = Surface::Cone(cone);
    for k in 1..20 {
        let q = cone.apex() - f.z * (k as f64 * 0.5);
        assert!(s.point_uv(s.invert(q)).distance(cone.apex()) < TOL);
    }
    let sphere = Surface::Sphere(Sphere {
        frame: f,
        radius: 5.0,
    });
    for k in 1..20 {
        let q = f.origin + f.z * (k as f64 * 0.7);
        assert!(
            sphere
                .point_uv(sphere.invert(q))
                .distance(f.origin + f.z * 5.0)
                < TOL
        );
    }
}

struct CurveCase {
    name: &'static str,
    curve: Curve,
    range: Interval,
    special: Vec<f64>,
    max_offset: f64,
}

fn curvature(c: &Curve, t: f64) -> f64 {
    let d = c.derivs(t);
    d.d1.cross(d.d2).length() / d.d1.length().powi(3)
}

fn check_curve(c: &CurveCase, rng: &mut Rng) -> (f64, f64) {
    let (mut on, mut off) = (0.0f64, 0.0f64);
    for i in 0..N {
        let t = sample(rng, c.range, &c.special);
        let p = c.curve.point(t);
        let (t2, d) = c.curve.closest(p, c.range);
        let e = c.curve.point(t2).distance(p);
        assert!(
            e <= TOL && d <= TOL,
            "{}: round trip at {t:e}: {e:e}",
            c.name
        );
        assert!(c.range.contains(t2), "{}: {t2} outside the range", c.name);
        on = on.max(e);
        let dd = c.curve.derivs(t);
        let tan = dd.d1.normalize();
        let normal = (dd.d2 - tan * dd.d2.dot(tan))
            .try_normalize()
            .unwrap_or_else(|| kernel::math::any_perpendicular(tan));
        let binormal = tan.cross(normal);
        let k = curvature(&c.curve, t);
        let delta = 0.3
            * if k > 0.0 {
                (1.0 / k).min(c.max_offset)
            } else {
                c.max_offset
            };
        let dir = match i % 3 {
            0 => normal,
            1 => -normal,
            _ => binormal,
        };
        // Only interior points: beyond an end of an open range the foot may be the end point.
        if t > c.range.lo && t < c.range.hi {
            let x = p + dir * delta;
            let (t3, _) = c.curve.closest(x, c.range);
            let e = c.curve.point(t3).distance(p);
            assert!(
                e <= TOL,
                "{}: foot at {t:e} offset {delta:e}: {e:e}",
                c.name
            );
            off = off.max(e);
        }
    }
    (on, off)
}

#[test]
fn curve_inversion_round_trips_for_every_kind() {
    let g = tilted(DVec3::new(-1.0, 0.5, 2.0));
    let line = Line {
        origin: g.origin,
        dir: g.x,
    };
    let helix: Vec<DVec3> = (0..9)
        .map(|i| {
            g.to_world(
                3.0 * (i as f64 * 0.8).cos(),
                3.0 * (i as f64 * 0.8).sin(),
                i as f64 * 0.7,
            )
        })
        .collect();
    let nh = NurbsCurve::interpolate(
        &helix,
        &InterpolateOptions {
            degree: 4,
            ..InterpolateOptions::default()
        },
    )
    .unwrap();
    let circle = Circle {
        frame: g,
        radius: 2.5,
    };
    let nc = NurbsCurve::from_circle_arc(&circle, Interval::new(0.0, TAU)).unwrap();
    let ell = Ellipse {
        frame: g,
        major: 4.0,
        minor: 1.5,
    };
    let ne = NurbsCurve::from_ellipse_arc(&ell, Interval::new(0.5, 5.0)).unwrap();
    let cases = vec![
        CurveCase {
            name: "line",
            curve: Curve::Line(line),
            range: Interval::new(-20.0, 20.0),
            special: vec![],
            max_offset: 5.0,
        },
        CurveCase {
            name: "circle",
            curve: Curve::Circle(circle),
            range: Interval::new(0.0, TAU),
            special: vec![0.0, TAU],
            max_offset: 2.5,
        },
        CurveCase {
            name: "circle arc",
            curve: Curve::Circle(circle),
            range: Interval::new(1.0, 4.5),
            special: vec![1.0, 4.5],
            max_offset: 2.5,
        },
        CurveCase {
            name: "ellipse",
            curve: Curve::Ellipse(ell),
            range: Interval::new(0.0, TAU),
            special: vec![0.0, TAU, PI],
            max_offset: 1.5 * 1.5 / 4.0,
        },
        CurveCase {
            name: "ellipse arc",
            curve: Curve::Ellipse(ell),
            range: Interval::new(2.0, 6.0),
            special: vec![2.0, 6.0],
            max_offset: 1.5 * 1.5 / 4.0,
        },
        CurveCase {
            name: "nurbs (interpolated, degree 4)",
            range: nh.domain(),
            special: nh.knots.clone(),
            curve: Curve::Nurbs(nh),
            max_offset: 2.0,
        },
        CurveCase {
            name: "nurbs (rational full circle)",
            range: nc.domain(),
            special: vec![0.0, TAU, FRAC_PI_2],
            curve: Curve::Nurbs(nc),
            max_offset: 2.5,
        },
        CurveCase {
            name: "nurbs (rational ellipse arc)",
            range: ne.domain(),
            special: ne.knots.clone(),
            curve: Curve::Nurbs(ne),
            max_offset: 1.5 * 1.5 / 4.0,
        },
    ];
    let mut rng = Rng(0xc0ff_ee00_1234_5678);
    for c in &cases {
        let (on, off) = check_curve(c, &mut rng);
        println!(
            "{:<32} worst on-curve {on:.2e} mm, worst foot {off:.2e} mm",
            c.name
        );
    }
}

#[test]
fn nurbs_2d_curve_inversion_round_trips() {
    let pts: Vec<DVec2> = [(0.0, 0.0), (2.0, 1.5), (4.0, -0.5), (5.0, 2.0), (7.0, 1.0)]
        .iter()
        .map(|&(x, y)| DVec2::new(x, y))
        .collect();
    let c = NurbsCurve2::interpolate(
        &pts,
        &InterpolateOptions {
            params: kernel::geom::nurbs::ParamMethod::Centripetal,
            ..Default::default()
        },
    )
    .unwrap();
    let dom = c.domain();
    let mut rng = Rng(17);
    let mut worst = 0.0f64;
    for _ in 0..N {
        let t = rng.range(dom.lo, dom.hi);
        let p = c.point(t);
        let (t2, _) = c.closest(p, dom);
        worst = worst.max(c.point(t2).distance(p));
        let [_, d1, d2] = c.derivs2(t);
        let k = d1.perp_dot(d2).abs() / d1.length().powi(3);
        let n = d1.perp().normalize();
        let delta = 0.3 * (1.0 / k).min(0.5);
        if t > dom.lo && t < dom.hi {
            let (t3, _) = c.closest(p + n * delta, dom);
            if c.point(t3).distance(p) > TOL {
                println!(
                    "t={t} t3={t3} delta={delta} k={k} e={}",
                    c.point(t3).distance(p)
                );
            }
            worst = worst.max(c.point(t3).distance(p));
        }
    }
    println!("nurbs 2d worst {worst:.2e} mm");
    assert!(worst <= TOL, "{worst:e}");
}
