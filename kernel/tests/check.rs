//! `kernel::check` on every fixture of the shared catalogue (all valid, no findings at all) and
//! on deliberately broken copies of them (issue 2 acceptance): a missing face, a flipped face,
//! a pcurve moved off its edge, a loop out of order, a duplicated name, an inside-out body.
//! Each breakage must be reported with the right finding kind, on the right entity, with the
//! entity's persistent name.

use glam::DVec2;
use kernel::check::edge_use::EdgeUseFinding;
use kernel::check::loop_closure::LoopClosureFinding;
use kernel::check::loop_orientation::LoopOrientationFinding;
use kernel::check::names::NameFinding;
use kernel::check::orientation::OrientationFinding;
use kernel::check::{check, Entity, FindingKind, Report};
use kernel::fixtures::catalogue;
use kernel::math::Frame;
use kernel::topo::{EdgeId, FaceId};
use kernel::{ops, Body, Tolerance};

mod check_support;
use check_support::{with_void, without_face};

fn run(b: &Body) -> Report {
    check(b, &Tolerance::default())
}

fn face_edges(b: &Body, f: FaceId) -> Vec<EdgeId> {
    let mut v: Vec<EdgeId> = b
        .topo
        .face(f)
        .loops
        .iter()
        .flat_map(|&l| b.topo.lp(l).coedges.iter().map(|&c| b.topo.coedge(c).edge))
        .collect();
    v.sort();
    v.dedup();
    v
}

