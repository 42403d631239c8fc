//! Rigid motions and mirrors: names kept, validity kept, mass properties transformed exactly,
//! mirror twice is the original.

mod extrude_support;

use std::f64::consts::PI;

use extrude_support::*;
use glam::{DAffine3, DQuat, DVec3};
use kernel::geom::{Line, Plane};
use kernel::math::Frame;
use kernel::ops::transform::mirror_map;
use kernel::ops::{
    extrude, make_box, make_cylinder, mirror, rotate, transformed, translate, Extent, ProfileLoop,
};
use kernel::{Body, KernelError};

/// The plate of the extrude tests: a slot and two holes (reversed cylinders), with an ellipse
/// hole (an Extrusion surface) and a B-spline arch on top, so every surface kind of extrude
/// goes through the transform.
fn part() -> (Body, f64) {
    let outer = ProfileLoop {
        segments: vec![
            line("sk.l1", (0.0, 0.0), (60.0, 0.0)),
            line("sk.l2", (60.0, 0.0), (60.0, 40.0)),
            bezier2("sk.b1", (60.0, 40.0), (30.0, 60.0), (0.0, 40.0)),
            line("sk.l4", (0.0, 40.0), (0.0, 0.0)),
        ],
    };
    let ellipse = ProfileLoop {
        segments: vec![kernel::ops::ProfileSegment {
            source: "sk.e1".into(),
            curve: kernel::geom::Curve2::Ellipse {
                center: glam::DVec2::new(50.0, 30.0),
                x: glam::DVec2::new(0.6, 0.8),
                y: glam::DVec2::new(-0.8, 0.6),
                major: 4.0,
                minor: 2.0,
            },
            range: kernel::geom::Interval::new(0.0, 2.0 * PI),
        }],
    };
    let p = profile(
        outer,
        vec![
            circle("sk.c1", (10.0, 10.0), 3.0),
            circle("sk.c2", (10.0, 30.0), 3.0),
            slot_loop("sk.s", (25.0, 20.0), 15.0, 4.0),
            ellipse,
        ],
    );
    let area = 60.0 * 40.0 + 2.0 / 3.0 * 60.0 * 10.0
        - 2.0 * PI * 9.0
        - (2.0 * 4.0 * 15.0 + PI * 16.0)
        - PI * 8.0;
    let (b, _) = extrude("pad1", &p, Extent::Distance(5.0), &tol()).unwrap();
    (b, area * 5.0)
}

#[test]
fn rotation_keeps_names_validity_and_mass() {
    let (b, vol) = part();
    assert_valid(&b, 4);
    let axis = Line {
        origin: DVec3::new(1.0, -2.0, 3.0),
        dir: DVec3::new(1.0, 2.0, 2.0) / 3.0,
    };
    let angle = 0.7;
    let r = rotate(&b, &axis, angle, &tol()).unwrap();
    assert_valid(&r, 4);
    assert_eq!(b.names, r.names);
    let (mb, mr) = (props(&b), props(&r));
    assert_rel(mb.volume, vol, 1e-9, "volume before");
    assert_rel(mr.volume, vol, 1e-9, "volume after rotation");
    assert_rel(mr.area, mb.area, 1e-9, "area");
    // The centroid moves exactly like a point.
    let q = DQuat::from_axis_angle(axis.dir, angle);
    let want = axis.origin + q * (mb.centroid - axis.origin);
    assert_point(mr.centroid, want, 1e-9 * 60.0, "centroid");
    for v in b.topo.vertex_ids() {
        assert_point(
            r.point(v),
            axis.origin + q * (b.point(v) - axis.origin),
            1e-12,
            "vertex",
        );
    }
}

