//! Dimension sweeps: each profile's driving dimension moved across its valid range in one
//! step and in 20 steps (each from the previous solution) lands on the same solution, which
//! is also the closed-form one (no mirror flip); moving past the valid range is an error
//! naming the topology change.

mod common;

use common::*;
use sketch::{FlipKind, Sketch, SolveError, SolveOptions};

struct Sweep {
    name: &'static str,
    build: Box<dyn Fn(f64) -> Sketch>,
    check: Box<dyn Fn(&sketch::Solution, f64)>,
    from: f64,
    to: f64,
}

fn sweeps() -> Vec<Sweep> {
    use std::f64::consts::PI;
    vec![
        Sweep {
            name: "rounded_rect W",
            build: Box::new(|w| rounded_rect(w, 60.0, 10.0)),
            check: Box::new(|s, w| check_rounded_rect(s, w, 60.0, 10.0)),
            from: 100.0,
            to: 22.0,
        },
        Sweep {
            name: "slot L",
            build: Box::new(|l| slot(l, 15.0)),
            check: Box::new(|s, l| check_slot(s, l, 15.0)),
            from: 80.0,
            to: 400.0,
        },
        Sweep {
            name: "circle D",
            build: Box::new(circle_section),
            check: Box::new(|s, d| close(radius_of(s, "c"), d / 2.0, "r")),
            from: 80.0,
            to: 1.0,
        },
        Sweep {
            name: "ellipse A",
            build: Box::new(|a| ellipse_section(a, 30.0)),
            check: Box::new(|s, a| match ent(s, "e") {
                sketch::Geometry::Ellipse {
                    major,
                    minor,
                    rotation,
                    ..
                } => {
                    close(*major, a, "a");
                    close(*minor, 30.0, "b");
                    close(rotation.sin(), 0.0, "rot");
                    assert!(rotation.cos() > 0.0, "major axis kept its sense");
                }
                g => panic!("{g:?}"),
            }),
            from: 50.0,
            to: 10.0,
        },
        Sweep {
            name: "flange ro",
            build: Box::new(|ro| flange(20.0, ro, 10.0, 35.0, 40.0)),
            check: Box::new(|s, ro| check_flange(s, 20.0, ro, 10.0, 35.0, 40.0)),
            from: 60.0,
            to: 250.0,
        },
        Sweep {
            name: "bolt pattern PCD",
            build: Box::new(|p| bolt_pattern(p, 5.0, 160.0, 60.0)),
            check: Box::new(|s, p| check_bolt_pattern(s, p, 5.0, 160.0, 60.0)),
            from: 100.0,
            to: 145.0,
        },
        Sweep {
            name: "triangle SSS side a",
            build: Box::new(|a| triangle_sss(10.0, a, 7.0)),
            check: Box::new(|s, a| check_triangle_sss(s, 10.0, a, 7.0)),
            from: 8.0,
            to: 16.5,
        },
        Sweep {
            name: "triangle SAS angle",
            build: Box::new(|t| triangle_sas(10.0, 6.0, t)),
            check: Box::new(|s, t| check_triangle_sas(s, 10.0, 6.0, t)),
            from: 1.0,
            to: PI - 0.2,
        },
        Sweep {
            name: "fillet R",
            build: Box::new(fillet_corner),
            check: Box::new(check_fillet_corner),
            from: 8.0,
            to: 38.0,
        },
        Sweep {
            name: "belt centre distance",
            build: Box::new(belt),
            check: Box::new(check_belt),
            from: 60.0,
            to: 11.0,
        },
    ]
}

