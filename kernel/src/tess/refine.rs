//! Refinement of a face triangulation until every triangle follows the exact surface.
//!
//! A triangle fails when a point of it (its centroid, the midpoints of its interior edges) is
//! farther than the chord tolerance from the surface, or when its normal differs from the
//! surface normal at a corner or at the centroid by more than the angle tolerance. A failing
//! triangle gets a new point at the midpoint of its longest interior edge (longest-edge
//! bisection keeps angles bounded), or at its centroid when the longest edge is on the boundary.
//!
//! Boundary (constraint) edges are never split: they are shared with the neighbouring face,
//! and splitting one side only would open the mesh. spade's own `refine` splits constraint
//! edges, so we do not use it.

use glam::{DVec2, DVec3};
use spade::handles::FixedFaceHandle;
use spade::{Point2, PositionInTriangulation, Triangulation};

use std::collections::HashMap;

use super::face_mesh::{Cdt, UvVertex, NO_ID};
use super::grid::FaceMetric;
use super::options::TessOptions;
use crate::geom::Surface;

/// Passes of evaluate-and-insert; each pass at least halves the failing triangles' longest
/// edges, so 24 passes cover a size ratio of 2^24 between the grid and the finest triangle.
const MAX_PASSES: usize = 24;
/// Gauss-Newton steps when measuring the distance from a mesh point to the surface (two are
/// enough from the `(u, v)` centroid; the cap only guards pathological parametrisations).
const PROJECT_STEPS: usize = 6;
/// Gauss-Newton stops when the tangential step is below this fraction of the distance: the
/// distance is then exact to within half its square, far below any tolerance.
const CONVERGED: f64 = 1e-3;
/// `|Su x Sv|` below this fraction of `|Su|^2 + |Sv|^2` counts as a pole, where the normal is
/// taken from [`Surface::normal`]'s limit instead.
const POLE_NORMAL: f64 = 1e-14;
/// New points closer than this fraction of the failing triangle's shortest edge to an existing
/// point or to a boundary edge are not inserted (they would only make slivers).
const MIN_GAP_REL: f64 = 1e-3;

/// Why refinement stopped early.
#[derive(Debug)]
pub(crate) enum RefineError {
    Budget,
    NonFinite,
    Insert(String),
}

/// Marks the triangles inside the face: a flood fill from the outer face that toggles
/// inside/outside at every constraint (boundary) edge. Indexed by face handle index.
pub(crate) fn classify(cdt: &Cdt) -> Vec<bool> {
    let n = cdt.num_all_faces();
    let mut state: Vec<u8> = vec![u8::MAX; n];
    let mut stack: Vec<(FixedFaceHandle<spade::handles::InnerTag>, u8)> = Vec::new();
    for f in cdt.inner_faces() {
        for e in f.adjacent_edges() {
            if e.rev().face().is_outer() {
                let parity = u8::from(e.as_undirected().data().is_constraint_edge());
                stack.push((f.fix(), parity));
                break;
            }
        }
    }
    while let Some((f, parity)) = stack.pop() {
        if state[f.index()] != u8::MAX {
            continue;
        }
        state[f.index()] = parity;
        for e in cdt.face(f).adjacent_edges() {
            if let Some(g) = e.rev().face().as_inner() {
                if state[g.fix().index()] == u8::MAX {
                    let flip = u8::from(e.as_undirected().data().is_constraint_edge());
                    stack.push((g.fix(), parity ^ flip));
                }
            }
        }
    }
    state.iter().map(|&s| s == 1).collect()
}

