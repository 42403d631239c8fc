//! Solid mode: entity 186 (manifold solid B-rep object) over 514 shell, 510 faces, 508 loops,
//! one 504 edge list and one 502 vertex list per body, as OpenCascade's own MSBO writer lays
//! them out.
//!
//! Parameter lists follow IGES 5.3 exactly; in particular each 508 loop edge is
//! `TYPE, E, NDX, OF, K` with `K = 0` (no parameter-space curves: readers rebuild them from
//! the 3D curves on the analytic surfaces; leaving `K` out crashes OpenCascade). Degenerate
//! pole edges have no 3D curve and are left out of the edge list, as in STEP; a loop with no
//! edge left is written as a single vertex use (`TYPE = 1`).

use kernel::topo::FaceId;
use kernel::Body;

use super::entities::{curve, surface, Span, DEPENDENT};
use super::records::{De, DeFields, Iges};
use super::FaceExtras;
use crate::error::Result;

/// Writes every solid of `body`; returns the 186 entities.
///
/// # Errors
/// Geometry the IGES entities cannot hold (see [`super::entities::surface`]).
pub fn write_body(g: &mut Iges, body: &Body, extras: &FaceExtras) -> Result<Vec<De>> {
    let t = &body.topo;
    let mut v = vec![t.vertices.to_string()];
    for vg in &body.vertices {
        v.extend(g.reals(&[vg.point.x, vg.point.y, vg.point.z], "vertex"));
    }
    let vlist = g.add(502, 1, v, DEPENDENT);

    // Edge list: 1-based index of each non-degenerate edge.
    let mut index = vec![0usize; t.edges.len()];
    let mut entries = Vec::new();
    for e in t.edge_ids() {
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
        let cd = curve(g, &span, false)?;
        entries.push([
            cd.to_string(),
            vlist.to_string(),
            (et.start.index() + 1).to_string(),
            vlist.to_string(),
            (et.end.index() + 1).to_string(),
        ]);
        index[e.index()] = entries.len();
    }
    let mut p = vec![entries.len().to_string()];
    p.extend(entries.into_iter().flatten());
    let elist = g.add(504, 1, p, DEPENDENT);

    let mut solids = Vec::with_capacity(t.solids.len());
    for solid in &t.solids {
        let mut shell_p = Vec::new();
        // A void shell would need 186's void list (not written yet): refuse rather than drop it.
        if solid.shells.len() != 1 {
            return Err(crate::ExportError::UnsupportedGeometry {
                format: "IGES",
                what: format!(
                    "a solid with {} shells (voids) in 186 mode",
                    solid.shells.len()
                ),
            });
        }
        let outer = solid.shells[0];
        let faces = &t.shell(outer).faces;
        shell_p.push(faces.len().to_string());
        for &f in faces {
            let fd = write_face(g, body, f, vlist, elist, &index, extras)?;
            shell_p.push(fd.to_string());
            shell_p.push(if t.face(f).reversed { "0" } else { "1" }.into());
        }
        let shell = g.add(514, 1, shell_p, DEPENDENT);
        let msbo = g.add(
            186,
            0,
            vec![shell.to_string(), "1".into(), "0".into()],
            DeFields::default(),
        );
        solids.push(msbo);
    }
    Ok(solids)
}

fn write_face(
    g: &mut Iges,
    body: &Body,
    f: FaceId,
    vlist: De,
    elist: De,
    index: &[usize],
    extras: &FaceExtras,
) -> Result<De> {
    let t = &body.topo;
    let face = t.face(f);
    let uv = super::face_uv_box(body, f);
    let (surf, _) = surface(g, body.surface(f), uv, DEPENDENT)?;
    let mut loops = Vec::with_capacity(face.loops.len());
    for &l in &face.loops {
        let mut p = Vec::new();
        let mut n = 0;
        let mut pole = None;
        for &c in &t.lp(l).coedges {
            let ce = t.coedge(c);
            let k = index[ce.edge.index()];
            if k == 0 {
                pole = pole.or(Some(t.edge(ce.edge).start));
                continue;
            }
            n += 1;
            p.extend([
                "0".to_string(),
                elist.to_string(),
                k.to_string(),
                if ce.reversed { "0" } else { "1" }.into(),
                "0".into(),
            ]);
        }
        if n == 0 {
            let Some(v) = pole else { continue };
            n = 1;
            p.extend([
                "1".to_string(),
                vlist.to_string(),
                (v.index() + 1).to_string(),
                "1".into(),
                "0".into(),
            ]);
        }
        p.insert(0, n.to_string());
        loops.push(g.add(508, 1, p, DEPENDENT));
    }
    let mut p = vec![surf.to_string(), loops.len().to_string(), "1".into()];
    p.extend(loops.iter().map(|l| l.to_string()));
    let fd = g.add(
        510,
        1,
        p,
        DeFields {
            colour: extras.colour(f),
            ..DEPENDENT
        },
    );
    if let Some(name) = extras.name(f) {
        g.add_property(fd, name);
    }
    Ok(fd)
}
