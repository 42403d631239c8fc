//! A k-d tree over a cloud's positions (kiddo's immutable tree, built once), answering the
//! nearest, k-nearest and within-radius queries of every stage.

use crate::error::{ReconError, Result};
use glam::DVec3;
use kiddo::{ImmutableKdTree, SquaredEuclidean};
use std::num::NonZeroUsize;

/// A spatial index over a fixed set of points. Distances it returns are squared.
pub struct PointIndex {
    tree: ImmutableKdTree<f64, 3>,
    len: usize,
}

impl std::fmt::Debug for PointIndex {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PointIndex")
            .field("len", &self.len)
            .finish()
    }
}

impl PointIndex {
    /// Build the tree (in parallel on the rayon pool).
    ///
    /// # Errors
    /// [`ReconError::EmptyCloud`]; [`ReconError::Degenerate`] for non-finite points.
    pub fn new(points: &[DVec3]) -> Result<PointIndex> {
        if points.is_empty() {
            return Err(ReconError::EmptyCloud);
        }
        if points.len() > u32::MAX as usize {
            return Err(ReconError::TooFewPoints {
                operation: "k-d tree (more than 2^32 points)",
                needed: 0,
                got: points.len(),
            });
        }
        if !points.iter().all(|p| p.is_finite()) {
            return Err(ReconError::Degenerate("k-d tree over non-finite points"));
        }
        let arr: Vec<[f64; 3]> = points.iter().map(|p| p.to_array()).collect();
        let tree = ImmutableKdTree::new_from_slice(&arr)
            .map_err(|e| ReconError::Internal(format!("k-d tree: {e:?}")))?;
        Ok(PointIndex {
            tree,
            len: points.len(),
        })
    }

    /// Number of indexed points.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the index is empty (never true: construction refuses empty input).
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The nearest indexed point: `(index, squared distance)`.
    pub fn nearest(&self, p: DVec3) -> (usize, f64) {
        let r = self
            .tree
            .query(&p.to_array())
            .nearest_one::<SquaredEuclidean<f64>>()
            .execute();
        (r.item as usize, r.distance)
    }

    /// The `k` nearest indexed points, nearest first: `(index, squared distance)`.
    pub fn knn(&self, p: DVec3, k: usize) -> Vec<(usize, f64)> {
        let Some(k) = NonZeroUsize::new(k.min(self.len)) else {
            return Vec::new();
        };
        self.tree
            .query(&p.to_array())
            .nearest_n::<SquaredEuclidean<f64>>(k)
            .execute()
            .into_iter()
            .map(|r| (r.item as usize, r.distance))
            .collect()
    }

    /// All indexed points within distance `radius` (inclusive), nearest first.
    pub fn within(&self, p: DVec3, radius: f64) -> Vec<(usize, f64)> {
        self.tree
            .query(&p.to_array())
            .within::<SquaredEuclidean<f64>>(radius * radius)
            .execute()
            .into_iter()
            .map(|r| (r.item as usize, r.distance))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn queries_agree_with_brute_force() {
        let mut rng = crate::rng::SplitMix64::new(7);
        let pts: Vec<DVec3> = (0..500)
            .map(|_| DVec3::new(rng.uniform(), rng.uniform(), rng.uniform()))
            .collect();
        let idx = PointIndex::new(&pts).unwrap();
        for q in [
            DVec3::splat(0.5),
            DVec3::new(0.1, 0.9, 0.3),
            DVec3::splat(2.0),
        ] {
            let mut brute: Vec<(usize, f64)> = pts
                .iter()
                .enumerate()
                .map(|(i, p)| (i, p.distance_squared(q)))
                .collect();
            brute.sort_by(|a, b| a.1.total_cmp(&b.1));
            assert_eq!(idx.nearest(q).0, brute[0].0);
            let k: Vec<usize> = idx.knn(q, 8).iter().map(|x| x.0).collect();
            assert_eq!(k, brute[..8].iter().map(|x| x.0).collect::<Vec<_>>());
            let r = 0.2;
            let mut w: Vec<usize> = idx.within(q, r).iter().map(|x| x.0).collect();
            w.sort();
            let mut bw: Vec<usize> = brute.iter().filter(|x| x.1 <= r * r).map(|x| x.0).collect();
            bw.sort();
            assert_eq!(w, bw);
        }
    }
}