/// The distance from `p` to `surface`, measured by Gauss-Newton from `uv`, and the unit
/// natural normal at `uv`. The distance is to an actual surface point, so it never
/// underestimates the true distance; iterations stop once the remaining tangential offset is
/// a negligible part of it.
pub(crate) fn probe(surface: &Surface, p: DVec3, uv: DVec2) -> (f64, DVec3) {
    let mut uv = uv;
    let mut normal = None;
    for _ in 0..PROJECT_STEPS {
        let d = surface.derivs(uv.x, uv.y);
        let r = p - d.p;
        let dist = r.length();
        let n_raw = d.du.cross(d.dv);
        let n0 = *normal.get_or_insert_with(|| {
            let len = n_raw.length();
            if len > POLE_NORMAL * (d.du.length_squared() + d.dv.length_squared()) {
                n_raw / len
            } else {
                surface.normal(uv.x, uv.y)
            }
        });
        let (a, b, c) = (d.du.dot(d.du), d.du.dot(d.dv), d.dv.dot(d.dv));
        // A small ridge keeps the step finite at a pole, where Su vanishes.
        let ridge = 1e-12 * (a + c);
        let (a, c) = (a + ridge, c + ridge);
        let det = a * c - b * b;
        if !(det > 0.0) {
            return (dist, n0);
        }
        let g = DVec2::new(r.dot(d.du), r.dot(d.dv));
        let step = DVec2::new(c * g.x - b * g.y, a * g.y - b * g.x) / det;
        let tangential = (d.du * step.x + d.dv * step.y).length();
        if tangential <= CONVERGED * dist || dist == 0.0 {
            return (dist, n0);
        }
        let next = uv + step;
        let nd = surface.point_uv(next).distance(p);
        if !(nd < dist) {
            return (dist, n0);
        }
        uv = next;
    }
    (
        surface.point_uv(uv).distance(p),
        normal.unwrap_or(DVec3::ZERO),
    )
}

/// One triangle's verdict.
#[derive(Clone, Copy)]
struct Verdict {
    deviation: f64,
    fails: bool,
    /// Where to insert a point if it fails.
    at: DVec2,
    shortest: f64,
}

/// Judges triangles, remembering verdicts (by vertex triple) and edge midpoint deviations
/// (by vertex pair) across passes: only triangles created by the last insertions are new.
struct Judge<'a> {
    surface: &'a Surface,
    opts: &'a TessOptions,
    cos_tol: f64,
    triangles: HashMap<[usize; 3], Option<Verdict>>,
    edges: HashMap<[usize; 2], f64>,
}

impl Judge<'_> {
    fn judge(
        &mut self,
        cdt: &Cdt,
        f: FixedFaceHandle<spade::handles::InnerTag>,
    ) -> Option<Verdict> {
        let face = cdt.face(f);
        let hv = face.vertices();
        let mut key = hv.map(|v| v.fix().index());
        key.sort_unstable();
        if let Some(v) = self.triangles.get(&key) {
            return *v;
        }
        let v = self.fresh(cdt, f);
        self.triangles.insert(key, v);
        v
    }

    fn fresh(
        &mut self,
        cdt: &Cdt,
        f: FixedFaceHandle<spade::handles::InnerTag>,
    ) -> Option<Verdict> {
        let face = cdt.face(f);
        let vs: [UvVertex; 3] = face.vertices().map(|v| *v.data());
        let same = |a: &UvVertex, b: &UvVertex| a.id != NO_ID && a.id == b.id;
        if same(&vs[0], &vs[1]) || same(&vs[1], &vs[2]) || same(&vs[0], &vs[2]) {
            return None; // collapses onto a pole
        }
        let [p0, p1, p2] = vs.map(|v| v.p3);
        let c3 = (p0 + p1 + p2) / 3.0;
        let cuv = (vs[0].uv + vs[1].uv + vs[2].uv) / 3.0;
        let (mut deviation, n_centroid) = probe(self.surface, c3, cuv);
        let mut longest: Option<(f64, DVec2)> = None;
        let mut longest_any = 0.0f64;
        let mut shortest = f64::INFINITY;
        for e in face.adjacent_edges() {
            let [a, b] = [*e.from().data(), *e.to().data()];
            let len = a.p3.distance(b.p3);
            longest_any = longest_any.max(len);
            shortest = shortest.min(e.length_2().sqrt());
            if e.as_undirected().data().is_constraint_edge() {
                continue;
            }
            let mid_uv = 0.5 * (a.uv + b.uv);
            let (i, j) = (e.from().fix().index(), e.to().fix().index());
            let key = [i.min(j), i.max(j)];
            let surface = self.surface;
            let d = *self
                .edges
                .entry(key)
                .or_insert_with(|| probe(surface, 0.5 * (a.p3 + b.p3), mid_uv).0);
            deviation = deviation.max(d);
            if longest.is_none_or(|(l, _)| len > l) {
                longest = Some((len, mid_uv));
            }
        }
        // Counter-clockwise in (u, v): the flat normal and the natural normals agree in sense
        // whatever the face's orientation.
        let normal = (p1 - p0).cross(p2 - p0).normalize_or_zero();
        let min_dot = [vs[0].normal, vs[1].normal, vs[2].normal, n_centroid]
            .iter()
            .map(|n| normal.dot(*n))
            .fold(f64::INFINITY, f64::min);
        let fails = deviation > self.opts.chord_tol
            || min_dot < self.cos_tol
            || self.opts.max_edge_len.is_some_and(|l| longest_any > l);
        // Bisect the longest interior edge unless a boundary edge is longer still.
        let at = match longest {
            Some((l, m)) if l >= longest_any => m,
            _ => cuv,
        };
        Some(Verdict {
            deviation,
            fails,
            at,
            shortest,
        })
    }
}

