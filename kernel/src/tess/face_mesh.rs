//! Meshing one face: its boundary polygon in `(u, v)` (from the shared edge polylines), a
//! curvature-sized interior grid, spade's constrained Delaunay triangulation in the scaled
//! parameter plane, refinement, then triangles kept inside the face and oriented outward.
//!
//! Seams need nothing special: the two coedges of a seam map the same edge points through
//! their two pcurves (one period apart), so the same mesh vertices appear on both sides of
//! the face's `(u, v)` rectangle. A pole (degenerate edge) is sampled along its pcurve at the
//! grid's columns; all those `(u, v)` points are the one pole vertex, and the triangles that
//! join two of them collapse and are dropped, leaving a fan around the pole.

use std::collections::BTreeMap;

use glam::{DVec2, DVec3};
use spade::{ConstrainedDelaunayTriangulation, HasPosition, Point2, Triangulation};

use super::edge_discretize::EdgePolyline;
use super::error::TessError;
use super::grid::FaceMetric;
use super::options::TessOptions;
use super::refine;
use crate::geom::Surface;
use crate::topo::FaceId;
use crate::Body;

/// Upper bound on the points of one face's triangulation; beyond it the tolerance is
/// unreasonably small for the face's size and we stop with an error instead of exhausting memory.
pub const MAX_FACE_POINTS: usize = 4_000_000;
/// Grid nodes closer than this fraction of the smaller grid step to the boundary are dropped,
/// so no sliver forms between a grid node and a boundary segment.
const GRID_CLEARANCE: f64 = 0.5;
/// Largest gap (relative to the face's size in the scaled plane) between the end of one
/// coedge's pcurve and the start of the next before the loop counts as open.
const LOOP_GAP_REL: f64 = 1e-6;

/// The id of a triangulation vertex that is not yet a mesh vertex (an interior point).
pub(crate) const NO_ID: u32 = u32::MAX;

/// A vertex of the face triangulation: its scaled plane position, its `(u, v)`, its 3D point
/// and its mesh index (boundary points) or [`NO_ID`] (interior points, numbered at the end).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct UvVertex {
    pub pos: Point2<f64>,
    pub uv: DVec2,
    pub p3: DVec3,
    /// The surface's unit natural normal at `uv` (not yet flipped for a reversed face).
    pub normal: DVec3,
    pub id: u32,
}

impl HasPosition for UvVertex {
    type Scalar = f64;
    fn position(&self) -> Point2<f64> {
        self.pos
    }
}

pub(crate) type Cdt = ConstrainedDelaunayTriangulation<UvVertex>;

/// The triangles of one face, with mesh indices, outward, and per-corner exact normals.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FaceMesh {
    pub triangles: Vec<[u32; 3]>,
    pub normals: Vec<[DVec3; 3]>,
    pub max_deviation: f64,
}

/// A boundary point of a face: `(u, v)`, mesh index and 3D position.
#[derive(Clone, Copy, Debug)]
struct BPoint {
    uv: DVec2,
    id: u32,
    p3: DVec3,
}

/// One coedge's contribution to a loop before degenerate coedges are sampled.
enum Piece {
    Points(Vec<BPoint>),
    /// A pole: the pcurve from `t0` to `t1` (in the coedge's direction) at vertex `id`.
    Pole {
        coedge: crate::topo::CoedgeId,
        t0: f64,
        t1: f64,
        id: u32,
    },
}

