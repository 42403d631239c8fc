//! Outlier removal. Statistical (as PCL's `StatisticalOutlierRemoval`): a point is an outlier
//! when its mean distance to its k neighbours exceeds the global mean of that quantity by more
//! than `std_ratio` standard deviations. Radius: a point is an outlier when fewer than
//! `min_neighbors` other points lie within `radius`.

use crate::error::{ReconError, Result};
use crate::index::PointIndex;
use crate::knn::KnnGraph;
use glam::DVec3;
use rayon::prelude::*;

/// Result of an outlier test: `keep[i]` is false for outliers; the statistics used.
#[derive(Clone, Debug, serde::Serialize)]
pub struct OutlierMask {
    /// One flag per point, true to keep.
    #[serde(skip)]
    pub keep: Vec<bool>,
    /// Number of points flagged as outliers.
    pub removed: usize,
    /// The threshold applied (a mean neighbour distance, or a neighbour count).
    pub threshold: f64,
}

/// Statistical outlier removal on a prebuilt k-NN graph.
///
/// # Errors
/// [`ReconError::InvalidParameter`] for a negative or non-finite `std_ratio`.
pub fn statistical(graph: &KnnGraph, std_ratio: f64) -> Result<OutlierMask> {
    if !(std_ratio.is_finite() && std_ratio >= 0.0) {
        return Err(ReconError::InvalidParameter {
            name: "std_ratio",
            value: std_ratio,
            reason: "must be finite and >= 0",
        });
    }
    let md = graph.mean_distances();
    let n = md.len() as f64;
    let mean = md.iter().sum::<f64>() / n;
    let var = md.iter().map(|d| (d - mean) * (d - mean)).sum::<f64>() / (n - 1.0).max(1.0);
    let threshold = mean + std_ratio * var.sqrt();
    let keep: Vec<bool> = md.iter().map(|d| *d <= threshold).collect();
    let removed = keep.iter().filter(|k| !**k).count();
    Ok(OutlierMask {
        keep,
        removed,
        threshold,
    })
}

/// Radius outlier removal.
///
/// # Errors
/// [`ReconError::InvalidParameter`] for a non-positive radius.
pub fn radius(
    points: &[DVec3],
    index: &PointIndex,
    radius: f64,
    min_neighbors: usize,
) -> Result<OutlierMask> {
    if !(radius.is_finite() && radius > 0.0) {
        return Err(ReconError::InvalidParameter {
            name: "radius",
            value: radius,
            reason: "must be positive",
        });
    }
    let keep: Vec<bool> = points
        .par_iter()
        .map(|p| index.within(*p, radius).len().saturating_sub(1) >= min_neighbors)
        .collect();
    let removed = keep.iter().filter(|k| !**k).count();
    Ok(OutlierMask {
        keep,
        removed,
        threshold: min_neighbors as f64,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64;

    /// A 60 x 60 grid (spacing 1) on z = 0 with small noise, plus 40 uniform outliers in the
    /// box inflated by 20 units: labels are exact.
    fn planted() -> (Vec<DVec3>, Vec<bool>) {
        let mut rng = SplitMix64::new(11);
        let mut pts = Vec::new();
        let mut inlier = Vec::new();
        for i in 0..60 {
            for j in 0..60 {
                pts.push(DVec3::new(i as f64, j as f64, 0.05 * rng.normal()));
                inlier.push(true);
            }
        }
        for _ in 0..40 {
            pts.push(DVec3::new(
                rng.uniform() * 100.0 - 20.0,
                rng.uniform() * 100.0 - 20.0,
                rng.uniform() * 40.0 + 5.0,
            ));
            inlier.push(false);
        }
        (pts, inlier)
    }

    #[test]
    fn statistical_removes_planted_outliers_only() {
        let (pts, truth) = planted();
        let g = KnnGraph::build(&pts, 10).unwrap();
        let m = statistical(&g, 1.0).unwrap();
        let wrongly_removed = (0..pts.len()).filter(|&i| truth[i] && !m.keep[i]).count();
        let missed = (0..pts.len()).filter(|&i| !truth[i] && m.keep[i]).count();
        assert_eq!(wrongly_removed, 0);
        assert_eq!(missed, 0);
        assert_eq!(m.removed, 40);
    }

    #[test]
    fn radius_removes_isolated_points() {
        let (pts, truth) = planted();
        let idx = PointIndex::new(&pts).unwrap();
        let m = radius(&pts, &idx, 1.5, 3).unwrap();
        assert_eq!(m.keep, truth);
        assert!(radius(&pts, &idx, -1.0, 3).is_err());
    }
}