#[test]
fn mirror_keeps_names_and_validity_and_flips_the_centroid() {
    let (b, vol) = part();
    let plane = Plane {
        frame: Frame::from_z(DVec3::new(2.0, 1.0, -1.0), DVec3::new(1.0, -0.5, 0.25)).unwrap(),
    };
    let m = mirror(&b, &plane, &tol()).unwrap();
    assert_valid(&m, 4);
    assert_eq!(b.names, m.names);
    let mm = props(&m);
    assert_rel(
        mm.volume,
        vol,
        1e-9,
        "mirrored volume (positive: outward normals kept)",
    );
    assert_point(
        mm.centroid,
        mirror_map(&plane).transform_point3(props(&b).centroid),
        1e-9 * 60.0,
        "centroid",
    );
}

#[test]
fn mirrored_primitives_pass_checks() {
    let t = tol();
    let plane = Plane {
        frame: Frame::from_z(DVec3::ZERO, DVec3::X).unwrap(),
    };
    let (bx, _) = make_box(
        "box1",
        DVec3::new(1.0, 2.0, 3.0),
        DVec3::new(4.0, 5.0, 6.0),
        &t,
    )
    .unwrap();
    let mb = mirror(&bx, &plane, &t).unwrap();
    assert_valid(&mb, 0);
    assert_rel(props(&mb).volume, 120.0, 1e-9, "box volume");
    assert_point(
        props(&mb).centroid,
        DVec3::new(-3.0, 4.5, 6.0),
        1e-9,
        "box centroid",
    );
    let (cy, _) = make_cylinder("cyl1", Frame::WORLD, 2.0, 5.0, &t).unwrap();
    let mc = mirror(&cy, &plane, &t).unwrap();
    assert_valid(&mc, 0);
    assert_rel(props(&mc).volume, PI * 4.0 * 5.0, 1e-9, "cylinder volume");
}

#[test]
fn mirror_twice_is_the_original() {
    let (b, _) = part();
    let plane = Plane {
        frame: Frame::from_z(DVec3::new(0.0, 3.0, 1.0), DVec3::new(0.2, 1.0, -0.3)).unwrap(),
    };
    let back = mirror(&mirror(&b, &plane, &tol()).unwrap(), &plane, &tol()).unwrap();
    assert_valid(&back, 4);
    // Same topology and senses, same names.
    assert_eq!(back.topo, b.topo);
    assert_eq!(back.names, b.names);
    // Same geometry: vertices, edge curves and every face's surface over its pcurves.
    for v in b.topo.vertex_ids() {
        assert_point(back.point(v), b.point(v), 1e-12, "vertex");
    }
    for e in b.topo.edge_ids() {
        let r = b.edge_geom(e).range;
        assert_eq!(r, back.edge_geom(e).range);
        for k in 0..=8 {
            let t = r.lerp(k as f64 / 8.0);
            assert_point(
                back.edge_point(e, t),
                b.edge_point(e, t),
                1e-12,
                "edge point",
            );
        }
    }
    for c in b.topo.coedge_ids() {
        let f = b.topo.coedge_face(c);
        let r = b.edge_geom(b.topo.coedge(c).edge).range;
        for k in 0..=8 {
            let t = r.lerp(k as f64 / 8.0);
            let (p0, p1) = (b.pcurve(c).point(t), back.pcurve(c).point(t));
            assert_point(
                back.surface(f).point_uv(p1),
                b.surface(f).point_uv(p0),
                1e-11,
                "surface over pcurve",
            );
            // Normals agree too (senses restored).
            let n0 =
                b.surface(f).normal(p0.x, p0.y) * if b.topo.face(f).reversed { -1.0 } else { 1.0 };
            let n1 = back.surface(f).normal(p1.x, p1.y)
                * if back.topo.face(f).reversed {
                    -1.0
                } else {
                    1.0
                };
            assert_point(n1, n0, 1e-9, "face normal");
        }
    }
}

#[test]
fn translation_moves_the_centroid() {
    let (b, _) = part();
    let d = DVec3::new(-7.0, 3.5, 100.0);
    let t = translate(&b, d, &tol()).unwrap();
    assert_valid(&t, 4);
    assert_point(
        props(&t).centroid,
        props(&b).centroid + d,
        1e-9 * 100.0,
        "centroid",
    );
}

