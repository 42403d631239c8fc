//! Stage 3 of revolve: topology and exact pcurves.
//!
//! For a segment from profile vertex `s` to vertex `e` that sweeps a non-planar surface, the
//! face's single loop is the rectangle `[u(0), u(angle)] x [v_s, v_e]` in `(u, v)`:
//! the circle (or pole) at `s`, the meridian turned by the angle, the circle (or pole) at `e`
//! backwards, the meridian at `theta = 0` backwards. In a full turn both meridians are the same
//! seam edge, used twice with pcurves one period apart; a vertex on the axis is a pole: one
//! vertex and, on every face that reaches it, a degenerate edge whose pcurve runs along the
//! pole line. Planar faces take their pcurves by projection; in a full turn they are discs or
//! annuli bounded by circles only (a plane has no seam).
//!
//! Orientation is decided per face and per loop from geometry, not bookkeeping: a face is
//! reversed when its surface's natural normal points into the material (known from the loop's
//! orientation in the meridian plane), and each loop is traversed so that its signed area in
//! `(u, v)` keeps the face on the left (outer loop) or right (hole) as the conventions require.

use std::f64::consts::TAU;

use glam::{DAffine3, DVec2, DVec3};

use super::meridian::{Lifted, Meridian};
use super::surface_of::{classify, Kind, Swept};
use super::Angle;
use crate::body::Body;
use crate::error::{KernelError, Result};
use crate::geom::{Circle, Curve, Curve2, Interval, Plane, Surface};
use crate::math::Frame;
use crate::name::FaceName;
use crate::ops::pcurve;
use crate::topo::{EdgeId, FaceId, ShellId, VertexId};
use crate::Tolerance;

/// Samples per coedge for the signed area that orients a loop (the loops are simple curves of
/// lines and arcs in `(u, v)`, so a coarse polygon has the right sign).
const AREA_SAMPLES: usize = 16;

/// The validated sweep angle.
#[derive(Clone, Copy, Debug)]
pub(super) struct Sweep {
    pub full: bool,
    /// The swept angle (2 pi for a full turn).
    pub angle: f64,
}

impl Sweep {
    /// A partial angle must be finite and at least the angular tolerance away from 0 and from
    /// a full turn (where the caps would coincide).
    pub fn new(a: Angle, tol: &Tolerance) -> Result<Sweep> {
        match a {
            Angle::Full => Ok(Sweep {
                full: true,
                angle: TAU,
            }),
            Angle::Partial(x) => {
                if !(x.is_finite() && x > tol.angular && x < TAU - tol.angular) {
                    return Err(KernelError::InvalidParameter {
                        what:
                            "revolve angle (radians, 0 < a < 2 pi; use Angle::Full for a full turn)",
                        value: format!("{x}"),
                    });
                }
                Ok(Sweep {
                    full: false,
                    angle: x,
                })
            }
        }
    }
}

type Use = (EdgeId, bool, Curve2);

struct Builder<'a> {
    body: Body,
    lifted: &'a Lifted,
    sweep: Sweep,
    tol: &'a Tolerance,
    rot: DAffine3,
    v0: Vec<Vec<Option<VertexId>>>,
    va: Vec<Vec<Option<VertexId>>>,
    /// Second vertices at pinch poles of a full turn (see [`Builder::vertex_end0`]).
    v_end: Vec<Vec<Option<VertexId>>>,
    circles: Vec<Vec<Option<EdgeId>>>,
    e0: Vec<Vec<Option<EdgeId>>>,
    ea: Vec<Vec<Option<EdgeId>>>,
}

