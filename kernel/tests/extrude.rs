//! Extrusions: counts, validity, exact volumes against closed forms, names and stable names,
//! and the errors of bad profiles.

mod extrude_support;

use std::f64::consts::PI;

use extrude_support::*;
use glam::DVec3;
use kernel::geom::Surface;
use kernel::name::{EntityName, Evolution};
use kernel::ops::profile_check::{check as check_profile, ProfileDefect};
use kernel::ops::{extrude, extrude_along, Extent, ProfileLoop};
use kernel::KernelError;

fn face<'a>(b: &'a kernel::Body, name: &str) -> (kernel::topo::FaceId, &'a Surface) {
    let f = b
        .topo
        .face_ids()
        .find(|&f| b.face_name(f).to_string() == name)
        .unwrap_or_else(|| {
            panic!(
                "no face {name}; faces: {:?}",
                b.names
                    .faces
                    .iter()
                    .map(|n| n.to_string())
                    .collect::<Vec<_>>()
            )
        });
    (f, b.surface(f))
}

#[test]
fn rectangle_box_counts_names_volume() {
    let (w, h, d) = (20.0, 10.0, 5.0);
    let p = profile(rect_loop("sk", 0.0, 0.0, w, h), vec![]);
    let (b, hist) = extrude("pad1", &p, Extent::Distance(d), &tol()).unwrap();
    assert_eq!(
        (b.face_count(), b.edge_count(), b.vertex_count()),
        (6, 12, 8)
    );
    assert_valid(&b, 0);
    let (faces, edges, _) = name_set(&b);
    assert_eq!(
        faces,
        [
            "pad1.cap_end",
            "pad1.cap_start",
            "pad1.side(sk.l1)",
            "pad1.side(sk.l2)",
            "pad1.side(sk.l3)",
            "pad1.side(sk.l4)"
        ]
    );
    assert!(edges.contains(&"edge[pad1.cap_start|pad1.side(sk.l1)]".to_string()));
    assert!(edges.contains(&"edge[pad1.side(sk.l1)|pad1.side(sk.l2)]".to_string()));
    // cap_start lies on the sketch plane, cap_end at z = d; all side planes face outwards.
    let (_, s) = face(&b, "pad1.cap_start");
    assert!(matches!(s, Surface::Plane(pl) if pl.frame.origin.z == 0.0 && pl.frame.z == -DVec3::Z));
    let (_, s) = face(&b, "pad1.cap_end");
    assert!(
        matches!(s, Surface::Plane(pl) if (pl.frame.origin.z - d).abs() < 1e-15 && pl.frame.z == DVec3::Z)
    );
    let (_, s) = face(&b, "pad1.side(sk.l1)");
    assert!(matches!(s, Surface::Plane(pl) if pl.frame.z.distance(-DVec3::Y) < 1e-15));
    let m = props(&b);
    assert_rel(m.volume, w * h * d, 1e-9, "volume");
    assert_rel(m.area, 2.0 * (w * h + w * d + h * d), 1e-9, "area");
    assert_point(
        m.centroid,
        DVec3::new(w / 2.0, h / 2.0, d / 2.0),
        1e-9 * w,
        "centroid",
    );
    // History: side faces generated from their sketch entity.
    let from_l3 = hist.entries.iter().any(|e| matches!(e,
        Evolution::Generated { from: Some(f), to: EntityName::Face(n) } if f == "sk.l3" && n.to_string() == "pad1.side(sk.l3)"));
    assert!(from_l3);
}

#[test]
fn clockwise_input_is_normalised_to_the_same_solid() {
    let ccw = profile(rect_loop("sk", 0.0, 0.0, 4.0, 3.0), vec![]);
    let cw = profile(rect_loop("sk", 0.0, 0.0, 4.0, 3.0).reversed(), vec![]);
    let (a, _) = extrude("pad1", &ccw, Extent::Distance(2.0), &tol()).unwrap();
    let (b, _) = extrude("pad1", &cw, Extent::Distance(2.0), &tol()).unwrap();
    assert_valid(&b, 0);
    assert_eq!(name_set(&a).0, name_set(&b).0);
    assert_rel(props(&b).volume, 24.0, 1e-9, "volume");
}

