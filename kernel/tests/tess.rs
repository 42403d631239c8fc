//! Acceptance tests of `kernel::tess` on every solid of the shared fixture catalogue:
//! closed and consistently oriented meshes (with and without merging coincident vertices),
//! no degenerate triangles, every mesh point within the chord tolerance of the exact surface
//! (measured by the surface's own point inversion, not by the mesher's estimate), normals
//! within the angle tolerance, and mesh volume and area converging to the closed-form values.

use std::collections::BTreeMap;

use glam::DVec3;
use kernel::fixtures::{catalogue, Fixture};
use kernel::tess::{tessellate, Mesh, TessError, TessOptions};
use kernel::{Body, Tolerance};

fn fixtures() -> Vec<Fixture> {
    let fx = catalogue().expect("catalogue builds");
    for f in &fx {
        let report = kernel::check::check(&f.body, &Tolerance::default());
        assert!(report.is_valid(), "fixture {} is invalid: {report}", f.name);
    }
    fx
}

/// Every directed edge used exactly once and its reverse exactly once: closed, manifold and
/// consistently oriented. Returns a description of the first problem.
fn closed_and_oriented(tris: &[[u32; 3]]) -> Result<(), String> {
    let mut directed: BTreeMap<(u32, u32), u32> = BTreeMap::new();
    for t in tris {
        for k in 0..3 {
            *directed.entry((t[k], t[(k + 1) % 3])).or_insert(0) += 1;
        }
    }
    for (&(a, b), &n) in &directed {
        if n != 1 {
            return Err(format!("directed edge {a}->{b} used {n} times"));
        }
        if directed.get(&(b, a)) != Some(&1) {
            return Err(format!("edge {a}->{b} has no opposite triangle"));
        }
    }
    Ok(())
}

/// Merges vertices closer than `eps` (as an STL reader would) and returns the new triangles.
fn merged_triangles(mesh: &Mesh, eps: f64) -> Vec<[u32; 3]> {
    let key = |p: DVec3| {
        (
            (p.x / eps).floor() as i64,
            (p.y / eps).floor() as i64,
            (p.z / eps).floor() as i64,
        )
    };
    let mut cells: BTreeMap<(i64, i64, i64), Vec<u32>> = BTreeMap::new();
    let mut remap = vec![0u32; mesh.positions.len()];
    let mut reps: Vec<DVec3> = Vec::new();
    for (i, &p) in mesh.positions.iter().enumerate() {
        let (x, y, z) = key(p);
        let mut found = None;
        'search: for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    if let Some(list) = cells.get(&(x + dx, y + dy, z + dz)) {
                        for &r in list {
                            if reps[r as usize].distance(p) <= eps {
                                found = Some(r);
                                break 'search;
                            }
                        }
                    }
                }
            }
        }
        remap[i] = found.unwrap_or_else(|| {
            reps.push(p);
            let r = (reps.len() - 1) as u32;
            cells.entry((x, y, z)).or_default().push(r);
            r
        });
    }
    mesh.triangles
        .iter()
        .map(|t| t.map(|i| remap[i as usize]))
        .collect()
}

struct Measured {
    /// Largest distance of a vertex, centroid or edge midpoint from its face's surface.
    max_dist: f64,
    /// Largest angle between a triangle's normal and the exact outward normal at its centroid.
    max_angle: f64,
    min_area: f64,
}

fn measure(body: &Body, mesh: &Mesh) -> Measured {
    let mut m = Measured {
        max_dist: 0.0,
        max_angle: 0.0,
        min_area: f64::INFINITY,
    };
    for fr in &mesh.faces {
        let s = body.surface(fr.face);
        let sign = if body.topo.face(fr.face).reversed {
            -1.0
        } else {
            1.0
        };
        for i in fr.triangles.clone() {
            let [a, b, c] = mesh.triangle(i);
            let centroid = (a + b + c) / 3.0;
            for p in [
                a,
                b,
                c,
                centroid,
                0.5 * (a + b),
                0.5 * (b + c),
                0.5 * (c + a),
            ] {
                m.max_dist = m.max_dist.max(s.distance(p));
            }
            let n = (b - a).cross(c - a);
            m.min_area = m.min_area.min(0.5 * n.length());
            let uv = s.invert(centroid);
            let exact = sign * s.normal(uv.x, uv.y);
            m.max_angle = m.max_angle.max(n.normalize().angle_between(exact));
        }
    }
    m
}

fn tess(body: &Body, chord: f64) -> Mesh {
    tessellate(body, &TessOptions::with_chord_tol(chord)).expect("tessellation succeeds")
}

