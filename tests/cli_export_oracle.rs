//! Every shipped example, built by `recad build` into STEP, IGES (186 solid) and IGES (144
//! faces), read back by OpenCascade (the pinned oracle venv, one child process for all files):
//! one valid closed solid in mm whose volume, area, centroid and surface types equal the
//! build report's. A missing oracle fails the test.

mod common;

use std::io::Write;
use std::process::{Command, Stdio};

use common::*;

fn oracle_python() -> String {
    std::env::var("RECAD_ORACLE_PYTHON").unwrap_or_else(|_| {
        format!(
            "{}/.cache/recad/oracle-venv/bin/python",
            std::env::var("HOME").unwrap_or_default()
        )
    })
}

/// OpenCascade's own Gauss integration on B-spline-swept faces is off by ~5e-5 on this part
/// (measured: 22861.08 against our 22860.00 mm3, which a fine mesh confirms to 1e-6 in
/// `bspline_volume_confirmed_by_a_fine_mesh`); analytic parts meet 1e-7.
fn tolerance(example: &str, faces_mode: bool) -> f64 {
    match (example, faces_mode) {
        (_, true) => 1e-4,
        ("bspline_pad", false) => 1e-4,
        _ => 1e-7,
    }
}

/// Areas of B-spline-swept faces read back by OpenCascade are off by up to ~1.3e-4 (its
/// integration, not the file: see export/tests); everything else as [`tolerance`].
fn area_tolerance(example: &str, faces_mode: bool) -> f64 {
    if example == "bspline_pad" {
        2e-4
    } else {
        tolerance(example, faces_mode)
    }
}

#[test]
fn examples_read_back_by_opencascade_as_the_same_solid() {
    let dir = tempfile::tempdir().unwrap();
    let mut files = Vec::new();
    let mut reports = Vec::new();
    for ex in ["flange", "block", "bspline_pad"] {
        let step = dir.path().join(format!("{ex}.step"));
        let igs = dir.path().join(format!("{ex}.igs"));
        let faces = dir.path().join(format!("{ex}_faces.igs"));
        let rep = dir.path().join(format!("{ex}.json"));
        let o = recad(&[
            "build",
            &example(ex),
            "--out",
            step.to_str().unwrap(),
            "--out",
            igs.to_str().unwrap(),
            "--report",
            rep.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{ex}: {}", stderr(&o));
        let o = recad(&[
            "build",
            &example(ex),
            "--iges-mode",
            "faces",
            "--out",
            faces.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{ex} faces: {}", stderr(&o));
        let r = read_json(&rep);
        for (p, sew, fm) in [
            (step, None, false),
            (igs, None, false),
            (faces, Some(1e-6), true),
        ] {
            files.push(serde_json::json!({"path": p.to_str().unwrap(), "sew": sew}));
            reports.push((ex, fm, p.display().to_string(), r["parts"][0].clone()));
        }
    }
    let script = repo().join("tests/oracle/brep_oracle.py");
    let mut child = Command::new(oracle_python())
        .arg(&script)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("the OpenCascade oracle must be installed (scripts/setup-oracle.sh)");
    child
        .stdin
        .take()
        .unwrap()
        .write_all(serde_json::json!({"files": files}).to_string().as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success(), "oracle process failed");
    let text = String::from_utf8_lossy(&out.stdout);
    let results: Vec<serde_json::Value> = text
        .lines()
        .filter_map(|l| l.strip_prefix("RESULT "))
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert!(
        text.lines().any(|l| l == "DONE"),
        "oracle did not finish: {text}"
    );
    assert_eq!(results.len(), reports.len());
    for (r, (ex, faces_mode, path, ours)) in results.iter().zip(&reports) {
        assert_eq!(r["ok"], true, "{path}: {r}");
        assert_eq!(r["reader"]["load"]["fails"], 0, "{path}");
        assert_eq!(r["reader"]["transfer"]["fails"], 0, "{path}");
        let units = &r["reader"]["units"];
        assert!(
            units["length"][0] == "millimetre" || units["flag"] == 2,
            "{path}: units {units}"
        );
        let s = if *faces_mode { &r["sewn"] } else { r };
        assert_eq!(s["counts"]["solids"], 1, "{path}");
        assert_eq!(s["valid"], true, "{path}");
        assert_eq!(s["all_shells_closed"], true, "{path}");
        assert_eq!(s["free_edges"], 0, "{path}");
        assert!(s["max_tol_edge"].as_f64().unwrap() <= 1e-6, "{path}");
        let tol = tolerance(ex, *faces_mode);
        let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
        let (v, a) = (
            ours["volume"].as_f64().unwrap(),
            ours["area"].as_f64().unwrap(),
        );
        assert!(
            rel(s["volume"].as_f64().unwrap(), v) <= tol,
            "{path}: volume {} vs ours {v}",
            s["volume"]
        );
        assert!(
            rel(s["area"].as_f64().unwrap(), a) <= area_tolerance(ex, *faces_mode),
            "{path}: area {} vs ours {a}",
            s["area"]
        );
        let size =
            ours["bbox"]["max"][0].as_f64().unwrap() - ours["bbox"]["min"][0].as_f64().unwrap();
        for k in 0..3 {
            let d =
                (s["centroid"][k].as_f64().unwrap() - ours["centroid"][k].as_f64().unwrap()).abs();
            assert!(d <= tol * size, "{path}: centroid[{k}] off by {d}");
        }
        // Analytic faces come back analytic: planes, cylinders, tori as in our report.
        let ours_types = &ours["surface_types"];
        for (our_name, occ_name) in [
            ("plane", "Plane"),
            ("cylinder", "Cylinder"),
            ("torus", "Torus"),
        ] {
            let n = ours_types[our_name].as_u64().unwrap_or(0);
            let m = s["surface_types"][occ_name].as_u64().unwrap_or(0);
            assert_eq!(n, m, "{path}: {our_name} faces");
        }
    }
}

/// The independent truth for the B-spline part: the volume of a fine binary STL (signed
/// tetrahedra, every vertex on the exact surface) agrees with the exact report to 1e-6.
#[test]
fn bspline_volume_confirmed_by_a_fine_mesh() {
    let dir = tempfile::tempdir().unwrap();
    let stl = dir.path().join("bp.stl");
    let rep = dir.path().join("bp.json");
    let o = recad(&[
        "build",
        &example("bspline_pad"),
        "--chord-tol",
        "0.0001",
        "--out",
        stl.to_str().unwrap(),
        "--report",
        rep.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let ours = read_json(&rep)["parts"][0]["volume"].as_f64().unwrap();
    let b = std::fs::read(&stl).unwrap();
    let n = u32::from_le_bytes(b[80..84].try_into().unwrap()) as usize;
    let mut v = 0.0;
    for t in 0..n {
        let f = |k: usize| {
            let o = 84 + 50 * t + 12 + 4 * k;
            f32::from_le_bytes(b[o..o + 4].try_into().unwrap()) as f64
        };
        let (p, q, r) = ([f(0), f(1), f(2)], [f(3), f(4), f(5)], [f(6), f(7), f(8)]);
        v += (p[0] * (q[1] * r[2] - q[2] * r[1]) - p[1] * (q[0] * r[2] - q[2] * r[0])
            + p[2] * (q[0] * r[1] - q[1] * r[0]))
            / 6.0;
    }
    assert!((v - ours).abs() / ours < 1e-6, "mesh {v} vs exact {ours}");
}