#[test]
fn extents_place_the_caps() {
    let p = profile(rect_loop("sk", 0.0, 0.0, 2.0, 3.0), vec![]);
    let cases = [
        (Extent::Distance(-4.0), -4.0, 0.0, 0.0),
        (Extent::Symmetric(4.0), -2.0, 2.0, -2.0),
        (
            Extent::TwoSided {
                forward: 3.0,
                backward: 1.0,
            },
            -1.0,
            3.0,
            -1.0,
        ),
    ];
    for (ext, zlo, zhi, zstart) in cases {
        let (b, _) = extrude("e", &p, ext, &tol()).unwrap();
        assert_valid(&b, 0);
        let bb = b.bbox();
        assert!(
            (bb.min.z - zlo).abs() < 1e-12 && (bb.max.z - zhi).abs() < 1e-12,
            "{ext:?}: {bb:?}"
        );
        let (_, s) = face(&b, "e.cap_start");
        assert!(
            matches!(s, Surface::Plane(pl) if (pl.frame.origin.z - zstart).abs() < 1e-12),
            "{ext:?}"
        );
        assert_rel(props(&b).volume, 6.0 * (zhi - zlo), 1e-9, "volume");
    }
}

/// A 60 x 40 plate with two round holes and a slot.
fn plate(w: f64, hole_r: f64) -> (kernel::ops::Profile, f64) {
    let (h, sr, sl) = (40.0, 4.0, 15.0);
    let p = profile(
        rect_loop("sk", 0.0, 0.0, w, h),
        vec![
            circle("sk.c1", (10.0, 10.0), hole_r),
            circle("sk.c2", (10.0, 30.0), hole_r),
            slot_loop("sk.s", (25.0, 20.0), sl, sr),
        ],
    );
    let area = w * h - 2.0 * PI * hole_r * hole_r - (2.0 * sr * sl + PI * sr * sr);
    (p, area)
}

#[test]
fn plate_with_holes_and_slot() {
    let (p, area) = plate(60.0, 3.0);
    let t = 8.0;
    let (b, _) = extrude("pad1", &p, Extent::Distance(t), &tol()).unwrap();
    // 4 + 1 + 1 + 4 segments: faces n + 2, edges 3n, vertices 2n.
    assert_eq!(
        (b.face_count(), b.edge_count(), b.vertex_count()),
        (12, 30, 20)
    );
    assert_valid(&b, 3);
    // Holes are reversed cylinders (material outside); the slot's arcs too.
    for n in [
        "pad1.side(sk.c1)",
        "pad1.side(sk.c2)",
        "pad1.side(sk.s.a1)",
        "pad1.side(sk.s.a2)",
    ] {
        let (f, s) = face(&b, n);
        assert!(matches!(s, Surface::Cylinder(_)), "{n}");
        assert!(b.topo.face(f).reversed, "{n} should be reversed");
    }
    let m = props(&b);
    assert_rel(m.volume, area * t, 1e-9, "volume");
}

#[test]
fn slot_outer_is_two_planes_two_cylinders() {
    let (r, len, h) = (3.0, 10.0, 2.5);
    let p = profile(slot_loop("sk", (0.0, 0.0), len, r), vec![]);
    let (b, _) = extrude("pad1", &p, Extent::Distance(h), &tol()).unwrap();
    assert_eq!(
        (b.face_count(), b.edge_count(), b.vertex_count()),
        (6, 12, 8)
    );
    assert_valid(&b, 0);
    for n in ["pad1.side(sk.a1)", "pad1.side(sk.a2)"] {
        let (f, s) = face(&b, n);
        assert!(matches!(s, Surface::Cylinder(c) if (c.radius - r).abs() < 1e-15));
        assert!(!b.topo.face(f).reversed);
    }
    let m = props(&b);
    let area = 2.0 * r * len + PI * r * r;
    assert_rel(m.volume, area * h, 1e-9, "volume");
    assert_rel(
        m.area,
        2.0 * area + (2.0 * len + 2.0 * PI * r) * h,
        1e-9,
        "area",
    );
    assert_point(
        m.centroid,
        DVec3::new(len / 2.0, 0.0, h / 2.0),
        1e-9 * len,
        "centroid",
    );
}

#[test]
fn concave_arc_notch_is_a_reversed_cylinder() {
    // A 10 x 6 rectangle whose top edge has a semicircular notch of radius 2 at x = 5.
    let r = 2.0;
    let lp = ProfileLoop {
        segments: vec![
            line("sk.l1", (0.0, 0.0), (10.0, 0.0)),
            line("sk.l2", (10.0, 0.0), (10.0, 6.0)),
            line("sk.l3", (10.0, 6.0), (7.0, 6.0)),
            arc_cw("sk.a1", (5.0, 6.0), r, 0.0, -PI),
            line("sk.l4", (3.0, 6.0), (0.0, 6.0)),
            line("sk.l5", (0.0, 6.0), (0.0, 0.0)),
        ],
    };
    let (b, _) = extrude("pad1", &profile(lp, vec![]), Extent::Distance(1.5), &tol()).unwrap();
    assert_valid(&b, 0);
    let (f, s) = face(&b, "pad1.side(sk.a1)");
    assert!(matches!(s, Surface::Cylinder(_)) && b.topo.face(f).reversed);
    assert_rel(
        props(&b).volume,
        (60.0 - 0.5 * PI * r * r) * 1.5,
        1e-9,
        "volume",
    );
}

