//! Primitive solids. Each face's surface is oriented so that its natural normal points out of
//! the solid (faces are not reversed), and loops follow the conventions in `topo`.

use std::collections::BTreeMap;
use std::f64::consts::TAU;

use glam::{DVec2, DVec3};

use super::pcurve;
use crate::body::Body;
use crate::error::{KernelError, Result};
use crate::geom::{Circle, Curve, Curve2, Cylinder, Interval, Line, Plane, Surface};
use crate::math::Frame;
use crate::name::{FaceName, History};
use crate::Tolerance;

fn positive(what: &'static str, v: f64, tol: &Tolerance) -> Result<()> {
    if !v.is_finite() || v <= tol.linear {
        return Err(KernelError::InvalidParameter {
            what,
            value: format!("{v}"),
        });
    }
    Ok(())
}

/// An axis-aligned box from its minimum corner and its size. Faces are named
/// `feature.xmin`, `feature.xmax`, `feature.ymin`, ... after the side they lie on.
///
/// # Errors
/// `InvalidParameter` when a size is not finite or not larger than the linear tolerance.
pub fn make_box(
    feature: &str,
    corner: DVec3,
    size: DVec3,
    tol: &Tolerance,
) -> Result<(Body, History)> {
    positive("box size x", size.x, tol)?;
    positive("box size y", size.y, tol)?;
    positive("box size z", size.z, tol)?;
    if !corner.is_finite() {
        return Err(KernelError::InvalidParameter {
            what: "box corner",
            value: format!("{corner}"),
        });
    }
    // Corner i has bits (x, y, z) = (i & 1, i & 2, i & 4).
    let p = |i: usize| {
        corner
            + DVec3::new(
                if i & 1 != 0 { size.x } else { 0.0 },
                if i & 2 != 0 { size.y } else { 0.0 },
                if i & 4 != 0 { size.z } else { 0.0 },
            )
    };
    // Each face: role, outward normal, corners counter-clockwise seen from outside.
    let faces: [(&str, DVec3, [usize; 4]); 6] = [
        ("xmin", -DVec3::X, [0, 4, 6, 2]),
        ("xmax", DVec3::X, [1, 3, 7, 5]),
        ("ymin", -DVec3::Y, [0, 1, 5, 4]),
        ("ymax", DVec3::Y, [2, 6, 7, 3]),
        ("zmin", -DVec3::Z, [0, 2, 3, 1]),
        ("zmax", DVec3::Z, [4, 5, 7, 6]),
    ];
    let mut body = Body::new();
    let verts: Vec<_> = (0..8).map(|i| body.add_vertex(p(i), tol.linear)).collect();
    let mut edges = BTreeMap::new();
    let shell = body.topo.add_shell();
    for (role, normal, c) in faces {
        let x = (p(c[1]) - p(c[0])).normalize();
        let frame = Frame {
            origin: p(c[0]),
            x,
            y: normal.cross(x),
            z: normal,
        };
        let plane = Plane { frame };
        let face = body.add_face(
            shell,
            Surface::Plane(plane),
            false,
            FaceName::new(feature, role),
        );
        let mut uses = Vec::with_capacity(4);
        for k in 0..4 {
            let (a, b) = (c[k], c[(k + 1) % 4]);
            let key = (a.min(b), a.max(b));
            let e = *edges.entry(key).or_insert_with(|| {
                let (s, t) = key;
                let line = Line::through(p(s), p(t)).expect("box corners are distinct");
                let len = p(s).distance(p(t));
                body.add_edge(
                    Curve::Line(line),
                    Interval::new(0.0, len),
                    verts[s],
                    verts[t],
                    tol.linear,
                )
            });
            let curve = body.edges[e.index()]
                .curve
                .clone()
                .expect("box edges have curves");
            uses.push((e, a != key.0, pcurve::on_plane(&plane, &curve)));
        }
        body.add_loop(face, uses);
    }
    body.topo.add_solid(vec![shell]);
    body.assign_derived_names();
    let h = History::all_generated(&body);
    Ok((body, h))
}

