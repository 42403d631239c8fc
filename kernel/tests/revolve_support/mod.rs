//! Shared helpers of the revolve and round-primitive tests: profiles from points in the
//! meridian plane, the topology assertions every built solid must pass, and Pappus/Guldinus
//! closed forms computed from the profile alone (independent of the kernel).
#![allow(dead_code)]

use std::collections::BTreeSet;
use std::f64::consts::TAU;

use glam::{DVec2, DVec3};
use kernel::geom::{Curve2, Interval};
use kernel::math::Frame;
use kernel::ops::{Axis, Profile, ProfileLoop, ProfileSegment};
use kernel::props::{mass_properties, MassProps, PropsOptions};
use kernel::{Body, Tolerance};

/// Pcurve-vs-edge and loop-closure agreement demanded (mm).
pub const MAP_EPS: f64 = 1e-9;
/// Relative agreement demanded of volume and area against closed forms.
pub const REL: f64 = 1e-9;

pub fn tol() -> Tolerance {
    Tolerance::default()
}

/// The meridian half-plane of a revolve: points `(rho, h)` are `g.origin + rho g.x + h g.z`,
/// the axis is `g.z`, the sweep turns from `g.x` towards `g.y`. The profile plane is a frame
/// rotated by `beta` inside that half-plane and shifted, so its 2D coordinates are not
/// `(rho, h)` themselves.
#[derive(Clone, Copy, Debug)]
pub struct Meridian {
    pub g: Frame,
    pub plane: Frame,
}

impl Meridian {
    pub fn new(g: Frame, beta: f64, shift: DVec2) -> Meridian {
        let (s, c) = beta.sin_cos();
        let x = c * g.x + s * g.z;
        let y = -s * g.x + c * g.z;
        let origin = g.origin + shift.x * g.x + shift.y * g.z;
        Meridian {
            g,
            plane: Frame {
                origin,
                x,
                y,
                z: x.cross(y),
            },
        }
    }
    pub fn world() -> Meridian {
        Meridian::new(
            Frame {
                origin: DVec3::ZERO,
                x: DVec3::X,
                y: DVec3::Y,
                z: DVec3::Z,
            },
            0.0,
            DVec2::ZERO,
        )
    }
    /// A tilted meridian plane (general position) used by most tests.
    pub fn tilted() -> Meridian {
        let g = Frame::from_z_x(
            DVec3::new(3.0, -1.0, 2.0),
            DVec3::new(0.3, -0.5, 1.0),
            DVec3::new(1.0, 0.2, 0.1),
        )
        .unwrap();
        Meridian::new(g, 0.7, DVec2::new(-4.0, 1.5))
    }
    /// The same meridian half-plane with the profile plane's axes swapped, so its normal (and
    /// with it the orientation of every profile loop seen in `(rho, h)`) is reversed.
    pub fn flipped(&self) -> Meridian {
        let p = self.plane;
        Meridian {
            g: self.g,
            plane: Frame {
                origin: p.origin,
                x: p.y,
                y: p.x,
                z: -p.z,
            },
        }
    }
    /// 2D profile coordinates of the meridian point `(rho, h)`.
    pub fn uv(&self, rho: f64, h: f64) -> DVec2 {
        let p = self.g.origin + rho * self.g.x + h * self.g.z;
        let l = self.plane.to_local(p);
        DVec2::new(l.x, l.y)
    }
    /// A 2D direction in profile coordinates from a meridian direction.
    pub fn dir(&self, drho: f64, dh: f64) -> DVec2 {
        let d = drho * self.g.x + dh * self.g.z;
        DVec2::new(d.dot(self.plane.x), d.dot(self.plane.y))
    }
    /// The revolve axis, given through a point away from the frame origin and a non-unit
    /// direction.
    pub fn axis(&self) -> Axis {
        Axis {
            origin: self.g.origin + 7.5 * self.g.z,
            dir: 2.5 * self.g.z,
        }
    }
    pub fn world_point(&self, local: DVec3) -> DVec3 {
        self.g.to_world(local.x, local.y, local.z)
    }
    /// A line segment between meridian points, with a non-unit parametrisation over [0, 1].
    pub fn line(&self, source: &str, a: (f64, f64), b: (f64, f64)) -> ProfileSegment {
        let pa = self.uv(a.0, a.1);
        let pb = self.uv(b.0, b.1);
        ProfileSegment {
            source: source.into(),
            curve: Curve2::line(pa, pb - pa),
            range: Interval::new(0.0, 1.0),
        }
    }
    /// A circular arc of centre `c` and radius `r` from angle `t0` to `t1` measured in the
    /// meridian plane from the `rho` direction towards `h` (counter-clockwise when t1 > t0,
    /// clockwise otherwise).
    pub fn arc(&self, source: &str, c: (f64, f64), r: f64, t0: f64, t1: f64) -> ProfileSegment {
        let x = self.dir(1.0, 0.0);
        let ccw = self.dir(0.0, 1.0);
        let (y, lo, hi) = if t1 > t0 {
            (ccw, t0, t1)
        } else {
            (-ccw, -t0, -t1)
        };
        ProfileSegment {
            source: source.into(),
            curve: Curve2::Circle {
                center: self.uv(c.0, c.1),
                x,
                y,
                radius: r,
            },
            range: Interval::new(lo, hi),
        }
    }
    /// A closed polygon of lines through meridian points, sources `{prefix}{i}`.
    pub fn polygon(&self, prefix: &str, pts: &[(f64, f64)]) -> ProfileLoop {
        let n = pts.len();
        ProfileLoop {
            segments: (0..n)
                .map(|i| self.line(&format!("{prefix}{}", i + 1), pts[i], pts[(i + 1) % n]))
                .collect(),
        }
    }
    pub fn profile(&self, outer: ProfileLoop, holes: Vec<ProfileLoop>) -> Profile {
        Profile {
            id: "sk1".into(),
            plane: self.plane,
            outer,
            holes,
        }
    }
}