#[test]
fn every_fixture_mesh_is_closed_and_oriented_without_merging() {
    for f in fixtures() {
        let mesh = tess(&f.body, 0.01);
        assert!(mesh.triangle_count() > 0, "{}", f.name);
        if let Err(e) = closed_and_oriented(&mesh.triangles) {
            panic!("{}: {e}", f.name);
        }
        for t in &mesh.triangles {
            assert!(
                t[0] != t[1] && t[1] != t[2] && t[0] != t[2],
                "{}: repeated corner {t:?}",
                f.name
            );
        }
        assert!(mesh.volume() > 0.0, "{}: inward mesh", f.name);
    }
}

#[test]
fn every_fixture_mesh_is_closed_after_merging_coincident_vertices() {
    for f in fixtures() {
        let mesh = tess(&f.body, 0.01);
        let merged = merged_triangles(&mesh, 1e-6);
        for t in &merged {
            assert!(
                t[0] != t[1] && t[1] != t[2] && t[0] != t[2],
                "{}: merging collapses {t:?}",
                f.name
            );
        }
        if let Err(e) = closed_and_oriented(&merged) {
            panic!("{} after merging: {e}", f.name);
        }
    }
}

#[test]
fn every_fixture_mesh_is_within_the_chord_and_angle_tolerances() {
    for f in fixtures() {
        for chord in [0.1, 0.01] {
            let opts = TessOptions::with_chord_tol(chord);
            let mesh = tessellate(&f.body, &opts).unwrap();
            let m = measure(&f.body, &mesh);
            println!(
                "{:<20} chord {chord:<5} triangles {:>7}  max dist {:.3e}  max angle {:.2} deg  min area {:.2e}",
                f.name,
                mesh.triangle_count(),
                m.max_dist,
                m.max_angle.to_degrees(),
                m.min_area
            );
            assert!(
                m.max_dist <= chord * (1.0 + 1e-6),
                "{} at {chord}: distance {}",
                f.name,
                m.max_dist
            );
            assert!(
                m.max_angle <= opts.angle_tol * (1.0 + 1e-6),
                "{} at {chord}: angle {}",
                f.name,
                m.max_angle.to_degrees()
            );
            assert!(
                m.min_area > 1e-12,
                "{} at {chord}: degenerate triangle (area {})",
                f.name,
                m.min_area
            );
            // Stored corner normals are unit, outward like the facet, and within the angle
            // tolerance of it (smooth shading agrees with the flat facets).
            for (i, ns) in mesh.normals.iter().enumerate() {
                let facet = mesh.facet_normal(i);
                for n in ns {
                    assert!((n.length() - 1.0).abs() < 1e-9, "{}: normal {n}", f.name);
                    let a = facet.angle_between(*n);
                    assert!(
                        a <= opts.angle_tol * (1.0 + 1e-6),
                        "{}: corner normal {} deg off",
                        f.name,
                        a.to_degrees()
                    );
                }
            }
            // The mesher's own estimate is an upper bound of the true distance.
            let est = mesh
                .faces
                .iter()
                .map(|r| r.max_deviation)
                .fold(0.0, f64::max);
            assert!(
                est <= chord * (1.0 + 1e-9),
                "{}: estimated deviation {est}",
                f.name
            );
        }
    }
}

#[test]
fn mesh_volume_and_area_converge_to_the_exact_values() {
    for f in fixtures() {
        let mut prev = f64::INFINITY;
        for chord in [0.1, 0.01, 0.001] {
            let mesh = tess(&f.body, chord);
            let dv = (mesh.volume() - f.exact.volume).abs();
            let da = (mesh.area() - f.exact.area).abs();
            let rel = dv / f.exact.volume;
            println!(
                "{:<20} chord {chord:<6} volume rel err {rel:.3e}  area rel err {:.3e}",
                f.name,
                da / f.exact.area
            );
            // Law: every mesh point is within `chord` of the surface, so the region between
            // the mesh and the exact boundary is at most area * chord thick everywhere.
            assert!(
                dv <= f.exact.area * chord,
                "{} at {chord}: volume error {dv}",
                f.name
            );
            // Shrinking the tolerance never makes the volume worse (exact solids stay exact).
            assert!(
                dv <= prev + 1e-9 * f.exact.volume,
                "{} at {chord}: {dv} after {prev}",
                f.name
            );
            // First-order convergence: an inscribed mesh's volume error is proportional to the
            // chord tolerance (sagitta), so ten times finer must be at least four times better.
            if chord == 0.001 && prev > 1e-9 * f.exact.volume {
                assert!(
                    dv <= 0.25 * prev,
                    "{}: {dv} at 0.001 after {prev} at 0.01",
                    f.name
                );
            }
            prev = dv;
        }
    }
}

