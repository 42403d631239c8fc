//! Cross-check against SolveSpace (python-solvespace, GPL) run out of process through the
//! pinned oracle venv: same DOF, and solved coordinates within 1e-8 on well-posed sketches.
//! A missing venv is a failure, not a skip (see scripts/setup-oracle.sh).

mod common;

use std::f64::consts::{FRAC_PI_2, PI};
use std::io::Write;
use std::process::{Command, Stdio};

use common::*;
use sketch::{ConstraintKind as K, Geometry, Sketch, Solution};

const ORACLE_TOL: f64 = 1e-8;

fn oracle_python() -> std::path::PathBuf {
    if let Ok(p) = std::env::var("RECAD_ORACLE_PYTHON") {
        return p.into();
    }
    let home = std::env::var("HOME").expect("HOME is set");
    std::path::PathBuf::from(home).join(".cache/recad/oracle-venv/bin/python")
}

fn script() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/oracle/solvespace_check.py")
}

/// Runs the oracle on `cases` and returns its JSON answer.
fn run_oracle(cases: &[(&str, &Sketch)]) -> serde_json::Value {
    let py = oracle_python();
    assert!(
        py.exists(),
        "oracle python {} missing: run scripts/setup-oracle.sh (or set RECAD_ORACLE_PYTHON)",
        py.display()
    );
    let input: Vec<serde_json::Value> = cases
        .iter()
        .map(|(n, s)| {
            let mut v = serde_json::to_value(s).unwrap();
            v["name"] = serde_json::Value::String(n.to_string());
            v
        })
        .collect();
    let mut child = Command::new(&py)
        .arg(script())
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("cannot start {}: {e}", py.display()));
    child
        .stdin
        .take()
        .unwrap()
        .write_all(serde_json::to_string(&input).unwrap().as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(
        out.status.success(),
        "oracle failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

/// Our solution in the oracle's per-entity value layout.
fn values(sol: &Solution, id: &str) -> Vec<f64> {
    match ent(sol, id) {
        Geometry::Point { at } => at.to_vec(),
        Geometry::Line { start, end } => vec![start[0], start[1], end[0], end[1]],
        Geometry::Circle { center, radius } => vec![center[0], center[1], *radius],
        Geometry::Arc { .. } => {
            let (c, a, b) = (
                pt(sol, &format!("{id}.center")),
                pt(sol, &format!("{id}.start")),
                pt(sol, &format!("{id}.end")),
            );
            vec![c[0], c[1], a[0], a[1], b[0], b[1]]
        }
        g => panic!("not comparable: {g:?}"),
    }
}

/// Rounded rectangle dimensioned by line lengths (SolveSpace has no horizontal distance).
fn rounded_rect_lengths(w: f64, h: f64, r: f64, with_size: bool) -> Sketch {
    let mut sk = rounded_rect(w, h, r);
    sk.constraints.retain(|c| c.id != "W" && c.id != "H");
    if with_size {
        let mut b = B { sk };
        b.length("W", "b", w - 2.0 * r)
            .length("H", "r", h - 2.0 * r);
        sk = b.build();
    }
    sk
}

/// A right trapezoid with a midpoint and a point symmetric to it about a side.
fn trapezoid() -> Sketch {
    let mut b = B::new();
    b.line("l1", [0.0, 0.0], [9.5, 0.3])
        .line("l2", [10.0, 0.2], [10.3, 4.2])
        .line("l3", [10.2, 4.0], [4.3, 3.8])
        .line("l4", [4.0, 4.1], [0.2, 0.1]);
    b.point("m", 2.5, 1.7).point("q", 16.0, 2.5);
    b.coincident("k1", "l1.end", "l2.start")
        .coincident("k2", "l2.end", "l3.start")
        .coincident("k3", "l3.end", "l4.start")
        .coincident("k4", "l4.end", "l1.start")
        .fix("A", "l1.start", 0.0, 0.0)
        .horizontal("h", "l1")
        .length("a", "l1", 10.0)
        .length("b", "l2", 4.0)
        .length("c", "l3", 6.0)
        .c(
            "perp",
            K::Perpendicular {
                a: s("l1"),
                b: s("l2"),
            },
        )
        .c(
            "par",
            K::Parallel {
                a: s("l1"),
                b: s("l3"),
            },
        )
        .c(
            "mid",
            K::Midpoint {
                point: s("m"),
                line: s("l4"),
            },
        )
        .c(
            "sym",
            K::Symmetric {
                a: s("m"),
                b: s("q"),
                axis: s("l2"),
            },
        );
    b.build()
}

/// A fillet corner dimensioned by leg lengths.
fn fillet_lengths(r: f64) -> Sketch {
    let mut sk = fillet_corner(r);
    sk.constraints.retain(|c| c.id != "X" && c.id != "Y");
    let mut b = B { sk };
    b.length("X", "l1", 50.0 - r).length("Y", "l2", 40.0 - r);
    b.build()
}

#[test]
fn solvespace_agrees_on_dof_and_coordinates() {
    let tri = triangle_sss(10.0, 8.0, 7.0);
    let sas = triangle_sas(10.0, 6.0, 1.0);
    let slot_s = slot(80.0, 15.0);
    let rr = rounded_rect_lengths(100.0, 60.0, 10.0, true);
    let rr_free = rounded_rect_lengths(100.0, 60.0, 10.0, false);
    let bolts = bolt_pattern(100.0, 5.0, 160.0, 60.0);
    let trap = trapezoid();
    let fil = fillet_lengths(8.0);
    let mut tri_free = tri.clone();
    tri_free.constraints.retain(|c| c.id != "a");
    let mut arc_free = B::new();
    arc_free
        .arc("a", [0.0, 0.0], 5.0, 0.2, 1.9)
        .fix("o", "a.center", 0.0, 0.0);
    let arc_free = arc_free.build();
    let cases: Vec<(&str, &Sketch, bool)> = vec![
        ("triangle_sss", &tri, true),
        ("triangle_sas", &sas, true),
        ("slot", &slot_s, true),
        ("rounded_rect", &rr, true),
        ("bolt_pattern", &bolts, true),
        ("trapezoid_mid_sym", &trap, true),
        ("fillet_corner", &fil, true),
        ("rounded_rect_no_size (dof 2)", &rr_free, false),
        ("triangle_missing_side (dof 1)", &tri_free, false),
        ("arc_centre_fixed (dof 3)", &arc_free, false),
    ];
    let answer = run_oracle(&cases.iter().map(|(n, s, _)| (*n, *s)).collect::<Vec<_>>());
    let answer = answer.as_array().unwrap();
    assert_eq!(answer.len(), cases.len());
    let mut worst: f64 = 0.0;
    for ((name, sk, well_posed), theirs) in cases.iter().zip(answer) {
        assert_eq!(
            theirs["result"], "okay",
            "{name}: SolveSpace {}",
            theirs["result"]
        );
        let ours = solve(sk);
        assert_eq!(
            ours.dof as u64,
            theirs["dof"].as_u64().unwrap(),
            "{name}: dof"
        );
        if !well_posed {
            continue;
        }
        for e in &sk.entities {
            let a = values(&ours, &e.id);
            let b: Vec<f64> = theirs["entities"][&e.id]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap())
                .collect();
            assert_eq!(a.len(), b.len(), "{name}.{}", e.id);
            for (x, y) in a.iter().zip(&b) {
                worst = worst.max((x - y).abs());
                assert!(
                    (x - y).abs() <= ORACLE_TOL,
                    "{name}.{}: ours {a:?} vs SolveSpace {b:?}",
                    e.id
                );
            }
        }
    }
    eprintln!("largest coordinate difference vs SolveSpace: {worst:e} mm");
    let _ = (FRAC_PI_2, PI);
}
