//! Profiles: closed loops into outward-oriented regions with holes, as kernel 2D curves;
//! open profiles and self-intersections are errors naming the entities.

mod common;

use std::f64::consts::PI;

use common::*;
use kernel::geom::Curve2;
use kernel::math::DVec2;
use sketch::{profile, ProfileError, ProfileOptions};

/// Evaluates a profile edge at its range ends (lines, circles, ellipses; NURBS via our own
/// conversion is checked by its control points).
fn ends(e: &sketch::ProfileEdge) -> (DVec2, DVec2) {
    match &e.curve {
        Curve2::Nurbs(n) => (n.ctrl[0], *n.ctrl.last().unwrap()),
        c => (c.point(e.range.lo), c.point(e.range.hi)),
    }
}

/// Every loop is closed end to start and its signed area has the expected sign.
fn check_loop(l: &sketch::ProfileLoop, ccw: bool) {
    let n = l.edges.len();
    for i in 0..n {
        let (_, b) = ends(&l.edges[i]);
        let (a, _) = ends(&l.edges[(i + 1) % n]);
        assert!(
            a.distance(b) < 1e-9,
            "gap between {} and {}",
            l.edges[i].entity,
            l.edges[(i + 1) % n].entity
        );
    }
    assert_eq!(l.area > 0.0, ccw, "area {}", l.area);
}

#[test]
fn rounded_rectangle_is_one_ccw_region_with_the_exact_area() {
    let (w, h, r) = (100.0, 60.0, 10.0);
    let sol = solve(&rounded_rect(w, h, r));
    let p = profile(&sol.entities, &ProfileOptions::default()).unwrap();
    assert_eq!(p.regions.len(), 1);
    let outer = &p.regions[0].outer;
    assert_eq!(outer.edges.len(), 8);
    check_loop(outer, true);
    let exact = w * h - (4.0 - PI) * r * r;
    assert!(
        (outer.area - exact).abs() < 1e-9,
        "area {} vs {exact}",
        outer.area
    );
    // Arc edges run counter-clockwise with their sweep as range.
    let a = outer.edges.iter().find(|e| e.entity == "abr").unwrap();
    assert!((a.range.hi - PI / 2.0).abs() < 1e-9);
}

#[test]
fn bolt_pattern_gives_one_region_with_seven_clockwise_holes() {
    let sol = solve(&bolt_pattern(100.0, 5.0, 160.0, 60.0));
    let p = profile(&sol.entities, &ProfileOptions::default()).unwrap();
    assert_eq!(p.regions.len(), 1, "construction geometry is not a region");
    let reg = &p.regions[0];
    assert_eq!(reg.outer.edges[0].entity, "od");
    assert_eq!(reg.holes.len(), 7);
    let mut total = reg.outer.area;
    for hole in &reg.holes {
        check_loop(hole, false);
        total += hole.area;
        // A clockwise circle: y axis is the clockwise perpendicular of x.
        match &hole.edges[0].curve {
            Curve2::Circle { x, y, .. } => assert!(x.perp_dot(*y) < 0.0),
            c => panic!("{c:?}"),
        }
    }
    let exact = PI * (80.0f64.powi(2) - 30.0f64.powi(2) - 6.0 * 25.0);
    assert!((total - exact).abs() < 1e-8, "{total} vs {exact}");
}

#[test]
fn a_clockwise_drawn_loop_is_reoriented_and_a_nested_island_is_a_second_region() {
    // Square drawn clockwise, with a square hole drawn counter-clockwise and an island circle
    // inside the hole.
    let mut b = B::new();
    b.line("a", [0.0, 0.0], [0.0, 10.0])
        .line("b", [0.0, 10.0], [10.0, 10.0])
        .line("c", [10.0, 10.0], [10.0, 0.0])
        .line("d", [10.0, 0.0], [0.0, 0.0]);
    b.line("e", [2.0, 2.0], [8.0, 2.0])
        .line("f", [8.0, 2.0], [8.0, 8.0])
        .line("g", [8.0, 8.0], [2.0, 8.0])
        .line("h", [2.0, 8.0], [2.0, 2.0]);
    b.circle("i", [5.0, 5.0], 1.0);
    let p = profile(&b.build().entities, &ProfileOptions::default()).unwrap();
    assert_eq!(p.regions.len(), 2);
    let outer = &p.regions[0];
    check_loop(&outer.outer, true);
    assert!((outer.outer.area - 100.0).abs() < 1e-12);
    assert!(
        outer.outer.edges.iter().all(|e| e.reversed),
        "drawn clockwise: every edge reversed"
    );
    assert_eq!(outer.holes.len(), 1);
    check_loop(&outer.holes[0], false);
    assert!((outer.holes[0].area + 36.0).abs() < 1e-12);
    let island = &p.regions[1];
    assert_eq!(island.outer.edges[0].entity, "i");
    assert!((island.outer.area - PI).abs() < 1e-12);
}