/// Meshes `face`. Interior points are appended to `positions`.
///
/// # Errors
/// [`TessError::OpenLoop`], [`TessError::BadBoundary`] for a boundary that does not close or
/// crosses itself in `(u, v)`, [`TessError::TooManyPoints`], [`TessError::Triangulation`].
pub fn mesh_face(
    body: &Body,
    face: FaceId,
    polylines: &[Option<EdgePolyline>],
    opts: &TessOptions,
    positions: &mut Vec<DVec3>,
) -> Result<FaceMesh, TessError> {
    let surface = body.surface(face);
    let reversed = body.topo.face(face).reversed;
    let fname = || body.face_name(face).to_string();

    // Phase A: the boundary points of every non-degenerate coedge, and the (u, v) box.
    let mut loops: Vec<Vec<Piece>> = Vec::new();
    let mut lo = DVec2::splat(f64::INFINITY);
    let mut hi = DVec2::splat(f64::NEG_INFINITY);
    for &lp in &body.topo.face(face).loops {
        let mut pieces = Vec::new();
        for &c in &body.topo.lp(lp).coedges {
            let ce = body.topo.coedge(c);
            let pc = body.pcurve(c);
            let eg = body.edge_geom(ce.edge);
            let piece = match &polylines[ce.edge.index()] {
                Some(pl) => {
                    let mut pts: Vec<BPoint> = pl
                        .params
                        .iter()
                        .zip(&pl.ids)
                        .map(|(&t, &id)| BPoint {
                            uv: pc.point(t),
                            id,
                            p3: positions[id as usize],
                        })
                        .collect();
                    if ce.reversed {
                        pts.reverse();
                    }
                    Piece::Points(pts)
                }
                None => {
                    let (t0, t1) = if ce.reversed {
                        (eg.range.hi, eg.range.lo)
                    } else {
                        (eg.range.lo, eg.range.hi)
                    };
                    Piece::Pole {
                        coedge: c,
                        t0,
                        t1,
                        id: body.topo.edge(ce.edge).start.index() as u32,
                    }
                }
            };
            match &piece {
                Piece::Points(pts) => pts.iter().for_each(|p| {
                    lo = lo.min(p.uv);
                    hi = hi.max(p.uv);
                }),
                Piece::Pole { t0, t1, .. } => {
                    for s in [0.0, 0.5, 1.0] {
                        let uv = pc.point(t0 + s * (t1 - t0));
                        lo = lo.min(uv);
                        hi = hi.max(uv);
                    }
                }
            }
            pieces.push(piece);
        }
        loops.push(pieces);
    }
    if !(lo.is_finite() && hi.is_finite()) {
        return Err(TessError::BadBoundary {
            face: fname(),
            reason: "is empty or not finite".into(),
        });
    }
    let metric = FaceMetric::measure(surface, lo, hi, opts);
    let steps_uv = DVec2::new(
        (hi.x - lo.x) / metric.cells[0] as f64,
        (hi.y - lo.y) / metric.cells[1] as f64,
    );

    // Phase B: sample poles at the grid's spacing and close the loops.
    let size = metric.to_plane(hi).length().max(f64::MIN_POSITIVE);
    let mut boundary: Vec<Vec<BPoint>> = Vec::new();
    for (li, pieces) in loops.into_iter().enumerate() {
        let mut runs: Vec<Vec<BPoint>> = Vec::new();
        for piece in pieces {
            match piece {
                Piece::Points(p) => runs.push(p),
                Piece::Pole { coedge, t0, t1, id } => {
                    let pc = body.pcurve(coedge);
                    let d = pc.point(t1) - pc.point(t0);
                    let along = |len: f64, step: f64| {
                        if step > 0.0 && step.is_finite() {
                            (len.abs() / step - 1e-9).ceil()
                        } else {
                            1.0
                        }
                    };
                    let n = along(d.x, steps_uv.x).max(along(d.y, steps_uv.y)).max(1.0);
                    if n > MAX_FACE_POINTS as f64 {
                        return Err(TessError::TooManyPoints {
                            face: fname(),
                            limit: MAX_FACE_POINTS,
                        });
                    }
                    let n = n as usize;
                    let p3 = positions[id as usize];
                    runs.push(
                        (0..=n)
                            .map(|k| BPoint {
                                uv: pc.point(t0 + (t1 - t0) * k as f64 / n as f64),
                                id,
                                p3,
                            })
                            .collect(),
                    );
                }
            }
        }
        let mut pts = Vec::new();
        for k in 0..runs.len() {
            let next = &runs[(k + 1) % runs.len()];
            let (last, first) = match (runs[k].last(), next.first()) {
                (Some(a), Some(b)) => (a, b),
                _ => {
                    return Err(TessError::Internal(format!(
                        "face {}: empty coedge polyline",
                        fname()
                    )))
                }
            };
            let gap = metric.to_plane(last.uv).distance(metric.to_plane(first.uv));
            if gap > LOOP_GAP_REL * size || last.id != first.id {
                return Err(TessError::OpenLoop {
                    face: fname(),
                    index: li,
                    gap,
                });
            }
            pts.extend_from_slice(&runs[k][..runs[k].len() - 1]);
        }
        if pts.len() < 3 {
            return Err(TessError::BadBoundary {
                face: fname(),
                reason: format!("loop {li} has fewer than 3 points"),
            });
        }
        boundary.push(pts);
    }

    // The triangulation's input: boundary points (deduplicated), constraints, grid nodes.
    let mut verts: Vec<UvVertex> = Vec::new();
    let mut index: BTreeMap<(u64, u64), usize> = BTreeMap::new();
    let mut constraints: Vec<[usize; 2]> = Vec::new();
    let mut segments: Vec<[DVec2; 2]> = Vec::new();
    for pts in &boundary {
        let mut ring = Vec::with_capacity(pts.len());
        for p in pts {
            let q = metric.to_plane(p.uv);
            if !q.is_finite() {
                return Err(TessError::BadBoundary {
                    face: fname(),
                    reason: "has a non-finite point".into(),
                });
            }
            let key = (q.x.to_bits(), q.y.to_bits());
            let i = match index.get(&key) {
                Some(&i) => {
                    if verts[i].id != p.id {
                        return Err(TessError::BadBoundary {
                            face: fname(),
                            reason: "has two different points at one place".into(),
                        });
                    }
                    i
                }
                None => {
                    verts.push(UvVertex {
                        pos: Point2::new(q.x, q.y),
                        uv: p.uv,
                        p3: p.p3,
                        normal: surface.normal(p.uv.x, p.uv.y),
                        id: p.id,
                    });
                    index.insert(key, verts.len() - 1);
                    verts.len() - 1
                }
            };
            ring.push(i);
        }
        for k in 0..ring.len() {
            let (a, b) = (ring[k], ring[(k + 1) % ring.len()]);
            if a != b {
                constraints.push([a, b]);
                let pa = verts[a].pos;
                let pb = verts[b].pos;
                segments.push([DVec2::new(pa.x, pa.y), DVec2::new(pb.x, pb.y)]);
            }
        }
    }
    grid_nodes(surface, &metric, &segments, &fname, &mut verts)?;

    let mut conflicts = 0usize;
    let mut cdt = Cdt::try_bulk_load_cdt(verts, constraints, |_| conflicts += 1).map_err(|e| {
        TessError::Triangulation {
            face: fname(),
            reason: format!("{e:?}"),
        }
    })?;
    if conflicts > 0 {
        return Err(TessError::BadBoundary {
            face: fname(),
            reason: format!("crosses itself ({conflicts} crossings)"),
        });
    }

    let max_deviation =
        refine::refine(&mut cdt, surface, &metric, opts, MAX_FACE_POINTS).map_err(|e| match e {
            refine::RefineError::Budget => TessError::TooManyPoints {
                face: fname(),
                limit: MAX_FACE_POINTS,
            },
            refine::RefineError::NonFinite => TessError::Triangulation {
                face: fname(),
                reason: "surface is not finite inside the face".into(),
            },
            refine::RefineError::Insert(s) => TessError::Triangulation {
                face: fname(),
                reason: s,
            },
        })?;

    let mut out = emit(&mut cdt, reversed, positions);
    out.max_deviation = max_deviation;
    Ok(out)
}