/// Exact area integrals of a polygon in `(rho, h)`: `[A, ∫rho, ∫h, ∫rho², ∫rho h]` (signed by
/// orientation; standard vertex formulas).
pub fn polygon_moments(pts: &[(f64, f64)]) -> [f64; 5] {
    let n = pts.len();
    let mut m = [0.0; 5];
    for i in 0..n {
        let (x0, y0) = pts[i];
        let (x1, y1) = pts[(i + 1) % n];
        let c = x0 * y1 - x1 * y0;
        m[0] += c / 2.0;
        m[1] += c * (x0 + x1) / 6.0;
        m[2] += c * (y0 + y1) / 6.0;
        m[3] += c * (x0 * x0 + x0 * x1 + x1 * x1) / 12.0;
        m[4] += c * (x0 * y1 + 2.0 * x0 * y0 + 2.0 * x1 * y1 + x1 * y0) / 24.0;
    }
    m
}

/// Volume and centroid (in the meridian frame `g`) of a region with area moments `m` (see
/// [`polygon_moments`], positive orientation) revolved by `a` radians (Pappus).
pub fn revolved_volume_centroid(m: [f64; 5], a: f64) -> (f64, DVec3) {
    let v = m[1] * a;
    let c = if (a - TAU).abs() < 1e-15 {
        DVec3::new(0.0, 0.0, m[4] * a / v)
    } else {
        DVec3::new(m[3] * a.sin() / v, m[3] * (1.0 - a.cos()) / v, m[4] * a / v)
    };
    (v, c)
}

/// Lateral area swept by the polygon's edges (Guldinus: length x centroid radius x angle).
pub fn polygon_swept_area(pts: &[(f64, f64)], a: f64) -> f64 {
    let n = pts.len();
    (0..n)
        .map(|i| {
            let (x0, y0) = pts[i];
            let (x1, y1) = pts[(i + 1) % n];
            (x1 - x0).hypot(y1 - y0) * 0.5 * (x0 + x1) * a
        })
        .sum()
}

pub fn rel_close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs().max(1e-300)
}

pub fn mass(body: &Body) -> MassProps {
    mass_properties(body, &PropsOptions::default()).expect("mass properties")
}

/// Asserts volume, area (relative `REL`) and centroid (`REL` of `size`) against closed forms.
pub fn assert_mass(body: &Body, volume: f64, area: f64, centroid: DVec3, size: f64) {
    let m = mass(body);
    assert!(
        rel_close(m.volume, volume, REL),
        "volume {} vs exact {} (rel {:e})",
        m.volume,
        volume,
        (m.volume - volume) / volume
    );
    assert!(
        rel_close(m.area, area, REL),
        "area {} vs exact {} (rel {:e})",
        m.area,
        area,
        (m.area - area) / area
    );
    let d = m.centroid.distance(centroid);
    assert!(
        d <= REL * size,
        "centroid {} vs exact {} (distance {d:e})",
        m.centroid,
        centroid
    );
}

