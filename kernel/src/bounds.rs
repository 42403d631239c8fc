//! Exact bounding boxes of bodies.
//!
//! A coordinate's extreme over a face lies on the face's boundary or at an interior point where
//! the surface normal is parallel to that axis. Boundary extremes come from the edges' exact
//! curve boxes. Interior critical points exist only on doubly curved kinds; they are computed in
//! closed form (sphere, torus) or by a 1D search along the meridian (revolution), and kept when
//! they lie inside the face's trimmed (u, v) domain. Planes, cylinders, cones and extrusions are
//! ruled: their extremes along a ruling are at the ruling's ends, on the boundary. NURBS faces
//! contribute their control-point hull (conservative, not tight).

use std::f64::consts::{PI, TAU};

use glam::{DVec2, DVec3};

use crate::geom::{Aabb, Surface};
use crate::topo::FaceId;
use crate::Body;

/// Boundary samples per pcurve for the point-in-face test (classification only).
const SAMPLES_PER_PCURVE: usize = 64;

/// The exact axis-aligned bounding box of `body` (see the module docs).
pub fn exact_bbox(body: &Body) -> Aabb {
    let mut b = body.bbox();
    for f in body.topo.face_ids() {
        for p in interior_extremes(body, f) {
            b.include(p);
        }
    }
    b
}

/// Candidate interior extreme points of a face (already filtered to lie inside it).
fn interior_extremes(body: &Body, f: FaceId) -> Vec<DVec3> {
    let s = body.surface(f);
    let mut cands: Vec<DVec2> = Vec::new();
    match s {
        Surface::Sphere(sp) => {
            for k in 0..3 {
                let e = DVec3::AXES[k];
                for sign in [1.0, -1.0] {
                    let p = sp.frame.origin + e * (sign * sp.radius);
                    cands.push(s.invert(p));
                }
            }
        }
        Surface::Torus(t) => {
            for k in 0..3 {
                let l = t.frame.to_local(t.frame.origin + DVec3::AXES[k]);
                let (a, bb, c) = (l.x, l.y, l.z);
                let rho = a.hypot(bb);
                let u0 = bb.atan2(a);
                for du in [0.0, PI] {
                    let sgn = if du == 0.0 { 1.0 } else { -1.0 };
                    let v0 = c.atan2(sgn * rho);
                    for dv in [0.0, PI] {
                        cands.push(DVec2::new(u0 + du, v0 + dv));
                    }
                }
            }
        }
        Surface::Revolution(r) => {
            let dom = r.curve.domain();
            if dom.is_finite() {
                for k in 0..3 {
                    let l = r.frame.to_local(r.frame.origin + DVec3::AXES[k]);
                    let u0 = l.y.atan2(l.x);
                    for du in [0.0, PI] {
                        // Maximise / minimise p(u0 + du, v)_k over v by dense sampling + golden
                        // refinement; critical points of a smooth function of one variable.
                        let g = |v: f64| s.point(u0 + du, v)[k];
                        const N: usize = 64;
                        for i in 1..N {
                            let (v0, v1, v2) = (
                                dom.lerp((i - 1) as f64 / N as f64),
                                dom.lerp(i as f64 / N as f64),
                                dom.lerp((i + 1) as f64 / N as f64),
                            );
                            let (g0, g1, g2) = (g(v0), g(v1), g(v2));
                            if (g1 >= g0 && g1 >= g2) || (g1 <= g0 && g1 <= g2) {
                                let v = refine_extreme(&g, v0, v2, g1 >= g0);
                                cands.push(DVec2::new(u0 + du, v));
                            }
                        }
                    }
                }
            }
        }
        Surface::Nurbs(n) => return n.ctrl.clone(),
        _ => {}
    }
    if cands.is_empty() {
        return Vec::new();
    }
    let polys = face_uv_polygons(body, f);
    let mut out = Vec::new();
    for c in cands {
        for shift in [0.0, TAU, -TAU, 2.0 * TAU] {
            let mut uv = c;
            if s.u_period().is_some() {
                uv.x = c.x + shift;
            } else if shift != 0.0 {
                continue;
            }
            for vshift in [0.0, TAU, -TAU] {
                let mut q = uv;
                if s.v_period().is_some() {
                    q.y += vshift;
                } else if vshift != 0.0 {
                    continue;
                }
                if inside_polys(&polys, q) {
                    out.push(s.point_uv(q));
                }
            }
        }
    }
    out
}

fn refine_extreme<G: Fn(f64) -> f64>(g: &G, mut a: f64, mut b: f64, maximise: bool) -> f64 {
    let phi = 0.5 * (5f64.sqrt() - 1.0);
    let sign = if maximise { -1.0 } else { 1.0 };
    for _ in 0..80 {
        let c = b - phi * (b - a);
        let d = a + phi * (b - a);
        if sign * g(c) < sign * g(d) {
            b = d;
        } else {
            a = c;
        }
    }
    0.5 * (a + b)
}

/// The face's loops as polygons in (u, v), sampled along the pcurves.
pub(crate) fn face_uv_polygons(body: &Body, f: FaceId) -> Vec<Vec<DVec2>> {
    let topo = &body.topo;
    topo.face(f)
        .loops
        .iter()
        .map(|&l| {
            let mut poly = Vec::new();
            for &c in &topo.lp(l).coedges {
                let ce = topo.coedge(c);
                let r = body.edge_geom(ce.edge).range;
                let pc = body.pcurve(c);
                for i in 0..SAMPLES_PER_PCURVE {
                    let s = i as f64 / SAMPLES_PER_PCURVE as f64;
                    let t = if ce.reversed {
                        r.lerp(1.0 - s)
                    } else {
                        r.lerp(s)
                    };
                    poly.push(pc.point(t));
                }
            }
            poly
        })
        .collect()
}

/// Even-odd point-in-region over all loops.
pub(crate) fn inside_polys(polys: &[Vec<DVec2>], q: DVec2) -> bool {
    let mut c = false;
    for poly in polys {
        let n = poly.len();
        for i in 0..n {
            let (a, b) = (poly[i], poly[(i + 1) % n]);
            if (a.y > q.y) != (b.y > q.y) && q.x < a.x + (q.y - a.y) * (b.x - a.x) / (b.y - a.y) {
                c = !c;
            }
        }
    }
    c
}
