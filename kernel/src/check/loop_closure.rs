//! Loops are closed cycles, in 3D and in `(u, v)`.
//!
//! In 3D: each coedge ends at the vertex where the next one starts (the same vertex id, so a
//! loop is closed topologically, not just geometrically). In `(u, v)`: each pcurve ends where
//! the next one starts. There is no period shift allowance: across a seam the two uses of the
//! seam edge carry pcurves already one period apart, so a valid loop closes exactly; the gap is
//! measured in model units (the `(u, v)` gap times the larger of `|Su|`, `|Sv|` there, which
//! stays positive at poles) against the edges' tolerance.

use glam::DVec2;

use super::{Ctx, Entity, Finding, FindingKind, Severity};
use crate::topo::CoedgeId;

/// A loop that does not close.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub enum LoopClosureFinding {
    /// The coedge ends at a vertex other than where `next` starts.
    Open3d { next: CoedgeId },
    /// The coedge's pcurve ends `gap` (model units) away from `next`'s pcurve start.
    OpenUv { next: CoedgeId, gap: f64 },
}

/// The `(u, v)` point where coedge `c` starts (`at_end == false`) or ends.
pub(crate) fn coedge_uv(ctx: &Ctx, c: CoedgeId, at_end: bool) -> DVec2 {
    let b = ctx.body;
    let ce = b.topo.coedge(c);
    let r = b.edge_geom(ce.edge).range;
    let t = if at_end != ce.reversed { r.hi } else { r.lo };
    b.pcurve(c).point(t)
}

pub fn check(ctx: &Ctx, out: &mut Vec<Finding>) {
    let b = ctx.body;
    let t = &b.topo;
    for l in t.loop_ids() {
        let cs = &t.lp(l).coedges;
        let surf = b.surface(t.lp(l).face);
        for (i, &c) in cs.iter().enumerate() {
            let next = cs[(i + 1) % cs.len()];
            if t.coedge_end(c) != t.coedge_start(next) {
                out.push(ctx.finding(
                    FindingKind::LoopClosure(LoopClosureFinding::Open3d { next }),
                    Severity::Error,
                    Entity::Coedge(c),
                    format!(
                        "ends at vertex {} but the next coedge starts at vertex {}",
                        t.coedge_end(c).index(),
                        t.coedge_start(next).index()
                    ),
                ));
                continue;
            }
            let a = coedge_uv(ctx, c, true);
            let z = coedge_uv(ctx, next, false);
            let d = surf.derivs(a.x, a.y);
            let scale = d.du.length().max(d.dv.length());
            let gap = (a - z).length() * scale;
            let tol = ctx
                .edge_tol(t.coedge(c).edge)
                .max(ctx.edge_tol(t.coedge(next).edge));
            if !(gap <= tol) {
                out.push(ctx.finding(
                    FindingKind::LoopClosure(LoopClosureFinding::OpenUv { next, gap }),
                    Severity::Error,
                    Entity::Coedge(c),
                    format!("pcurve ends at ({}, {}) but the next starts at ({}, {}): gap {gap:e} mm > {tol:e}", a.x, a.y, z.x, z.y),
                ));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_bodies::{cube, cylinder, run};
    use super::*;

    #[test]
    fn primitives_close() {
        assert!(run(&cube(), check).is_empty());
        assert!(run(&cylinder(), check).is_empty());
    }

    #[test]
    fn swapped_coedges_open_the_loop_in_3d() {
        let mut b = cube();
        b.topo.loops[0].coedges.swap(1, 2);
        let f = run(&b, check);
        assert!(!f.is_empty());
        assert!(f.iter().all(|x| matches!(
            x.kind,
            FindingKind::LoopClosure(LoopClosureFinding::Open3d { .. })
        )));
        assert!(f.iter().all(|x| x.name.contains("b.xmin")), "{f:?}");
    }

    #[test]
    fn seam_pcurve_on_the_wrong_period_opens_the_loop_in_uv() {
        let mut b = cylinder();
        // The side loop is bottom, seam (u = 2 pi), top reversed, seam reversed (u = 0). Put the
        // first seam use on u = 0 too: 3D is unchanged, (u, v) is open by 2 pi at two corners.
        let seam_use = b.topo.loops[0].coedges[1];
        b.pcurves[seam_use.index()] =
            b.pcurves[seam_use.index()].translated(DVec2::new(-std::f64::consts::TAU, 0.0));
        let f = run(&b, check);
        assert_eq!(f.len(), 2, "{f:?}");
        for x in &f {
            let FindingKind::LoopClosure(LoopClosureFinding::OpenUv { gap, .. }) = x.kind else {
                panic!("{x:?}")
            };
            assert!(
                (gap - std::f64::consts::TAU * 2.0).abs() < 1e-9,
                "gap {gap}"
            );
        }
    }
}
