//! The point cloud type shared by every stage.
//!
//! Positions are `f64` (`glam::DVec3`), like the kernel: scans arrive in f32 but registration
//! composes transforms and accumulates sums over millions of points, where f32's 7 digits lose
//! tenths of a micrometre at 100 mm and make results depend on summation order. Memory is
//! 24 bytes a point (24 MB per million), which the 1 M point acceptance cases can afford.
//! Optional per-point attributes (normals, colours, labels) are kept as parallel vectors and
//! every selection keeps them in step.

use crate::error::{ReconError, Result};
use glam::{DAffine3, DVec3};

/// A set of points with optional per-point attributes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PointCloud {
    /// Point positions (mm, or the file's units).
    pub positions: Vec<DVec3>,
    /// Unit normals, one per point, when known.
    pub normals: Option<Vec<DVec3>>,
    /// RGB colours, one per point, when known.
    pub colors: Option<Vec<[u8; 3]>>,
    /// Integer labels, one per point (for example the synthetic scanner's ground truth).
    pub labels: Option<Vec<u32>>,
}

impl PointCloud {
    /// A cloud of positions only.
    pub fn from_positions(positions: Vec<DVec3>) -> PointCloud {
        PointCloud {
            positions,
            ..Default::default()
        }
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    /// Whether the cloud has no points.
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }

