//! Body surgery for the `check` and `props` tests: copies of bodies with a face removed, turned
//! inside out, or combined into one solid with a void. Everything goes through the public
//! `Body` builder API, so the results are bodies any operation could have produced.

#![allow(dead_code)]

use kernel::topo::{EdgeId, FaceId, ShellId, VertexId};
use kernel::Body;

/// Appends every entity of `b` to `n`, its faces into `shell`, skipping face `skip`. With
/// `flip`, each face's sense is toggled and each loop reversed (coedge order and senses), so
/// the copy is `b` turned inside out.
fn append(n: &mut Body, b: &Body, shell: ShellId, skip: Option<FaceId>, flip: bool) {
    let v0 = n.vertices.len();
    let e0 = n.edges.len();
    for v in &b.vertices {
        n.add_vertex(v.point, v.tol);
    }
    for (i, e) in b.topo.edges.iter().enumerate() {
        let g = &b.edges[i];
        let (s, t) = (
            VertexId::new(v0 + e.start.index()),
            VertexId::new(v0 + e.end.index()),
        );
        match &g.curve {
            Some(c) => n.add_edge(c.clone(), g.range, s, t, g.tol),
            None => n.add_degenerate_edge(s, g.range, g.tol),
        };
    }
    for f in b.topo.face_ids().filter(|&f| Some(f) != skip) {
        let ft = b.topo.face(f);
        let nf = n.add_face(
            shell,
            b.surface(f).clone(),
            ft.reversed != flip,
            b.face_name(f).clone(),
        );
        for &l in &ft.loops {
            let mut uses: Vec<_> = b
                .topo
                .lp(l)
                .coedges
                .iter()
                .map(|&c| {
                    (
                        EdgeId::new(e0 + b.topo.coedge(c).edge.index()),
                        b.topo.coedge(c).reversed != flip,
                        b.pcurve(c).clone(),
                    )
                })
                .collect();
            if flip {
                uses.reverse();
            }
            n.add_loop(nf, uses);
        }
    }
}

/// A copy of `b` (one shell, one solid) without face `drop`; other names are kept as they were.
pub fn without_face(b: &Body, drop: FaceId) -> Body {
    let mut n = Body::new();
    let s = n.topo.add_shell();
    append(&mut n, b, s, Some(drop), false);
    n.topo.add_solid(vec![s]);
    n.names.edges = b.names.edges.clone();
    n.names.vertices = b.names.vertices.clone();
    n
}

/// One solid: `outer`'s shell, and `inner` as a void (turned inside out when `flip_void`, as a
/// valid void must be). Face names must differ between the two (distinct feature ids).
pub fn with_void(outer: &Body, inner: &Body, flip_void: bool) -> Body {
    let mut n = Body::new();
    let a = n.topo.add_shell();
    append(&mut n, outer, a, None, false);
    let b = n.topo.add_shell();
    append(&mut n, inner, b, None, flip_void);
    n.topo.add_solid(vec![a, b]);
    n.assign_derived_names();
    n
}

/// `b` turned inside out (every face flipped with its loops).
pub fn inside_out(b: &Body) -> Body {
    let mut n = Body::new();
    let s = n.topo.add_shell();
    append(&mut n, b, s, None, true);
    n.topo.add_solid(vec![s]);
    n.names.edges = b.names.edges.clone();
    n.names.vertices = b.names.vertices.clone();
    n
}