#[test]
fn ellipse_extrudes_to_an_extrusion_surface() {
    let (a, bb, h) = (5.0, 2.0, 3.0);
    let e = kernel::ops::ProfileSegment {
        source: "sk.e1".into(),
        curve: kernel::geom::Curve2::Ellipse {
            center: glam::DVec2::new(1.0, -1.0),
            x: glam::DVec2::X,
            y: glam::DVec2::Y,
            major: a,
            minor: bb,
        },
        range: kernel::geom::Interval::new(0.0, 2.0 * PI),
    };
    let p = profile(ProfileLoop { segments: vec![e] }, vec![]);
    let (b, _) = extrude("pad1", &p, Extent::Symmetric(h), &tol()).unwrap();
    assert_eq!(
        (b.face_count(), b.edge_count(), b.vertex_count()),
        (3, 3, 2)
    );
    assert_valid(&b, 0);
    let (f, s) = face(&b, "pad1.side(sk.e1)");
    assert!(matches!(s, Surface::Extrusion(_)) && !b.topo.face(f).reversed);
    let m = props(&b);
    assert_rel(m.volume, PI * a * bb * h, 1e-9, "volume");
    assert_point(m.centroid, DVec3::new(1.0, -1.0, 0.0), 1e-9 * a, "centroid");
}

#[test]
fn bspline_edges_polynomial_and_rational() {
    // A 10 x 5 rectangle topped by a parabolic arch (Archimedes: 2/3 of chord x height).
    let lp = ProfileLoop {
        segments: vec![
            line("sk.l1", (0.0, 0.0), (10.0, 0.0)),
            line("sk.l2", (10.0, 0.0), (10.0, 5.0)),
            bezier2("sk.b1", (10.0, 5.0), (5.0, 10.0), (0.0, 5.0)),
            line("sk.l3", (0.0, 5.0), (0.0, 0.0)),
        ],
    };
    let (b, _) = extrude("pad1", &profile(lp, vec![]), Extent::Distance(2.0), &tol()).unwrap();
    assert_valid(&b, 0);
    let (_, s) = face(&b, "pad1.side(sk.b1)");
    assert!(matches!(s, Surface::Extrusion(_)));
    assert_rel(
        props(&b).volume,
        (50.0 + 2.0 / 3.0 * 10.0 * 2.5) * 2.0,
        1e-9,
        "parabola volume",
    );

    // A quarter disc bounded by an exact rational arc.
    let r = 4.0;
    let lp = ProfileLoop {
        segments: vec![
            line("sk.l1", (0.0, 0.0), (r, 0.0)),
            quarter_circle_nurbs("sk.q1", r),
            line("sk.l2", (0.0, r), (0.0, 0.0)),
        ],
    };
    let (b, _) = extrude("pad2", &profile(lp, vec![]), Extent::Distance(3.0), &tol()).unwrap();
    assert_valid(&b, 0);
    assert_rel(
        props(&b).volume,
        0.25 * PI * r * r * 3.0,
        1e-9,
        "quarter disc volume",
    );
}

#[test]
fn oblique_extrusion_obeys_cavalieri() {
    // Along a direction 30 degrees off the normal: volume = area * distance * cos.
    let (p, area) = plate(60.0, 3.0);
    let dir = DVec3::new(0.5, 0.0, 3f64.sqrt() / 2.0);
    let dist = 6.0;
    let (b, _) = extrude_along("pad1", &p, dir, Extent::Distance(dist), &tol()).unwrap();
    assert_valid(&b, 3);
    // Circles swept obliquely are elliptic cylinders: Extrusion surfaces.
    let (_, s) = face(&b, "pad1.side(sk.c1)");
    assert!(matches!(s, Surface::Extrusion(_)));
    assert_rel(
        props(&b).volume,
        area * dist * dir.z,
        1e-9,
        "oblique volume",
    );
    // A direction against the normal extrudes to the other side.
    let (b2, _) = extrude_along("pad1", &p, -dir, Extent::Distance(dist), &tol()).unwrap();
    assert_valid(&b2, 3);
    assert!(b2.bbox().max.z.abs() < 1e-12 && (b2.bbox().min.z + dist * dir.z).abs() < 1e-12);
    assert_eq!(name_set(&b).0, name_set(&b2).0);
}