/// Adds the interior grid nodes that lie inside the boundary and clear of it.
fn grid_nodes(
    surface: &Surface,
    metric: &FaceMetric,
    segments: &[[DVec2; 2]],
    fname: &dyn Fn() -> String,
    verts: &mut Vec<UvVertex>,
) -> Result<(), TessError> {
    let [nu, nv] = metric.cells;
    if nu < 2 || nv < 2 {
        return Ok(());
    }
    let (cu, cv) = (nu - 1, nv - 1);
    if cu.saturating_mul(cv) > MAX_FACE_POINTS {
        return Err(TessError::TooManyPoints {
            face: fname(),
            limit: MAX_FACE_POINTS,
        });
    }
    let node = |i: usize, j: usize| metric.to_plane(DVec2::new(metric.grid_u(i), metric.grid_v(j)));
    let step = metric.plane_steps();
    let clear = GRID_CLEARANCE * step.x.min(step.y);
    // Drop nodes near the boundary: visit the nodes in each segment's inflated box.
    let mut blocked = vec![false; cu * cv];
    for [a, b] in segments {
        let bmin = a.min(*b) - DVec2::splat(clear);
        let bmax = a.max(*b) + DVec2::splat(clear);
        let i0 = ((bmin.x / step.x).floor().max(1.0)) as usize;
        let i1 = ((bmax.x / step.x).ceil().min(cu as f64)) as usize;
        let j0 = ((bmin.y / step.y).floor().max(1.0)) as usize;
        let j1 = ((bmax.y / step.y).ceil().min(cv as f64)) as usize;
        for i in i0..=i1.max(i0) {
            for j in j0..=j1.max(j0) {
                if i > cu || j > cv {
                    continue;
                }
                if segment_distance(node(i, j), *a, *b) < clear {
                    blocked[(i - 1) * cv + (j - 1)] = true;
                }
            }
        }
    }
    // Inside by the even-odd rule along each grid row.
    let mut xs = Vec::new();
    for j in 1..nv {
        let y = node(0, j).y;
        xs.clear();
        for [a, b] in segments {
            if (a.y <= y) != (b.y <= y) {
                xs.push(a.x + (y - a.y) / (b.y - a.y) * (b.x - a.x));
            }
        }
        xs.sort_by(f64::total_cmp);
        for i in 1..nu {
            if blocked[(i - 1) * cv + (j - 1)] {
                continue;
            }
            let q = node(i, j);
            if xs.partition_point(|&x| x < q.x) % 2 == 1 {
                let uv = DVec2::new(metric.grid_u(i), metric.grid_v(j));
                let p3 = surface.point_uv(uv);
                if !p3.is_finite() {
                    return Err(TessError::Triangulation {
                        face: fname(),
                        reason: format!("surface not finite at {uv}"),
                    });
                }
                verts.push(UvVertex {
                    pos: Point2::new(q.x, q.y),
                    uv,
                    p3,
                    normal: surface.normal(uv.x, uv.y),
                    id: NO_ID,
                });
            }
        }
    }
    Ok(())
}

