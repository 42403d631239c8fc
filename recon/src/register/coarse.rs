//! Automatic coarse alignment from principal axes: the source's PCA frame is mapped onto the
//! target's for each of the four proper sign choices (PCA fixes axes only up to sign), each
//! candidate is refined by ICP, and the best is kept. "Best" is the lowest trimmed RMSE among
//! candidates whose overlap is at least [`OVERLAP_SHARE`] of the largest overlap, so a pose
//! that fits a small part of the target very well cannot beat one that explains it all.
//! On a (nearly) symmetric part several candidates tie; [`super::symmetry`] says which error
//! components are then unobservable.

use super::icp::{icp_point_to_plane, IcpOptions, IcpResult};
use crate::error::{ReconError, Result};
use crate::index::PointIndex;
use crate::pca::principal_axes;
use glam::{DAffine3, DMat3, DVec3};

/// Candidates must reach this share of the best overlap to compete on RMSE.
pub const OVERLAP_SHARE: f64 = 0.9;

/// Result of automatic coarse-plus-fine alignment.
#[derive(Clone, Debug, serde::Serialize)]
pub struct CoarseResult {
    /// The chosen candidate's ICP result (its transform maps source to target).
    pub icp: IcpResult,
    /// Index of the chosen sign candidate (0-3).
    pub candidate: usize,
    /// RMSE and overlap of every candidate, for the report.
    pub candidates: Vec<(f64, f64)>,
}

/// Align `source` to `target` without user input.
///
/// # Errors
/// PCA errors for degenerate clouds; [`ReconError::NoOverlap`] when no candidate converges.
pub fn coarse_by_pca(
    source: &[DVec3],
    target: &[DVec3],
    target_normals: &[DVec3],
    target_index: &PointIndex,
    opts: &IcpOptions,
) -> Result<CoarseResult> {
    let ps = principal_axes(source)?.placement();
    let pt = principal_axes(target)?.placement();
    let flips = [
        DVec3::new(1.0, 1.0, 1.0),
        DVec3::new(-1.0, -1.0, 1.0),
        DVec3::new(-1.0, 1.0, -1.0),
        DVec3::new(1.0, -1.0, -1.0),
    ];
    let mut results: Vec<Option<IcpResult>> = Vec::new();
    for f in flips {
        let init = pt.inverse() * DAffine3::from_mat3(DMat3::from_diagonal(f)) * ps;
        results.push(
            icp_point_to_plane(source, target, target_normals, target_index, init, opts).ok(),
        );
    }
    let best_overlap = results
        .iter()
        .flatten()
        .map(|r| r.overlap)
        .fold(0.0f64, f64::max);
    let chosen = results
        .iter()
        .enumerate()
        .filter_map(|(k, r)| r.as_ref().map(|r| (k, r)))
        .filter(|(_, r)| r.overlap >= OVERLAP_SHARE * best_overlap)
        .min_by(|a, b| a.1.rmse.total_cmp(&b.1.rmse).then(a.0.cmp(&b.0)));
    let Some((k, r)) = chosen else {
        return Err(ReconError::NoOverlap {
            matched: 0,
            max_distance: opts.distance_schedule.first().copied().unwrap_or(0.0),
        });
    };
    Ok(CoarseResult {
        icp: r.clone(),
        candidate: k,
        candidates: results
            .iter()
            .map(|r| {
                r.as_ref()
                    .map_or((f64::INFINITY, 0.0), |r| (r.rmse, r.overlap))
            })
            .collect(),
    })
}
