//! Diagnostics with exact ids: redundant-but-consistent, conflicting, under-constrained.

mod common;

use std::collections::BTreeMap;

use common::*;
use sketch::{ConstraintKind as K, Diagnostic, SolveError, SolveOptions, Status};

/// A 100 x 60 rectangle: 4 lines, 4 corner coincidences, the bottom horizontal, a fixed corner,
/// width and height, and a right angle at every corner. Only three right angles are
/// independent: the fourth (declared last) is reported as redundant.
fn rectangle_with_four_perpendiculars() -> B {
    let mut b = B::new();
    b.line("l1", [0.0, 0.0], [98.0, 1.0])
        .line("l2", [99.0, 0.5], [101.0, 59.0])
        .line("l3", [100.5, 61.0], [1.0, 60.0])
        .line("l4", [0.5, 59.0], [-0.5, 1.0]);
    b.coincident("k1", "l1.end", "l2.start")
        .coincident("k2", "l2.end", "l3.start")
        .coincident("k3", "l3.end", "l4.start")
        .coincident("k4", "l4.end", "l1.start")
        .horizontal("h", "l1")
        .fix("o", "l1.start", 0.0, 0.0)
        .length("w", "l1", 100.0)
        .length("ht", "l2", 60.0);
    for (id, a, c) in [
        ("p1", "l1", "l2"),
        ("p2", "l2", "l3"),
        ("p3", "l3", "l4"),
        ("p4", "l4", "l1"),
    ] {
        b.c(id, K::Perpendicular { a: s(a), b: s(c) });
    }
    b
}

#[test]
fn rectangle_with_four_perpendiculars_is_redundant_consistent() {
    let sol = solve(&rectangle_with_four_perpendiculars().build());
    assert_eq!(sol.status, Status::Redundant);
    assert_eq!(sol.dof, 0);
    // Solved exactly despite the redundancy.
    close_pt(pt(&sol, "l2.end"), [100.0, 60.0], "corner");
    let red: Vec<&Diagnostic> = sol
        .diagnostics
        .iter()
        .filter(|d| matches!(d, Diagnostic::Redundant { .. }))
        .collect();
    assert_eq!(red.len(), 1, "{:?}", sol.diagnostics);
    match red[0] {
        Diagnostic::Redundant {
            constraint,
            redundant_with,
        } => {
            assert_eq!(constraint, "p4");
            // At a rectangle the four normalised right-angle residuals have gradients that sum
            // to zero exactly (each direction's two contributions cancel), so the fourth is
            // minus the sum of the other three: the group is exactly p1, p2, p3.
            assert_eq!(redundant_with, &vec![s("p1"), s("p2"), s("p3")]);
        }
        _ => unreachable!(),
    }
}

#[test]
fn a_point_fixed_twice_in_two_places_is_a_conflict_of_exactly_those_two() {
    let mut b = B::new();
    b.point("p", 0.3, 0.2)
        .fix("fa", "p", 0.0, 0.0)
        .fix("fb", "p", 1.0, 0.0)
        .point("q", 5.0, 5.0)
        .fix("fq", "q", 5.0, 5.0);
    match sketch::solve(&b.build(), &SolveOptions::default()) {
        Err(SolveError::Conflicting { groups, residuals }) => {
            assert_eq!(groups, vec![vec![s("fa"), s("fb")]]);
            let named: Vec<&str> = residuals.iter().map(|r| r.constraint.as_str()).collect();
            assert!(
                named.contains(&"fa") && named.contains(&"fb") && !named.contains(&"fq"),
                "{residuals:?}"
            );
        }
        r => panic!("expected a conflict, got {r:?}"),
    }
}

#[test]
fn a_distance_between_two_fixed_points_conflicts_with_the_fixes() {
    let mut b = B::new();
    b.point("p", 0.0, 0.0)
        .fix("fp", "p", 0.0, 0.0)
        .point("q", 3.0, 0.0)
        .fix("fq", "q", 3.0, 0.0)
        .dist("d", "p", "q", 5.0);
    b.circle("c", [9.0, 9.0], 1.0)
        .radius("r", "c", 1.0)
        .fix("fc", "c.center", 9.0, 9.0);
    match sketch::solve(&b.build(), &SolveOptions::default()) {
        Err(SolveError::Conflicting { groups, .. }) => {
            assert_eq!(groups.len(), 1);
            assert_eq!(groups[0], vec![s("fp"), s("fq"), s("d")]);
        }
        r => panic!("expected a conflict, got {r:?}"),
    }
}