    /// Check that every attribute has one entry per point.
    ///
    /// # Errors
    /// [`ReconError::AttributeLength`] naming the first attribute of the wrong length.
    pub fn validate(&self) -> Result<()> {
        let n = self.len();
        let check = |attribute: &'static str, got: Option<usize>| match got {
            Some(got) if got != n => Err(ReconError::AttributeLength {
                attribute,
                expected: n,
                got,
            }),
            _ => Ok(()),
        };
        check("normals", self.normals.as_ref().map(Vec::len))?;
        check("colors", self.colors.as_ref().map(Vec::len))?;
        check("labels", self.labels.as_ref().map(Vec::len))
    }

    /// Check that the cloud is usable by a processing stage: at least `needed` points, all
    /// finite, attributes in step.
    ///
    /// # Errors
    /// [`ReconError::EmptyCloud`], [`ReconError::TooFewPoints`], [`ReconError::AllNonFinite`]
    /// or [`ReconError::AttributeLength`].
    pub fn require(&self, operation: &'static str, needed: usize) -> Result<()> {
        self.validate()?;
        if self.is_empty() {
            return Err(ReconError::EmptyCloud);
        }
        if self.len() < needed {
            return Err(ReconError::TooFewPoints {
                operation,
                needed,
                got: self.len(),
            });
        }
        if !self.positions.iter().all(|p| p.is_finite()) {
            return Err(ReconError::Degenerate(
                "the cloud has non-finite points; drop them first",
            ));
        }
        Ok(())
    }

    /// The sub-cloud of the given indices, in that order, attributes kept in step.
    /// Indices out of range are a caller bug and are skipped.
    pub fn select(&self, indices: &[usize]) -> PointCloud {
        let n = self.len();
        let pick = |i: &&usize| **i < n;
        PointCloud {
            positions: indices
                .iter()
                .filter(pick)
                .map(|&i| self.positions[i])
                .collect(),
            normals: self
                .normals
                .as_ref()
                .map(|v| indices.iter().filter(pick).map(|&i| v[i]).collect()),
            colors: self
                .colors
                .as_ref()
                .map(|v| indices.iter().filter(pick).map(|&i| v[i]).collect()),
            labels: self
                .labels
                .as_ref()
                .map(|v| indices.iter().filter(pick).map(|&i| v[i]).collect()),
        }
    }

    /// The sub-cloud of the points where `keep[i]` is true.
    pub fn select_mask(&self, keep: &[bool]) -> PointCloud {
        let idx: Vec<usize> = keep
            .iter()
            .enumerate()
            .filter(|(_, k)| **k)
            .map(|(i, _)| i)
            .collect();
        self.select(&idx)
    }

    /// Drop points whose position is not finite; returns the cleaned cloud and the number of
    /// points dropped. A finite point with a non-finite normal is kept and its normal set to
    /// zero, which every stage reads as "unknown" (PCL writes NaN normals where a
    /// neighbourhood was too small; the point itself is good).
    pub fn without_non_finite(&self) -> (PointCloud, usize) {
        let keep: Vec<bool> = self.positions.iter().map(|p| p.is_finite()).collect();
        let mut out = self.select_mask(&keep);
        if let Some(n) = out.normals.as_mut() {
            for v in n.iter_mut().filter(|v| !v.is_finite()) {
                *v = DVec3::ZERO;
            }
        }
        let dropped = self.len() - out.len();
        (out, dropped)
    }

    /// The cloud moved by a rigid transform (normals rotated with it).
    pub fn transformed(&self, t: &DAffine3) -> PointCloud {
        PointCloud {
            positions: self
                .positions
                .iter()
                .map(|p| t.transform_point3(*p))
                .collect(),
            normals: self.normals.as_ref().map(|v| {
                v.iter()
                    .map(|n| t.transform_vector3(*n).normalize_or_zero())
                    .collect()
            }),
            colors: self.colors.clone(),
            labels: self.labels.clone(),
        }
    }

    /// Append another cloud. An attribute survives only if both clouds have it.
    pub fn append(&mut self, other: &PointCloud) {
        fn join<T: Clone>(a: &mut Option<Vec<T>>, b: &Option<Vec<T>>, a_empty: bool) {
            match (a.as_mut(), b) {
                (Some(x), Some(y)) => x.extend_from_slice(y),
                (None, Some(y)) if a_empty => *a = Some(y.clone()),
                _ => *a = None,
            }
        }
        let a_empty = self.is_empty();
        join(&mut self.normals, &other.normals, a_empty);
        join(&mut self.colors, &other.colors, a_empty);
        join(&mut self.labels, &other.labels, a_empty);
        self.positions.extend_from_slice(&other.positions);
    }

    /// Axis-aligned bounding box `(min, max)`, or `None` for an empty cloud.
    pub fn bounds(&self) -> Option<(DVec3, DVec3)> {
        let first = *self.positions.first()?;
        Some(
            self.positions
                .iter()
                .fold((first, first), |(lo, hi), p| (lo.min(*p), hi.max(*p))),
        )
    }

    /// Length of the bounding-box diagonal (0 for an empty cloud).
    pub fn diagonal(&self) -> f64 {
        self.bounds().map_or(0.0, |(lo, hi)| (hi - lo).length())
    }

    /// Mean of the positions, or `None` for an empty cloud.
    pub fn centroid(&self) -> Option<DVec3> {
        if self.is_empty() {
            return None;
        }
        let s: DVec3 = self.positions.iter().copied().sum();
        Some(s / self.len() as f64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> PointCloud {
        PointCloud {
            positions: vec![DVec3::X, DVec3::new(f64::NAN, 0.0, 0.0), DVec3::Y],
            normals: Some(vec![DVec3::Z, DVec3::Z, DVec3::splat(f64::NAN)]),
            colors: Some(vec![[1, 2, 3], [4, 5, 6], [7, 8, 9]]),
            labels: Some(vec![10, 11, 12]),
        }
    }

    #[test]
    fn non_finite_points_are_dropped_with_their_attributes() {
        let (c, dropped) = sample().without_non_finite();
        assert_eq!(dropped, 1);
        assert_eq!(c.positions, vec![DVec3::X, DVec3::Y]);
        assert_eq!(c.colors.unwrap(), vec![[1, 2, 3], [7, 8, 9]]);
        assert_eq!(c.labels.unwrap(), vec![10, 12]);
        // The NaN normal of a good point becomes "unknown" (zero), the point stays.
        assert_eq!(c.normals.unwrap(), vec![DVec3::Z, DVec3::ZERO]);
    }

    #[test]
    fn validate_names_the_wrong_attribute() {
        let mut c = sample();
        c.labels = Some(vec![1]);
        match c.validate() {
            Err(ReconError::AttributeLength {
                attribute,
                expected,
                got,
            }) => {
                assert_eq!((attribute, expected, got), ("labels", 3, 1));
            }
            other => panic!("expected AttributeLength, got {other:?}"),
        }
    }

    #[test]
    fn append_drops_attributes_missing_on_one_side() {
        let mut a = sample();
        a.normals = None;
        let b = PointCloud::from_positions(vec![DVec3::Z]);
        a.append(&b);
        assert_eq!(a.len(), 4);
        assert!(a.colors.is_none() && a.labels.is_none());
        a.validate().unwrap();
    }

    #[test]
    fn transform_rotates_normals() {
        let c = PointCloud {
            positions: vec![DVec3::X],
            normals: Some(vec![DVec3::X]),
            ..Default::default()
        };
        let t = DAffine3::from_rotation_z(std::f64::consts::FRAC_PI_2)
            * DAffine3::from_translation(DVec3::Z);
        let m = c.transformed(&t);
        assert!((m.positions[0] - DVec3::new(0.0, 1.0, 1.0)).length() < 1e-12);
        assert!((m.normals.unwrap()[0] - DVec3::Y).length() < 1e-12);
    }
}