/// Builds the revolved body (names of edges and vertices are derived by the caller).
pub(super) fn build(
    lifted: &Lifted,
    names: &[Vec<FaceName>],
    caps: &[FaceName; 2],
    sweep: Sweep,
    tol: &Tolerance,
) -> Result<Body> {
    let f = lifted.frame;
    let rot = DAffine3::from_translation(f.origin)
        * DAffine3::from_axis_angle(f.z, sweep.angle)
        * DAffine3::from_translation(-f.origin);
    let sizes: Vec<usize> = lifted.loops.iter().map(|l| l.segments.len()).collect();
    let none_v = || sizes.iter().map(|&n| vec![None; n]).collect::<Vec<_>>();
    let mut b = Builder {
        body: Body::new(),
        lifted,
        sweep,
        tol,
        rot,
        v0: none_v(),
        va: none_v(),
        v_end: none_v(),
        circles: sizes.iter().map(|&n| vec![None; n]).collect(),
        e0: sizes.iter().map(|&n| vec![None; n]).collect(),
        ea: sizes.iter().map(|&n| vec![None; n]).collect(),
    };
    // A full turn of a profile with holes gives one closed shell per loop (the holes' shells
    // are voids); a partial turn connects them all through the caps.
    let shells: Vec<ShellId> = if sweep.full {
        lifted
            .loops
            .iter()
            .map(|_| b.body.topo.add_shell())
            .collect()
    } else {
        vec![b.body.topo.add_shell()]
    };
    for (l, lp) in lifted.loops.iter().enumerate() {
        let shell = shells[if sweep.full { l } else { 0 }];
        for (j, m) in lp.segments.iter().enumerate() {
            match classify(m, &f, tol) {
                Kind::OnAxis => {}
                Kind::Plane { h } => b.plane_face(shell, l, j, h, names[l][j].clone())?,
                Kind::Swept(s) => b.swept_face(shell, l, j, s, names[l][j].clone())?,
            }
        }
    }
    if !sweep.full {
        b.caps(shells[0], caps)?;
    }
    b.body.topo.add_solid(shells);
    Ok(b.body)
}

