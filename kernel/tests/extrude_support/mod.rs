//! Shared helpers of the extrude and transform tests: profile builders and the body checks
//! every built solid must pass (kernel::check, edge use, pcurve fit, Euler-Poincaré, volume).

#![allow(dead_code)]

use std::f64::consts::PI;

use glam::{DVec2, DVec3};
use kernel::geom::nurbs::NurbsCurveG;
use kernel::geom::{Curve2, Interval};
use kernel::math::Frame;
use kernel::ops::{Profile, ProfileLoop, ProfileSegment};
use kernel::props::{mass_properties, MassProps, PropsOptions};
use kernel::{Body, Tolerance};

pub fn tol() -> Tolerance {
    Tolerance::default()
}

pub fn line(src: &str, a: (f64, f64), b: (f64, f64)) -> ProfileSegment {
    let (a, b) = (DVec2::new(a.0, a.1), DVec2::new(b.0, b.1));
    ProfileSegment {
        source: src.into(),
        curve: Curve2::line(a, b - a),
        range: Interval::new(0.0, 1.0),
    }
}

/// A counter-clockwise arc from angle `a0` to `a1 > a0`.
pub fn arc_ccw(src: &str, c: (f64, f64), r: f64, a0: f64, a1: f64) -> ProfileSegment {
    ProfileSegment {
        source: src.into(),
        curve: Curve2::circle_ccw(DVec2::new(c.0, c.1), r),
        range: Interval::new(a0, a1),
    }
}

/// A clockwise arc from polar angle `a0` down to `a1 < a0`.
pub fn arc_cw(src: &str, c: (f64, f64), r: f64, a0: f64, a1: f64) -> ProfileSegment {
    ProfileSegment {
        source: src.into(),
        curve: Curve2::Circle {
            center: DVec2::new(c.0, c.1),
            x: DVec2::X,
            y: -DVec2::Y,
            radius: r,
        },
        range: Interval::new(-a0, -a1),
    }
}

pub fn circle(src: &str, c: (f64, f64), r: f64) -> ProfileLoop {
    ProfileLoop {
        segments: vec![arc_ccw(src, c, r, 0.0, 2.0 * PI)],
    }
}

pub fn rect_loop(p: &str, x0: f64, y0: f64, w: f64, h: f64) -> ProfileLoop {
    let c = [(x0, y0), (x0 + w, y0), (x0 + w, y0 + h), (x0, y0 + h)];
    ProfileLoop {
        segments: (0..4)
            .map(|i| line(&format!("{p}.l{}", i + 1), c[i], c[(i + 1) % 4]))
            .collect(),
    }
}

pub fn profile(outer: ProfileLoop, holes: Vec<ProfileLoop>) -> Profile {
    Profile {
        id: "sk".into(),
        plane: Frame::WORLD,
        outer,
        holes,
    }
}

/// A slot: two lines and two half circles, arc centres `(0, 0)` and `(len, 0)`, radius `r`.
/// Area `2 r len + pi r^2`.
pub fn slot_loop(p: &str, c: (f64, f64), len: f64, r: f64) -> ProfileLoop {
    let (x, y) = c;
    ProfileLoop {
        segments: vec![
            line(&format!("{p}.l1"), (x, y - r), (x + len, y - r)),
            arc_ccw(&format!("{p}.a1"), (x + len, y), r, -0.5 * PI, 0.5 * PI),
            line(&format!("{p}.l2"), (x + len, y + r), (x, y + r)),
            arc_ccw(&format!("{p}.a2"), (x, y), r, 0.5 * PI, 1.5 * PI),
        ],
    }
}

/// A quadratic (polynomial) Bezier as a B-spline segment.
pub fn bezier2(src: &str, p0: (f64, f64), p1: (f64, f64), p2: (f64, f64)) -> ProfileSegment {
    let v = |p: (f64, f64)| DVec2::new(p.0, p.1);
    ProfileSegment {
        source: src.into(),
        curve: Curve2::Nurbs(NurbsCurveG {
            degree: 2,
            knots: vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0],
            ctrl: vec![v(p0), v(p1), v(p2)],
            weights: None,
        }),
        range: Interval::new(0.0, 1.0),
    }
}