#[test]
fn under_constrained_entities_and_their_free_directions() {
    let mut b = B::new();
    // l1: start fixed, end free (2 dof, along x2 and y2). c1: centre fixed, radius free
    // (1 dof, along r). l2: horizontal, fully free otherwise (3 dof).
    b.line("l1", [0.0, 0.0], [5.0, 3.0])
        .fix("f", "l1.start", 0.0, 0.0);
    b.circle("c1", [10.0, 0.0], 2.0)
        .fix("fc", "c1.center", 10.0, 0.0);
    b.line("l2", [0.0, 10.0], [5.0, 10.0]).horizontal("h", "l2");
    b.point("p", 1.0, 1.0).fix("fp", "p", 1.0, 1.0);
    let sol = solve(&b.build());
    assert_eq!(sol.status, Status::UnderConstrained);
    assert_eq!(sol.dof, 2 + 1 + 3);
    let mut free: BTreeMap<String, (usize, Vec<BTreeMap<String, f64>>)> = BTreeMap::new();
    for d in &sol.diagnostics {
        if let Diagnostic::UnderConstrained {
            entity,
            free_dof,
            directions,
        } = d
        {
            free.insert(entity.clone(), (*free_dof, directions.clone()));
        }
    }
    assert_eq!(
        free.keys().cloned().collect::<Vec<_>>(),
        vec![s("c1"), s("l1"), s("l2")],
        "p is fixed"
    );
    assert_eq!(free["l1"].0, 2);
    for d in &free["l1"].1 {
        assert!(
            d.keys().all(|k| k == "l1.x2" || k == "l1.y2"),
            "l1 moves only its end: {d:?}"
        );
    }
    assert_eq!(free["c1"].0, 1);
    assert_eq!(free["c1"].1[0].len(), 1);
    close(free["c1"].1[0]["c1.r"], 1.0, "c1 moves along r");
    assert_eq!(free["l2"].0, 3);
    // Every free direction of l2 keeps it horizontal: dy1 = dy2.
    for d in &free["l2"].1 {
        let dy1 = d.get("l2.y1").copied().unwrap_or(0.0);
        let dy2 = d.get("l2.y2").copied().unwrap_or(0.0);
        assert!((dy1 - dy2).abs() < 1e-9, "{d:?}");
    }
}

#[test]
fn the_report_json_has_the_cli_shape() {
    let sk = rectangle_with_four_perpendiculars().build();
    let r = sketch::solve(&sk, &SolveOptions::default());
    let rep = sketch::SketchReport::new("sketch1", &r, &sk.entities);
    let v: serde_json::Value = serde_json::to_value(&rep).unwrap();
    assert_eq!(v["id"], "sketch1");
    assert_eq!(v["status"], "redundant");
    assert_eq!(v["dof"], 0);
    assert_eq!(v["diagnostics"][0]["kind"], "redundant");
    assert_eq!(v["diagnostics"][0]["constraint"], "p4");
    assert_eq!(v["entities"].as_array().unwrap().len(), 4);
    assert_eq!(v["entities"][1]["id"], "l2");
    let end = &v["entities"][1]["end"];
    assert!(
        (end[0].as_f64().unwrap() - 100.0).abs() < 1e-9
            && (end[1].as_f64().unwrap() - 60.0).abs() < 1e-9
    );

    let mut b = B::new();
    b.point("p", 0.0, 0.0)
        .fix("fa", "p", 0.0, 0.0)
        .fix("fb", "p", 1.0, 0.0);
    let sk = b.build();
    let rep = sketch::SketchReport::new(
        "s2",
        &sketch::solve(&sk, &SolveOptions::default()),
        &sk.entities,
    );
    let v = serde_json::to_value(&rep).unwrap();
    assert_eq!(v["status"], "conflicting");
    assert!(v["dof"].is_null());
    assert_eq!(
        v["diagnostics"][0]["error"]["Conflicting"]["groups"][0][1],
        "fb"
    );
}

#[test]
fn the_svg_draws_every_entity_and_labels_dimensions() {
    let sk = rounded_rect(100.0, 60.0, 10.0);
    let sol = solve(&sk);
    let svg = sketch::to_svg(&sk, &sol.entities);
    assert!(svg.starts_with("<svg"));
    for id in ["b", "r", "t", "l", "abr", "atr", "atl", "abl"] {
        assert!(svg.contains(&format!("id=\"{id}\"")), "{id} missing");
    }
    assert!(
        svg.contains(">W = 100.000<")
            && svg.contains(">H = 60.000<")
            && svg.contains(">R = 10.000<")
    );
    // Deterministic output.
    assert_eq!(svg, sketch::to_svg(&sk, &sol.entities));
}
