//! Persistent names: every face, edge and vertex has one, and no two entities of a kind share
//! a name text (references in the model file are resolved by name, so a duplicate would make
//! a reference ambiguous).

use std::collections::BTreeMap;

use super::{Ctx, Entity, Finding, FindingKind, Severity};
use crate::topo::{EdgeId, FaceId, VertexId};

/// A naming problem.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub enum NameFinding {
    /// The entity has no name (the name vector is too short or the name is empty).
    Missing,
    /// The entity's name text equals that of `first`.
    Duplicate { first: Entity },
    /// There are more names than entities.
    Surplus {
        kind: &'static str,
        names: usize,
        entities: usize,
    },
}

fn scan(
    ctx: &Ctx,
    out: &mut Vec<Finding>,
    kind: &'static str,
    texts: Vec<Option<String>>,
    names_len: usize,
    ent: impl Fn(usize) -> Entity,
) {
    let mut seen: BTreeMap<String, Entity> = BTreeMap::new();
    let n = texts.len();
    for (i, t) in texts.into_iter().enumerate() {
        let e = ent(i);
        match t {
            None => out.push(ctx.finding(
                FindingKind::Name(NameFinding::Missing),
                Severity::Error,
                e,
                format!("{kind} has no persistent name"),
            )),
            Some(t) if t.is_empty() => out.push(ctx.finding(
                FindingKind::Name(NameFinding::Missing),
                Severity::Error,
                e,
                format!("{kind} has an empty name"),
            )),
            Some(t) => {
                if let Some(&first) = seen.get(&t) {
                    out.push(ctx.finding(
                        FindingKind::Name(NameFinding::Duplicate { first }),
                        Severity::Error,
                        e,
                        format!("{kind} name `{t}` is also the name of {}", ctx_label(first)),
                    ));
                } else {
                    seen.insert(t, e);
                }
            }
        }
    }
    if names_len > n {
        out.push(ctx.finding(
            FindingKind::Name(NameFinding::Surplus {
                kind,
                names: names_len,
                entities: n,
            }),
            Severity::Error,
            Entity::Body,
            format!("{names_len} {kind} names for {n} {kind}s"),
        ));
    }
}

fn ctx_label(e: Entity) -> String {
    match e {
        Entity::Face(f) => format!("face {}", f.index()),
        Entity::Edge(x) => format!("edge {}", x.index()),
        Entity::Vertex(v) => format!("vertex {}", v.index()),
        other => format!("{other:?}"),
    }
}

pub fn check(ctx: &Ctx, out: &mut Vec<Finding>) {
    let b = ctx.body;
    let n = &b.names;
    let faces = (0..b.topo.faces.len())
        .map(|i| {
            n.faces
                .get(i)
                .filter(|x| !x.feature.is_empty())
                .map(|x| x.to_string())
        })
        .collect();
    scan(ctx, out, "face", faces, n.faces.len(), |i| {
        Entity::Face(FaceId::new(i))
    });
    let edges = (0..b.topo.edges.len())
        .map(|i| n.edges.get(i).map(|x| x.to_string()))
        .collect();
    scan(ctx, out, "edge", edges, n.edges.len(), |i| {
        Entity::Edge(EdgeId::new(i))
    });
    let verts = (0..b.topo.vertices)
        .map(|i| n.vertices.get(i).map(|x| x.to_string()))
        .collect();
    scan(ctx, out, "vertex", verts, n.vertices.len(), |i| {
        Entity::Vertex(VertexId::new(i))
    });
}

#[cfg(test)]
mod tests {
    use super::super::test_bodies::{cube, cylinder, run};
    use super::*;

    #[test]
    fn primitives_have_unique_names() {
        assert!(run(&cube(), check).is_empty());
        assert!(run(&cylinder(), check).is_empty());
    }

    #[test]
    fn duplicate_and_missing_names_are_found() {
        let mut b = cube();
        b.names.edges[5] = b.names.edges[2].clone();
        b.names.vertices.pop();
        let f = run(&b, check);
        assert_eq!(f.len(), 2, "{f:?}");
        assert_eq!(f[0].entity, Entity::Edge(EdgeId::new(5)));
        assert_eq!(
            f[0].kind,
            FindingKind::Name(NameFinding::Duplicate {
                first: Entity::Edge(EdgeId::new(2))
            })
        );
        assert_eq!(f[1].entity, Entity::Vertex(VertexId::new(7)));
        assert_eq!(f[1].kind, FindingKind::Name(NameFinding::Missing));
    }
}
