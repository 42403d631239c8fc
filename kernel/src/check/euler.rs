//! Euler-Poincaré per shell: `V - E + F - (L - F) = 2 (S - G)` with `S = 1` (one shell) and
//! `G` the genus (through holes).
//!
//! What is decidable. Every face is a planar domain in its `(u, v)` (loops close exactly in
//! `(u, v)`, which `loop_closure` checks; seams and poles are edges), so the left side is the
//! Euler characteristic `χ` of the shell's surface computed from a valid cell structure. `G`
//! has no independent definition in the data (no handle count is stored), so it is derived,
//! `G = 1 - χ / 2`, and the formula can only fail where that is impossible for a closed
//! orientable connected surface:
//! - `χ` odd (no integer genus: an open shell or a face counted with a wrong loop count);
//! - `χ > 2` (negative genus: e.g. two disjoint closed pieces in one shell);
//! - the shell's faces not connected through shared edges (`S` is then not 1: the formula's
//!   `S` counts connected pieces, so the report names the component count).
//!
//! A degenerate (pole) edge is a point, not a 1-cell: it is left out of `E` (a sphere with
//! one face, a seam and two poles counts `2 - 1 + 1 - 0 = 2`). The derived genus is stated in
//! the message of every finding.

use std::collections::BTreeSet;

use super::{Ctx, Entity, Finding, FindingKind, Severity};
use crate::topo::ShellId;

/// An Euler-Poincaré violation.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub enum EulerFinding {
    /// `V - E + F - (L - F)` is odd or above 2, so no genus `G >= 0` satisfies the formula.
    Characteristic {
        vertices: usize,
        edges: usize,
        faces: usize,
        loops: usize,
        chi: i64,
    },
    /// The shell's faces form `components` pieces (connected through edges), not one.
    Disconnected { components: usize },
}

/// Counts of one shell's entities.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ShellCounts {
    pub vertices: usize,
    pub edges: usize,
    pub faces: usize,
    pub loops: usize,
    /// Connected components of faces through shared edges.
    pub components: usize,
}

impl ShellCounts {
    /// `V - E + F - (L - F)`.
    pub fn chi(&self) -> i64 {
        self.vertices as i64 - self.edges as i64 + self.faces as i64
            - (self.loops as i64 - self.faces as i64)
    }
}

fn find(p: &mut [usize], mut x: usize) -> usize {
    while p[x] != x {
        p[x] = p[p[x]];
        x = p[x];
    }
    x
}

/// The counts of shell `s` (vertices and non-degenerate edges are those its coedges use).
pub fn counts(ctx: &Ctx, s: ShellId) -> ShellCounts {
    let t = &ctx.body.topo;
    let faces = &t.shell(s).faces;
    let mut edges = BTreeSet::new();
    let mut verts = BTreeSet::new();
    let mut loops = 0;
    // Union-find over the shell's faces (by position in `faces`), joined through edges.
    let mut parent: Vec<usize> = (0..faces.len()).collect();
    let mut edge_face: std::collections::BTreeMap<usize, usize> = Default::default();
    for (k, &f) in faces.iter().enumerate() {
        for &l in &t.face(f).loops {
            loops += 1;
            for &c in &t.lp(l).coedges {
                let e = t.coedge(c).edge;
                if !t.edge(e).degenerate {
                    edges.insert(e);
                }
                verts.insert(t.edge(e).start);
                verts.insert(t.edge(e).end);
                if let Some(&k0) = edge_face.get(&e.index()) {
                    let (a, b) = (find(&mut parent, k0), find(&mut parent, k));
                    parent[a] = b;
                } else {
                    edge_face.insert(e.index(), k);
                }
            }
        }
    }
    let components = (0..faces.len())
        .filter(|&k| find(&mut parent, k) == k)
        .count();
    ShellCounts {
        vertices: verts.len(),
        edges: edges.len(),
        faces: faces.len(),
        loops,
        components,
    }
}

pub fn check(ctx: &Ctx, out: &mut Vec<Finding>) {
    for s in 0..ctx.body.topo.shells.len() {
        let s = ShellId::new(s);
        let n = counts(ctx, s);
        if n.faces == 0 {
            continue;
        }
        if n.components != 1 {
            out.push(ctx.finding(
                FindingKind::Euler(EulerFinding::Disconnected {
                    components: n.components,
                }),
                Severity::Error,
                Entity::Shell(s),
                format!(
                    "shell faces form {} pieces not connected by edges",
                    n.components
                ),
            ));
            continue;
        }
        let chi = n.chi();
        if chi % 2 != 0 || chi > 2 {
            out.push(ctx.finding(
                FindingKind::Euler(EulerFinding::Characteristic { vertices: n.vertices, edges: n.edges, faces: n.faces, loops: n.loops, chi }),
                Severity::Error,
                Entity::Shell(s),
                format!(
                    "V - E + F - (L - F) = {} - {} + {} - ({} - {}) = {chi}, so the genus 1 - {chi}/2 = {} is not a whole number >= 0",
                    n.vertices,
                    n.edges,
                    n.faces,
                    n.loops,
                    n.faces,
                    1.0 - chi as f64 / 2.0
                ),
            ));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_bodies::{cube, cylinder, run};
    use super::*;

    #[test]
    fn primitives_have_genus_zero() {
        for b in [cube(), cylinder()] {
            assert!(run(&b, check).is_empty());
            let tol = crate::Tolerance::default();
            let n = counts(
                &Ctx {
                    body: &b,
                    tol: &tol,
                },
                ShellId::new(0),
            );
            assert_eq!(n.chi(), 2, "{n:?}");
        }
        let b = cube();
        let tol = crate::Tolerance::default();
        let n = counts(
            &Ctx {
                body: &b,
                tol: &tol,
            },
            ShellId::new(0),
        );
        assert_eq!(
            (n.vertices, n.edges, n.faces, n.loops, n.components),
            (8, 12, 6, 6, 1)
        );
    }

    #[test]
    fn an_extra_loop_makes_chi_odd() {
        // Give the top face a second, hole-like loop reusing its circle: L grows by one.
        let mut b = cylinder();
        let top = crate::topo::FaceId::new(2);
        let e = b
            .topo
            .coedge(b.topo.lp(b.topo.face(top).loops[0]).coedges[0])
            .edge;
        let pc = b.pcurves[b.topo.lp(b.topo.face(top).loops[0]).coedges[0].index()].clone();
        b.add_loop(top, vec![(e, true, pc)]);
        let f = run(&b, check);
        assert_eq!(f.len(), 1, "{f:?}");
        assert!(matches!(
            f[0].kind,
            FindingKind::Euler(EulerFinding::Characteristic { chi: 1, .. })
        ));
    }
}