/// A solid cylinder on `frame` (base centre at the origin, axis `frame.z`) of `radius` and
/// `height`. Faces: `feature.side`, `feature.bottom`, `feature.top`. The seam lies at `u = 0`
/// (the frame's `x` direction).
///
/// # Errors
/// `InvalidParameter` when the radius or height is not finite or not positive.
pub fn make_cylinder(
    feature: &str,
    frame: Frame,
    radius: f64,
    height: f64,
    tol: &Tolerance,
) -> Result<(Body, History)> {
    positive("cylinder radius", radius, tol)?;
    positive("cylinder height", height, tol)?;
    let f = frame;
    let mut body = Body::new();
    let top_frame = Frame {
        origin: f.origin + f.z * height,
        ..f
    };
    let v0 = body.add_vertex(f.origin + f.x * radius, tol.linear);
    let v1 = body.add_vertex(top_frame.origin + f.x * radius, tol.linear);
    let full = Interval::new(0.0, TAU);
    let bottom_c = Circle { frame: f, radius };
    let top_c = Circle {
        frame: top_frame,
        radius,
    };
    let e_bot = body.add_edge(Curve::Circle(bottom_c), full, v0, v0, tol.linear);
    let e_top = body.add_edge(Curve::Circle(top_c), full, v1, v1, tol.linear);
    let seam = Line {
        origin: f.origin + f.x * radius,
        dir: f.z,
    };
    let e_seam = body.add_edge(
        Curve::Line(seam),
        Interval::new(0.0, height),
        v0,
        v1,
        tol.linear,
    );

    let shell = body.topo.add_shell();
    let cyl = Surface::Cylinder(Cylinder { frame: f, radius });
    let side = body.add_face(shell, cyl, false, FaceName::new(feature, "side"));
    body.add_loop(
        side,
        vec![
            (e_bot, false, Curve2::line(DVec2::ZERO, DVec2::X)),
            (e_seam, false, Curve2::line(DVec2::new(TAU, 0.0), DVec2::Y)),
            (e_top, true, Curve2::line(DVec2::new(0.0, height), DVec2::X)),
            (e_seam, true, Curve2::line(DVec2::ZERO, DVec2::Y)),
        ],
    );
    let bot_plane = Plane {
        frame: Frame {
            origin: f.origin,
            x: f.x,
            y: -f.y,
            z: -f.z,
        },
    };
    let bottom = body.add_face(
        shell,
        Surface::Plane(bot_plane),
        false,
        FaceName::new(feature, "bottom"),
    );
    body.add_loop(
        bottom,
        vec![(
            e_bot,
            true,
            pcurve::on_plane(&bot_plane, &Curve::Circle(bottom_c)),
        )],
    );
    let top_plane = Plane { frame: top_frame };
    let top = body.add_face(
        shell,
        Surface::Plane(top_plane),
        false,
        FaceName::new(feature, "top"),
    );
    body.add_loop(
        top,
        vec![(
            e_top,
            false,
            pcurve::on_plane(&top_plane, &Curve::Circle(top_c)),
        )],
    );
    body.topo.add_solid(vec![shell]);
    body.assign_derived_names();
    let h = History::all_generated(&body);
    Ok((body, h))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_counts_and_names() {
        let (b, _) = make_box(
            "box1",
            DVec3::ZERO,
            DVec3::new(1.0, 2.0, 3.0),
            &Tolerance::default(),
        )
        .unwrap();
        assert_eq!(
            (b.face_count(), b.edge_count(), b.vertex_count()),
            (6, 12, 8)
        );
        // Every edge is used twice with opposite senses.
        for e in b.topo.edge_ids() {
            let cs = &b.topo.edge(e).coedges;
            assert_eq!(cs.len(), 2);
            assert_ne!(b.topo.coedge(cs[0]).reversed, b.topo.coedge(cs[1]).reversed);
        }
        let names: std::collections::BTreeSet<String> =
            b.names.edges.iter().map(|n| n.to_string()).collect();
        assert_eq!(names.len(), 12);
        assert!(names.contains("edge[box1.xmin|box1.ymin]"));
    }

    #[test]
    fn box_rejects_bad_size() {
        let t = Tolerance::default();
        assert!(make_box("b", DVec3::ZERO, DVec3::new(0.0, 1.0, 1.0), &t).is_err());
        assert!(make_box("b", DVec3::ZERO, DVec3::new(f64::NAN, 1.0, 1.0), &t).is_err());
    }

    #[test]
    fn cylinder_pcurves_match_edges() {
        let (b, _) = make_cylinder("cyl", Frame::WORLD, 2.0, 5.0, &Tolerance::default()).unwrap();
        for c in b.topo.coedge_ids() {
            let ce = b.topo.coedge(c);
            let eg = b.edge_geom(ce.edge);
            let s = b.surface(b.topo.coedge_face(c));
            for k in 0..=8 {
                let t = eg.range.lerp(k as f64 / 8.0);
                let p3 = b.edge_point(ce.edge, t);
                let p2 = s.point_uv(b.pcurve(c).point(t));
                assert!(p3.distance(p2) < 1e-12, "coedge {c:?} at {t}: {p3} vs {p2}");
            }
        }
    }
}
