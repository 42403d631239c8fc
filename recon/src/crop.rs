//! Cropping by a box, a sphere or a half-space (the "selection traps" of scanner software).

use crate::cloud::PointCloud;
use crate::error::{ReconError, Result};
use glam::DVec3;

/// A region of space.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub enum Region {
    /// Axis-aligned box `min <= p <= max`.
    Box {
        /// Lower corner.
        min: DVec3,
        /// Upper corner.
        max: DVec3,
    },
    /// Closed ball.
    Sphere {
        /// Centre.
        center: DVec3,
        /// Radius.
        radius: f64,
    },
    /// The side of a plane the normal points into (`(p - point) . normal >= 0`).
    HalfSpace {
        /// A point on the plane.
        point: DVec3,
        /// The plane normal (need not be unit).
        normal: DVec3,
    },
}

impl Region {
    /// Check the region's parameters.
    ///
    /// # Errors
    /// [`ReconError::InvalidParameter`] or [`ReconError::Degenerate`].
    pub fn validate(&self) -> Result<()> {
        match *self {
            Region::Box { min, max }
                if !(min.is_finite() && max.is_finite() && min.cmple(max).all()) =>
            {
                Err(ReconError::Degenerate("crop box needs finite min <= max"))
            }
            Region::Sphere { radius, center }
                if !(radius >= 0.0 && radius.is_finite() && center.is_finite()) =>
            {
                Err(ReconError::InvalidParameter {
                    name: "radius",
                    value: radius,
                    reason: "must be finite and >= 0",
                })
            }
            Region::HalfSpace { normal, point }
                if !(normal.length_squared() > 0.0 && normal.is_finite() && point.is_finite()) =>
            {
                Err(ReconError::Degenerate(
                    "half-space needs a finite non-zero normal",
                ))
            }
            _ => Ok(()),
        }
    }

    /// Whether `p` lies in the region.
    pub fn contains(&self, p: DVec3) -> bool {
        match *self {
            Region::Box { min, max } => p.cmpge(min).all() && p.cmple(max).all(),
            Region::Sphere { center, radius } => p.distance_squared(center) <= radius * radius,
            Region::HalfSpace { point, normal } => (p - point).dot(normal) >= 0.0,
        }
    }
}

/// Keep the points inside (`keep_inside`) or outside the region.
///
/// # Errors
/// As [`Region::validate`].
pub fn crop(cloud: &PointCloud, region: &Region, keep_inside: bool) -> Result<PointCloud> {
    region.validate()?;
    let keep: Vec<bool> = cloud
        .positions
        .iter()
        .map(|p| region.contains(*p) == keep_inside)
        .collect();
    Ok(cloud.select_mask(&keep))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regions_select_by_closed_form() {
        let pts: Vec<DVec3> = (-5..=5).map(|i| DVec3::new(i as f64, 0.0, 0.0)).collect();
        let c = PointCloud::from_positions(pts);
        let b = Region::Box {
            min: DVec3::new(-2.0, -1.0, -1.0),
            max: DVec3::new(3.0, 1.0, 1.0),
        };
        assert_eq!(crop(&c, &b, true).unwrap().len(), 6);
        assert_eq!(crop(&c, &b, false).unwrap().len(), 5);
        let s = Region::Sphere {
            center: DVec3::new(1.0, 0.0, 0.0),
            radius: 2.0,
        };
        assert_eq!(crop(&c, &s, true).unwrap().len(), 5);
        let h = Region::HalfSpace {
            point: DVec3::ZERO,
            normal: DVec3::NEG_X,
        };
        assert_eq!(
            crop(&c, &h, true).unwrap().positions.last().copied(),
            Some(DVec3::ZERO)
        );
        assert!(crop(
            &c,
            &Region::Box {
                min: DVec3::ONE,
                max: DVec3::ZERO
            },
            true
        )
        .is_err());
    }
}
