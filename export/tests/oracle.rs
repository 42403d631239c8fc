//! Every catalogue solid written as STEP, IGES 186 and IGES 144 and read back by OpenCascade
//! 7.9.3 (one Python process for all files): zero reader failures, millimetres, one valid
//! closed solid without free edges, edge tolerances at most 1e-6, analytic surface and curve
//! types preserved, and volume, area, centroid and box equal to `kernel::props` within 1e-7
//! (STEP, IGES solid) or 1e-4 (IGES faces, after sewing at 1e-6). Where OpenCascade's own
//! integration cannot reach that (swept and B-spline faces, see `common::GPROP_*`), the
//! measured GProp limit is the tolerance. Also: a two-part file with colours through XCAF, and
//! file sizes against OpenCascade's writers.

mod common;

use std::path::PathBuf;

use common::*;
use export::{ExportOptions, IgesMode, Part};

/// The sewing tolerance the faces mode must close at (the issue asks 1e-5 or finer).
const SEW_TOL: f64 = 1e-6;

#[test]
fn catalogue_round_trips_through_opencascade() {
    let mut fixtures = kernel::fixtures::catalogue().expect("catalogue");
    fixtures.extend(common::bspline_bodies());
    assert!(fixtures.len() >= 2);
    let dir = tempfile::tempdir().unwrap();
    let mut files: Vec<(PathBuf, Option<f64>)> = Vec::new();
    for fx in &fixtures {
        let part = Part::new(fx.name, &fx.body);
        let opts = ExportOptions::default();
        let step = dir.path().join(format!("{}.step", fx.name));
        export::write_step(std::slice::from_ref(&part), &step, &opts)
            .unwrap_or_else(|e| panic!("{}: {e}", fx.name));
        let igs = dir.path().join(format!("{}.igs", fx.name));
        export::write_iges(std::slice::from_ref(&part), &igs, &opts)
            .unwrap_or_else(|e| panic!("{}: {e}", fx.name));
        let faces = dir.path().join(format!("{}_faces.igs", fx.name));
        let fopts = ExportOptions {
            iges_mode: IgesMode::Faces,
            ..ExportOptions::default()
        };
        export::write_iges(&[part], &faces, &fopts).unwrap_or_else(|e| panic!("{}: {e}", fx.name));
        if fx.name == "box_rational_top" {
            let text = std::fs::read_to_string(&step).unwrap();
            assert!(
                text.contains("RATIONAL_B_SPLINE_SURFACE(((1.,1.,1.),(1.,1.,1.)))"),
                "rational complex form written"
            );
        }
        files.extend([(step, None), (igs, None), (faces, Some(SEW_TOL))]);
    }
    let results = read_back(&files);
    // RECAD_KEEP=1 keeps the written files for inspection (the path is printed).
    if std::env::var_os("RECAD_KEEP").is_some() {
        println!("files kept in {:?}", dir.path());
        let _ = dir.keep();
    }
    for (k, fx) in fixtures.iter().enumerate() {
        let ours = ours(&fx.body);
        // Our reference itself against the fixture's closed form.
        assert!(
            (ours.volume - fx.exact.volume).abs() <= 1e-9 * fx.exact.volume,
            "{}: props volume",
            fx.name
        );
        let exact_box = edge_box_is_exact(&fx.body);
        let surf = expected_surface_types(&fx.body);
        let curves = expected_curve_types(&fx.body);
        for (j, kind) in ["step", "iges186", "iges144"].iter().enumerate() {
            let r = &results[3 * k + j];
            let label = format!("{} ({kind})", fx.name);
            assert_read_clean(&label, r);
            let (shape, rel) = if *kind == "iges144" {
                let s = &r["sewn"];
                assert_eq!(
                    s["sewing"]["open_shells"].as_u64(),
                    Some(0),
                    "{label}: sewing left open shells"
                );
                (s, 1e-4)
            } else {
                (r, 1e-7)
            };
            assert_solid_matches(&label, shape, &ours, &fx.body, rel, exact_box);
            assert_eq!(
                histogram(&shape["surface_types"], ""),
                surf,
                "{label}: surface types"
            );
            assert_eq!(
                histogram(&shape["curve_types"], "Degenerated"),
                curves,
                "{label}: curve types"
            );
            println!(
                "{label}: volume {:.12} (ours {:.12}), area {:.12} (ours {:.12}), max edge tol {:e}",
                f(shape, "volume"),
                ours.volume,
                f(shape, "area"),
                ours.area,
                f(shape, "max_tol_edge")
            );
        }
    }
}

