//! Point inversion throughput per surface and curve kind: `cargo run --release -p
//! recad-kernel --example bench_inversion`. Prints inversions per second; it asserts nothing
//! (tests never time anything). Query points are surface points pushed off along the normal
//! by a small random distance, the typical Boolean and tessellation workload.

use std::f64::consts::{FRAC_PI_2, TAU};
use std::hint::black_box;
use std::time::Instant;

use glam::{DQuat, DVec2, DVec3};
use kernel::geom::nurbs::InterpolateOptions;
use kernel::geom::{
    Circle, Cone, Curve, Cylinder, Ellipse, Extrusion, Interval, Line, NurbsCurve, NurbsSurface,
    Plane, Revolution, Sphere, Surface, Torus,
};
use kernel::math::Frame;

/// Query points per kind.
const QUERIES: usize = 20_000;

struct Rng(u64);
impl Rng {
    fn f(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn frame() -> Frame {
    let q = DQuat::from_euler(glam::EulerRot::XYZ, 0.4, -0.3, 0.9);
    Frame {
        origin: DVec3::new(1.0, -2.0, 3.0),
        x: q * DVec3::X,
        y: q * DVec3::Y,
        z: q * DVec3::Z,
    }
}

fn nurbs_patch() -> NurbsSurface {
    let (nu, nv) = (8, 7);
    let mut ctrl = Vec::new();
    for i in 0..nu {
        for j in 0..nv {
            ctrl.push(DVec3::new(
                i as f64 * 3.0,
                j as f64 * 3.0,
                2.0 * ((i as f64 * 0.9).sin() * (j as f64 * 0.7).cos()),
            ));
        }
    }
    let ku = vec![0.0, 0.0, 0.0, 0.0, 0.2, 0.4, 0.6, 0.8, 1.0, 1.0, 1.0, 1.0];
    let kv = vec![0.0, 0.0, 0.0, 0.0, 0.3, 0.5, 0.7, 1.0, 1.0, 1.0, 1.0];
    NurbsSurface::new(3, 3, ku, kv, nu, nv, ctrl, None).expect("valid patch")
}

fn main() {
    let f = frame();
    let mer = Frame {
        origin: f.origin,
        x: f.x,
        y: f.z,
        z: -f.y,
    };
    let vase: Vec<DVec3> = [
        (3.0, 0.0),
        (4.0, 1.5),
        (2.5, 3.5),
        (2.0, 5.0),
        (3.5, 7.0),
        (3.0, 8.0),
    ]
    .iter()
    .map(|&(x, z)| f.to_world(x, 0.0, z))
    .collect();
    let vase = NurbsCurve::interpolate(&vase, &InterpolateOptions::default()).expect("vase");
    let prof: Vec<DVec3> = [(0.0, 0.0), (3.0, 1.0), (5.0, -1.0), (8.0, 0.5), (10.0, 2.0)]
        .iter()
        .map(|&(x, y)| f.to_world(x, y, 0.0))
        .collect();
    let prof = NurbsCurve::interpolate(&prof, &InterpolateOptions::default()).expect("profile");
    let patch = nurbs_patch();
    let kinds: Vec<(&str, Surface, Interval, Interval)> = vec![
        (
            "plane",
            Surface::Plane(Plane { frame: f }),
            Interval::new(-10.0, 10.0),
            Interval::new(-10.0, 10.0),
        ),
        (
            "cylinder",
            Surface::Cylinder(Cylinder {
                frame: f,
                radius: 4.0,
            }),
            Interval::new(0.0, TAU),
            Interval::new(-5.0, 5.0),
        ),
        (
            "cone",
            Surface::Cone(Cone {
                frame: f,
                radius: 1.5,
                half_angle: 0.5,
            }),
            Interval::new(0.0, TAU),
            Interval::new(0.0, 8.0),
        ),
        (
            "sphere",
            Surface::Sphere(Sphere {
                frame: f,
                radius: 5.0,
            }),
            Interval::new(0.0, TAU),
            Interval::new(-FRAC_PI_2, FRAC_PI_2),
        ),
        (
            "torus",
            Surface::Torus(Torus {
                frame: f,
                major: 6.0,
                minor: 2.0,
            }),
            Interval::new(0.0, TAU),
            Interval::new(0.0, TAU),
        ),
        (
            "nurbs bicubic 8x7",
            Surface::Nurbs(patch.clone()),
            patch.domain_u(),
            patch.domain_v(),
        ),
        (
            "revolution (line)",
            Surface::Revolution(Revolution {
                curve: Box::new(Curve::Line(
                    Line::through(f.to_world(2.0, 0.0, 0.0), f.to_world(4.0, 0.0, 5.0))
                        .expect("line"),
                )),
                frame: f,
            }),
            Interval::new(0.0, TAU),
            Interval::new(0.0, 5.0),
        ),
        (
            "revolution (arc)",
            Surface::Revolution(Revolution {
                curve: Box::new(Curve::Circle(Circle {
                    frame: Frame {
                        origin: f.to_world(5.0, 0.0, 1.0),
                        ..mer
                    },
                    radius: 1.5,
                })),
                frame: f,
            }),
            Interval::new(0.0, TAU),
            Interval::new(0.0, TAU),
        ),
        (
            "revolution (nurbs)",
            Surface::Revolution(Revolution {
                curve: Box::new(Curve::Nurbs(vase.clone())),
                frame: f,
            }),
            Interval::new(0.0, TAU),
            vase.domain(),
        ),
        (
            "extrusion (circle)",
            Surface::Extrusion(Extrusion {
                curve: Box::new(Curve::Circle(Circle {
                    frame: f,
                    radius: 3.0,
                })),
                dir: f.z,
            }),
            Interval::new(0.0, TAU),
            Interval::new(-5.0, 5.0),
        ),
        (
            "extrusion (ellipse)",
            Surface::Extrusion(Extrusion {
                curve: Box::new(Curve::Ellipse(Ellipse {
                    frame: f,
                    major: 4.0,
                    minor: 1.5,
                })),
                dir: f.z,
            }),
            Interval::new(0.0, TAU),
            Interval::new(-5.0, 5.0),
        ),
        (
            "extrusion (nurbs)",
            Surface::Extrusion(Extrusion {
                curve: Box::new(Curve::Nurbs(prof.clone())),
                dir: f.z,
            }),
            prof.domain(),
            Interval::new(-4.0, 4.0),
        ),
    ];
    println!(
        "{:<24} {:>16} {:>14}",
        "surface kind", "inversions/s", "us/inversion"
    );
    for (name, s, ur, vr) in &kinds {
        let mut rng = Rng(0x1234_5678_9abc_def1);
        let pts: Vec<DVec3> = (0..QUERIES)
            .map(|_| {
                let (u, v) = (ur.lerp(rng.f()), vr.lerp(rng.f()));
                s.point(u, v) + s.normal(u, v) * (0.2 * (rng.f() - 0.5))
            })
            .collect();
        let t0 = Instant::now();
        let mut acc = DVec2::ZERO;
        for p in &pts {
            acc += s.invert(black_box(*p));
        }
        let dt = t0.elapsed().as_secs_f64();
        black_box(acc);
        println!(
            "{:<24} {:>16.0} {:>14.3}",
            name,
            QUERIES as f64 / dt,
            dt / QUERIES as f64 * 1e6
        );
    }
    // Curves, for comparison.
    let curves: Vec<(&str, Curve, Interval)> = vec![
        (
            "curve: circle",
            Curve::Circle(Circle {
                frame: f,
                radius: 2.5,
            }),
            Interval::new(0.0, TAU),
        ),
        (
            "curve: ellipse",
            Curve::Ellipse(Ellipse {
                frame: f,
                major: 4.0,
                minor: 1.5,
            }),
            Interval::new(0.0, TAU),
        ),
        (
            "curve: nurbs cubic",
            Curve::Nurbs(prof.clone()),
            prof.domain(),
        ),
    ];
    for (name, c, r) in &curves {
        let mut rng = Rng(7);
        let pts: Vec<DVec3> = (0..QUERIES)
            .map(|_| c.point(r.lerp(rng.f())) + DVec3::new(rng.f(), rng.f(), rng.f()) * 0.1)
            .collect();
        let t0 = Instant::now();
        let mut acc = 0.0;
        for p in &pts {
            acc += c.closest(black_box(*p), *r).0;
        }
        let dt = t0.elapsed().as_secs_f64();
        black_box(acc);
        println!(
            "{:<24} {:>16.0} {:>14.3}",
            name,
            QUERIES as f64 / dt,
            dt / QUERIES as f64 * 1e6
        );
    }
}
