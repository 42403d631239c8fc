//! Closed, consistently oriented shells: every non-degenerate edge is used by exactly two
//! coedges of opposite sense (the two faces meeting there traverse it in opposite
//! directions); a degenerate pole edge is used once (by the one face around the pole). An edge
//! used once is a hole in the shell (a missing face); the same sense twice is a flipped face.

use super::{Ctx, Entity, Finding, FindingKind, Severity};

/// A misused edge.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub enum EdgeUseFinding {
    /// The edge is used `uses` times instead of `expected`.
    Count { uses: usize, expected: usize },
    /// Both uses run the same way along the edge.
    SameSense,
}

pub fn check(ctx: &Ctx, out: &mut Vec<Finding>) {
    let t = &ctx.body.topo;
    for e in t.edge_ids() {
        let et = t.edge(e);
        let expected = if et.degenerate { 1 } else { 2 };
        let uses = et.coedges.len();
        if uses != expected {
            let what = if et.degenerate {
                "degenerate edge"
            } else {
                "edge"
            };
            out.push(ctx.finding(
                FindingKind::EdgeUse(EdgeUseFinding::Count { uses, expected }),
                Severity::Error,
                Entity::Edge(e),
                format!("{what} used by {uses} coedge(s), expected {expected}"),
            ));
        } else if uses == 2 && t.coedge(et.coedges[0]).reversed == t.coedge(et.coedges[1]).reversed
        {
            out.push(ctx.finding(
                FindingKind::EdgeUse(EdgeUseFinding::SameSense),
                Severity::Error,
                Entity::Edge(e),
                "both coedges run the same way (a face is flipped)".into(),
            ));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_bodies::{cube, cylinder, run};
    use super::*;
    use crate::topo::EdgeId;

    #[test]
    fn primitives_use_every_edge_twice() {
        assert!(run(&cube(), check).is_empty());
        assert!(run(&cylinder(), check).is_empty());
    }

    #[test]
    fn dropped_use_and_same_sense_are_found() {
        let mut b = cube();
        let c = b.topo.edges[0].coedges.pop().unwrap();
        let c1 = b.topo.edges[1].coedges[0];
        b.topo.coedges[c1.index()].reversed ^= true;
        let _ = c;
        let f = run(&b, check);
        assert_eq!(f.len(), 2, "{f:?}");
        assert_eq!(
            (f[0].entity, &f[0].kind),
            (
                Entity::Edge(EdgeId::new(0)),
                &FindingKind::EdgeUse(EdgeUseFinding::Count {
                    uses: 1,
                    expected: 2
                })
            )
        );
        assert_eq!(
            (f[1].entity, &f[1].kind),
            (
                Entity::Edge(EdgeId::new(1)),
                &FindingKind::EdgeUse(EdgeUseFinding::SameSense)
            )
        );
        assert!(f[0].name.starts_with("edge["), "{}", f[0].name);
    }
}