/// Runs tests/oracle/occ_writers.py with `req`; one JSON per item.
fn occ_writers(req: &serde_json::Value) -> Vec<serde_json::Value> {
    use std::io::Write;
    let mut child = std::process::Command::new(oracle_python())
        .arg(repo_root().join("tests/oracle/occ_writers.py"))
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("start occ_writers.py");
    child
        .stdin
        .take()
        .unwrap()
        .write_all(req.to_string().as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.lines().any(|l| l == "DONE"),
        "occ_writers.py failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    text.lines()
        .filter_map(|l| l.strip_prefix("RESULT "))
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

/// Our files against OpenCascade's own writers on the same parts built by build123d (the
/// catalogue's box and tilted cylinder): ours must be no larger than 1.5 times theirs.
#[test]
fn file_sizes_within_one_and_a_half_times_opencascade() {
    let cat = kernel::fixtures::catalogue().unwrap();
    let bx = cat.iter().find(|f| f.name == "box").unwrap();
    let cyl = cat.iter().find(|f| f.name == "cylinder_tilted").unwrap();
    let dir = tempfile::tempdir().unwrap();
    let d = |s: &str| dir.path().join(s).to_string_lossy().into_owned();
    // The cylinder's frame from its side face.
    let kernel::geom::Surface::Cylinder(c) = cyl.body.surfaces[0] else {
        panic!("cylinder side first")
    };
    let req = serde_json::json!({"build": [
        {"kind": "box", "corner": [-1.0, 2.0, 3.0], "size": [10.0, 20.0, 30.0], "out": d("occ_box")},
        {"kind": "cylinder", "origin": c.frame.origin.to_array(), "x": c.frame.x.to_array(), "z": c.frame.z.to_array(),
         "radius": c.radius, "height": 12.0, "out": d("occ_cyl")},
    ]});
    let theirs = occ_writers(&req);
    for (fx, occ) in [(bx, &theirs[0]), (cyl, &theirs[1])] {
        assert_eq!(
            occ["faces"].as_u64(),
            Some(fx.body.face_count() as u64),
            "{}: same part",
            fx.name
        );
        let part = [Part::new(fx.name, &fx.body)];
        let opts = ExportOptions::default();
        let step = export::step::to_string(&part, "p.step", &opts)
            .unwrap()
            .len() as f64;
        let iges = export::iges::to_string(&part, "p.igs", &opts)
            .unwrap()
            .len() as f64;
        let (os, oi) = (
            occ["step_bytes"].as_f64().unwrap(),
            occ["iges_bytes"].as_f64().unwrap(),
        );
        println!("{}: STEP ours {step} B, OpenCascade {os} B (ratio {:.3}); IGES 186 ours {iges} B, OpenCascade {oi} B (ratio {:.3})", fx.name, step / os, iges / oi);
        assert!(step <= 1.5 * os, "{}: STEP {step} > 1.5 x {os}", fx.name);
        assert!(iges <= 1.5 * oi, "{}: IGES {iges} > 1.5 x {oi}", fx.name);
    }
}

/// Two parts in one file, with a part colour and a face colour: OpenCascade reads two valid
/// solids whose volumes are ours, XCAF sees both product names and both colours; the IGES
/// file of the same parts reads as two solids too.
#[test]
fn several_parts_names_and_colours_read_back() {
    let cat = kernel::fixtures::catalogue().unwrap();
    let (bx, cyl) = (&cat[0], &cat[1]);
    let mut a = Part::new("bracket_A", &bx.body);
    a.colour = Some(export::Colour::new(1.0, 0.0, 0.0));
    let mut b = Part::new("pin_B", &cyl.body);
    b.face_colours = vec![Some(export::Colour::new(0.0, 0.5, 1.0))];
    let dir = tempfile::tempdir().unwrap();
    let step = dir.path().join("two.step");
    let igs = dir.path().join("two.igs");
    export::write_step(&[a.clone(), b.clone()], &step, &ExportOptions::default()).unwrap();
    export::write_iges(&[a, b], &igs, &ExportOptions::default()).unwrap();
    let r = read_back_items(&[
        serde_json::json!({"path": step, "xcaf": true}),
        serde_json::json!({"path": igs}),
    ]);
    let total = ours(&bx.body).volume + ours(&cyl.body).volume;
    for (label, res) in [("two.step", &r[0]), ("two.igs", &r[1])] {
        assert_read_clean(label, res);
        assert_eq!(res["counts"]["solids"].as_u64(), Some(2), "{label}");
        assert_eq!(res["valid"].as_bool(), Some(true), "{label}");
        assert!(
            (f(res, "volume") - total).abs() <= 1e-7 * total,
            "{label}: {} vs {total}",
            f(res, "volume")
        );
    }
    let x = &r[0]["xcaf"];
    let products: Vec<&str> = x["products"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|v| v.as_str())
        .collect();
    assert!(
        products.contains(&"bracket_A") && products.contains(&"pin_B"),
        "{x}"
    );
    let has = |key: &str, c: [f64; 3]| {
        x[key]
            .as_array()
            .unwrap()
            .iter()
            .any(|v| (0..3).all(|k| (v[k].as_f64().unwrap() - c[k]).abs() < 1e-6))
    };
    assert!(
        has("solid_colours", [1.0, 0.0, 0.0]) || has("face_colours", [1.0, 0.0, 0.0]),
        "part colour: {x}"
    );
    assert!(has("face_colours", [0.0, 0.5, 1.0]), "face colour: {x}");
}
