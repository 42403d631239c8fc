//! RANSAC plane detection and podium removal.
//!
//! Hypotheses from three random points are scored on a fixed random subsample (so an
//! iteration costs the same on a million points as on fifty thousand); the best is refined by
//! least squares (PCA of its inliers) on the full cloud, twice. The podium the part stood on
//! is the dominant plane: [`remove_podium`] drops its inliers and everything on the far side
//! of it from the part.

use crate::cloud::PointCloud;
use crate::error::{ReconError, Result};
use crate::pca::{covariance, symmetric_eigen};
use crate::rng::SplitMix64;
use glam::DVec3;
use rayon::prelude::*;

/// A least-squares refit is accepted when it keeps at least this share of the inliers.
const REFIT_KEEP: f64 = 0.9;

/// A plane `normal . p = offset` with a unit normal.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Plane {
    /// Unit normal.
    pub normal: DVec3,
    /// Signed distance of the plane from the origin along the normal.
    pub offset: f64,
}

impl Plane {
    /// Signed distance of `p` from the plane.
    pub fn signed_distance(&self, p: DVec3) -> f64 {
        self.normal.dot(p) - self.offset
    }

    /// Plane through three points, `None` when they are (nearly) collinear.
    pub fn through(a: DVec3, b: DVec3, c: DVec3) -> Option<Plane> {
        let n = (b - a).cross(c - a).try_normalize()?;
        Some(Plane {
            normal: n,
            offset: n.dot(a),
        })
    }
}

/// RANSAC settings.
#[derive(Clone, Copy, Debug, serde::Serialize)]
pub struct RansacOptions {
    /// Inlier distance from the plane (file units). Required; no default fits every scale.
    pub threshold: f64,
    /// Hypotheses tried (default 1000: a plane holding 20 % of the points is sampled with
    /// probability 1 - (1 - 0.2^3)^1000 > 0.9997).
    pub iterations: usize,
    /// Points used to score hypotheses (default 50 000).
    pub score_sample: usize,
    /// Fewest inliers accepted (default 3).
    pub min_inliers: usize,
    /// Random seed (default 1).
    pub seed: u64,
}

impl RansacOptions {
    /// Defaults with the given inlier threshold.
    pub fn with_threshold(threshold: f64) -> RansacOptions {
        RansacOptions {
            threshold,
            iterations: 1000,
            score_sample: 50_000,
            min_inliers: 3,
            seed: 1,
        }
    }
}

/// A detected plane and its support.
#[derive(Clone, Debug, serde::Serialize)]
pub struct PlaneFit {
    /// The refined plane.
    pub plane: Plane,
    /// Indices of the points within the threshold, ascending.
    #[serde(skip)]
    pub inliers: Vec<usize>,
    /// Number of inliers.
    pub inlier_count: usize,
    /// RMS distance of the inliers from the plane.
    pub rms: f64,
}

fn inliers_of(points: &[DVec3], plane: &Plane, t: f64) -> Vec<usize> {
    points
        .par_iter()
        .enumerate()
        .filter(|(_, p)| plane.signed_distance(**p).abs() <= t)
        .map(|(i, _)| i)
        .collect()
}

fn refit(points: &[DVec3], idx: &[usize]) -> Option<Plane> {
    let (c, cov) = covariance(idx.iter().map(|&i| points[i]))?;
    let (_, vecs) = symmetric_eigen(cov);
    let n = vecs[0].try_normalize()?;
    Some(Plane {
        normal: n,
        offset: n.dot(c),
    })
}

