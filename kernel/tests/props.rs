//! Mass properties against closed forms and laws (issue 2 acceptance): every fixture of the
//! shared catalogue within 1e-9 relative (volume, area) and 1e-9 of the part size (centroid);
//! inertia tensors of box, cylinder and sphere against their formulas; convergence of the
//! quadrature; invariance under rigid motions written as primitives built on moved frames.

use std::f64::consts::PI;

use glam::{DMat3, DQuat, DVec3};
use kernel::check::check;
use kernel::fixtures::{catalogue, Fixture};
use kernel::math::Frame;
use kernel::props::{face_area, mass_properties, MassProps, PropsOptions};
use kernel::{ops, Body, Tolerance};

mod check_support;

/// The acceptance bound of issue 2.
const REL: f64 = 1e-9;

fn props(b: &Body) -> MassProps {
    let r = check(b, &Tolerance::default());
    assert!(r.is_valid(), "{r}");
    mass_properties(b, &PropsOptions::default()).expect("mass properties")
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

fn mat_close(a: &DMat3, b: &DMat3, scale: f64, eps: f64) -> bool {
    let d = *a - *b;
    d.to_cols_array().iter().all(|x| x.abs() <= eps * scale)
}

fn max_abs(m: &DMat3) -> f64 {
    m.to_cols_array().iter().fold(0.0f64, |a, x| a.max(x.abs()))
}

/// `|g|² E - g gᵀ`: the parallel-axis term per unit mass.
fn shift_term(g: DVec3) -> DMat3 {
    DMat3::from_diagonal(DVec3::splat(g.length_squared()))
        - DMat3::from_cols(g * g.x, g * g.y, g * g.z)
}

fn frame_matrix(f: &Frame) -> DMat3 {
    DMat3::from_cols(f.x, f.y, f.z)
}

#[test]
fn every_fixture_matches_its_closed_form() {
    let fixtures: Vec<Fixture> = catalogue().expect("catalogue builds");
    assert!(fixtures.len() >= 2);
    let mut bad = Vec::new();
    for fx in &fixtures {
        let m = props(&fx.body);
        let size = fx.body.bbox().diagonal();
        let (ev, ea) = (rel(m.volume, fx.exact.volume), rel(m.area, fx.exact.area));
        let ec = (m.centroid - fx.exact.centroid).length() / size;
        println!(
            "{:24} volume {:.3e} area {:.3e} centroid {:.3e} (estimate {:.1e}, {} refinements)",
            fx.name,
            ev,
            ea,
            ec,
            m.rel_error_estimate.unwrap_or(f64::NAN),
            m.refinements
        );
        if !(ev <= REL && ea <= REL && ec <= REL) {
            bad.push(format!(
                "{}: volume {ev:e} area {ea:e} centroid {ec:e}",
                fx.name
            ));
        }
    }
    assert!(
        bad.is_empty(),
        "fixtures off their closed form:\n{}",
        bad.join("\n")
    );
}

#[test]
fn quadrature_converges_and_estimates_its_error() {
    // Two independent orders agree far below the acceptance bound, and the reported estimate
    // is below it too.
    let hi = PropsOptions {
        order: 20,
        reference_order: None,
        ..PropsOptions::default()
    };
    for fx in catalogue().unwrap() {
        let a = props(&fx.body);
        let b = mass_properties(&fx.body, &hi).unwrap();
        let est = a
            .rel_error_estimate
            .expect("default options estimate the error");
        assert!(est <= REL, "{}: estimate {est:e}", fx.name);
        assert!(
            rel(a.volume, b.volume) <= 1e-11,
            "{}: {} vs {}",
            fx.name,
            a.volume,
            b.volume
        );
        assert!(
            rel(a.area, b.area) <= 1e-11,
            "{}: {} vs {}",
            fx.name,
            a.area,
            b.area
        );
        let s = max_abs(&b.inertia_centroid);
        assert!(
            mat_close(&a.inertia_centroid, &b.inertia_centroid, s, 1e-11),
            "{}",
            fx.name
        );
    }
}

#[test]
fn face_areas_add_up_to_the_body_area() {
    for fx in catalogue().unwrap() {
        let m = props(&fx.body);
        let sum: f64 = fx
            .body
            .topo
            .face_ids()
            .map(|f| face_area(&fx.body, f).unwrap())
            .sum();
        assert!(
            rel(sum, m.area) <= 1e-12,
            "{}: {sum} vs {}",
            fx.name,
            m.area
        );
        for f in fx.body.topo.face_ids() {
            assert!(
                face_area(&fx.body, f).unwrap() > 0.0,
                "{}: face {f:?}",
                fx.name
            );
        }
    }
}

#[test]
fn box_inertia_closed_form() {
    let tol = Tolerance::default();
    let (corner, s) = (DVec3::new(3.0, -4.0, 5.0), DVec3::new(2.0, 7.0, 11.0));
    let (b, _) = ops::make_box("b", corner, s, &tol).unwrap();
    let m = props(&b);
    let v = s.x * s.y * s.z;
    let ic = DMat3::from_diagonal(
        DVec3::new(
            s.y * s.y + s.z * s.z,
            s.x * s.x + s.z * s.z,
            s.x * s.x + s.y * s.y,
        ) * (v / 12.0),
    );
    let g = corner + 0.5 * s;
    let io = ic + shift_term(g) * v;
    assert!(rel(m.volume, v) <= 1e-13);
    assert!(
        mat_close(&m.inertia_centroid, &ic, max_abs(&ic), 1e-12),
        "{:?} vs {ic:?}",
        m.inertia_centroid
    );
    assert!(
        mat_close(&m.inertia_origin, &io, max_abs(&io), 1e-12),
        "{:?} vs {io:?}",
        m.inertia_origin
    );
}

#[test]
fn cylinder_inertia_closed_form_on_a_tilted_frame() {
    let tol = Tolerance::default();
    let f = Frame::from_z_x(
        DVec3::new(1.0, 2.0, -3.0),
        DVec3::new(-1.0, 2.0, 0.5),
        DVec3::new(0.0, 0.0, 1.0),
    )
    .unwrap();
    let (r, h) = (3.0, 8.0);
    let (b, _) = ops::make_cylinder("c", f, r, h, &tol).unwrap();
    let m = props(&b);
    let v = PI * r * r * h;
    let local = DMat3::from_diagonal(DVec3::new(
        v * (3.0 * r * r + h * h) / 12.0,
        v * (3.0 * r * r + h * h) / 12.0,
        v * r * r / 2.0,
    ));
    let rm = frame_matrix(&f);
    let ic = rm * local * rm.transpose();
    let g = f.origin + f.z * (h / 2.0);
    assert!(rel(m.volume, v) <= REL && rel(m.area, 2.0 * PI * r * (r + h)) <= REL);
    assert!((m.centroid - g).length() <= REL * h);
    assert!(
        mat_close(&m.inertia_centroid, &ic, max_abs(&ic), REL),
        "{:?} vs {ic:?}",
        m.inertia_centroid
    );
    let io = ic + shift_term(g) * v;
    assert!(mat_close(&m.inertia_origin, &io, max_abs(&io), REL));
}

#[test]
fn sphere_inertia_closed_form() {
    let tol = Tolerance::default();
    let f = Frame::from_z_x(
        DVec3::new(-2.0, 0.5, 4.0),
        DVec3::new(0.3, -1.0, 1.0),
        DVec3::X,
    )
    .unwrap();
    let r = 2.5;
    let (b, _) = ops::make_sphere("s", f, r, &tol).unwrap();
    let m = props(&b);
    let v = 4.0 / 3.0 * PI * r.powi(3);
    assert!(rel(m.volume, v) <= REL, "{}", m.volume);
    assert!(rel(m.area, 4.0 * PI * r * r) <= REL, "{}", m.area);
    assert!((m.centroid - f.origin).length() <= REL * r);
    let ic = DMat3::from_diagonal(DVec3::splat(0.4 * v * r * r));
    assert!(
        mat_close(&m.inertia_centroid, &ic, max_abs(&ic), REL),
        "{:?}",
        m.inertia_centroid
    );
    let io = ic + shift_term(f.origin) * v;
    assert!(mat_close(&m.inertia_origin, &io, max_abs(&io), REL));
}

/// A rigid motion applied to a frame: rotate about the world origin, then translate.
fn moved(f: Frame, q: DQuat, t: DVec3) -> Frame {
    Frame {
        origin: q * f.origin + t,
        x: q * f.x,
        y: q * f.y,
        z: q * f.z,
    }
}

#[test]
fn rigid_motion_keeps_volume_and_area_and_moves_centroid_and_inertia() {
    let tol = Tolerance::default();
    let q = DQuat::from_axis_angle(DVec3::new(1.0, -2.0, 0.7).normalize(), 0.9);
    let t = DVec3::new(12.0, -5.0, 30.0);
    let f0 = Frame::from_z_x(
        DVec3::new(0.5, 1.0, -1.0),
        DVec3::new(0.0, 1.0, 1.0),
        DVec3::X,
    )
    .unwrap();
    let f1 = moved(f0, q, t);
    type Make = fn(Frame) -> Body;
    let makers: [(&str, Make); 4] = [
        ("cylinder", |f| {
            ops::make_cylinder("c", f, 2.0, 5.0, &Tolerance::default())
                .unwrap()
                .0
        }),
        ("sphere", |f| {
            ops::make_sphere("s", f, 3.0, &Tolerance::default())
                .unwrap()
                .0
        }),
        ("cone", |f| {
            ops::make_cone("k", f, 3.0, 1.0, 4.0, &Tolerance::default())
                .unwrap()
                .0
        }),
        ("torus", |f| {
            ops::make_torus("t", f, 5.0, 1.5, &Tolerance::default())
                .unwrap()
                .0
        }),
    ];
    let rm = DMat3::from_quat(q);
    for (name, make) in makers {
        let (a, b) = (props(&make(f0)), props(&make(f1)));
        assert!(
            rel(b.volume, a.volume) <= 1e-12,
            "{name}: {} vs {}",
            b.volume,
            a.volume
        );
        assert!(rel(b.area, a.area) <= 1e-12, "{name}");
        let g = q * a.centroid + t;
        assert!(
            (b.centroid - g).length() <= 1e-12 * t.length(),
            "{name}: {} vs {g}",
            b.centroid
        );
        let i = rm * a.inertia_centroid * rm.transpose();
        assert!(
            mat_close(&b.inertia_centroid, &i, max_abs(&i), 1e-11),
            "{name}"
        );
    }
    // Translation of a box (axis-aligned by construction).
    let s = DVec3::new(1.0, 2.0, 3.0);
    let a = props(&ops::make_box("b", DVec3::ZERO, s, &tol).unwrap().0);
    let b = props(&ops::make_box("b", t, s, &tol).unwrap().0);
    assert!(rel(b.volume, a.volume) <= 1e-13 && rel(b.area, a.area) <= 1e-13);
    assert!((b.centroid - (a.centroid + t)).length() <= 1e-13 * t.length());
    assert!(mat_close(
        &b.inertia_centroid,
        &a.inertia_centroid,
        max_abs(&a.inertia_centroid),
        1e-12
    ));
}

#[test]
fn torus_and_cone_closed_forms() {
    let tol = Tolerance::default();
    let f = Frame::from_z_x(
        DVec3::new(1.0, 1.0, 1.0),
        DVec3::new(1.0, 0.0, 1.0),
        DVec3::Y,
    )
    .unwrap();
    let (big, r) = (6.0, 1.25);
    let m = props(&ops::make_torus("t", f, big, r, &tol).unwrap().0);
    assert!(
        rel(m.volume, 2.0 * PI * PI * big * r * r) <= REL,
        "{}",
        m.volume
    );
    assert!(rel(m.area, 4.0 * PI * PI * big * r) <= REL, "{}", m.area);
    assert!((m.centroid - f.origin).length() <= REL * big);
    // Solid torus: I_axis = V (R² + 3 r² / 4), I_perp = V (R² / 2 + 5 r² / 8).
    let v = 2.0 * PI * PI * big * r * r;
    let local = DMat3::from_diagonal(DVec3::new(
        v * (big * big / 2.0 + 5.0 * r * r / 8.0),
        v * (big * big / 2.0 + 5.0 * r * r / 8.0),
        v * (big * big + 0.75 * r * r),
    ));
    let rm = frame_matrix(&f);
    let ic = rm * local * rm.transpose();
    assert!(
        mat_close(&m.inertia_centroid, &ic, max_abs(&ic), REL),
        "{:?} vs {ic:?}",
        m.inertia_centroid
    );
    // Frustum r1 = 3, r2 = 1, h = 4: V = pi h (r1² + r1 r2 + r2²) / 3, lateral area
    // pi (r1 + r2) slant, centroid at h (r1² + 2 r1 r2 + 3 r2²) / (4 (r1² + r1 r2 + r2²)).
    let (r1, r2, h) = (3.0, 1.0, 4.0);
    let m = props(&ops::make_cone("k", f, r1, r2, h, &tol).unwrap().0);
    let slant = ((r1 - r2) * (r1 - r2) + h * h).sqrt();
    assert!(
        rel(m.volume, PI * h * (r1 * r1 + r1 * r2 + r2 * r2) / 3.0) <= REL,
        "{}",
        m.volume
    );
    assert!(
        rel(m.area, PI * (r1 * r1 + r2 * r2 + (r1 + r2) * slant)) <= REL,
        "{}",
        m.area
    );
    let zc = h * (r1 * r1 + 2.0 * r1 * r2 + 3.0 * r2 * r2) / (4.0 * (r1 * r1 + r1 * r2 + r2 * r2));
    assert!((m.centroid - (f.origin + f.z * zc)).length() <= REL * h);
}

#[test]
fn box_with_spherical_void() {
    // Volume, area, centroid and inertia subtract (area adds) exactly.
    let tol = Tolerance::default();
    let (corner, a) = (DVec3::new(-1.0, 2.0, 0.5), 10.0);
    let (outer, _) = ops::make_box("box", corner, DVec3::splat(a), &tol).unwrap();
    let (c2, r) = (corner + DVec3::new(4.0, 5.5, 6.0), 3.0);
    let (ball, _) = ops::make_sphere(
        "ball",
        Frame {
            origin: c2,
            ..Frame::WORLD
        },
        r,
        &tol,
    )
    .unwrap();
    let m = props(&check_support::with_void(&outer, &ball, true));
    let (v1, v2) = (a * a * a, 4.0 / 3.0 * PI * r.powi(3));
    let g1 = corner + DVec3::splat(a / 2.0);
    assert!(rel(m.volume, v1 - v2) <= REL, "{}", m.volume);
    assert!(
        rel(m.area, 6.0 * a * a + 4.0 * PI * r * r) <= REL,
        "{}",
        m.area
    );
    let g = (g1 * v1 - c2 * v2) / (v1 - v2);
    assert!(
        (m.centroid - g).length() <= REL * a,
        "{} vs {g}",
        m.centroid
    );
    let i1 = DMat3::from_diagonal(DVec3::splat(v1 * a * a / 6.0)) + shift_term(g1) * v1;
    let i2 = DMat3::from_diagonal(DVec3::splat(0.4 * v2 * r * r)) + shift_term(c2) * v2;
    let io = i1 - i2;
    assert!(
        mat_close(&m.inertia_origin, &io, max_abs(&io), REL),
        "{:?} vs {io:?}",
        m.inertia_origin
    );
    let ic = io - shift_term(g) * (v1 - v2);
    assert!(mat_close(&m.inertia_centroid, &ic, max_abs(&ic), REL));
}

#[test]
fn refinement_reaches_the_target_from_a_coarse_rule() {
    // A 3-point rule on pi/4 pieces is far from 1e-9 on a sphere; with a 2-point reference the
    // estimate drives halvings until the target is met, and the error really shrinks.
    let tol = Tolerance::default();
    let r = 2.0;
    let b = ops::make_sphere("s", Frame::WORLD, r, &tol).unwrap().0;
    let exact = 4.0 / 3.0 * PI * r.powi(3);
    let coarse = PropsOptions {
        order: 3,
        reference_order: None,
        ..PropsOptions::default()
    };
    let e0 = rel(mass_properties(&b, &coarse).unwrap().volume, exact);
    let adaptive = PropsOptions {
        order: 3,
        reference_order: Some(2),
        rtol: 1e-9,
        max_refinements: 8,
    };
    let m = mass_properties(&b, &adaptive).unwrap();
    let e1 = rel(m.volume, exact);
    println!(
        "order 3: unrefined {e0:e}, {} refinements {e1:e}, estimate {:e}",
        m.refinements,
        m.rel_error_estimate.unwrap()
    );
    assert!(e0 > 1e-8, "the coarse rule should be visibly off: {e0:e}");
    assert!(m.refinements >= 1);
    assert!(m.rel_error_estimate.unwrap() <= 1e-9);
    assert!(e1 <= 1e-9 && e1 < e0 / 100.0, "{e1:e} vs {e0:e}");
}