#[test]
fn names_are_stable_when_a_dimension_changes() {
    let (p1, _) = plate(60.0, 3.0);
    let (p2, _) = plate(75.0, 4.5);
    let (a, _) = extrude("pad1", &p1, Extent::Distance(8.0), &tol()).unwrap();
    let (b, _) = extrude("pad1", &p2, Extent::Distance(12.0), &tol()).unwrap();
    assert_valid(&b, 3);
    let (na, nb) = (name_set(&a), name_set(&b));
    assert_eq!(na.0, nb.0, "face names");
    assert_eq!(na.1, nb.1, "edge names");
    assert_eq!(na.2, nb.2, "vertex names");
    // Names are unique within a body.
    let mut e = na.1.clone();
    e.dedup();
    assert_eq!(e.len(), a.edge_count());
}

// ---- bad input ----

fn defect(p: &kernel::ops::Profile) -> ProfileDefect {
    check_profile(p, &tol()).expect_err("profile should be rejected")
}

#[test]
fn open_profile_names_the_gap() {
    let mut lp = rect_loop("sk", 0.0, 0.0, 4.0, 3.0);
    lp.segments[2] = line("sk.l3", (4.0, 3.0), (0.5, 3.0)); // ends 0.5 short of l4's start
    let p = profile(lp, vec![]);
    match defect(&p) {
        ProfileDefect::Open { after, before, gap } => {
            assert_eq!((after.as_str(), before.as_str()), ("sk.l3", "sk.l4"));
            assert!((gap - 0.5).abs() < 1e-12);
        }
        d => panic!("wrong defect {d:?}"),
    }
    let err = extrude("pad1", &p, Extent::Distance(1.0), &tol()).unwrap_err();
    assert!(
        matches!(&err, KernelError::BadProfile { profile, reason } if profile == "sk" && reason.contains("sk.l3") && reason.contains("sk.l4")),
        "{err}"
    );
}

#[test]
fn bow_tie_self_intersection_names_both_segments() {
    let lp = ProfileLoop {
        segments: vec![
            line("sk.l1", (0.0, 0.0), (4.0, 0.0)),
            line("sk.l2", (4.0, 0.0), (0.0, 3.0)),
            line("sk.l3", (0.0, 3.0), (4.0, 3.0)),
            line("sk.l4", (4.0, 3.0), (0.0, 0.0)),
        ],
    };
    match defect(&profile(lp, vec![])) {
        ProfileDefect::SelfIntersection { a, b, at } => {
            assert_eq!((a.as_str(), b.as_str()), ("sk.l2", "sk.l4"));
            assert!(at.distance(glam::DVec2::new(2.0, 1.5)) < 1e-12);
        }
        d => panic!("wrong defect {d:?}"),
    }
}

#[test]
fn curved_self_intersections_are_found() {
    // A hole circle crossing the outer boundary (circle/line, exact).
    let p = profile(
        rect_loop("sk", 0.0, 0.0, 10.0, 10.0),
        vec![circle("sk.c1", (9.0, 5.0), 2.0)],
    );
    assert!(
        matches!(defect(&p), ProfileDefect::SelfIntersection { a, b, .. } if a == "sk.l2" && b == "sk.c1")
    );
    // Two overlapping hole circles (circle/circle, exact).
    let p = profile(
        rect_loop("sk", 0.0, 0.0, 10.0, 10.0),
        vec![
            circle("sk.c1", (4.0, 5.0), 2.0),
            circle("sk.c2", (6.0, 5.0), 2.0),
        ],
    );
    assert!(
        matches!(defect(&p), ProfileDefect::SelfIntersection { a, b, .. } if a == "sk.c1" && b == "sk.c2")
    );
    // A parabolic arch dipping below the floor line (B-spline/line, sampled and refined).
    let lp = ProfileLoop {
        segments: vec![
            line("sk.l1", (0.0, 0.0), (10.0, 0.0)),
            line("sk.l2", (10.0, 0.0), (10.0, 5.0)),
            bezier2("sk.b1", (10.0, 5.0), (5.0, -8.0), (0.0, 5.0)),
            line("sk.l3", (0.0, 5.0), (0.0, 0.0)),
        ],
    };
    match defect(&profile(lp, vec![])) {
        ProfileDefect::SelfIntersection { a, b, at } => {
            assert_eq!((a.as_str(), b.as_str()), ("sk.l1", "sk.b1"));
            assert!(at.y.abs() < 1e-9, "{at}");
        }
        d => panic!("wrong defect {d:?}"),
    }
    // A segment doubling back on its neighbour (collinear overlap).
    let lp = ProfileLoop {
        segments: vec![
            line("sk.l1", (0.0, 0.0), (4.0, 0.0)),
            line("sk.l2", (4.0, 0.0), (2.0, 0.0)),
            line("sk.l3", (2.0, 0.0), (2.0, 3.0)),
            line("sk.l4", (2.0, 3.0), (0.0, 0.0)),
        ],
    };
    assert!(
        matches!(defect(&profile(lp, vec![])), ProfileDefect::SelfIntersection { a, b, .. } if a == "sk.l1" && b == "sk.l2")
    );
}

