//! Exact bounding boxes: closed forms for round solids, and for every fixture the box must
//! contain the fine mesh and touch it on all six sides (tight to the chord tolerance).

use glam::DVec3;
use kernel::bounds::exact_bbox;
use kernel::math::Frame;
use kernel::ops::{make_sphere, make_torus};
use kernel::tess::{tessellate, TessOptions};
use kernel::Tolerance;

#[test]
fn sphere_and_torus_boxes_are_exact_on_tilted_frames() {
    let tol = Tolerance::default();
    let frame = Frame::from_z_x(
        DVec3::new(1.0, 2.0, -3.0),
        DVec3::new(1.0, 2.0, 2.0),
        DVec3::X,
    )
    .unwrap();
    let (s, _) = make_sphere("s", frame, 7.0, &tol).unwrap();
    let b = exact_bbox(&s);
    assert!(
        (b.min - (frame.origin - DVec3::splat(7.0)))
            .abs()
            .max_element()
            < 1e-12,
        "{b:?}"
    );
    assert!(
        (b.max - (frame.origin + DVec3::splat(7.0)))
            .abs()
            .max_element()
            < 1e-12,
        "{b:?}"
    );
    // Torus about z': the half-extent along world axis k is R * sqrt(1 - z'_k^2) + r.
    let (big, r) = (10.0, 2.5);
    let (t, _) = make_torus("t", frame, big, r, &tol).unwrap();
    let b = exact_bbox(&t);
    for k in 0..3 {
        let half = big * (1.0 - frame.z[k] * frame.z[k]).sqrt() + r;
        assert!(
            (b.max[k] - (frame.origin[k] + half)).abs() < 1e-9,
            "axis {k}: {b:?}"
        );
        assert!(
            (b.min[k] - (frame.origin[k] - half)).abs() < 1e-9,
            "axis {k}: {b:?}"
        );
    }
}

#[test]
fn every_fixture_box_contains_and_touches_its_mesh() {
    let opts = TessOptions {
        chord_tol: 0.001,
        ..Default::default()
    };
    for f in kernel::fixtures::catalogue().unwrap() {
        let b = exact_bbox(&f.body);
        let m = tessellate(&f.body, &opts).unwrap();
        let mut lo = DVec3::INFINITY;
        let mut hi = DVec3::NEG_INFINITY;
        for &p in &m.positions {
            assert!(
                p.cmpge(b.min - DVec3::splat(1e-9)).all()
                    && p.cmple(b.max + DVec3::splat(1e-9)).all(),
                "{}: {p} outside {b:?}",
                f.name
            );
            lo = lo.min(p);
            hi = hi.max(p);
        }
        let gap = (lo - b.min).max_element().max((b.max - hi).max_element());
        assert!(
            gap <= opts.chord_tol * 1.01,
            "{}: box not tight by {gap}",
            f.name
        );
    }
}
