//! Bad files and degenerate clouds give typed errors naming the file, never panics.

use recon::io::{read_cloud, write_ply, PlyEncoding};
use recon::knn::KnnGraph;
use recon::{PointCloud, ReconError};
use std::path::Path;

fn write(dir: &Path, name: &str, bytes: &[u8]) -> std::path::PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

fn inner(e: &ReconError) -> &ReconError {
    match e {
        ReconError::InFile { source, .. } => source,
        e => e,
    }
}

#[test]
fn empty_and_all_nan_clouds_are_refused() {
    let d = tempfile::tempdir().unwrap();
    let e = read_cloud(&write(d.path(), "empty.xyz", b"")).unwrap_err();
    assert!(matches!(inner(&e), ReconError::EmptyCloud), "{e}");
    assert!(e.to_string().contains("empty.xyz"));
    let e = read_cloud(&write(d.path(), "nan.xyz", b"nan nan nan\nNaN 1 2\n")).unwrap_err();
    assert!(
        matches!(inner(&e), ReconError::AllNonFinite { count: 2 }),
        "{e}"
    );
}

#[test]
fn a_single_point_reads_but_stages_needing_neighbours_refuse_it() {
    let d = tempfile::tempdir().unwrap();
    let l = read_cloud(&write(d.path(), "one.xyz", b"1 2 3\n")).unwrap();
    assert_eq!(l.cloud.len(), 1);
    assert!(matches!(
        KnnGraph::build(&l.cloud.positions, 10),
        Err(ReconError::TooFewPoints {
            needed: 11,
            got: 1,
            ..
        })
    ));
    assert!(matches!(
        recon::pca::principal_axes(&l.cloud.positions),
        Err(ReconError::TooFewPoints { .. })
    ));
}

#[test]
fn truncated_binary_ply_names_the_byte_where_it_ends() {
    let c = PointCloud::from_positions((0..100).map(|i| glam::DVec3::splat(i as f64)).collect());
    let bytes = write_ply(&c, PlyEncoding::BinaryLittleEndian).unwrap();
    let d = tempfile::tempdir().unwrap();
    let cut = bytes.len() - 1000;
    let e = read_cloud(&write(d.path(), "cut.ply", &bytes[..cut])).unwrap_err();
    match inner(&e) {
        ReconError::Byte { offset, .. } => assert_eq!(*offset, cut as u64),
        other => panic!("{other:?}"),
    }
    assert!(e.to_string().contains("cut.ply"), "{e}");
}

#[test]
fn pcd_whose_header_lies_about_its_size_is_refused() {
    let d = tempfile::tempdir().unwrap();
    // Claims 1000 binary points of 12 bytes; holds 2.
    let mut b = b"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1000\nHEIGHT 1\nPOINTS 1000\nDATA binary\n".to_vec();
    b.extend_from_slice(&[0u8; 24]);
    let e = read_cloud(&write(d.path(), "lie.pcd", &b)).unwrap_err();
    assert!(matches!(inner(&e), ReconError::Byte { .. }), "{e}");
    // A compressed block whose declared sizes exceed the file.
    let mut b = b"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA binary_compressed\n".to_vec();
    b.extend_from_slice(&5000u32.to_le_bytes());
    b.extend_from_slice(&24u32.to_le_bytes());
    b.extend_from_slice(&[0u8; 10]);
    let e = read_cloud(&write(d.path(), "lie2.pcd", &b)).unwrap_err();
    assert!(matches!(inner(&e), ReconError::Byte { .. }), "{e}");
}

#[test]
fn unknown_extension_and_missing_file() {
    let d = tempfile::tempdir().unwrap();
    let e = read_cloud(&write(d.path(), "a.las", b"x")).unwrap_err();
    assert!(matches!(inner(&e), ReconError::UnsupportedFormat(_)), "{e}");
    let e = read_cloud(&d.path().join("missing.ply")).unwrap_err();
    assert!(matches!(e, ReconError::Io { .. }), "{e}");
}

#[test]
fn random_garbage_never_panics() {
    let mut rng = recon::rng::SplitMix64::new(99);
    for fmt in [
        recon::io::Format::Pcd,
        recon::io::Format::Ply,
        recon::io::Format::Xyz,
        recon::io::Format::Stl,
        recon::io::Format::Obj,
    ] {
        for len in [0usize, 1, 7, 100, 3000] {
            let mut b: Vec<u8> = (0..len).map(|_| rng.next_u64() as u8).collect();
            let _ = recon::io::parse_bytes(fmt, &b);
            // Garbage after a valid-looking header.
            let mut h = match fmt {
                recon::io::Format::Pcd => b"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 50\nPOINTS 50\nDATA binary_compressed\n".to_vec(),
                recon::io::Format::Ply => b"ply\nformat binary_little_endian 1.0\nelement vertex 50\nproperty float x\nproperty float y\nproperty float z\nend_header\n".to_vec(),
                _ => Vec::new(),
            };
            h.append(&mut b);
            let _ = recon::io::parse_bytes(fmt, &h);
        }
    }
}