/// Distance from `q` to the segment `[a, b]` in the plane.
pub(crate) fn segment_distance(q: DVec2, a: DVec2, b: DVec2) -> f64 {
    let d = b - a;
    let l2 = d.length_squared();
    let s = if l2 > 0.0 {
        ((q - a).dot(d) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    q.distance(a + s * d)
}

/// Numbers the interior points, then returns the kept triangles, outward, with normals.
fn emit(cdt: &mut Cdt, reversed: bool, positions: &mut Vec<DVec3>) -> FaceMesh {
    let inside = refine::classify(cdt);
    let mut used = vec![false; cdt.num_vertices()];
    for f in cdt.inner_faces() {
        if inside[f.fix().index()] {
            for v in f.vertices() {
                used[v.fix().index()] = true;
            }
        }
    }
    let handles: Vec<_> = cdt.fixed_vertices().collect();
    for h in handles {
        if used[h.index()] && cdt.vertex(h).data().id == NO_ID {
            let p3 = cdt.vertex(h).data().p3;
            cdt.vertex_data_mut(h).id = positions.len() as u32;
            positions.push(p3);
        }
    }
    let sign = if reversed { -1.0 } else { 1.0 };
    let mut out = FaceMesh::default();
    for f in cdt.inner_faces() {
        if !inside[f.fix().index()] {
            continue;
        }
        let vs = f.vertices().map(|v| *v.data());
        let [a, b, c] = vs.map(|v| v.id);
        if a == b || b == c || a == c {
            continue; // two corners on one pole: the triangle collapses
        }
        let n = vs.map(|v| sign * v.normal);
        if reversed {
            out.triangles.push([a, c, b]);
            out.normals.push([n[0], n[2], n[1]]);
        } else {
            out.triangles.push([a, b, c]);
            out.normals.push(n);
        }
    }
    out
}