#[test]
fn slot_and_spline_profiles_close_with_exact_areas() {
    let sol = solve(&slot(80.0, 15.0));
    let p = profile(&sol.entities, &ProfileOptions::default()).unwrap();
    check_loop(&p.regions[0].outer, true);
    let exact = 80.0 * 30.0 + PI * 225.0;
    assert!((p.regions[0].outer.area - exact).abs() < 1e-9);

    // A D shape: a parabola-reproducing spline closed by a line. Area under y = 4 - x^2/4
    // on [-4, 4] is 64/3 (the Bessel-ended spline reproduces the parabola exactly).
    let pts: Vec<[f64; 2]> = (-4..=4)
        .map(|i| [i as f64, 4.0 - (i * i) as f64 / 4.0])
        .collect();
    let mut b = B::new();
    b.spline("s", &pts).line("base", [-4.0, 0.0], [4.0, 0.0]);
    let p = profile(&b.build().entities, &ProfileOptions::default()).unwrap();
    let outer = &p.regions[0].outer;
    check_loop(outer, true);
    assert!((outer.area - 64.0 / 3.0).abs() < 1e-12, "{}", outer.area);
    let s = outer.edges.iter().find(|e| e.entity == "s").unwrap();
    assert!(s.reversed, "the spline runs right to left in a CCW loop");
    match &s.curve {
        Curve2::Nurbs(n) => {
            assert_eq!(n.ctrl[0], DVec2::new(4.0, 0.0));
            assert_eq!(n.degree, 3);
            assert_eq!(n.knots.len(), n.ctrl.len() + 4);
        }
        c => panic!("{c:?}"),
    }
}

#[test]
fn open_profile_and_self_intersection_name_the_entities() {
    let mut b = B::new();
    b.line("a", [0.0, 0.0], [10.0, 0.0])
        .line("b", [10.0, 0.0], [10.0, 10.0])
        .line("c", [10.0, 10.0], [0.0, 0.5]);
    assert_eq!(
        profile(&b.build().entities, &ProfileOptions::default()),
        Err(ProfileError::Open {
            entities: vec![s("a"), s("c")]
        })
    );

    // A bow tie: a-b-c-d closed but a and c cross.
    let mut b = B::new();
    b.line("a", [0.0, 0.0], [10.0, 10.0])
        .line("b", [10.0, 10.0], [10.0, 0.0])
        .line("c", [10.0, 0.0], [0.0, 10.0])
        .line("d", [0.0, 10.0], [0.0, 0.0]);
    assert_eq!(
        profile(&b.build().entities, &ProfileOptions::default()),
        Err(ProfileError::SelfIntersection {
            a: s("a"),
            b: s("c")
        })
    );

    // A circle crossing a square's side.
    let mut b = B::new();
    b.line("a", [0.0, 0.0], [10.0, 0.0])
        .line("b", [10.0, 0.0], [10.0, 10.0])
        .line("c", [10.0, 10.0], [0.0, 10.0])
        .line("d", [0.0, 10.0], [0.0, 0.0]);
    b.circle("k", [10.0, 5.0], 2.0);
    assert_eq!(
        profile(&b.build().entities, &ProfileOptions::default()),
        Err(ProfileError::SelfIntersection {
            a: s("b"),
            b: s("k")
        })
    );

    // Three lines meeting at one point.
    let mut b = B::new();
    b.line("a", [0.0, 0.0], [1.0, 0.0])
        .line("b", [1.0, 0.0], [0.0, 1.0])
        .line("c", [0.0, 1.0], [0.0, 0.0])
        .line("x", [0.0, 0.0], [-1.0, -1.0]);
    assert!(matches!(
        profile(&b.build().entities, &ProfileOptions::default()),
        Err(ProfileError::Branching { .. }) | Err(ProfileError::Open { .. })
    ));
}