#[test]
fn tangent_joints_are_not_intersections() {
    // The slot's lines meet its arcs tangentially; two arcs on one circle meet end to end.
    let p = profile(
        slot_loop("sk", (0.0, 0.0), 10.0, 3.0),
        vec![ProfileLoop {
            segments: vec![
                arc_ccw("sk.h1", (5.0, 0.0), 1.0, 0.0, 2.0),
                arc_ccw("sk.h2", (5.0, 0.0), 1.0, 2.0, 2.0 * PI),
            ],
        }],
    );
    let v = check_profile(&p, &tol()).unwrap();
    assert_rel(v.area(), 60.0 + 9.0 * PI - PI, 1e-12, "net area");
    let (b, _) = extrude("pad1", &p, Extent::Distance(1.0), &tol()).unwrap();
    assert_valid(&b, 1);
    assert_rel(props(&b).volume, 60.0 + 8.0 * PI, 1e-9, "volume");
}

#[test]
fn hole_outside_and_nested_holes_are_rejected() {
    let p = profile(
        rect_loop("sk", 0.0, 0.0, 10.0, 10.0),
        vec![
            circle("sk.c1", (5.0, 5.0), 1.0),
            circle("sk.c9", (20.0, 5.0), 1.0),
        ],
    );
    assert_eq!(
        defect(&p),
        ProfileDefect::HoleOutside {
            hole: "sk.c9".into()
        }
    );
    let p = profile(
        rect_loop("sk", 0.0, 0.0, 10.0, 10.0),
        vec![
            circle("sk.c1", (5.0, 5.0), 3.0),
            circle("sk.c2", (5.0, 5.0), 1.0),
        ],
    );
    assert_eq!(
        defect(&p),
        ProfileDefect::NestedHoles {
            outer: "sk.c1".into(),
            inner: "sk.c2".into()
        }
    );
}

#[test]
fn zero_length_segment_and_zero_length_extrude_are_errors() {
    let mut lp = rect_loop("sk", 0.0, 0.0, 4.0, 3.0);
    lp.segments.insert(2, line("sk.l9", (4.0, 3.0), (4.0, 3.0)));
    assert_eq!(
        defect(&profile(lp, vec![])),
        ProfileDefect::ZeroLength {
            source_id: "sk.l9".into()
        }
    );
    let p = profile(rect_loop("sk", 0.0, 0.0, 4.0, 3.0), vec![]);
    for ext in [
        Extent::Distance(0.0),
        Extent::Symmetric(0.0),
        Extent::TwoSided {
            forward: 2.0,
            backward: -2.0,
        },
    ] {
        let err = extrude("pad7", &p, ext, &tol()).unwrap_err();
        assert!(
            matches!(&err, KernelError::InvalidParameter { value, .. } if value.contains("pad7")),
            "{ext:?}: {err}"
        );
    }
    let err = extrude_along("pad7", &p, DVec3::X, Extent::Distance(1.0), &tol()).unwrap_err();
    assert!(matches!(err, KernelError::Degenerate(_)));
}

#[test]
fn extrude_fixtures_match_their_closed_forms() {
    let cat = kernel::fixtures::catalogue().unwrap();
    let genus = [
        ("plate_holes_slot", 3),
        ("ellipse_extruded", 0),
        ("rounded_rect_symmetric", 0),
        ("box_mirrored", 0),
    ];
    for (name, g) in genus {
        let fx = cat
            .iter()
            .find(|f| f.name == name)
            .unwrap_or_else(|| panic!("fixture {name} missing"));
        assert_valid(&fx.body, g);
        let m = props(&fx.body);
        let size = fx.body.bbox().diagonal();
        assert_rel(m.volume, fx.exact.volume, 1e-9, &format!("{name} volume"));
        assert_rel(m.area, fx.exact.area, 1e-9, &format!("{name} area"));
        assert_point(
            m.centroid,
            fx.exact.centroid,
            1e-9 * size,
            &format!("{name} centroid"),
        );
    }
}

