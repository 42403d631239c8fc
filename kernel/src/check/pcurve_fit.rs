//! Pcurves are "same parameter" with their edge: the surface at the pcurve's point at `t` is
//! the edge's curve at `t` (the pole's vertex for a degenerate edge), within the edge's
//! tolerance, at [`SAMPLES`] parameters spread over the edge's range. Tessellation and Booleans
//! rely on it: a pcurve off its edge opens cracks between faces.

use super::{Ctx, Entity, Finding, FindingKind, Severity};

/// Parameters sampled per coedge (ends included). Nine samples catch an offset, a wrong
/// period or a reversed parametrisation; builders make pcurves exactly, so any miss is a bug.
pub const SAMPLES: usize = 9;

/// A pcurve off its edge.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct PcurveOffEdge {
    /// The largest distance found (mm) and the edge parameter where it was.
    pub distance: f64,
    pub parameter: f64,
    pub tolerance: f64,
}

pub fn check(ctx: &Ctx, out: &mut Vec<Finding>) {
    let b = ctx.body;
    let t = &b.topo;
    for c in t.coedge_ids() {
        let e = t.coedge(c).edge;
        let range = b.edge_geom(e).range;
        let surf = b.surface(t.coedge_face(c));
        let pc = b.pcurve(c);
        let (mut worst, mut at) = (0.0f64, range.lo);
        for k in 0..SAMPLES {
            let s = range.lerp(k as f64 / (SAMPLES - 1) as f64);
            let d = surf.point_uv(pc.point(s)).distance(b.edge_point(e, s));
            if !(d <= worst) {
                worst = d;
                at = s;
            }
        }
        let tol = ctx.edge_tol(e);
        if !(worst <= tol) {
            out.push(ctx.finding(
                FindingKind::PcurveOffEdge(PcurveOffEdge {
                    distance: worst,
                    parameter: at,
                    tolerance: tol,
                }),
                Severity::Error,
                Entity::Coedge(c),
                format!("pcurve maps {worst:e} mm off its edge at t = {at} (tolerance {tol:e})"),
            ));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_bodies::{cube, cylinder, run};
    use super::*;
    use glam::DVec2;

    #[test]
    fn primitive_pcurves_fit() {
        assert!(run(&cube(), check).is_empty());
        assert!(run(&cylinder(), check).is_empty());
    }

    #[test]
    fn translated_pcurve_is_found_with_its_distance() {
        let mut b = cube();
        b.pcurves[3] = b.pcurves[3].translated(DVec2::new(0.1, 0.0));
        let f = run(&b, check);
        assert_eq!(f.len(), 1);
        assert_eq!(f[0].entity, Entity::Coedge(crate::topo::CoedgeId::new(3)));
        let FindingKind::PcurveOffEdge(p) = &f[0].kind else {
            panic!()
        };
        // A plane's (u, v) is an orthonormal frame, so the 3D distance is the uv shift.
        assert!((p.distance - 0.1).abs() < 1e-12, "{p:?}");
    }
}