#[test]
fn scaling_and_shear_are_rejected() {
    let (b, _) = part();
    let shear =
        DAffine3::from_cols_array(&[1.0, 0.0, 0.0, 1e-6, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]);
    for t in [
        DAffine3::from_scale(DVec3::new(1.0, 1.0, 1.0 + 1e-6)),
        shear,
    ] {
        assert!(matches!(
            transformed(&b, &t, &tol()),
            Err(KernelError::InvalidParameter { .. })
        ));
    }
    // A rotation built in floating point is accepted.
    assert!(transformed(&b, &DAffine3::from_rotation_z(1.234), &tol()).is_ok());
}

mod laws {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig { cases: 32, ..ProptestConfig::default() })]

        /// Random rigid motions and mirrors: valid, names kept, volume kept, the centroid moves
        /// like a point.
        #[test]
        fn random_motions(ax in (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64), angle in -6.3..6.3f64,
                          t in (-100.0..100.0f64, -100.0..100.0f64, -100.0..100.0f64), mirrored in any::<bool>()) {
            let axis = DVec3::new(ax.0, ax.1, ax.2);
            prop_assume!(axis.length() > 0.1);
            let (b, vol) = part();
            let mut m = DAffine3::from_translation(DVec3::new(t.0, t.1, t.2)) * DAffine3::from_axis_angle(axis.normalize(), angle);
            if mirrored {
                m *= mirror_map(&Plane { frame: Frame::from_z(DVec3::new(1.0, 2.0, 3.0), axis).unwrap() });
            }
            let moved = transformed(&b, &m, &tol()).unwrap();
            assert_valid(&moved, 4);
            prop_assert_eq!(&moved.names, &b.names);
            let (p0, p1) = (props(&b), props(&moved));
            assert_rel(p1.volume, vol, 1e-9, "volume");
            assert_point(p1.centroid, m.transform_point3(p0.centroid), 1e-9 * 200.0, "centroid");
        }
    }
}

#[test]
fn revolved_primitives_survive_mirror_and_rotation() {
    // Poles (degenerate edges), cone apexes and torus double seams through the uv maps.
    use kernel::ops::{make_cone, make_sphere, make_torus};
    let t = tol();
    let f = Frame::from_z_x(
        DVec3::new(1.0, 2.0, -1.0),
        DVec3::new(0.3, 0.4, 1.0),
        DVec3::X,
    )
    .unwrap();
    let bodies = [
        (
            make_sphere("sph", f, 3.0, &t).unwrap().0,
            4.0 / 3.0 * PI * 27.0,
        ),
        (
            make_cone("cone", f, 2.0, 0.0, 5.0, &t).unwrap().0,
            PI * 4.0 * 5.0 / 3.0,
        ),
        (
            make_cone("frustum", f, 2.0, 1.0, 5.0, &t).unwrap().0,
            PI * 5.0 / 3.0 * (4.0 + 2.0 + 1.0),
        ),
        (
            make_torus("tor", f, 5.0, 1.5, &t).unwrap().0,
            2.0 * PI * PI * 5.0 * 1.5 * 1.5,
        ),
    ];
    let plane = Plane {
        frame: Frame::from_z(DVec3::new(0.0, 1.0, 0.0), DVec3::new(1.0, -2.0, 0.5)).unwrap(),
    };
    let axis = Line {
        origin: DVec3::new(-1.0, 0.0, 2.0),
        dir: DVec3::new(0.0, 0.6, 0.8),
    };
    for (b, vol) in bodies {
        let g = if b.names.faces.iter().any(|n| n.feature == "tor") {
            1
        } else {
            0
        };
        // The primitive itself first, so a failure here is not blamed on the transform.
        assert_valid(&b, g);
        for moved in [
            mirror(&b, &plane, &t).unwrap(),
            rotate(&b, &axis, 2.1, &t).unwrap(),
        ] {
            assert_valid(&moved, g);
            assert_eq!(moved.names, b.names);
            let (p0, p1) = (props(&b), props(&moved));
            assert_rel(p1.volume, vol, 1e-9, "volume");
            assert_rel(p1.area, p0.area, 1e-9, "area");
        }
    }
}