#[test]
fn every_fixture_is_valid_without_findings() {
    let mut bad = Vec::new();
    for fx in catalogue().expect("catalogue builds") {
        let r = run(&fx.body);
        if !r.findings.is_empty() {
            bad.push(format!("{}:\n{r}", fx.name));
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

#[test]
fn missing_face_leaves_its_edges_used_once() {
    for fx in catalogue().unwrap() {
        if fx.body.face_count() < 2 {
            continue; // a one-face body without its face has nothing left to check
        }
        let f = FaceId::new(0);
        let b = without_face(&fx.body, f);
        let r = run(&b);
        assert!(!r.is_valid(), "{}", fx.name);
        // Every non-degenerate edge of the dropped face that another face also uses is now
        // used once; seams (both uses on the dropped face) are used zero times.
        for e in face_edges(&fx.body, f) {
            if fx.body.topo.edge(e).degenerate {
                continue;
            }
            let left = b.topo.edge(e).coedges.len();
            let hit = r.findings.iter().any(|x| {
                x.entity == Entity::Edge(e)
                    && x.kind
                        == FindingKind::EdgeUse(EdgeUseFinding::Count {
                            uses: left,
                            expected: 2,
                        })
                    && x.name == fx.body.names.edges[e.index()].to_string()
            });
            assert!(hit, "{}: edge {e:?} not reported:\n{r}", fx.name);
        }
    }
}

#[test]
fn flipped_face_sense_is_a_loop_orientation_finding() {
    for fx in catalogue().unwrap() {
        let mut b = fx.body.clone();
        b.topo.faces[0].reversed ^= true;
        let r = run(&b);
        let outer = b.topo.face(FaceId::new(0)).loops[0];
        let hit = r.findings.iter().any(|x| {
            x.entity == Entity::Loop(outer)
                && matches!(
                    x.kind,
                    FindingKind::LoopOrientation(LoopOrientationFinding::WrongSense {
                        outer: true,
                        ..
                    })
                )
        });
        assert!(hit, "{}: not reported:\n{r}", fx.name);
        assert!(
            r.findings[0]
                .name
                .contains(&fx.body.face_name(FaceId::new(0)).to_string()),
            "{}",
            r.findings[0].name
        );
    }
}

#[test]
fn face_flipped_with_its_loops_shares_edge_senses_with_its_neighbours() {
    // Reverse face 0 completely (sense, loop order, coedge senses): locally consistent, but its
    // edges shared with other faces are now traversed the same way twice.
    let (mut b, _) = ops::make_box(
        "b",
        glam::DVec3::ZERO,
        glam::DVec3::ONE,
        &Tolerance::default(),
    )
    .unwrap();
    b.topo.faces[0].reversed = true;
    let l = b.topo.faces[0].loops[0];
    b.topo.loops[l.index()].coedges.reverse();
    for c in b.topo.loops[l.index()].coedges.clone() {
        b.topo.coedges[c.index()].reversed ^= true;
    }
    let r = run(&b);
    let same: Vec<_> = r
        .findings
        .iter()
        .filter(|x| x.kind == FindingKind::EdgeUse(EdgeUseFinding::SameSense))
        .collect();
    assert_eq!(same.len(), 4, "{r}");
    for x in same {
        assert!(x.name.contains("b.xmin"), "{}", x.name);
    }
}

#[test]
fn pcurve_moved_off_its_edge_is_found() {
    for fx in catalogue().unwrap() {
        let mut b = fx.body.clone();
        let c = b.topo.lp(b.topo.face(FaceId::new(0)).loops[0]).coedges[0];
        b.pcurves[c.index()] = b.pcurves[c.index()].translated(DVec2::new(0.1, 0.1));
        let r = run(&b);
        let hit = r.findings.iter().find(|x| {
            x.entity == Entity::Coedge(c) && matches!(x.kind, FindingKind::PcurveOffEdge(_))
        });
        let Some(x) = hit else {
            panic!("{}: not reported:\n{r}", fx.name)
        };
        let FindingKind::PcurveOffEdge(p) = &x.kind else {
            unreachable!()
        };
        assert!(p.distance > 1e-3, "{}: {p:?}", fx.name);
        let e = b.topo.coedge(c).edge;
        assert!(
            x.name.starts_with(&b.names.edges[e.index()].to_string()),
            "{}",
            x.name
        );
    }
}

#[test]
fn loop_out_of_order_is_open() {
    for fx in catalogue().unwrap() {
        let mut b = fx.body.clone();
        let Some(l) = b.topo.loop_ids().find(|&l| b.topo.lp(l).coedges.len() >= 3) else {
            continue;
        };
        b.topo.loops[l.index()].coedges.swap(0, 1);
        let r = run(&b);
        // Open in 3D when the loop has several vertices; a loop through one vertex (a torus
        // face bounded by its two seams) stays closed in 3D and opens in (u, v).
        let one_vertex = b
            .topo
            .lp(l)
            .coedges
            .iter()
            .all(|&c| b.topo.coedge_start(c) == b.topo.coedge_start(b.topo.lp(l).coedges[0]));
        let hit = r.findings.iter().any(|x| {
            let right = match x.kind {
                FindingKind::LoopClosure(LoopClosureFinding::Open3d { .. }) => !one_vertex,
                FindingKind::LoopClosure(LoopClosureFinding::OpenUv { .. }) => one_vertex,
                _ => false,
            };
            right && matches!(x.entity, Entity::Coedge(c) if b.topo.coedge(c).lp == l)
        });
        assert!(hit, "{}: not reported:\n{r}", fx.name);
    }
}

#[test]
fn duplicated_name_is_found() {
    for fx in catalogue().unwrap() {
        let mut b = fx.body.clone();
        if b.edge_count() < 2 {
            continue;
        }
        let (a, z) = (0, b.edge_count() - 1);
        b.names.edges[z] = b.names.edges[a].clone();
        let r = run(&b);
        let want = FindingKind::Name(NameFinding::Duplicate {
            first: Entity::Edge(EdgeId::new(a)),
        });
        assert!(
            r.findings
                .iter()
                .any(|x| x.entity == Entity::Edge(EdgeId::new(z)) && x.kind == want),
            "{}:\n{r}",
            fx.name
        );
    }
}

#[test]
fn inside_out_body_has_negative_volume() {
    for fx in catalogue().unwrap() {
        let mut b = fx.body.clone();
        for f in 0..b.topo.faces.len() {
            b.topo.faces[f].reversed ^= true;
        }
        for l in 0..b.topo.loops.len() {
            b.topo.loops[l].coedges.reverse();
            for c in b.topo.loops[l].coedges.clone() {
                b.topo.coedges[c.index()].reversed ^= true;
            }
        }
        let r = run(&b);
        // With one shell the reported volume is minus the closed form (with voids the outer
        // shell alone encloses more than the body's volume).
        let one_shell = b.topo.shells.len() == 1;
        assert!(
            r.findings.iter().any(|x| matches!(x.kind, FindingKind::Orientation(OrientationFinding::Inward { volume })
                if volume < 0.0 && (!one_shell || (volume + fx.exact.volume).abs() < 1e-6 * fx.exact.volume))),
            "{}:\n{r}",
            fx.name
        );
        // Nothing else is wrong with it (voids excepted: those shells flip to positive).
        assert!(
            r.findings
                .iter()
                .all(|x| matches!(x.kind, FindingKind::Orientation(_))),
            "{}:\n{r}",
            fx.name
        );
    }
}

#[test]
fn round_primitives_are_valid() {
    let tol = Tolerance::default();
    let f = Frame::from_z_x(
        glam::DVec3::new(1.0, 2.0, 3.0),
        glam::DVec3::new(0.2, 1.0, -0.4),
        glam::DVec3::X,
    )
    .unwrap();
    let bodies = [
        ("sphere", ops::make_sphere("s", f, 2.0, &tol).unwrap().0),
        (
            "cone",
            ops::make_cone("k", f, 2.0, 0.0, 3.0, &tol).unwrap().0,
        ),
        (
            "frustum",
            ops::make_cone("k", f, 2.0, 1.0, 3.0, &tol).unwrap().0,
        ),
        ("torus", ops::make_torus("t", f, 4.0, 1.0, &tol).unwrap().0),
    ];
    for (name, b) in bodies {
        let r = run(&b);
        assert!(r.findings.is_empty(), "{name}:\n{r}");
    }
}

#[test]
fn void_must_face_into_itself() {
    let tol = Tolerance::default();
    let (outer, _) =
        ops::make_box("box", glam::DVec3::ZERO, glam::DVec3::splat(10.0), &tol).unwrap();
    let f = Frame {
        origin: glam::DVec3::new(4.0, 5.0, 6.0),
        ..Frame::WORLD
    };
    let (ball, _) = ops::make_sphere("ball", f, 3.0, &tol).unwrap();
    let good = with_void(&outer, &ball, true);
    let r = run(&good);
    assert!(r.findings.is_empty(), "{r}");
    let bad = with_void(&outer, &ball, false);
    let r = run(&bad);
    assert_eq!(r.findings.len(), 1, "{r}");
    let x = &r.findings[0];
    assert_eq!(x.entity, Entity::Shell(kernel::topo::ShellId::new(1)));
    let FindingKind::Orientation(OrientationFinding::VoidOutward { volume }) = x.kind else {
        panic!("{x}")
    };
    let exact = 4.0 / 3.0 * std::f64::consts::PI * 27.0;
    assert!((volume - exact).abs() < 1e-9 * exact, "{volume}");
}
