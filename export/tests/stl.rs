//! STL writer tests: binary and ASCII round trips through a tiny independent reader, the
//! header rule, determinism, watertightness of the written file, and atomic writes.

use std::collections::BTreeMap;
use std::path::Path;

use export::{stl_bytes, write_body_stl, write_stl, ExportError, StlFormat, StlOptions};
use kernel::fixtures::catalogue;
use kernel::math::DVec3;
use kernel::tess::{tessellate, Mesh, TessOptions};
use kernel::Tolerance;

/// One facet as read back: normal and three corners.
type Facet = [[f32; 3]; 4];

/// A minimal binary STL reader: header, count, 50-byte facets.
fn read_binary(bytes: &[u8]) -> (Vec<u8>, Vec<Facet>) {
    assert!(bytes.len() >= 84, "too short");
    let header = bytes[..80].to_vec();
    let n = u32::from_le_bytes(bytes[80..84].try_into().unwrap()) as usize;
    assert_eq!(
        bytes.len(),
        84 + 50 * n,
        "size does not match the facet count"
    );
    let f = |o: usize| f32::from_le_bytes(bytes[o..o + 4].try_into().unwrap());
    let facets = (0..n)
        .map(|i| {
            let o = 84 + 50 * i;
            assert_eq!(&bytes[o + 48..o + 50], &[0, 0], "attribute");
            [0, 1, 2, 3].map(|k| [f(o + 12 * k), f(o + 12 * k + 4), f(o + 12 * k + 8)])
        })
        .collect();
    (header, facets)
}

/// A minimal ASCII STL reader (token based, strict about the keywords).
fn read_ascii(text: &str) -> (String, Vec<Facet>) {
    let mut tok = text.split_whitespace();
    assert_eq!(tok.next(), Some("solid"));
    let name = tok.next().unwrap().to_string();
    let mut facets = Vec::new();
    let num = |t: &mut std::str::SplitWhitespace| -> [f32; 3] {
        [0, 1, 2].map(|_| t.next().unwrap().parse::<f32>().unwrap())
    };
    loop {
        match tok.next() {
            Some("facet") => {
                assert_eq!(tok.next(), Some("normal"));
                let n = num(&mut tok);
                assert_eq!((tok.next(), tok.next()), (Some("outer"), Some("loop")));
                let mut v = [[0.0; 3]; 3];
                for c in &mut v {
                    assert_eq!(tok.next(), Some("vertex"));
                    *c = num(&mut tok);
                }
                assert_eq!(
                    (tok.next(), tok.next()),
                    (Some("endloop"), Some("endfacet"))
                );
                facets.push([n, v[0], v[1], v[2]]);
            }
            Some("endsolid") => {
                assert_eq!(tok.next(), Some(name.as_str()));
                assert_eq!(tok.next(), None);
                return (name, facets);
            }
            other => panic!("unexpected token {other:?}"),
        }
    }
}

/// What the facets should be: corners and flat normals of the mesh as f32.
fn expected(mesh: &Mesh) -> Vec<Facet> {
    let f = |v: DVec3| [v.x as f32, v.y as f32, v.z as f32];
    (0..mesh.triangle_count())
        .map(|i| {
            let [a, b, c] = mesh.triangle(i);
            let n = (b - a).cross(c - a).normalize();
            [f(n), f(a), f(b), f(c)]
        })
        .collect()
}

fn meshes() -> Vec<(&'static str, Mesh)> {
    catalogue()
        .unwrap()
        .into_iter()
        .map(|f| {
            (
                f.name,
                tessellate(&f.body, &TessOptions::default()).unwrap(),
            )
        })
        .collect()
}

#[test]
fn binary_round_trip_is_exact() {
    for (name, mesh) in meshes() {
        let opts = StlOptions {
            format: StlFormat::Binary,
            name: name.to_string(),
        };
        let bytes = stl_bytes(&mesh, &opts).unwrap();
        let (header, facets) = read_binary(&bytes);
        assert!(!header.starts_with(b"solid"));
        assert!(String::from_utf8_lossy(&header).contains(name));
        assert_eq!(facets, expected(&mesh), "{name}");
    }
}

#[test]
fn ascii_round_trip_is_exact() {
    for (name, mesh) in meshes() {
        let opts = StlOptions {
            format: StlFormat::Ascii,
            name: format!("part {name}"),
        };
        let text = String::from_utf8(stl_bytes(&mesh, &opts).unwrap()).unwrap();
        let (solid, facets) = read_ascii(&text);
        assert_eq!(solid, format!("part_{name}"));
        // Shortest round-trip formatting: the f32 values come back bit for bit.
        assert_eq!(facets, expected(&mesh), "{name}");
    }
}

#[test]
fn binary_header_never_starts_with_solid() {
    let mesh = &meshes()[0].1;
    let bytes = stl_bytes(
        mesh,
        &StlOptions {
            format: StlFormat::Binary,
            name: "solid block".into(),
        },
    )
    .unwrap();
    assert!(!bytes.starts_with(b"solid"));
    assert!(String::from_utf8_lossy(&bytes[..80]).contains("solid block"));
}