/// Everything a built solid must satisfy: `kernel::check` passes, and independently here:
/// every pcurve maps onto its edge (degenerate edges onto their pole) at sampled parameters,
/// loops close in 3D and in `(u, v)`, non-degenerate edges are used twice with opposite
/// senses, pole edges once, seams' two pcurves lie one period apart, and every entity has a
/// unique name.
pub fn assert_valid(body: &Body) {
    let report = kernel::check::check(body, &tol());
    assert!(report.is_valid(), "kernel::check failed:\n{report}");
    let t = &body.topo;
    for c in t.coedge_ids() {
        let ce = t.coedge(c);
        let eg = body.edge_geom(ce.edge);
        let s = body.surface(t.coedge_face(c));
        for k in 0..=16 {
            let x = eg.range.lerp(k as f64 / 16.0);
            let p3 = body.edge_point(ce.edge, x);
            let p2 = s.point_uv(body.pcurve(c).point(x));
            assert!(
                p3.distance(p2) < MAP_EPS,
                "coedge {c:?} ({}) at t={x}: edge {p3} vs pcurve {p2}",
                body.names.edges[ce.edge.index()]
            );
        }
    }
    for l in t.loop_ids() {
        let cs = &t.lp(l).coedges;
        for i in 0..cs.len() {
            let (a, b) = (cs[i], cs[(i + 1) % cs.len()]);
            assert_eq!(
                t.coedge_end(a),
                t.coedge_start(b),
                "loop {l:?} not closed in 3D"
            );
            let end_uv = |c| {
                let ce = t.coedge(c);
                let r = body.edge_geom(ce.edge).range;
                body.pcurve(c).point(if ce.reversed { r.lo } else { r.hi })
            };
            let start_uv = |c| {
                let ce = t.coedge(c);
                let r = body.edge_geom(ce.edge).range;
                body.pcurve(c).point(if ce.reversed { r.hi } else { r.lo })
            };
            assert!(
                end_uv(a).distance(start_uv(b)) < MAP_EPS,
                "loop {l:?} not closed in (u, v): {} vs {}",
                end_uv(a),
                start_uv(b)
            );
        }
    }
    for e in t.edge_ids() {
        let et = t.edge(e);
        if et.degenerate {
            assert_eq!(
                et.coedges.len(),
                1,
                "pole edge {e:?} used {} times",
                et.coedges.len()
            );
            continue;
        }
        assert_eq!(
            et.coedges.len(),
            2,
            "edge {e:?} used {} times",
            et.coedges.len()
        );
        let (a, b) = (et.coedges[0], et.coedges[1]);
        assert_ne!(
            t.coedge(a).reversed,
            t.coedge(b).reversed,
            "edge {e:?} used twice in the same sense"
        );
        if t.coedge_face(a) == t.coedge_face(b) {
            // A seam: the two pcurves differ by one period in u or v everywhere.
            let r = body.edge_geom(e).range;
            let d0 = body.pcurve(a).point(r.lo) - body.pcurve(b).point(r.lo);
            let d1 = body.pcurve(a).point(r.hi) - body.pcurve(b).point(r.hi);
            assert!(d0.distance(d1) < MAP_EPS, "seam {e:?} pcurves not parallel");
            let period = (d0.x.abs() - TAU).abs() < MAP_EPS && d0.y.abs() < MAP_EPS
                || (d0.y.abs() - TAU).abs() < MAP_EPS && d0.x.abs() < MAP_EPS;
            assert!(period, "seam {e:?} pcurves {d0} apart, not one period");
        }
    }
    let faces: BTreeSet<String> = body.names.faces.iter().map(|n| n.to_string()).collect();
    let edges: BTreeSet<String> = body.names.edges.iter().map(|n| n.to_string()).collect();
    let verts: BTreeSet<String> = body.names.vertices.iter().map(|n| n.to_string()).collect();
    assert_eq!(
        faces.len(),
        body.face_count(),
        "face names not unique: {faces:?}"
    );
    assert_eq!(
        edges.len(),
        body.edge_count(),
        "edge names not unique: {edges:?}"
    );
    assert_eq!(
        verts.len(),
        body.vertex_count(),
        "vertex names not unique: {verts:?}"
    );
}

pub fn counts(body: &Body) -> (usize, usize, usize) {
    (body.face_count(), body.edge_count(), body.vertex_count())
}

/// Surface kind names of the faces, sorted.
pub fn kinds(body: &Body) -> Vec<&'static str> {
    let mut k: Vec<_> = body
        .topo
        .face_ids()
        .map(|f| body.surface(f).kind_name())
        .collect();
    k.sort();
    k
}

pub fn face_names(body: &Body) -> BTreeSet<String> {
    body.names.faces.iter().map(|n| n.to_string()).collect()
}

pub fn all_names(body: &Body) -> BTreeSet<String> {
    let mut s = face_names(body);
    s.extend(body.names.edges.iter().map(|n| n.to_string()));
    s.extend(body.names.vertices.iter().map(|n| n.to_string()));
    s
}
