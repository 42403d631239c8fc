//! Round primitives (cone, sphere, torus) and the box and cylinder: topology, exact pcurves,
//! names, mass properties against closed forms, bad sizes; and the catalogue fixtures they
//! feed, checked against their own closed-form formulas.

mod revolve_support;

use std::f64::consts::PI;

use glam::DVec3;
use kernel::math::Frame;
use kernel::ops::{make_cone, make_cylinder, make_sphere, make_torus};
use kernel::KernelError;
use revolve_support::*;

fn tilted() -> Frame {
    Frame::from_z_x(
        DVec3::new(1.0, -2.0, 0.5),
        DVec3::new(1.0, 1.0, 2.0),
        DVec3::X,
    )
    .unwrap()
}

#[test]
fn cone_frustum() {
    let f = tilted();
    let (r1, r2, h) = (5.0, 2.0, 7.0);
    let (b, hist) = make_cone("cone1", f, r1, r2, h, &tol()).unwrap();
    assert_valid(&b);
    assert_eq!(counts(&b), (3, 3, 2)); // two circles and the seam
    assert_eq!(kinds(&b), ["cone", "plane", "plane"]);
    let names = face_names(&b);
    for n in ["cone1.side", "cone1.bottom", "cone1.top"] {
        assert!(names.contains(n), "{names:?}");
    }
    assert_eq!(
        hist.entries.len(),
        b.face_count() + b.edge_count() + b.vertex_count()
    );
    let s = (h * h + (r1 - r2) * (r1 - r2)).sqrt();
    let v = PI * h * (r1 * r1 + r1 * r2 + r2 * r2) / 3.0;
    let area = PI * (r1 + r2) * s + PI * (r1 * r1 + r2 * r2);
    let zc = h * (r1 * r1 + 2.0 * r1 * r2 + 3.0 * r2 * r2) / (4.0 * (r1 * r1 + r1 * r2 + r2 * r2));
    assert_mass(&b, v, area, f.origin + f.z * zc, h);
    // The seam lies at u = 0: in the frame's x-z half-plane.
    for p in b.vertices.iter().map(|v| v.point) {
        let l = f.to_local(p);
        assert!(l.y.abs() < 1e-12 && l.x > 0.0, "{l}");
    }
}

#[test]
fn cone_with_apex_top_and_bottom() {
    let f = tilted();
    let (r, h): (f64, f64) = (3.0, 8.0);
    let s = (r * r + h * h).sqrt();
    for (r1, r2, zc, role) in [
        (r, 0.0, h / 4.0, "cone1.bottom"),
        (0.0, r, 0.75 * h, "cone1.top"),
    ] {
        let (b, _) = make_cone("cone1", f, r1, r2, h, &tol()).unwrap();
        assert_valid(&b);
        assert_eq!(counts(&b), (2, 3, 2));
        assert_eq!(b.topo.edges.iter().filter(|e| e.degenerate).count(), 1);
        assert!(face_names(&b).contains(role));
        assert_mass(
            &b,
            PI * r * r * h / 3.0,
            PI * r * r + PI * r * s,
            f.origin + f.z * zc,
            h,
        );
    }
}

#[test]
fn equal_radii_give_the_cylinder() {
    let f = tilted();
    let (c, _) = make_cone("c", f, 2.0, 2.0, 5.0, &tol()).unwrap();
    let (y, _) = make_cylinder("c", f, 2.0, 5.0, &tol()).unwrap();
    assert_valid(&c);
    assert_eq!(kinds(&c), kinds(&y));
    assert_eq!(counts(&c), counts(&y));
    assert_eq!(face_names(&c), face_names(&y));
    assert!(rel_close(mass(&c).volume, mass(&y).volume, REL));
}

