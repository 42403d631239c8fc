//! Faces mode: one entity 144 (trimmed parametric surface) per face, bounded by 142 curves on
//! surface whose model-space curves are 102 composites of the face's edges in loop order.
//!
//! Each edge is written once per use (twice in a closed shell), both times from the same vertex
//! coordinates, so the two copies of a shared boundary are bit-identical where they are lines
//! and agree to rounding on arcs: sewing at 1e-6 closes the shell. A reversed face's loops are
//! written backwards so every boundary runs counter-clockwise about the surface normal, as 144
//! (which has no face sense) requires.

use kernel::topo::FaceId;
use kernel::Body;

use super::entities::{curve, surface, Span, DEPENDENT};
use super::records::{De, DeFields, Iges};
use super::FaceExtras;
use crate::error::Result;

/// Writes every face of `body` as a 144 entity; returns them.
///
/// # Errors
/// Geometry the IGES entities cannot hold.
pub fn write_body(g: &mut Iges, body: &Body, extras: &FaceExtras) -> Result<Vec<De>> {
    let mut out = Vec::with_capacity(body.face_count());
    for f in body.topo.face_ids() {
        out.push(write_face(g, body, f, extras)?);
    }
    Ok(out)
}

fn write_face(g: &mut Iges, body: &Body, f: FaceId, extras: &FaceExtras) -> Result<De> {
    let t = &body.topo;
    let face = t.face(f);
    let (surf, _) = surface(g, body.surface(f), super::face_uv_box(body, f), DEPENDENT)?;
    let mut bounds = Vec::with_capacity(face.loops.len());
    // A face covering its whole closed surface (a full sphere: only seams and poles in its
    // loops) is untrimmed: 144 with N1 = 0 uses the surface's own boundary.
    let whole = face.loops.iter().all(|&l| {
        t.lp(l).coedges.iter().all(|&c| {
            let e = t.coedge(c).edge;
            t.edge(e).degenerate || t.edge(e).coedges.iter().all(|&o| t.coedge_face(o) == f)
        })
    });
    for &l in face.loops.iter().filter(|_| !whole) {
        let mut uses: Vec<(kernel::topo::EdgeId, bool)> = t
            .lp(l)
            .coedges
            .iter()
            .map(|&c| (t.coedge(c).edge, t.coedge(c).reversed))
            .collect();
        if face.reversed {
            uses.reverse();
            for u in &mut uses {
                u.1 = !u.1;
            }
        }
        let mut parts = Vec::new();
        for (e, rev) in uses {
            let et = t.edge(e);
            let eg = body.edge_geom(e);
            let Some(c) = &eg.curve else { continue };
            if et.degenerate {
                continue;
            }
            let span = Span {
                curve: c,
                range: eg.range,
                start: body.point(et.start),
                end: body.point(et.end),
            };
            parts.push(curve(g, &span, rev)?);
        }
        if parts.is_empty() {
            continue;
        }
        let mut p = vec![parts.len().to_string()];
        p.extend(parts.iter().map(|d| d.to_string()));
        let comp = g.add(102, 0, p, DEPENDENT);
        let params = vec![
            "0".into(),
            surf.to_string(),
            "0".into(),
            comp.to_string(),
            "2".into(),
        ];
        bounds.push(g.add(142, 0, params, DEPENDENT));
    }
    let (outer, inner) = match bounds.split_first() {
        Some((o, i)) => (o.to_string(), i),
        None => ("0".to_string(), &[][..]),
    };
    let n1 = if bounds.is_empty() { "0" } else { "1" };
    let mut p = vec![surf.to_string(), n1.into(), inner.len().to_string(), outer];
    p.extend(inner.iter().map(|d| d.to_string()));
    let fd = g.add(
        144,
        0,
        p,
        DeFields {
            colour: extras.colour(f),
            ..DeFields::default()
        },
    );
    if let Some(name) = extras.name(f) {
        g.add_property(fd, name);
    }
    Ok(fd)
}
