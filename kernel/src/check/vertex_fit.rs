//! Vertices lie on the ends of their edges' curves: the edge's curve at the start (end) of its
//! range is the start (end) vertex's point, within the larger of the vertex and edge
//! tolerances. Degenerate edges have no curve and are skipped (their pcurves are checked by
//! `pcurve_fit` against the pole vertex).

use super::{Ctx, Entity, Finding, FindingKind, Severity};
use crate::topo::EdgeId;

/// A vertex away from an edge end.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct VertexOffEdge {
    pub edge: EdgeId,
    /// Whether it is the edge's end vertex (else its start vertex).
    pub at_end: bool,
    pub distance: f64,
}

pub fn check(ctx: &Ctx, out: &mut Vec<Finding>) {
    let b = ctx.body;
    for e in b.topo.edge_ids() {
        let g = b.edge_geom(e);
        let Some(curve) = &g.curve else { continue };
        let et = b.topo.edge(e);
        for (v, s, at_end) in [(et.start, g.range.lo, false), (et.end, g.range.hi, true)] {
            let d = curve.point(s).distance(b.point(v));
            let tol = ctx.edge_tol(e).max(b.vertices[v.index()].tol);
            if !(d <= tol) {
                out.push(ctx.finding(
                    FindingKind::VertexOffEdge(VertexOffEdge {
                        edge: e,
                        at_end,
                        distance: d,
                    }),
                    Severity::Error,
                    Entity::Vertex(v),
                    format!(
                        "{d:e} mm from the {} of {} (tolerance {tol:e})",
                        if at_end { "end" } else { "start" },
                        ctx.name(Entity::Edge(e))
                    ),
                ));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_bodies::{cube, cylinder, run};
    use super::*;
    use crate::topo::VertexId;

    #[test]
    fn primitive_vertices_fit() {
        assert!(run(&cube(), check).is_empty());
        assert!(run(&cylinder(), check).is_empty());
    }

    #[test]
    fn moved_vertex_is_found_on_each_of_its_edges() {
        let mut b = cube();
        b.vertices[0].point.x += 1e-3;
        let f = run(&b, check);
        // Corner 0 of a box ends three edges.
        assert_eq!(f.len(), 3, "{f:?}");
        for x in &f {
            assert_eq!(x.entity, Entity::Vertex(VertexId::new(0)));
            let FindingKind::VertexOffEdge(v) = &x.kind else {
                panic!()
            };
            assert!((v.distance - 1e-3).abs() < 1e-12);
        }
    }
}