/// Refines `cdt` in place; returns the largest deviation measured on the final triangles.
pub(crate) fn refine(
    cdt: &mut Cdt,
    surface: &Surface,
    metric: &FaceMetric,
    opts: &TessOptions,
    budget: usize,
) -> Result<f64, RefineError> {
    let mut judge = Judge {
        surface,
        opts,
        cos_tol: opts.angle_tol.cos(),
        triangles: HashMap::new(),
        edges: HashMap::new(),
    };
    let mut pass = 0;
    loop {
        let inside = classify(cdt);
        let mut max_dev = 0.0f64;
        let mut wanted: Vec<(DVec2, f64)> = Vec::new();
        for f in cdt.fixed_inner_faces() {
            if !inside[f.index()] {
                continue;
            }
            if let Some(v) = judge.judge(cdt, f) {
                max_dev = max_dev.max(v.deviation);
                if v.fails {
                    wanted.push((v.at, v.shortest));
                }
            }
        }
        if wanted.is_empty() || pass == MAX_PASSES {
            return Ok(max_dev);
        }
        pass += 1;
        // Shared longest edges give the same midpoint twice: insert it once.
        wanted.sort_by(|a, b| a.0.x.total_cmp(&b.0.x).then(a.0.y.total_cmp(&b.0.y)));
        wanted.dedup_by(|a, b| a.0 == b.0);
        let mut inserted = 0usize;
        for (uv, shortest) in wanted {
            let q = metric.to_plane(uv);
            let pos = Point2::new(q.x, q.y);
            let gap = MIN_GAP_REL * shortest;
            match cdt.locate(pos) {
                PositionInTriangulation::OnFace(fh) => {
                    let face = cdt.face(fh);
                    let near = face.vertices().iter().any(|v| {
                        let p = v.position();
                        DVec2::new(p.x, p.y).distance(q) < gap
                    }) || face.adjacent_edges().iter().any(|e| {
                        let [a, b] = e.positions().map(|p| DVec2::new(p.x, p.y));
                        e.as_undirected().data().is_constraint_edge()
                            && super::face_mesh::segment_distance(q, a, b) < gap
                    });
                    if near {
                        continue;
                    }
                }
                PositionInTriangulation::OnEdge(e) => {
                    if cdt.is_constraint_edge(e.as_undirected()) {
                        continue;
                    }
                }
                _ => continue,
            }
            let p3 = surface.point_uv(uv);
            if !p3.is_finite() {
                return Err(RefineError::NonFinite);
            }
            cdt.insert(UvVertex {
                pos,
                uv,
                p3,
                normal: surface.normal(uv.x, uv.y),
                id: NO_ID,
            })
            .map_err(|e| RefineError::Insert(format!("{e:?}")))?;
            inserted += 1;
        }
        if cdt.num_vertices() > budget {
            return Err(RefineError::Budget);
        }
        if inserted == 0 {
            return Ok(max_dev);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Sphere;
    use crate::math::Frame;

    #[test]
    fn probe_matches_the_closed_form_on_a_sphere() {
        let s = Surface::Sphere(Sphere {
            frame: Frame::WORLD,
            radius: 5.0,
        });
        // A point 0.3 mm inside the sphere, seeded from a wrong (u, v) nearby.
        let dir = DVec3::new(1.0, 2.0, 2.0) / 3.0;
        let p = dir * 4.7;
        let seed = s.invert(dir * 5.0) + DVec2::new(0.05, -0.04);
        let (d, n) = probe(&s, p, seed);
        // Never below the true distance, and within half the squared stopping ratio of it.
        assert!(d >= 0.3 - 1e-15 && d - 0.3 < 0.3 * 1e-6, "{d}");
        // The normal is the sphere's outward radial direction at the seed.
        let radial = (s.point_uv(seed) / 5.0).normalize();
        assert!((n - radial).length() < 1e-12, "{n}");
    }
}
