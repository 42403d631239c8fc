//! Readers, normals and plane detection on the real files in `shared/data/external`.

mod common;

use common::external;
use glam::DVec3;
use recon::io::{read_cloud, read_obj_mesh, Format};
use recon::knn::KnnGraph;
use recon::plane::{detect_plane, remove_podium, RansacOptions};

#[test]
fn bunny_scans_read_with_their_counts_and_normals() {
    let b0 = read_cloud(&external("bun0.pcd")).unwrap();
    assert_eq!(b0.format, Format::Pcd);
    assert_eq!(b0.cloud.len(), 397);
    assert_eq!(b0.dropped_non_finite, 0);
    // First data line of the file: 0.0054215998 0.11349 0.040748999 -0.16884723 ...
    let p = b0.cloud.positions[0];
    assert!((p - DVec3::new(0.0054215998, 0.11349, 0.040748999)).length() < 1e-7);
    let n = b0.cloud.normals.as_ref().unwrap();
    assert!(n.iter().all(|v| (v.length() - 1.0).abs() < 1e-5));
    // bun4 is PCD v.5 (no VIEWPOINT line).
    let b4 = read_cloud(&external("bun4.pcd")).unwrap();
    assert_eq!(b4.cloud.len(), 361);
    assert!(b4.cloud.normals.is_none());
}

#[test]
fn our_normals_agree_with_the_normals_pcl_stored_in_bun0() {
    let b0 = read_cloud(&external("bun0.pcd")).unwrap().cloud;
    let pcl = b0.normals.clone().unwrap();
    let g = KnnGraph::build(&b0.positions, 10).unwrap();
    let mut est = recon::normals::estimate(&b0.positions, &g).unwrap();
    // PCL orients towards the sensor viewpoint (the origin for this file).
    recon::normals::orient_toward(&b0.positions, &mut est.normals, DVec3::ZERO);
    let cos: Vec<f64> = est
        .normals
        .iter()
        .zip(&pcl)
        .map(|(a, b)| a.dot(*b))
        .collect();
    let agree = cos.iter().filter(|c| **c > 0.9).count() as f64 / cos.len() as f64;
    let mut sorted = cos.clone();
    sorted.sort_by(f64::total_cmp);
    let median = sorted[sorted.len() / 2];
    println!(
        "bun0 normals: {:.1} % within 26 deg of PCL's, median cosine {median:.4}",
        100.0 * agree
    );
    // PCL's neighbourhood size for this file is unknown; with k = 10 most normals agree.
    assert!(agree > 0.85, "{agree}");
    assert!(median > 0.98, "{median}");
}

#[test]
fn compressed_organized_stereo_scene_decodes_to_a_coherent_image() {
    let l = read_cloud(&external("table_scene_mug_stereo_textured.pcd")).unwrap();
    let total = l.cloud.len() + l.dropped_non_finite;
    assert_eq!(total, 640 * 480);
    assert!(l.dropped_non_finite > 0, "the scene has NaN pixels");
    assert!(l.cloud.colors.is_some());
    println!("mug scene: {} finite of {total}", l.cloud.len());
    // A wrong column-major decode scatters coordinates; a right one keeps consecutive finite
    // pixels of a row close: the median step between successive points is below 1 cm.
    let mut steps: Vec<f64> = l
        .cloud
        .positions
        .windows(2)
        .map(|w| w[0].distance(w[1]))
        .collect();
    steps.sort_by(f64::total_cmp);
    let med = steps[steps.len() / 2];
    assert!(med < 0.01, "median step {med}");
    // Depth of a stereo rig looking at a table: z within (0, 3) m.
    assert!(l.cloud.positions.iter().all(|p| p.z > 0.0 && p.z < 3.0));
}

#[test]
fn table_plane_is_found_in_the_mug_scene() {
    let l = read_cloud(&external("table_scene_mug_stereo_textured.pcd")).unwrap();
    let opts = RansacOptions::with_threshold(0.01);
    let (rest, pod) = remove_podium(&l.cloud, &opts).unwrap();
    let n = pod.fit.plane.normal;
    // PCL's cylinder-segmentation tutorial on this file reports the table plane as
    // 0.0161902 x - 0.837667 y - 0.545941 z + 0.528862 = 0 (after a z < 1.5 m pass-through).
    let pcl_n = DVec3::new(0.0161902, -0.837667, -0.545941).normalize();
    let angle = n.dot(pcl_n).abs().min(1.0).acos().to_degrees();
    let offset = pod.fit.plane.offset * n.dot(pcl_n).signum();
    println!("table: normal {n:?} ({angle:.2} deg from PCL's), offset {offset:.4}, {} inliers, rms {:.4}", pod.fit.inlier_count, pod.fit.rms);
    assert!(angle < 2.0, "{angle}");
    assert!((offset - -0.528862).abs() < 0.02, "{offset}");
    // The table dominates the scene and the part (mug) is above it.
    assert!(pod.fit.inlier_count * 3 > l.cloud.len());
    assert!(rest.len() > 1000 && rest.len() < l.cloud.len() - pod.fit.inlier_count);
}

#[test]
fn sac_plane_test_plane_matches_pcl() {
    let c = read_cloud(&external("sac_plane_test.pcd")).unwrap().cloud;
    assert_eq!(c.len(), 3283);
    let fit = detect_plane(&c.positions, &RansacOptions::with_threshold(0.03)).unwrap();
    // PCL's RANSAC test on this file (threshold 0.03) finds 2525 inliers and refines the
    // plane to (0.5554245114, 0.3644647598, 0.747441709, -0.619598031).
    let pcl_n = DVec3::new(0.5554245114, 0.3644647598, 0.747441709);
    let s = fit.plane.normal.dot(pcl_n).signum();
    let angle = fit
        .plane
        .normal
        .dot(pcl_n)
        .abs()
        .min(1.0)
        .acos()
        .to_degrees();
    println!(
        "sac_plane_test: {} inliers, normal {:?} ({angle:.3} deg from PCL), offset {}",
        fit.inlier_count,
        fit.plane.normal,
        fit.plane.offset * s
    );
    assert!(angle < 1.0, "{angle}");
    assert!((fit.plane.offset * s - 0.619598031).abs() < 0.005);
    assert!(
        (2450..=2650).contains(&fit.inlier_count),
        "{}",
        fit.inlier_count
    );
}

#[test]
fn milk_carton_and_fandisk_read() {
    let m = read_cloud(&external("milk.pcd")).unwrap();
    assert_eq!(m.cloud.len() + m.dropped_non_finite, 13704);
    let (lo, hi) = m.cloud.bounds().unwrap();
    // A milk carton is tens of centimetres, not garbage-decoded floats.
    assert!(
        (hi - lo).max_element() < 1.0 && (hi - lo).min_element() > 0.01,
        "{lo:?} {hi:?}"
    );
    let f = read_cloud(&external("fandisk.obj")).unwrap();
    assert_eq!(f.cloud.len(), 6475);
    let mesh = read_obj_mesh(&std::fs::read(external("fandisk.obj")).unwrap()).unwrap();
    assert_eq!(mesh.triangles.len(), 12946);
    mesh.validate().unwrap();
    // Closed triangle mesh: Euler characteristic V - E + F = 2 with E = 3F/2.
    assert_eq!(mesh.vertices.len() as i64 - 3 * 12946 / 2 + 12946, 2);
}