fn run(sk: &Sketch) -> sketch::Solution {
    sketch::solve(sk, &SolveOptions::default()).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn one_step_and_twenty_steps_agree_with_the_closed_form() {
    let mut failures = Vec::new();
    let all = sweeps();
    assert_eq!(all.len(), 10);
    for sw in &all {
        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            let start = run(&(sw.build)(sw.from));
            (sw.check)(&start, sw.from);
            let one = run(&(sw.build)(sw.to).with_entities(&start.entities));
            (sw.check)(&one, sw.to);
            let mut prev = start.clone();
            for k in 1..=20 {
                let v = sw.from + (sw.to - sw.from) * k as f64 / 20.0;
                prev = run(&(sw.build)(v).with_entities(&prev.entities));
                (sw.check)(&prev, v);
            }
            let (a, b) = (flat(&one), flat(&prev));
            assert_eq!(a.len(), b.len());
            for (i, (x, y)) in a.iter().zip(&b).enumerate() {
                assert!(
                    (x - y).abs() <= TOL * x.abs().max(1.0),
                    "coordinate {i}: one step {x}, 20 steps {y}"
                );
            }
        }));
        if let Err(e) = r {
            let msg = e
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            failures.push(format!("{}: {msg}", sw.name));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Past the valid range the solver names the entity whose topology would change.
#[test]
fn leaving_the_valid_range_names_the_topology_change() {
    // Rounded rectangle narrower than two radii: the bottom and top lines would reverse.
    let start = run(&rounded_rect(100.0, 60.0, 10.0));
    let err = sketch::solve(
        &rounded_rect(15.0, 60.0, 10.0).with_entities(&start.entities),
        &SolveOptions::default(),
    )
    .unwrap_err();
    match err {
        SolveError::OrientationChange {
            item,
            kind: FlipKind::LineReversed,
            at_fraction,
        } => {
            assert!(item == "b" || item == "t", "item {item}");
            // W = 100 - 85 s reaches 2 R = 20 at s = 80/85.
            assert!((at_fraction - 80.0 / 85.0).abs() < 0.01, "at {at_fraction}");
        }
        e => panic!("expected a line reversal, got {e:?}"),
    }
    // Fillet radius beyond the vertical leg (40): the leg l2 would reverse.
    let start = run(&fillet_corner(8.0));
    let err = sketch::solve(
        &fillet_corner(45.0).with_entities(&start.entities),
        &SolveOptions::default(),
    )
    .unwrap_err();
    match err {
        SolveError::OrientationChange {
            item,
            kind: FlipKind::LineReversed,
            ..
        } => assert_eq!(item, "l2"),
        e => panic!("expected l2 reversal, got {e:?}"),
    }
    // Triangle inequality violated (a > b + c): the path a = 8 + 10 s ends at the flat
    // triangle a = b + c = 17, s = 0.9; beyond it there is no solution, reported with the
    // residual of every unsatisfied constraint.
    let start = run(&triangle_sss(10.0, 8.0, 7.0));
    let err = sketch::solve(
        &triangle_sss(10.0, 18.0, 7.0).with_entities(&start.entities),
        &SolveOptions::default(),
    )
    .unwrap_err();
    match err {
        SolveError::DidNotConverge {
            reached, residuals, ..
        } => {
            assert!((reached - 0.9).abs() < 0.01, "reached {reached}");
            assert!(
                residuals
                    .iter()
                    .any(|r| r.constraint == "a" && r.residual > 1e-3),
                "{residuals:?}"
            );
            assert!(
                residuals.windows(2).all(|w| w[0].residual >= w[1].residual),
                "largest first"
            );
        }
        e => panic!("expected no convergence, got {e:?}"),
    }
}

/// The mirror root exists (the SSS triangle's apex below the base satisfies every equation),
/// but starting above, the solver never returns it, even for a change that passes close to
/// the degenerate (flat) triangle.
#[test]
fn triangle_never_flips_to_its_mirror() {
    let start = run(&triangle_sss(10.0, 8.0, 7.0));
    for a in [3.2, 5.0, 12.0, 16.9] {
        let sol = run(&triangle_sss(10.0, a, 7.0).with_entities(&start.entities));
        let c = pt(&sol, "bc.end");
        assert!(c[1] > 0.0, "a = {a}: apex flipped to {c:?}");
        check_triangle_sss(&sol, 10.0, a, 7.0);
    }
}

/// Driving a triangle's apex through its base with a signed vertical distance would mirror
/// the closed profile: refused as a winding change, never returned.
#[test]
fn a_change_that_would_mirror_a_profile_is_refused() {
    let build = |h: f64| {
        let mut b = B::new();
        b.line("ab", [0.0, 0.0], [10.0, 0.0])
            .line("bc", [10.0, 0.0], [4.0, h])
            .line("ca", [4.0, h], [0.0, 0.0]);
        b.coincident("k1", "ab.end", "bc.start")
            .coincident("k2", "bc.end", "ca.start")
            .coincident("k3", "ca.end", "ab.start")
            .fix("A", "ab.start", 0.0, 0.0)
            .fix("B", "ab.end", 10.0, 0.0)
            .hdist("x", "ab.start", "bc.end", 4.0)
            .vdist("h", "ab.start", "bc.end", h);
        b.build()
    };
    let start = run(&build(5.0));
    close_pt(pt(&start, "bc.end"), [4.0, 5.0], "apex");
    // Still on the same side: fine.
    let ok = run(&build(0.5).with_entities(&start.entities));
    close_pt(pt(&ok, "bc.end"), [4.0, 0.5], "apex");
    match sketch::solve(
        &build(-5.0).with_entities(&start.entities),
        &SolveOptions::default(),
    ) {
        Err(SolveError::OrientationChange {
            item,
            kind: FlipKind::ProfileWinding,
            at_fraction,
        }) => {
            assert_eq!(item, "ab+bc+ca");
            assert!(
                (at_fraction - 0.5).abs() < 0.01,
                "h = 5 - 10 s reaches 0 at s = 0.5, got {at_fraction}"
            );
        }
        r => panic!("expected a winding change, got {r:?}"),
    }
}
