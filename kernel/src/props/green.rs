//! Integrals over a face's trimmed `(u, v)` domain by Green's theorem.
//!
//! For `f(u, v)` on the trimmed domain `D` of a face, with `F(u, v) = ∫_{u0}^{u} f(s, v) ds`,
//!
//! ```text
//! ∮_∂D F dv = ∫∫_D ∂F/∂u du dv = ∫∫_D f du dv      (∂D counter-clockwise)
//! ```
//!
//! `∂D` is every coedge's pcurve, seams and degenerate pole edges included (they are part of the
//! `(u, v)` boundary: a seam's two pcurves one period apart contribute `F(u0 + T, v) - F(u0, v)`),
//! each traversed in the coedge's sense. Loops keep the face on the left for a non-reversed face
//! and on the right for a reversed one, so the loop integral is `s ∫∫_D f` with `s = ±1` the face
//! sense. Both integrals (`F` along `u`, and the loop integral along each pcurve) are
//! Gauss-Legendre on pieces cut by [`super::breaks`], so the trimmed domain is integrated exactly
//! up to quadrature error, with no mesh.

use glam::DVec2;

use super::breaks::{for_each_piece, pcurve_pieces, surface_breaks, Breaks};
use super::quadrature::GaussRule;
use crate::body::Body;
use crate::geom::{Curve2, Surface, SurfaceDerivs};
use crate::topo::{CoedgeId, FaceId, LoopId};

/// The setting of one evaluation: the rule and how many extra halvings of every piece.
pub(crate) struct Quad<'a> {
    pub rule: &'a GaussRule,
    pub refine: usize,
}

/// The parameter range a coedge's pcurve spans, traversed upwards, and the coedge's sign
/// (`-1` when the coedge runs against its edge).
fn coedge_span(body: &Body, c: CoedgeId) -> (crate::geom::Interval, f64) {
    let ce = body.topo.coedge(c);
    let range = body.edge_geom(ce.edge).range;
    (range, if ce.reversed { -1.0 } else { 1.0 })
}

/// A `u` below (or at) every `u` the face's loops reach: the start of the inner integrals.
/// Any value works in exact arithmetic; one at the domain keeps `F` short and, for NURBS
/// surfaces, inside the surface's domain.
fn face_u0(body: &Body, face: FaceId) -> f64 {
    let mut u0 = f64::INFINITY;
    for &l in &body.topo.face(face).loops {
        for &c in &body.topo.lp(l).coedges {
            let (r, _) = coedge_span(body, c);
            let pc = body.pcurve(c);
            for k in 0..=8 {
                u0 = u0.min(pc.point(r.lerp(k as f64 / 8.0)).x);
            }
        }
    }
    if u0.is_finite() {
        u0
    } else {
        0.0
    }
}

/// `∮_{loops of face} F dv` for the vector integrand `f(derivs at (u, v))`, which equals
/// `s ∫∫_D f du dv` (`s = -1` for a reversed face).
pub(crate) fn face_loop_integral<const N: usize>(
    body: &Body,
    face: FaceId,
    q: &Quad,
    f: &impl Fn(&SurfaceDerivs) -> [f64; N],
) -> [f64; N] {
    let surf = body.surface(face);
    let (ub, vb) = surface_breaks(surf);
    let u0 = face_u0(body, face);
    let mut acc = [0.0; N];
    for &l in &body.topo.face(face).loops {
        for &c in &body.topo.lp(l).coedges {
            let (range, sign) = coedge_span(body, c);
            let pc = body.pcurve(c);
            if let Curve2::Line { dir, .. } = pc {
                if dir.y == 0.0 {
                    continue; // dv = 0 along the whole pcurve (poles, u-lines of periodic faces)
                }
            }
            for (a, b) in pcurve_pieces(pc, range, &ub, &vb, q.refine) {
                for (t, w) in q.rule.mapped(a, b) {
                    let d = pc.derivs(t);
                    let dv = d.d1.y;
                    if dv == 0.0 {
                        continue;
                    }
                    let inner = inner_integral(surf, &ub, u0, d.p, q, f);
                    for k in 0..N {
                        acc[k] += sign * w * dv * inner[k];
                    }
                }
            }
        }
    }
    acc
}