/// Detect the plane with the most inliers.
///
/// # Errors
/// [`ReconError::TooFewPoints`] below 3 points, [`ReconError::InvalidParameter`] for a bad
/// threshold, [`ReconError::NoPlane`] when the best plane has fewer than `min_inliers`.
pub fn detect_plane(points: &[DVec3], opts: &RansacOptions) -> Result<PlaneFit> {
    if points.len() < 3 {
        return Err(ReconError::TooFewPoints {
            operation: "RANSAC plane",
            needed: 3,
            got: points.len(),
        });
    }
    if !(opts.threshold.is_finite() && opts.threshold > 0.0) {
        return Err(ReconError::InvalidParameter {
            name: "threshold",
            value: opts.threshold,
            reason: "must be positive",
        });
    }
    let mut rng = SplitMix64::new(opts.seed);
    let sample: Vec<DVec3> = if points.len() <= opts.score_sample {
        points.to_vec()
    } else {
        (0..opts.score_sample)
            .map(|_| points[rng.below(points.len())])
            .collect()
    };
    let hyps: Vec<Option<Plane>> = (0..opts.iterations.max(1))
        .map(|_| {
            let a = sample[rng.below(sample.len())];
            let b = sample[rng.below(sample.len())];
            let c = sample[rng.below(sample.len())];
            Plane::through(a, b, c)
        })
        .collect();
    let t = opts.threshold;
    let best = hyps
        .par_iter()
        .enumerate()
        .filter_map(|(k, h)| {
            h.map(|pl| {
                (
                    sample
                        .iter()
                        .filter(|p| pl.signed_distance(**p).abs() <= t)
                        .count(),
                    k,
                    pl,
                )
            })
        })
        .max_by(|a, b| a.0.cmp(&b.0).then(b.1.cmp(&a.1)));
    let Some((_, _, mut plane)) = best else {
        return Err(ReconError::NoPlane {
            min_inliers: opts.min_inliers,
            best: 0,
        });
    };
    let mut inl = inliers_of(points, &plane, t);
    for _ in 0..2 {
        if inl.len() < 3 {
            break;
        }
        // Least-squares refit of the inliers (as PCL's optimizeModelCoefficients), kept unless
        // it loses a large share of the support (then the refit slid off a thin plane).
        if let Some(p) = refit(points, &inl) {
            let again = inliers_of(points, &p, t);
            if again.len() as f64 >= REFIT_KEEP * inl.len() as f64 {
                plane = p;
                inl = again;
            }
        }
    }
    if inl.len() < opts.min_inliers.max(3) {
        return Err(ReconError::NoPlane {
            min_inliers: opts.min_inliers,
            best: inl.len(),
        });
    }
    let rms = (inl
        .iter()
        .map(|&i| plane.signed_distance(points[i]).powi(2))
        .sum::<f64>()
        / inl.len() as f64)
        .sqrt();
    Ok(PlaneFit {
        plane,
        inlier_count: inl.len(),
        inliers: inl,
        rms,
    })
}

/// Result of podium removal.
#[derive(Clone, Debug, serde::Serialize)]
pub struct PodiumRemoval {
    /// The podium plane, its normal pointing towards the part.
    pub fit: PlaneFit,
    /// Points removed beyond the plane (on the side away from the part).
    pub removed_below: usize,
}

/// Remove the dominant plane (the podium) and everything on its far side; the normal of the
/// returned plane points to the side that holds more of the remaining points (the part).
///
/// # Errors
/// As [`detect_plane`].
pub fn remove_podium(
    cloud: &PointCloud,
    opts: &RansacOptions,
) -> Result<(PointCloud, PodiumRemoval)> {
    let mut fit = detect_plane(&cloud.positions, opts)?;
    let t = opts.threshold;
    let (mut above, mut below) = (0usize, 0usize);
    for p in &cloud.positions {
        let d = fit.plane.signed_distance(*p);
        if d > t {
            above += 1;
        } else if d < -t {
            below += 1;
        }
    }
    if below > above {
        fit.plane = Plane {
            normal: -fit.plane.normal,
            offset: -fit.plane.offset,
        };
        std::mem::swap(&mut above, &mut below);
    }
    let keep: Vec<bool> = cloud
        .positions
        .iter()
        .map(|p| fit.plane.signed_distance(*p) > t)
        .collect();
    Ok((
        cloud.select_mask(&keep),
        PodiumRemoval {
            fit,
            removed_below: below,
        },
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tilted_plane_with_clutter_is_recovered() {
        let mut rng = SplitMix64::new(2);
        let n = DVec3::new(0.2, -0.3, 1.0).normalize();
        let u = n.any_orthonormal_vector();
        let v = n.cross(u);
        let mut pts = Vec::new();
        for _ in 0..3000 {
            let (a, b) = (rng.uniform() * 100.0 - 50.0, rng.uniform() * 100.0 - 50.0);
            pts.push(u * a + v * b + n * (7.0 + 0.05 * rng.normal()));
        }
        for _ in 0..2000 {
            pts.push(DVec3::new(rng.uniform(), rng.uniform(), rng.uniform()) * 100.0 - 50.0);
        }
        let fit = detect_plane(&pts, &RansacOptions::with_threshold(0.25)).unwrap();
        let cos = fit.plane.normal.dot(n).abs();
        assert!(cos > 1.0 - 1e-5, "normal off by {} rad", cos.acos());
        assert!((fit.plane.offset * fit.plane.normal.dot(n).signum() - 7.0).abs() < 0.01);
        // All 3000 plane points are inliers; clutter inliers are the random points within
        // 0.2 of the plane (about 2000 * 0.4 / 100 = 8, less near the box edges).
        assert!(
            fit.inlier_count >= 3000 && fit.inlier_count < 3040,
            "{}",
            fit.inlier_count
        );
        assert!((fit.rms - 0.05).abs() < 0.01);
    }
}