/// The exact quarter circle of radius `r` about the origin from `(r, 0)` to `(0, r)` as a
/// rational quadratic B-spline.
pub fn quarter_circle_nurbs(src: &str, r: f64) -> ProfileSegment {
    ProfileSegment {
        source: src.into(),
        curve: Curve2::Nurbs(NurbsCurveG {
            degree: 2,
            knots: vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0],
            ctrl: vec![DVec2::new(r, 0.0), DVec2::new(r, r), DVec2::new(0.0, r)],
            weights: Some(vec![1.0, std::f64::consts::FRAC_1_SQRT_2, 1.0]),
        }),
        range: Interval::new(0.0, 1.0),
    }
}

/// Every check a built solid must pass; `genus` is the number of through holes.
pub fn assert_valid(b: &Body, genus: i64) {
    let report = kernel::check::check(b, &tol());
    assert!(report.is_valid(), "kernel::check failed:\n{report}");
    // Every edge used twice with opposite senses (a degenerate pole edge once).
    for e in b.topo.edge_ids() {
        let cs = &b.topo.edge(e).coedges;
        if b.topo.edge(e).degenerate {
            assert_eq!(
                cs.len(),
                1,
                "pole edge {} used {} times",
                b.names.edges[e.index()],
                cs.len()
            );
            continue;
        }
        assert_eq!(
            cs.len(),
            2,
            "edge {} used {} times",
            b.names.edges[e.index()],
            cs.len()
        );
        assert_ne!(
            b.topo.coedge(cs[0]).reversed,
            b.topo.coedge(cs[1]).reversed,
            "edge {}",
            b.names.edges[e.index()]
        );
    }
    // Every pcurve maps onto its edge (same parameter) to 1e-9.
    for c in b.topo.coedge_ids() {
        let ce = b.topo.coedge(c);
        let eg = b.edge_geom(ce.edge);
        let s = b.surface(b.topo.coedge_face(c));
        for k in 0..=16 {
            let t = eg.range.lerp(k as f64 / 16.0);
            let p3 = b.edge_point(ce.edge, t);
            let p2 = s.point_uv(b.pcurve(c).point(t));
            assert!(
                p3.distance(p2) < 1e-9,
                "coedge {c:?} of {} at t={t}: {p3} vs {p2}",
                b.face_name(b.topo.coedge_face(c))
            );
        }
    }
    // Loops chain in 3D.
    for l in b.topo.loop_ids() {
        let cs = &b.topo.lp(l).coedges;
        for i in 0..cs.len() {
            assert_eq!(
                b.topo.coedge_end(cs[i]),
                b.topo.coedge_start(cs[(i + 1) % cs.len()])
            );
        }
    }
    // Euler-Poincaré: V - E + F - (L - F) = 2 (S - G) with one shell; pole edges (no 3D
    // extent, only there to close (u, v) loops) are not counted.
    let e = b
        .topo
        .edge_ids()
        .filter(|&e| !b.topo.edge(e).degenerate)
        .count() as i64;
    let (v, f, l) = (
        b.vertex_count() as i64,
        b.face_count() as i64,
        b.topo.loops.len() as i64,
    );
    assert_eq!(
        v - e + f - (l - f),
        2 * (1 - genus),
        "V={v} E={e} F={f} L={l}"
    );
}

pub fn props(b: &Body) -> MassProps {
    mass_properties(b, &PropsOptions::default()).expect("mass properties")
}

pub fn assert_rel(got: f64, want: f64, rel: f64, what: &str) {
    assert!(
        (got - want).abs() <= rel * want.abs(),
        "{what}: got {got}, want {want} (rel {:e})",
        (got - want).abs() / want.abs()
    );
}

pub fn assert_point(got: DVec3, want: DVec3, abs: f64, what: &str) {
    assert!(got.distance(want) <= abs, "{what}: got {got}, want {want}");
}

/// The sorted text forms of every face, edge and vertex name.
pub fn name_set(b: &Body) -> (Vec<String>, Vec<String>, Vec<String>) {
    let mut f: Vec<String> = b.names.faces.iter().map(|n| n.to_string()).collect();
    let mut e: Vec<String> = b.names.edges.iter().map(|n| n.to_string()).collect();
    let mut v: Vec<String> = b.names.vertices.iter().map(|n| n.to_string()).collect();
    f.sort();
    e.sort();
    v.sort();
    (f, e, v)
}