#[test]
fn tilted_plane_and_two_arc_hole() {
    // A hole made of two semicircles on a sketch plane that is not the world frame.
    let plane = kernel::math::Frame::from_z_x(
        DVec3::new(3.0, -1.0, 2.0),
        DVec3::new(-0.4, 0.7, 0.5),
        DVec3::Y,
    )
    .unwrap();
    let hole = ProfileLoop {
        segments: vec![
            arc_ccw("sk.h1", (4.0, 3.0), 1.5, 0.0, PI),
            arc_ccw("sk.h2", (4.0, 3.0), 1.5, PI, 2.0 * PI),
        ],
    };
    let mut p = profile(rect_loop("sk", 0.0, 0.0, 8.0, 6.0), vec![hole]);
    p.plane = plane;
    let (b, _) = extrude("pad1", &p, Extent::Distance(2.0), &tol()).unwrap();
    assert_eq!(
        (b.face_count(), b.edge_count(), b.vertex_count()),
        (8, 18, 12)
    );
    assert_valid(&b, 1);
    let m = props(&b);
    assert_rel(m.volume, (48.0 - PI * 2.25) * 2.0, 1e-9, "volume");
    let want = plane.to_world(
        (4.0 * 48.0 - 4.0 * PI * 2.25) / (48.0 - PI * 2.25),
        3.0,
        1.0,
    );
    assert_point(m.centroid, want, 1e-9 * 10.0, "centroid");
}

#[test]
fn spline_and_ellipse_defects() {
    // A cubic B-spline with a loop in it crosses itself.
    let v = glam::DVec2::new;
    let looped = kernel::ops::ProfileSegment {
        source: "sk.b1".into(),
        curve: kernel::geom::Curve2::Nurbs(kernel::geom::nurbs::NurbsCurveG {
            degree: 3,
            knots: vec![0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0],
            ctrl: vec![v(10.0, 5.0), v(-2.0, 12.0), v(12.0, 12.0), v(0.0, 5.0)],
            weights: None,
        }),
        range: kernel::geom::Interval::new(0.0, 1.0),
    };
    let lp = ProfileLoop {
        segments: vec![
            line("sk.l1", (0.0, 0.0), (10.0, 0.0)),
            line("sk.l2", (10.0, 0.0), (10.0, 5.0)),
            looped,
            line("sk.l3", (0.0, 5.0), (0.0, 0.0)),
        ],
    };
    assert!(
        matches!(defect(&profile(lp, vec![])), ProfileDefect::SelfIntersection { a, b, .. } if a == "sk.b1" && b == "sk.b1")
    );
    // An elliptic hole poking through the outer boundary (sampled ellipse/line).
    let e = kernel::ops::ProfileSegment {
        source: "sk.e1".into(),
        curve: kernel::geom::Curve2::Ellipse {
            center: v(5.0, 5.0),
            x: glam::DVec2::X,
            y: glam::DVec2::Y,
            major: 6.0,
            minor: 1.0,
        },
        range: kernel::geom::Interval::new(0.0, 2.0 * PI),
    };
    let p = profile(
        rect_loop("sk", 0.0, 0.0, 10.0, 10.0),
        vec![ProfileLoop { segments: vec![e] }],
    );
    match defect(&p) {
        ProfileDefect::SelfIntersection { a, b, at } => {
            assert_eq!(b, "sk.e1");
            assert!(a == "sk.l2" || a == "sk.l4", "{a}");
            // On x = 0 or x = 10: (x - 5)^2 / 36 + (y - 5)^2 = 1.
            let y = 5.0 + (1.0 - 25.0 / 36.0f64).sqrt();
            assert!(
                (at.y - y).abs() < 1e-7 || (at.y - (10.0 - y)).abs() < 1e-7,
                "{at}"
            );
        }
        d => panic!("wrong defect {d:?}"),
    }
}