impl Builder<'_> {
    fn seg(&self, l: usize, j: usize) -> &Meridian {
        &self.lifted.loops[l].segments[j]
    }
    fn next(&self, l: usize, j: usize) -> usize {
        (j + 1) % self.lifted.loops[l].segments.len()
    }
    /// Whether profile vertex `i` of loop `l` (the start of segment `i`) lies on the axis.
    fn is_pole(&self, l: usize, i: usize) -> bool {
        self.seg(l, i).rho[0] <= self.tol.linear
    }
    /// The profile vertex at `theta = 0`; a vertex on the axis is put exactly on it.
    fn point0(&self, l: usize, i: usize) -> DVec3 {
        let m = self.seg(l, i);
        if self.is_pole(l, i) {
            let f = &self.lifted.frame;
            f.origin + f.z * m.h[0]
        } else {
            m.curve.point(m.range.lo)
        }
    }
    fn vertex0(&mut self, l: usize, i: usize) -> VertexId {
        if let Some(v) = self.v0[l][i] {
            return v;
        }
        let p = self.point0(l, i);
        let v = self.body.add_vertex(p, self.tol.linear);
        self.v0[l][i] = Some(v);
        v
    }
    /// The vertex where segment `i - 1` ends. It is [`Builder::vertex0`] except at a pinch of a
    /// full turn: a pole between two segments that both make faces (a profile touching the
    /// axis at a vertex). There the surface pinches to a point (a horn torus); giving each side
    /// its own vertex keeps the shell a 2-manifold (Euler-Poincare holds), the two vertices
    /// coinciding in space. A partial turn needs one vertex there: the caps pass through it.
    fn vertex_end0(&mut self, l: usize, i: usize) -> VertexId {
        let n = self.lifted.loops[l].segments.len();
        let prev = (i + n - 1) % n;
        let pinch = self.sweep.full
            && self.is_pole(l, i)
            && !self.seg(l, i).on_axis
            && !self.seg(l, prev).on_axis;
        if !pinch {
            return self.vertex0(l, i);
        }
        if let Some(v) = self.v_end[l][i] {
            return v;
        }
        let p = self.point0(l, i);
        let v = self.body.add_vertex(p, self.tol.linear);
        self.v_end[l][i] = Some(v);
        v
    }
    /// The profile vertex turned by the angle (the same vertex for a full turn or a pole).
    fn vertex_a(&mut self, l: usize, i: usize) -> VertexId {
        if self.sweep.full || self.is_pole(l, i) {
            return self.vertex0(l, i);
        }
        if let Some(v) = self.va[l][i] {
            return v;
        }
        let p = self.rot.transform_point3(self.point0(l, i));
        let v = self.body.add_vertex(p, self.tol.linear);
        self.va[l][i] = Some(v);
        v
    }
    /// The circle swept by profile vertex `i` (not a pole), `theta` in `[0, angle]`.
    fn circle(&mut self, l: usize, i: usize) -> EdgeId {
        if let Some(e) = self.circles[l][i] {
            return e;
        }
        let (s, t) = (self.vertex0(l, i), self.vertex_a(l, i));
        let curve = Curve::Circle(self.circle_curve(l, i));
        let e = self.body.add_edge(
            curve,
            Interval::new(0.0, self.sweep.angle),
            s,
            t,
            self.tol.linear,
        );
        self.circles[l][i] = Some(e);
        e
    }
    fn circle_curve(&self, l: usize, i: usize) -> Circle {
        let f = self.lifted.frame;
        let m = self.seg(l, i);
        Circle {
            frame: Frame {
                origin: f.origin + f.z * m.h[0],
                ..f
            },
            radius: m.rho[0],
        }
    }
    /// The meridian edge of segment `j` at `theta = 0`.
    fn meridian0(&mut self, l: usize, j: usize) -> EdgeId {
        if let Some(e) = self.e0[l][j] {
            return e;
        }
        let n = self.next(l, j);
        let (s, t) = (self.vertex0(l, j), self.vertex_end0(l, n));
        let m = self.seg(l, j);
        let (curve, range) = (m.curve.clone(), m.range);
        let e = self.body.add_edge(curve, range, s, t, self.tol.linear);
        self.e0[l][j] = Some(e);
        e
    }
    /// The meridian edge of segment `j` turned by the angle (the seam itself for a full turn,
    /// the same edge for a segment on the axis).
    fn meridian_a(&mut self, l: usize, j: usize) -> EdgeId {
        if self.sweep.full || self.seg(l, j).on_axis {
            return self.meridian0(l, j);
        }
        if let Some(e) = self.ea[l][j] {
            return e;
        }
        let n = self.next(l, j);
        let (s, t) = (self.vertex_a(l, j), self.vertex_a(l, n));
        let m = self.seg(l, j);
        let (curve, range) = (m.curve.transformed(&self.rot), m.range);
        let e = self.body.add_edge(curve, range, s, t, self.tol.linear);
        self.ea[l][j] = Some(e);
        e
    }
    fn curve_of(&self, e: EdgeId) -> Result<Curve> {
        self.body.edges[e.index()].curve.clone().ok_or_else(|| {
            KernelError::Internal("revolve: a planar face uses a degenerate edge".into())
        })
    }
    /// The direction pointing out of the material at the middle of segment `(l, j)`, in the
    /// profile plane.
    fn outward(&self, l: usize, j: usize) -> DVec3 {
        let f = &self.lifted.frame;
        let m = self.seg(l, j);
        let t = m.curve.derivs(m.range.mid()).d1;
        // The meridian plane's (rho, h) orientation has normal x cross z.
        let n = f.x.cross(f.z);
        if self.lifted.loops[l].material_left {
            t.cross(n)
        } else {
            n.cross(t)
        }
    }

    fn plane_face(
        &mut self,
        shell: ShellId,
        l: usize,
        j: usize,
        h: f64,
        name: FaceName,
    ) -> Result<()> {
        let f = self.lifted.frame;
        let z = if self.outward(l, j).dot(f.z) > 0.0 {
            f.z
        } else {
            -f.z
        };
        let plane = Plane {
            frame: Frame {
                origin: f.origin + f.z * h,
                x: f.x,
                y: z.cross(f.x),
                z,
            },
        };
        let face = self
            .body
            .add_face(shell, Surface::Plane(plane), false, name);
        let n = self.next(l, j);
        if self.sweep.full {
            // A disc or an annulus: the circle farther from the axis bounds it outside.
            let mut rims: Vec<(f64, usize)> = [j, n]
                .iter()
                .filter(|&&i| !self.is_pole(l, i))
                .map(|&i| (self.seg(l, i).rho[0], i))
                .collect();
            rims.sort_by(|a, b| b.0.total_cmp(&a.0));
            for (k, &(_, i)) in rims.iter().enumerate() {
                let e = self.circle(l, i);
                let pc = pcurve::on_plane(&plane, &self.curve_of(e)?);
                self.add_loop_oriented(face, vec![(e, false, pc)], k == 0);
            }
        } else {
            let mut uses = Vec::with_capacity(4);
            let e = self.meridian0(l, j);
            uses.push((e, false));
            if !self.is_pole(l, n) {
                uses.push((self.circle(l, n), false));
            }
            uses.push((self.meridian_a(l, j), true));
            if !self.is_pole(l, j) {
                uses.push((self.circle(l, j), true));
            }
            let uses = uses
                .into_iter()
                .map(|(e, r)| Ok((e, r, pcurve::on_plane(&plane, &self.curve_of(e)?))))
                .collect::<Result<Vec<Use>>>()?;
            self.add_loop_oriented(face, uses, true);
        }
        Ok(())
    }

    fn swept_face(
        &mut self,
        shell: ShellId,
        l: usize,
        j: usize,
        s: Swept,
        name: FaceName,
    ) -> Result<()> {
        let m = self.seg(l, j);
        let uv_mid = s.meridian.point(m.range.mid());
        let reversed = s.surface.normal(uv_mid.x, uv_mid.y).dot(self.outward(l, j)) < 0.0;
        let n = self.next(l, j);
        let angle = self.sweep.angle;
        let face = self.body.add_face(shell, s.surface.clone(), reversed, name);
        let start = self.rim(l, j, false);
        let end = self.rim(l, n, true);
        let uses = vec![
            (start, false, s.circle(0)),
            (self.meridian_a(l, j), false, s.meridian_at(angle)),
            (end, true, s.circle(1)),
            (self.meridian0(l, j), true, s.meridian_at(0.0)),
        ];
        self.add_loop_oriented(face, uses, !reversed);
        Ok(())
    }

    /// The edge a swept face has at profile vertex `i` (where its segment ends if `at_end`):
    /// the circle, or at a pole a new degenerate edge of its own (a pole edge is used once).
    fn rim(&mut self, l: usize, i: usize, at_end: bool) -> EdgeId {
        if self.is_pole(l, i) {
            let v = if at_end {
                self.vertex_end0(l, i)
            } else {
                self.vertex0(l, i)
            };
            self.body
                .add_degenerate_edge(v, Interval::new(0.0, self.sweep.angle), self.tol.linear)
        } else {
            self.circle(l, i)
        }
    }

    fn caps(&mut self, shell: ShellId, names: &[FaceName; 2]) -> Result<()> {
        let f = self.lifted.frame;
        // cap_start lies in the profile plane facing against the sweep; cap_end is the profile
        // turned by the angle, facing along it.
        let start = Plane {
            frame: Frame {
                origin: f.origin,
                x: f.x,
                y: f.z,
                z: f.x.cross(f.z),
            },
        };
        let xa = self.rot.transform_vector3(f.x);
        let end = Plane {
            frame: Frame {
                origin: f.origin,
                x: xa,
                y: -f.z,
                z: xa.cross(-f.z),
            },
        };
        for (k, plane) in [start, end].into_iter().enumerate() {
            let face = self
                .body
                .add_face(shell, Surface::Plane(plane), false, names[k].clone());
            for l in 0..self.lifted.loops.len() {
                let mut uses = Vec::new();
                for j in 0..self.lifted.loops[l].segments.len() {
                    let e = if k == 0 {
                        self.meridian0(l, j)
                    } else {
                        self.meridian_a(l, j)
                    };
                    uses.push((e, false, pcurve::on_plane(&plane, &self.curve_of(e)?)));
                }
                self.add_loop_oriented(face, uses, l == 0);
            }
        }
        Ok(())
    }

    /// Adds the loop, reversed if needed so that its signed area in `(u, v)` is positive when
    /// `ccw` and negative otherwise.
    fn add_loop_oriented(&mut self, face: FaceId, mut uses: Vec<Use>, ccw: bool) {
        let mut pts: Vec<DVec2> = Vec::new();
        for (e, rev, pc) in &uses {
            let r = self.body.edges[e.index()].range;
            for k in 0..AREA_SAMPLES {
                let s = k as f64 / AREA_SAMPLES as f64;
                pts.push(pc.point(r.lerp(if *rev { 1.0 - s } else { s })));
            }
        }
        let n = pts.len();
        let area: f64 = (0..n)
            .map(|i| pts[i].perp_dot(pts[(i + 1) % n]))
            .sum::<f64>()
            * 0.5;
        if (area > 0.0) != ccw {
            uses.reverse();
            for u in &mut uses {
                u.1 = !u.1;
            }
        }
        self.body.add_loop(face, uses);
    }
}