#[test]
fn sphere() {
    let f = tilted();
    let r = 4.25;
    let (b, _) = make_sphere("sph1", f, r, &tol()).unwrap();
    assert_valid(&b);
    assert_eq!(counts(&b), (1, 3, 2));
    assert_eq!(kinds(&b), ["sphere"]);
    assert!(face_names(&b).contains("sph1.side"));
    // The poles are on the frame's z axis.
    for v in &b.vertices {
        assert!((v.point - f.origin).cross(f.z).length() < 1e-12);
    }
    assert_mass(
        &b,
        4.0 / 3.0 * PI * r.powi(3),
        4.0 * PI * r * r,
        f.origin,
        r,
    );
}

#[test]
fn torus() {
    let f = tilted();
    let (big, r) = (7.0, 2.0);
    let (b, _) = make_torus("tor1", f, big, r, &tol()).unwrap();
    assert_valid(&b);
    assert_eq!(counts(&b), (1, 2, 1));
    assert_eq!(kinds(&b), ["torus"]);
    assert!(face_names(&b).contains("tor1.side"));
    assert_mass(
        &b,
        2.0 * PI * PI * big * r * r,
        4.0 * PI * PI * big * r,
        f.origin,
        big,
    );
}

#[test]
fn names_do_not_depend_on_dimensions() {
    let f = tilted();
    let a = make_cone("c", f, 5.0, 2.0, 7.0, &tol()).unwrap().0;
    let b = make_cone("c", f, 9.0, 1.0, 3.0, &tol()).unwrap().0;
    assert_eq!(all_names(&a), all_names(&b));
    let a = make_torus("t", f, 5.0, 2.0, &tol()).unwrap().0;
    let b = make_torus("t", f, 9.0, 1.0, &tol()).unwrap().0;
    assert_eq!(all_names(&a), all_names(&b));
}

#[test]
fn bad_sizes_are_invalid_parameters() {
    let f = tilted();
    let t = tol();
    let bad = |r: kernel::error::Result<(kernel::Body, kernel::name::History)>| {
        matches!(r, Err(KernelError::InvalidParameter { .. }))
    };
    assert!(bad(make_cone("c", f, -1.0, 2.0, 3.0, &t)));
    assert!(bad(make_cone("c", f, 1.0, f64::NAN, 3.0, &t)));
    assert!(bad(make_cone("c", f, 0.0, 0.0, 3.0, &t)));
    assert!(bad(make_cone("c", f, 1.0, 2.0, 0.0, &t)));
    assert!(bad(make_cone("c", f, 1.0, 2.0, -3.0, &t)));
    assert!(bad(make_cone("c", f, 1.0, 2.0, f64::INFINITY, &t)));
    assert!(bad(make_sphere("s", f, 0.0, &t)));
    assert!(bad(make_sphere("s", f, -2.0, &t)));
    assert!(bad(make_sphere("s", f, f64::NAN, &t)));
    assert!(bad(make_torus("t", f, 2.0, 0.0, &t)));
    assert!(bad(make_torus("t", f, 2.0, 2.0, &t)));
    assert!(bad(make_torus("t", f, 1.0, 2.0, &t)));
    assert!(bad(make_torus("t", f, f64::NAN, 1.0, &t)));
}

/// The round and revolved fixtures of the shared catalogue: valid, and their mass properties
/// agree with the closed forms written in the catalogue.
#[test]
fn round_and_revolved_fixtures_match_their_closed_forms() {
    let cat = kernel::fixtures::catalogue().unwrap();
    let ours = [
        "cone_frustum",
        "cone_apex",
        "sphere",
        "torus",
        "revolve_rect_120",
        "revolve_flange",
    ];
    for name in ours {
        let fx = cat
            .iter()
            .find(|f| f.name == name)
            .unwrap_or_else(|| panic!("fixture {name} missing"));
        assert_valid(&fx.body);
        let size = fx.body.bbox().max.distance(fx.body.bbox().min);
        assert_mass(
            &fx.body,
            fx.exact.volume,
            fx.exact.area,
            fx.exact.centroid,
            size,
        );
    }
}