/// `F(u, v) = ∫_{u0}^{u} f(s, v) ds` by Gauss-Legendre on the pieces of `[u0, u]`.
fn inner_integral<const N: usize>(
    surf: &Surface,
    ub: &Breaks,
    u0: f64,
    uv: DVec2,
    q: &Quad,
    f: &impl Fn(&SurfaceDerivs) -> [f64; N],
) -> [f64; N] {
    let mut out = [0.0; N];
    for_each_piece(ub, u0, uv.x, q.refine, |a, b| {
        for (s, w) in q.rule.mapped(a, b) {
            let vals = f(&surf.derivs(s, uv.y));
            for k in 0..N {
                out[k] += w * vals[k];
            }
        }
    });
    out
}

/// The signed area `∮ u dv` enclosed by a loop in `(u, v)` (positive counter-clockwise).
/// The integrand `u v'(t)` is exact for line pcurves with any rule of 1 point or more, and
/// converges geometrically on conic and NURBS pieces.
pub(crate) fn loop_uv_area(body: &Body, lp: LoopId, q: &Quad) -> f64 {
    let face = body.topo.lp(lp).face;
    let (ub, vb) = surface_breaks(body.surface(face));
    let mut acc = 0.0;
    for &c in &body.topo.lp(lp).coedges {
        let (range, sign) = coedge_span(body, c);
        let pc = body.pcurve(c);
        for (a, b) in pcurve_pieces(pc, range, &ub, &vb, q.refine) {
            for (t, w) in q.rule.mapped(a, b) {
                let d = pc.derivs(t);
                acc += sign * w * d.p.x * d.d1.y;
            }
        }
    }
    acc
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Frame;
    use crate::ops;
    use crate::Tolerance;
    use glam::DVec3;
    use std::f64::consts::{PI, TAU};

    #[test]
    fn unit_integrand_gives_the_uv_area_of_each_face() {
        let (b, _) =
            ops::make_cylinder("c", Frame::WORLD, 2.0, 5.0, &Tolerance::default()).unwrap();
        let rule = GaussRule::new(8);
        let q = Quad {
            rule: &rule,
            refine: 1,
        };
        // Side: [0, 2 pi] x [0, 5]; caps: discs of radius 2 in their plane's (u, v).
        let want = [TAU * 5.0, PI * 4.0, PI * 4.0];
        for (f, w) in b.topo.face_ids().zip(want) {
            let got = face_loop_integral(&b, f, &q, &|_| [1.0])[0];
            assert!((got - w).abs() < 1e-13 * w, "{f:?}: {got} vs {w}");
            let lp = b.topo.face(f).loops[0];
            let a = loop_uv_area(&b, lp, &q);
            assert!((a - w).abs() < 1e-13 * w, "{f:?}: loop area {a} vs {w}");
        }
    }

    #[test]
    fn polynomial_integrand_over_a_box_face_is_exact() {
        let (b, _) = ops::make_box(
            "b",
            DVec3::ZERO,
            DVec3::new(2.0, 3.0, 4.0),
            &Tolerance::default(),
        )
        .unwrap();
        let rule = GaussRule::new(3);
        let q = Quad {
            rule: &rule,
            refine: 1,
        };
        // zmax face is x in [0, 2], y in [0, 3] at z = 4; ∫∫ x^2 y dA = (8/3)(9/2) = 12.
        let zmax = b.topo.face_ids().nth(5).unwrap();
        let got = face_loop_integral(&b, zmax, &q, &|d| [d.p.x * d.p.x * d.p.y])[0];
        assert!((got - 12.0).abs() < 1e-12, "{got}");
    }
}