#[test]
fn full_circle_outer_is_a_cylinder_with_a_seam() {
    let (r, h) = (2.5, 4.0);
    let p = profile(circle("sk.c1", (1.0, 1.0), r), vec![]);
    let (b, _) = extrude("pad1", &p, Extent::Distance(h), &tol()).unwrap();
    assert_eq!(
        (b.face_count(), b.edge_count(), b.vertex_count()),
        (3, 3, 2)
    );
    assert_valid(&b, 0);
    let (f, s) = face(&b, "pad1.side(sk.c1)");
    assert!(matches!(s, Surface::Cylinder(_)) && !b.topo.face(f).reversed);
    // The seam: one edge used twice by the side loop.
    let lp = b.topo.lp(b.topo.face(f).loops[0]);
    let edges: Vec<_> = lp.coedges.iter().map(|&c| b.topo.coedge(c).edge).collect();
    assert_eq!(edges.len(), 4);
    assert_eq!(edges[1], edges[3]);
    let m = props(&b);
    assert_rel(m.volume, PI * r * r * h, 1e-9, "volume");
    assert_rel(m.area, 2.0 * PI * r * (r + h), 1e-9, "area");
}

#[test]
fn nearly_upright_direction_sweeps_cylinders() {
    // A drift far below the tolerance over the extent counts as along the normal.
    let p = profile(slot_loop("sk", (0.0, 0.0), 10.0, 3.0), vec![]);
    let (b, _) = extrude_along(
        "pad1",
        &p,
        DVec3::new(1e-12, 0.0, 1.0),
        Extent::Distance(5.0),
        &tol(),
    )
    .unwrap();
    assert_valid(&b, 0);
    assert!(matches!(
        face(&b, "pad1.side(sk.a1)").1,
        Surface::Cylinder(_)
    ));
    // A visible tilt gives an elliptic cylinder (Extrusion) with the Cavalieri volume.
    let dir = DVec3::new(1e-3, 0.0, 1.0);
    let (b, _) = extrude_along("pad1", &p, dir, Extent::Distance(5.0), &tol()).unwrap();
    assert_valid(&b, 0);
    assert!(matches!(
        face(&b, "pad1.side(sk.a1)").1,
        Surface::Extrusion(_)
    ));
    assert_rel(
        props(&b).volume,
        (60.0 + 9.0 * PI) * 5.0 * dir.normalize().z,
        1e-9,
        "volume",
    );
}

/// Shoelace area of a segment chain sampled with `n` points per segment, Richardson
/// extrapolated (the polygon error is O(n^-2)): an independent check of curved areas.
fn richardson_area(lp: &ProfileLoop, n: usize) -> f64 {
    let shoelace = |n: usize| {
        let mut pts = Vec::new();
        for s in &lp.segments {
            for i in 0..n {
                pts.push(s.curve.point(s.range.lerp(i as f64 / n as f64)));
            }
        }
        let mut a = 0.0;
        for i in 0..pts.len() {
            let (p, q) = (pts[i], pts[(i + 1) % pts.len()]);
            a += 0.5 * (p.x * q.y - p.y * q.x);
        }
        a
    };
    (4.0 * shoelace(2 * n) - shoelace(n)) / 3.0
}

#[test]
fn closed_bspline_loop() {
    let v = glam::DVec2::new;
    let ctrl = vec![
        v(0.0, 0.0),
        v(4.0, -2.0),
        v(8.0, 0.0),
        v(8.0, 6.0),
        v(0.0, 6.0),
        v(-2.0, 3.0),
        v(0.0, 0.0),
    ];
    let seg = kernel::ops::ProfileSegment {
        source: "sk.b1".into(),
        curve: kernel::geom::Curve2::Nurbs(kernel::geom::nurbs::NurbsCurveG {
            degree: 3,
            knots: vec![0.0, 0.0, 0.0, 0.0, 1.0, 2.0, 3.0, 4.0, 4.0, 4.0, 4.0],
            ctrl,
            weights: None,
        }),
        range: kernel::geom::Interval::new(0.0, 4.0),
    };
    let lp = ProfileLoop {
        segments: vec![seg],
    };
    let area = richardson_area(&lp, 4000);
    let valid = check_profile(&profile(lp.clone(), vec![]), &tol()).unwrap();
    assert_rel(
        valid.area(),
        area,
        1e-9,
        "Green area vs Richardson shoelace",
    );
    let (b, _) = extrude("pad1", &profile(lp, vec![]), Extent::Distance(3.0), &tol()).unwrap();
    assert_eq!(
        (b.face_count(), b.edge_count(), b.vertex_count()),
        (3, 3, 2)
    );
    assert_valid(&b, 0);
    assert_rel(props(&b).volume, area * 3.0, 1e-9, "volume");
}

