//! Topology: arena storage with typed ids and adjacency only. No geometry lives here; a
//! [`crate::body::Body`] keeps geometry in vectors indexed by these ids.
//!
//! Solid -> Shell -> Face (sense, outer loop + inner loops) -> Loop -> Coedge (edge, sense) ->
//! Edge (two vertices) -> Vertex.
//!
//! Conventions every builder keeps and `check` verifies:
//! - a coedge with `reversed == false` runs along its edge from `start` to `end`;
//! - a loop's coedges are in order, each ending where the next starts;
//! - traversed along its pcurves, a face's loops keep the face on the left in `(u, v)` when the
//!   face agrees with its surface's natural normal (`reversed == false`), on the right otherwise;
//!   the outer loop is counter-clockwise in that sense, holes clockwise;
//! - a closed face (cylinder side) has a *seam* edge used twice in one loop, once each way;
//!   a pole is a *degenerate* edge (one vertex, no 3D extent) that still has a pcurve, so every
//!   loop is closed in `(u, v)`.

mod ids;

pub use ids::{CoedgeId, EdgeId, FaceId, LoopId, ShellId, SolidId, VertexId};

/// An edge's adjacency.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EdgeT {
    pub start: VertexId,
    pub end: VertexId,
    /// The coedges that use this edge (two in a valid closed shell).
    pub coedges: Vec<CoedgeId>,
    /// A degenerate edge has no 3D extent (a pole); `start == end`.
    pub degenerate: bool,
}

/// A use of an edge by a loop.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CoedgeT {
    pub edge: EdgeId,
    pub reversed: bool,
    pub lp: LoopId,
}

#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LoopT {
    pub coedges: Vec<CoedgeId>,
    pub face: FaceId,
}

#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FaceT {
    /// The outer loop first, then holes. A face of a closed surface without boundary (a full
    /// sphere, a full torus) may have loops that consist of seams and degenerate edges only.
    pub loops: Vec<LoopId>,
    pub reversed: bool,
    pub shell: ShellId,
}

#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ShellT {
    pub faces: Vec<FaceId>,
    pub solid: Option<SolidId>,
}

#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SolidT {
    /// The outer shell first, then voids.
    pub shells: Vec<ShellId>,
}

/// The arena. Entities are never removed: operations build new bodies.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Topology {
    pub vertices: usize,
    pub edges: Vec<EdgeT>,
    pub coedges: Vec<CoedgeT>,
    pub loops: Vec<LoopT>,
    pub faces: Vec<FaceT>,
    pub shells: Vec<ShellT>,
    pub solids: Vec<SolidT>,
}

impl Topology {
    pub fn add_vertex(&mut self) -> VertexId {
        self.vertices += 1;
        VertexId::new(self.vertices - 1)
    }
    pub fn add_edge(&mut self, start: VertexId, end: VertexId, degenerate: bool) -> EdgeId {
        self.edges.push(EdgeT {
            start,
            end,
            coedges: Vec::new(),
            degenerate,
        });
        EdgeId::new(self.edges.len() - 1)
    }
    pub fn add_shell(&mut self) -> ShellId {
        self.shells.push(ShellT {
            faces: Vec::new(),
            solid: None,
        });
        ShellId::new(self.shells.len() - 1)
    }
    pub fn add_solid(&mut self, shells: Vec<ShellId>) -> SolidId {
        let id = SolidId::new(self.solids.len());
        for s in &shells {
            self.shells[s.index()].solid = Some(id);
        }
        self.solids.push(SolidT { shells });
        id
    }
    /// Adds a face to `shell` with no loops yet.
    pub fn add_face(&mut self, shell: ShellId, reversed: bool) -> FaceId {
        let id = FaceId::new(self.faces.len());
        self.faces.push(FaceT {
            loops: Vec::new(),
            reversed,
            shell,
        });
        self.shells[shell.index()].faces.push(id);
        id
    }
    /// Adds a loop to `face` made of the given `(edge, reversed)` uses, in order.
    pub fn add_loop(&mut self, face: FaceId, uses: &[(EdgeId, bool)]) -> LoopId {
        let lp = LoopId::new(self.loops.len());
        let mut coedges = Vec::with_capacity(uses.len());
        for &(edge, reversed) in uses {
            let c = CoedgeId::new(self.coedges.len());
            self.coedges.push(CoedgeT { edge, reversed, lp });
            self.edges[edge.index()].coedges.push(c);
            coedges.push(c);
        }
        self.loops.push(LoopT { coedges, face });
        self.faces[face.index()].loops.push(lp);
        lp
    }

    pub fn edge(&self, e: EdgeId) -> &EdgeT {
        &self.edges[e.index()]
    }
    pub fn coedge(&self, c: CoedgeId) -> &CoedgeT {
        &self.coedges[c.index()]
    }
    pub fn lp(&self, l: LoopId) -> &LoopT {
        &self.loops[l.index()]
    }
    pub fn face(&self, f: FaceId) -> &FaceT {
        &self.faces[f.index()]
    }
    pub fn shell(&self, s: ShellId) -> &ShellT {
        &self.shells[s.index()]
    }

    /// The vertex a coedge starts from (in its own direction).
    pub fn coedge_start(&self, c: CoedgeId) -> VertexId {
        let ce = self.coedge(c);
        let e = self.edge(ce.edge);
        if ce.reversed {
            e.end
        } else {
            e.start
        }
    }
    /// The vertex a coedge ends at (in its own direction).
    pub fn coedge_end(&self, c: CoedgeId) -> VertexId {
        let ce = self.coedge(c);
        let e = self.edge(ce.edge);
        if ce.reversed {
            e.start
        } else {
            e.end
        }
    }
    /// The face a coedge bounds.
    pub fn coedge_face(&self, c: CoedgeId) -> FaceId {
        self.lp(self.coedge(c).lp).face
    }

    pub fn vertex_ids(&self) -> impl Iterator<Item = VertexId> {
        (0..self.vertices).map(VertexId::new)
    }
    pub fn edge_ids(&self) -> impl Iterator<Item = EdgeId> {
        (0..self.edges.len()).map(EdgeId::new)
    }
    pub fn coedge_ids(&self) -> impl Iterator<Item = CoedgeId> {
        (0..self.coedges.len()).map(CoedgeId::new)
    }
    pub fn face_ids(&self) -> impl Iterator<Item = FaceId> {
        (0..self.faces.len()).map(FaceId::new)
    }
    pub fn loop_ids(&self) -> impl Iterator<Item = LoopId> {
        (0..self.loops.len()).map(LoopId::new)
    }
}
