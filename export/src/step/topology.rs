//! Topology entities: one `MANIFOLD_SOLID_BREP` per solid of a body, its `CLOSED_SHELL` of
//! `ADVANCED_FACE`s bounded by `EDGE_LOOP`s of `ORIENTED_EDGE`s over shared `EDGE_CURVE`s.
//!
//! Conventions carried over from the kernel (ARCHITECTURE.md, topology conventions):
//! - an edge runs from its start vertex to its end vertex with its curve's parameter, so its
//!   `EDGE_CURVE` has `same_sense = .T.`; a coedge's sense is the `ORIENTED_EDGE` orientation;
//! - a face's `same_sense` is `.T.` when it agrees with its surface's natural normal; the
//!   kernel's loops then keep the face on the left seen along that normal, which is what STEP
//!   asks of a bound with orientation `.T.`;
//! - a seam edge appears twice in its loop, once each way, as OpenCascade writes it;
//! - degenerate pole edges have no 3D extent and are omitted, as OpenCascade omits them
//!   (it writes a hemisphere's loop as seam, seam reversed, circle); a loop left with no edge
//!   at all becomes a `VERTEX_LOOP` on the pole vertex (OpenCascade's full sphere).

use kernel::topo::{FaceId, ShellId};
use kernel::Body;

use super::geometry::{curve, point, surface};
use super::writer::{boolean, refs, string, Ref, Writer};
use crate::error::{ExportError, Result};

/// What a written body exposes to the rest of the file (styling, representation items).
pub struct WrittenBody {
    /// One `MANIFOLD_SOLID_BREP` per solid, in solid order.
    pub breps: Vec<Ref>,
    /// The `ADVANCED_FACE` of each face, indexed by `FaceId::index()`.
    pub faces: Vec<Ref>,
}

/// Writes every solid of `body`.
///
/// # Errors
/// `UnsupportedGeometry` for a solid with voids (inner shells are not written yet).
pub fn write_body(w: &mut Writer, part: &str, body: &Body) -> Result<WrittenBody> {
    let t = &body.topo;
    let vertices: Vec<Ref> = (0..t.vertices)
        .map(|i| {
            let p = point(w, body.vertices[i].point);
            w.add(format!("VERTEX_POINT('',{p})"))
        })
        .collect();
    let mut edges: Vec<Option<Ref>> = Vec::with_capacity(t.edges.len());
    for e in t.edge_ids() {
        let et = t.edge(e);
        let eg = body.edge_geom(e);
        match (&eg.curve, et.degenerate) {
            (Some(c), false) => {
                let cr = curve(w, c);
                let (a, b) = (vertices[et.start.index()], vertices[et.end.index()]);
                edges.push(Some(w.add(format!("EDGE_CURVE('',{a},{b},{cr},.T.)"))));
            }
            _ => edges.push(None),
        }
    }
    let mut faces = vec![Ref(0); t.faces.len()];
    let mut breps = Vec::with_capacity(t.solids.len());
    for (si, solid) in t.solids.iter().enumerate() {
        if solid.shells.len() != 1 {
            return Err(ExportError::UnsupportedGeometry {
                format: "STEP",
                what: format!(
                    "part '{part}' solid {si} with {} shells (voids)",
                    solid.shells.len()
                ),
            });
        }
        let shell = write_shell(w, body, solid.shells[0], &vertices, &edges, &mut faces);
        breps.push(w.add(format!("MANIFOLD_SOLID_BREP({},{shell})", string(part))));
    }
    Ok(WrittenBody { breps, faces })
}

fn write_shell(
    w: &mut Writer,
    body: &Body,
    shell: ShellId,
    vertices: &[Ref],
    edges: &[Option<Ref>],
    faces: &mut [Ref],
) -> Ref {
    let t = &body.topo;
    let mut face_refs = Vec::new();
    for &f in &t.shell(shell).faces {
        let r = write_face(w, body, f, vertices, edges);
        faces[f.index()] = r;
        face_refs.push(r);
    }
    w.add(format!("CLOSED_SHELL('',{})", refs(&face_refs)))
}

fn write_face(
    w: &mut Writer,
    body: &Body,
    f: FaceId,
    vertices: &[Ref],
    edges: &[Option<Ref>],
) -> Ref {
    let t = &body.topo;
    let face = t.face(f);
    let mut bounds = Vec::with_capacity(face.loops.len());
    for (k, &l) in face.loops.iter().enumerate() {
        let mut oriented = Vec::new();
        let mut pole = None;
        for &c in &t.lp(l).coedges {
            let ce = t.coedge(c);
            match edges[ce.edge.index()] {
                Some(e) => oriented.push(w.add(format!(
                    "ORIENTED_EDGE('',*,*,{e},{})",
                    boolean(!ce.reversed)
                ))),
                None => pole = pole.or(Some(t.edge(ce.edge).start)),
            }
        }
        let lp = if oriented.is_empty() {
            match pole {
                Some(v) => w.add(format!("VERTEX_LOOP('',{})", vertices[v.index()])),
                None => continue,
            }
        } else {
            w.add(format!("EDGE_LOOP('',{})", refs(&oriented)))
        };
        let kind = if k == 0 && !oriented.is_empty() {
            "FACE_OUTER_BOUND"
        } else {
            "FACE_BOUND"
        };
        bounds.push(w.add(format!("{kind}('',{lp},.T.)")));
    }
    let s = surface(w, body.surface(f));
    let name = string(&body.face_name(f).to_string());
    w.add(format!(
        "ADVANCED_FACE({name},{},{s},{})",
        refs(&bounds),
        boolean(!face.reversed)
    ))
}