#[test]
fn touching_loops_are_rejected() {
    // A hole tangent to the outer boundary (touching at one point) is not a valid region.
    let p = profile(
        rect_loop("sk", 0.0, 0.0, 10.0, 10.0),
        vec![circle("sk.c1", (5.0, 8.0), 2.0)],
    );
    match defect(&p) {
        ProfileDefect::SelfIntersection { a, b, at } => {
            assert_eq!((a.as_str(), b.as_str()), ("sk.l3", "sk.c1"));
            assert!(at.distance(glam::DVec2::new(5.0, 10.0)) < 1e-9, "{at}");
        }
        d => panic!("wrong defect {d:?}"),
    }
    // Two holes tangent to each other.
    let p = profile(
        rect_loop("sk", 0.0, 0.0, 10.0, 10.0),
        vec![
            circle("sk.c1", (3.0, 5.0), 2.0),
            circle("sk.c2", (7.0, 5.0), 2.0),
        ],
    );
    assert!(
        matches!(defect(&p), ProfileDefect::SelfIntersection { a, b, at } if a == "sk.c1" && b == "sk.c2" && at.distance(glam::DVec2::new(5.0, 5.0)) < 1e-9)
    );
}

mod laws {
    use super::*;
    use proptest::prelude::*;

    fn frame(o: (f64, f64, f64), theta: f64, phi: f64, spin: f64) -> kernel::math::Frame {
        let z = DVec3::new(
            theta.sin() * phi.cos(),
            theta.sin() * phi.sin(),
            theta.cos(),
        );
        let x = kernel::math::any_perpendicular(z);
        let y = z.cross(x);
        kernel::math::Frame::from_z_x(
            DVec3::new(o.0, o.1, o.2),
            z,
            x * spin.cos() + y * spin.sin(),
        )
        .unwrap()
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

        /// Random plates with k round holes on random planes and extents: valid, exact volume
        /// and centroid, and the same names as a reference plate with the same structure.
        #[test]
        fn random_plates(w in 5.0..100.0f64, h in 5.0..100.0f64, k in 0usize..4, rf in 0.1..0.4f64,
                         o in (-50.0..50.0f64, -50.0..50.0f64, -50.0..50.0f64),
                         theta in 0.0..3.1f64, phi in 0.0..std::f64::consts::TAU, spin in 0.0..std::f64::consts::TAU,
                         kind in 0usize..3, d in 0.5..30.0f64, back in 0.1..10.0f64) {
            let cell = w / k.max(1) as f64;
            let r = rf * cell.min(h);
            let centres: Vec<(f64, f64)> = (0..k).map(|i| ((i as f64 + 0.5) * cell, 0.5 * h)).collect();
            let holes = |r: f64, cs: &[(f64, f64)]| cs.iter().enumerate().map(|(i, &c)| circle(&format!("sk.c{i}"), c, r)).collect::<Vec<_>>();
            let mut p = profile(rect_loop("sk", 0.0, 0.0, w, h), holes(r, &centres));
            let fr = frame(o, theta, phi, spin);
            p.plane = fr;
            let (ext, lo, hi) = match kind {
                0 => (Extent::Distance(-d), -d, 0.0),
                1 => (Extent::Symmetric(d), -0.5 * d, 0.5 * d),
                _ => (Extent::TwoSided { forward: d, backward: back }, -back, d),
            };
            let (b, _) = extrude("pad1", &p, ext, &tol()).unwrap();
            assert_valid(&b, k as i64);
            let a_hole = PI * r * r;
            let area = w * h - k as f64 * a_hole;
            let cx = (0.5 * w * w * h - a_hole * centres.iter().map(|c| c.0).sum::<f64>()) / area;
            let m = props(&b);
            assert_rel(m.volume, area * (hi - lo), 1e-9, "volume");
            assert_point(m.centroid, fr.to_world(cx, 0.5 * h, 0.5 * (lo + hi)), 1e-9 * (w + h + d + back), "centroid");
            // Stable names: a reference with other dimensions and the same structure.
            let rc: Vec<(f64, f64)> = (0..k).map(|i| (10.0 * i as f64 + 5.0, 5.0)).collect();
            let q = profile(rect_loop("sk", 0.0, 0.0, 10.0 * k.max(1) as f64, 10.0), holes(2.0, &rc));
            let (reference, _) = extrude("pad1", &q, Extent::Distance(1.0), &tol()).unwrap();
            prop_assert_eq!(name_set(&b), name_set(&reference));
        }
    }
}
