//! Structural integrity: every id in range, back references agree (an edge lists exactly the
//! coedges that use it, a face lists the loops that name it...), and the geometry vectors have
//! one entry per entity. Every other rule indexes by id, so [`super::check`] stops here when
//! this rule finds anything: a malformed body yields findings, never a panic.

use super::{Ctx, Entity, Finding, FindingKind, Severity};

/// What is structurally wrong.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub enum StructureFinding {
    /// A geometry or name vector does not have one entry per entity.
    CountMismatch {
        what: &'static str,
        entities: usize,
        entries: usize,
    },
    /// An id points past the end of its arena.
    DanglingId { what: &'static str },
    /// A reference is not mirrored by its back reference.
    BackReference { what: &'static str },
    /// An edge's parameter range is empty or not finite.
    BadRange,
    /// An edge flagged degenerate has a curve or two vertices, or the reverse.
    DegenerateMismatch,
    /// A loop without coedges.
    EmptyLoop,
}

pub fn check(ctx: &Ctx, out: &mut Vec<Finding>) {
    let b = ctx.body;
    let t = &b.topo;
    let mut push = |f: StructureFinding, e: Entity, msg: String| {
        out.push(Finding {
            kind: FindingKind::Structure(f),
            severity: Severity::Error,
            entity: e,
            name: String::new(),
            message: msg,
        });
    };
    let counts = [
        ("vertex geometry", t.vertices, b.vertices.len()),
        ("edge geometry", t.edges.len(), b.edges.len()),
        ("pcurves", t.coedges.len(), b.pcurves.len()),
        ("surfaces", t.faces.len(), b.surfaces.len()),
    ];
    for (what, entities, entries) in counts {
        if entities != entries {
            push(
                StructureFinding::CountMismatch {
                    what,
                    entities,
                    entries,
                },
                Entity::Body,
                format!("{entities} entities but {entries} {what}"),
            );
        }
    }
    let (nv, ne, nc, nl, nf, ns, nsol) = (
        t.vertices,
        t.edges.len(),
        t.coedges.len(),
        t.loops.len(),
        t.faces.len(),
        t.shells.len(),
        t.solids.len(),
    );
    for e in t.edge_ids() {
        let et = t.edge(e);
        let ent = Entity::Edge(e);
        if et.start.index() >= nv || et.end.index() >= nv {
            push(
                StructureFinding::DanglingId {
                    what: "edge vertex",
                },
                ent,
                "edge names a vertex that does not exist".into(),
            );
        }
        for &c in &et.coedges {
            if c.index() >= nc || t.coedge(c).edge != e {
                push(
                    StructureFinding::BackReference {
                        what: "edge coedges",
                    },
                    ent,
                    format!("edge lists coedge {} which does not use it", c.index()),
                );
            }
        }
        if let Some(g) = b.edges.get(e.index()) {
            if !(g.range.is_finite() && g.range.hi > g.range.lo) {
                push(
                    StructureFinding::BadRange,
                    ent,
                    format!("parameter range [{}, {}]", g.range.lo, g.range.hi),
                );
            }
            if et.degenerate != g.curve.is_none() || (et.degenerate && et.start != et.end) {
                push(
                    StructureFinding::DegenerateMismatch,
                    ent,
                    "degenerate flag, curve and vertices disagree".into(),
                );
            }
        }
    }
    for c in t.coedge_ids() {
        let ce = t.coedge(c);
        let ent = Entity::Coedge(c);
        if ce.edge.index() >= ne || ce.lp.index() >= nl {
            push(
                StructureFinding::DanglingId {
                    what: "coedge edge or loop",
                },
                ent,
                "coedge names an edge or loop that does not exist".into(),
            );
            continue;
        }
        if !t.edge(ce.edge).coedges.contains(&c) {
            push(
                StructureFinding::BackReference {
                    what: "coedge edge",
                },
                ent,
                "its edge does not list it".into(),
            );
        }
        if !t.lp(ce.lp).coedges.contains(&c) {
            push(
                StructureFinding::BackReference {
                    what: "coedge loop",
                },
                ent,
                "its loop does not list it".into(),
            );
        }
    }
    for l in t.loop_ids() {
        let lp = t.lp(l);
        let ent = Entity::Loop(l);
        if lp.coedges.is_empty() {
            push(
                StructureFinding::EmptyLoop,
                ent,
                "loop has no coedges".into(),
            );
        }
        if lp.face.index() >= nf || !t.face(lp.face).loops.contains(&l) {
            push(
                StructureFinding::BackReference { what: "loop face" },
                ent,
                "its face does not list it".into(),
            );
        }
        for &c in &lp.coedges {
            if c.index() >= nc || t.coedge(c).lp != l {
                push(
                    StructureFinding::BackReference {
                        what: "loop coedges",
                    },
                    ent,
                    format!("lists coedge {} which belongs elsewhere", c.index()),
                );
            }
        }
    }
    for f in t.face_ids() {
        let ft = t.face(f);
        let ent = Entity::Face(f);
        for &l in &ft.loops {
            if l.index() >= nl || t.lp(l).face != f {
                push(
                    StructureFinding::BackReference { what: "face loops" },
                    ent,
                    format!("lists loop {} of another face", l.index()),
                );
            }
        }
        if ft.shell.index() >= ns || !t.shell(ft.shell).faces.contains(&f) {
            push(
                StructureFinding::BackReference { what: "face shell" },
                ent,
                "its shell does not list it".into(),
            );
        }
    }
    for s in 0..ns {
        let sh = &t.shells[s];
        let ent = Entity::Shell(crate::topo::ShellId::new(s));
        for &f in &sh.faces {
            if f.index() >= nf || t.face(f).shell.index() != s {
                push(
                    StructureFinding::BackReference {
                        what: "shell faces",
                    },
                    ent,
                    format!("lists face {} of another shell", f.index()),
                );
            }
        }
        if let Some(sol) = sh.solid {
            if sol.index() >= nsol || !t.solids[sol.index()].shells.iter().any(|x| x.index() == s) {
                push(
                    StructureFinding::BackReference {
                        what: "shell solid",
                    },
                    ent,
                    "its solid does not list it".into(),
                );
            }
        }
    }
    for (i, sol) in t.solids.iter().enumerate() {
        for sh in &sol.shells {
            if sh.index() >= ns {
                push(
                    StructureFinding::DanglingId {
                        what: "solid shell",
                    },
                    Entity::Solid(crate::topo::SolidId::new(i)),
                    "names a shell that does not exist".into(),
                );
            }
        }
    }
    // Name the findings now that the body is known to be readable enough for names.
    for f in out.iter_mut() {
        f.name = ctx.name(f.entity);
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_bodies::{cube, run};
    use super::*;
    use crate::topo::CoedgeId;

    #[test]
    fn primitive_is_sound() {
        assert!(run(&cube(), check).is_empty());
    }

    #[test]
    fn dangling_and_missing_entries_are_found_without_panicking() {
        let mut b = cube();
        b.pcurves.pop();
        b.topo.edges[0].coedges.push(CoedgeId::new(999));
        let f = run(&b, check);
        assert!(f.iter().any(|x| matches!(
            x.kind,
            FindingKind::Structure(StructureFinding::CountMismatch {
                what: "pcurves",
                ..
            })
        )));
        assert!(f
            .iter()
            .any(|x| x.entity == Entity::Edge(crate::topo::EdgeId::new(0))
                && matches!(
                    x.kind,
                    FindingKind::Structure(StructureFinding::BackReference { .. })
                )));
        // The full check stops after structure and reports the same.
        let r = super::super::check(&b, &crate::Tolerance::default());
        assert!(
            !r.is_valid()
                && r.findings
                    .iter()
                    .all(|x| matches!(x.kind, FindingKind::Structure(_)))
        );
    }
}
