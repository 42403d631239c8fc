//! Every catalogue solid written as STEP, IGES 186 and IGES 144 and read back by OpenCascade
//! 7.9.3 (one Python process for all files): zero reader failures, millimetres, one valid
//! closed solid without free edges, edge tolerances at most 1e-6, analytic surface and curve
//! types preserved, and volume, area, centroid and box equal to `kernel::props` within 1e-7
//! (STEP, IGES solid) or 1e-4 (IGES faces, after sewing at 1e-6).

mod common;

use std::path::PathBuf;

use common::*;
use export::{ExportOptions, IgesMode, Part};

/// The sewing tolerance the faces mode must close at (the issue asks 1e-5 or finer).
const SEW_TOL: f64 = 1e-6;

#[test]
fn catalogue_round_trips_through_opencascade() {
    let fixtures = kernel::fixtures::catalogue().expect("catalogue");
    assert!(fixtures.len() >= 2);
    let dir = tempfile::tempdir().unwrap();
    let mut files: Vec<(PathBuf, Option<f64>)> = Vec::new();
    for fx in &fixtures {
        let part = Part::new(fx.name, &fx.body);
        let opts = ExportOptions::default();
        let step = dir.path().join(format!("{}.step", fx.name));
        export::write_step(&[part.clone()], &step, &opts)
            .unwrap_or_else(|e| panic!("{}: {e}", fx.name));
        let igs = dir.path().join(format!("{}.igs", fx.name));
        export::write_iges(&[part.clone()], &igs, &opts)
            .unwrap_or_else(|e| panic!("{}: {e}", fx.name));
        let faces = dir.path().join(format!("{}_faces.igs", fx.name));
        let fopts = ExportOptions {
            iges_mode: IgesMode::Faces,
            ..ExportOptions::default()
        };
        export::write_iges(&[part], &faces, &fopts).unwrap_or_else(|e| panic!("{}: {e}", fx.name));
        files.extend([(step, None), (igs, None), (faces, Some(SEW_TOL))]);
    }
    let results = read_back(&files);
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
