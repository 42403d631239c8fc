//! Adaptive thinning keeps curved regions denser and stays within the noise of the full cloud.

use glam::DVec3;
use recon::index::PointIndex;
use recon::knn::KnnGraph;
use recon::pca::{covariance, symmetric_eigen};
use recon::rng::SplitMix64;

/// A cylinder side (radius 10, height 40: curvature 0.1) and a flat 40 x 40 plate beside it,
/// sampled area-uniformly at the same density, with Gaussian noise `sigma`.
fn cylinder_and_plate(n: usize, sigma: f64) -> (Vec<DVec3>, Vec<bool>) {
    let mut rng = SplitMix64::new(21);
    let side = std::f64::consts::TAU * 10.0 * 40.0;
    let plate = 1600.0;
    let mut pts = Vec::new();
    let mut curved = Vec::new();
    for _ in 0..n {
        let noise = DVec3::new(rng.normal(), rng.normal(), rng.normal()) * sigma;
        if rng.uniform() * (side + plate) < side {
            let a = rng.uniform() * std::f64::consts::TAU;
            pts.push(DVec3::new(10.0 * a.cos(), 10.0 * a.sin(), rng.uniform() * 40.0) + noise);
            curved.push(true);
        } else {
            pts.push(
                DVec3::new(
                    30.0 + rng.uniform() * 40.0,
                    rng.uniform() * 40.0 - 20.0,
                    0.0,
                ) + noise,
            );
            curved.push(false);
        }
    }
    (pts, curved)
}

/// RMS distance of each point of `full` from the plane fitted to its 8 nearest points of `thin`.
fn deviation(full: &[DVec3], thin: &[DVec3]) -> f64 {
    let idx = PointIndex::new(thin).unwrap();
    let s: f64 = full
        .iter()
        .map(|p| {
            let nb = idx.knn(*p, 8);
            let (c, cov) = covariance(nb.iter().map(|(j, _)| thin[*j])).unwrap();
            let (_, v) = symmetric_eigen(cov);
            (*p - c).dot(v[0]).powi(2)
        })
        .sum();
    (s / full.len() as f64).sqrt()
}

#[test]
fn adaptive_thinning_to_20_percent_keeps_curved_regions_denser_within_the_noise() {
    let sigma = 0.02;
    let (pts, curved) = cylinder_and_plate(60_000, sigma);
    let g = KnnGraph::build(&pts, 60).unwrap();
    let normals = recon::normals::estimate(&pts, &g).unwrap().normals;
    let spacing = g.median_spacing();
    let (kept, tol) =
        recon::thin::adaptive_to_fraction(&pts, &g, &normals, 0.2, 0.0, 8.0 * spacing).unwrap();
    let frac = kept.len() as f64 / pts.len() as f64;
    let kept_curved = kept.iter().filter(|&&i| curved[i]).count() as f64;
    let kept_flat = kept.len() as f64 - kept_curved;
    let side_area = std::f64::consts::TAU * 400.0;
    let (dc, df) = (kept_curved / side_area, kept_flat / 1600.0);
    let thin: Vec<DVec3> = kept.iter().map(|&i| pts[i]).collect();
    let dev = deviation(&pts, &thin);
    // The same measure on a uniform (voxel) thinning to the same count, for comparison.
    let (vox, _) =
        recon::thin::to_count(&recon::PointCloud::from_positions(pts.clone()), kept.len()).unwrap();
    let dev_vox = deviation(&pts, &vox.positions);
    println!("adaptive: kept {:.3} (tolerance {tol:.4}), density curved {dc:.3} / flat {df:.3} per unit^2, deviation {dev:.4} (sigma {sigma}); voxel to the same count: deviation {dev_vox:.4}", frac);
    assert!((frac - 0.2).abs() < 0.01, "{frac}");
    assert!(dc > 1.5 * df, "curved {dc} flat {df}");
    // The measure includes each full point's own noise (about sigma), so "within the noise"
    // means close to sigma; adaptive thinning must also beat uniform thinning at equal count.
    assert!(dev < sigma * 1.2, "{dev}");
    assert!(dev <= dev_vox, "adaptive {dev} vs voxel {dev_vox}");
}