#[test]
fn cylinder_mesh_volume_is_the_inscribed_prism() {
    // The side triangles join the two circle polylines, so the mesh is exactly the prism on
    // the inscribed n-gon: V = n/2 r^2 sin(2 pi / n) h, n the number of circle segments.
    let (r, h) = (2.5, 7.0);
    let frame =
        kernel::math::Frame::from_z(DVec3::new(1.0, 2.0, 3.0), DVec3::new(-1.0, 0.5, 0.2)).unwrap();
    let (body, _) = kernel::ops::make_cylinder("c", frame, r, h, &Tolerance::default()).unwrap();
    for chord in [0.1, 0.01, 0.001] {
        let mesh = tess(&body, chord);
        let on_bottom = mesh
            .positions
            .iter()
            .filter(|p| (**p - frame.origin).dot(frame.z).abs() < 1e-9)
            .count();
        let n = on_bottom as f64;
        let prism = 0.5 * n * r * r * (std::f64::consts::TAU / n).sin() * h;
        assert!(
            (mesh.volume() - prism).abs() < 1e-9 * prism,
            "chord {chord}: {} vs {prism}",
            mesh.volume()
        );
        // And n is the smallest count whose sagitta r (1 - cos(pi / n)) meets the tolerance.
        let sag = |n: f64| r * (1.0 - (std::f64::consts::PI / n).cos());
        let angle_ok = |n: f64| std::f64::consts::TAU / n <= 15f64.to_radians() + 1e-12;
        assert!(sag(n) <= chord && angle_ok(n));
        assert!(
            sag(n - 1.0) > chord || !angle_ok(n - 1.0),
            "chord {chord}: {n} segments is not minimal"
        );
    }
}

#[test]
fn face_ranges_tile_the_mesh_and_carry_the_face_names() {
    for f in fixtures() {
        let mesh = tess(&f.body, 0.01);
        assert_eq!(mesh.faces.len(), f.body.face_count(), "{}", f.name);
        let mut next = 0;
        for (i, r) in mesh.faces.iter().enumerate() {
            assert_eq!(r.face.index(), i);
            assert_eq!(&r.name, f.body.face_name(r.face));
            assert_eq!(r.triangles.start, next);
            assert!(
                !r.triangles.is_empty(),
                "{}: face {} has no triangles",
                f.name,
                r.name
            );
            next = r.triangles.end;
        }
        assert_eq!(next, mesh.triangle_count());
        assert_eq!(mesh.normals.len(), mesh.triangle_count());
        // Body vertices keep their index and position.
        for (i, v) in f.body.vertices.iter().enumerate() {
            assert_eq!(mesh.positions[i], v.point);
        }
    }
}

#[test]
fn tessellation_is_deterministic() {
    for f in fixtures() {
        let a = tess(&f.body, 0.01);
        let b = tess(&f.body, 0.01);
        assert_eq!(a, b, "{}", f.name);
    }
}

#[test]
fn box_mesh_is_exact_and_bounded_edges_are_respected() {
    let (body, _) = kernel::ops::make_box(
        "b",
        DVec3::ZERO,
        DVec3::new(10.0, 4.0, 3.0),
        &Tolerance::default(),
    )
    .unwrap();
    let mesh = tess(&body, 0.01);
    assert_eq!(mesh.triangle_count(), 12);
    assert!((mesh.volume() - 120.0).abs() < 1e-10);
    let opts = TessOptions {
        max_edge_len: Some(1.5),
        ..Default::default()
    };
    let mesh = tessellate(&body, &opts).unwrap();
    closed_and_oriented(&mesh.triangles).unwrap();
    assert!((mesh.volume() - 120.0).abs() < 1e-9);
    for i in 0..mesh.triangle_count() {
        let [a, b, c] = mesh.triangle(i);
        for (p, q) in [(a, b), (b, c), (c, a)] {
            assert!(p.distance(q) <= 1.5 + 1e-9, "edge {}", p.distance(q));
        }
    }
}

#[test]
fn bad_options_are_rejected_with_the_field_named() {
    let (body, _) =
        kernel::ops::make_box("b", DVec3::ZERO, DVec3::ONE, &Tolerance::default()).unwrap();
    let e = tessellate(&body, &TessOptions::with_chord_tol(-1.0)).unwrap_err();
    assert!(
        matches!(
            e,
            TessError::InvalidOption {
                what: "chord_tol",
                ..
            }
        ),
        "{e}"
    );
    let e = tessellate(
        &body,
        &TessOptions {
            angle_tol: 0.0,
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(
        matches!(
            e,
            TessError::InvalidOption {
                what: "angle_tol",
                ..
            }
        ),
        "{e}"
    );
}
