//! Union of registered scans with the overlap's redundancy removed: scans are added in order,
//! and a point of a later scan is dropped when an already-kept point lies within `radius`
//! (the overlap band is then sampled once, at the density of the earlier scan).

use crate::cloud::PointCloud;
use crate::error::{ReconError, Result};
use crate::index::PointIndex;
use rayon::prelude::*;

/// What a merge did.
#[derive(Clone, Debug, serde::Serialize)]
pub struct MergeReport {
    /// Points of each input scan.
    pub input: Vec<usize>,
    /// Points in the union.
    pub output: usize,
    /// Points dropped as redundant.
    pub redundant_removed: usize,
    /// The redundancy radius used.
    pub radius: f64,
}

/// Merge registered clouds.
///
/// # Errors
/// [`ReconError::EmptyCloud`] with no input; [`ReconError::InvalidParameter`] for a negative radius.
pub fn merge_without_redundancy(
    clouds: &[PointCloud],
    radius: f64,
) -> Result<(PointCloud, MergeReport)> {
    if !(radius.is_finite() && radius >= 0.0) {
        return Err(ReconError::InvalidParameter {
            name: "radius",
            value: radius,
            reason: "must be finite and >= 0",
        });
    }
    let first = clouds.first().ok_or(ReconError::EmptyCloud)?;
    let mut out = first.clone();
    let mut removed = 0;
    for c in &clouds[1..] {
        if c.is_empty() {
            continue;
        }
        let keep: Vec<bool> = if out.is_empty() || radius == 0.0 {
            vec![true; c.len()]
        } else {
            let idx = PointIndex::new(&out.positions)?;
            c.positions
                .par_iter()
                .map(|p| idx.nearest(*p).1 > radius * radius)
                .collect()
        };
        let add = c.select_mask(&keep);
        removed += c.len() - add.len();
        out.append(&add);
    }
    let report = MergeReport {
        input: clouds.iter().map(PointCloud::len).collect(),
        output: out.len(),
        redundant_removed: removed,
        radius,
    };
    Ok((out, report))
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    #[test]
    fn overlap_is_kept_once() {
        let a =
            PointCloud::from_positions((0..10).map(|i| DVec3::new(i as f64, 0.0, 0.0)).collect());
        let b = PointCloud::from_positions(
            (5..15)
                .map(|i| DVec3::new(i as f64 + 0.1, 0.0, 0.0))
                .collect(),
        );
        let (m, r) = merge_without_redundancy(&[a, b], 0.5).unwrap();
        assert_eq!(m.len(), 15);
        assert_eq!(r.redundant_removed, 5);
    }
}