#[test]
fn written_files_are_byte_identical_across_runs() {
    let d = tempfile::tempdir().unwrap();
    for format in [StlFormat::Binary, StlFormat::Ascii] {
        let opts = StlOptions {
            format,
            name: "det".into(),
        };
        for f in catalogue().unwrap() {
            let a = d.path().join("a.stl");
            let b = d.path().join("b.stl");
            // Tessellate separately for each file: the whole pipeline must be deterministic.
            write_stl(
                &tessellate(&f.body, &TessOptions::default()).unwrap(),
                &a,
                &opts,
            )
            .unwrap();
            write_stl(
                &tessellate(&f.body, &TessOptions::default()).unwrap(),
                &b,
                &opts,
            )
            .unwrap();
            assert_eq!(
                std::fs::read(&a).unwrap(),
                std::fs::read(&b).unwrap(),
                "{} {format:?}",
                f.name
            );
        }
    }
}

#[test]
fn written_binary_stl_is_closed_after_merging_equal_vertices() {
    // What a downstream reader sees: facets only. Equal f32 corners merge into one vertex and
    // every edge must then be used once in each direction.
    for (name, mesh) in meshes() {
        let (_, facets) = read_binary(&stl_bytes(&mesh, &StlOptions::default()).unwrap());
        let mut ids: BTreeMap<[u32; 3], u32> = BTreeMap::new();
        let mut id = |v: [f32; 3]| {
            let n = ids.len() as u32;
            *ids.entry(v.map(f32::to_bits)).or_insert(n)
        };
        let mut directed: BTreeMap<(u32, u32), u32> = BTreeMap::new();
        for f in &facets {
            let t = [id(f[1]), id(f[2]), id(f[3])];
            for k in 0..3 {
                *directed.entry((t[k], t[(k + 1) % 3])).or_insert(0) += 1;
            }
        }
        for (&(a, b), &n) in &directed {
            assert_eq!(n, 1, "{name}: edge {a}->{b} used {n} times");
            assert_eq!(
                directed.get(&(b, a)),
                Some(&1),
                "{name}: edge {a}->{b} is open"
            );
        }
    }
}

#[test]
fn a_write_into_a_missing_directory_fails_and_leaves_no_file() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("missing").join("part.stl");
    let e = write_stl(&meshes()[0].1, &p, &StlOptions::default()).unwrap_err();
    assert!(
        matches!(&e, ExportError::Io { path, .. } if path == &p),
        "{e}"
    );
    assert!(e.to_string().contains("part.stl"), "{e}");
    assert!(!p.exists());
    assert!(!d.path().join("missing").exists());
}

fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn a_failed_write_leaves_the_last_good_file_untouched() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("part.stl");
    let good = meshes().remove(0).1;
    write_stl(&good, &p, &StlOptions::default()).unwrap();
    let before = std::fs::read(&p).unwrap();
    // A mesh with a non-finite coordinate and one with a dangling index are both refused.
    let mut bad = good.clone();
    bad.positions[0].x = f64::NAN;
    assert!(matches!(
        write_stl(&bad, &p, &StlOptions::default()),
        Err(ExportError::NonFinite { .. })
    ));
    let mut dangling = good.clone();
    dangling.triangles[0][1] = u32::MAX;
    assert!(matches!(
        write_stl(&dangling, &p, &StlOptions::default()),
        Err(ExportError::InvalidMesh(_))
    ));
    // A directory in the way of the target: the rename fails after the data was written.
    let blocked = d.path().join("dir.stl");
    std::fs::create_dir(&blocked).unwrap();
    assert!(matches!(
        write_stl(&good, &blocked, &StlOptions::default()),
        Err(ExportError::Io { .. })
    ));
    assert_eq!(std::fs::read(&p).unwrap(), before);
    assert_eq!(
        entries(d.path()),
        vec!["dir.stl".to_string(), "part.stl".to_string()],
        "no temporary left"
    );
}

#[test]
fn an_empty_mesh_is_refused() {
    let e = stl_bytes(&Mesh::default(), &StlOptions::default()).unwrap_err();
    assert!(matches!(e, ExportError::Empty(_)), "{e}");
}

#[test]
fn write_body_stl_checks_tessellates_and_writes() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("box.stl");
    let f = catalogue().unwrap().remove(0);
    write_body_stl(
        "box",
        &f.body,
        &p,
        &TessOptions::default(),
        &StlOptions::default(),
        &Tolerance::default(),
    )
    .unwrap();
    let (_, facets) = read_binary(&std::fs::read(&p).unwrap());
    // Volume of the read-back facets (signed tetrahedra) equals the exact volume for a box.
    let v: f64 = facets
        .iter()
        .map(|f| {
            let [a, b, c] =
                [f[1], f[2], f[3]].map(|p| DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64));
            a.dot(b.cross(c)) / 6.0
        })
        .sum();
    assert!(
        (v - f.exact.volume).abs() < 1e-4 * f.exact.volume,
        "{v} vs {}",
        f.exact.volume
    );
}
