//! Symmetry-aware scoring. A part that is (nearly) a solid of revolution fixes its pose only
//! up to a rotation about its axis: registration cannot observe that twist and it does not
//! change the merged geometry. [`detect_axis`] tests each principal axis by rotating the cloud
//! about it and measuring how far the rotated points are from the cloud; [`pose_error`] splits
//! an estimated pose's error into tilt (observable) and twist about the axis (reported, not
//! counted), plus the shift of the axis point.

use crate::index::PointIndex;
use crate::pca::principal_axes;
use glam::{DAffine3, DQuat, DVec3};
use rayon::prelude::*;

/// Test angles (degrees) for the rotational self-match: irregular so that an n-fold symmetric
/// pattern (bolt holes) is not mistaken for full rotational symmetry unless it really is.
const TEST_ANGLES_DEG: [f64; 4] = [23.0, 61.0, 97.0, 163.0];
/// Points sampled for the self-match test.
const TEST_SAMPLE: usize = 5000;

/// A detected axis of rotational symmetry.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct SymmetryAxis {
    /// A point on the axis (the centroid).
    pub point: DVec3,
    /// Unit direction.
    pub direction: DVec3,
    /// Worst RMS distance of the rotated cloud from itself over the test angles.
    pub residual: f64,
}

/// RMS nearest-neighbour distance of `pts` rotated by `angle` about the axis, to the cloud.
fn self_match(pts: &[DVec3], index: &PointIndex, point: DVec3, dir: DVec3, angle: f64) -> f64 {
    let q = DQuat::from_axis_angle(dir, angle);
    let s: f64 = pts
        .par_iter()
        .map(|p| index.nearest(point + q * (*p - point)).1)
        .sum();
    (s / pts.len() as f64).sqrt()
}

/// The principal axis about which the cloud is rotationally symmetric, if any: rotated copies
/// of the cloud must lie as close to it as its own points lie to each other (the RMS distance
/// to the nearest other point, the sampling baseline) plus `tolerance` (an RMS distance,
/// typically two or three noise sigmas).
pub fn detect_axis(points: &[DVec3], index: &PointIndex, tolerance: f64) -> Option<SymmetryAxis> {
    let pa = principal_axes(points).ok()?;
    let step = (points.len() / TEST_SAMPLE).max(1);
    let sample: Vec<DVec3> = points.iter().step_by(step).copied().collect();
    let base: f64 = sample
        .par_iter()
        .map(|p| index.knn(*p, 2).get(1).map_or(0.0, |x| x.1))
        .sum();
    let baseline = (base / sample.len() as f64).sqrt();
    let mut best: Option<SymmetryAxis> = None;
    for dir in pa.axes {
        let residual = TEST_ANGLES_DEG
            .iter()
            .map(|a| self_match(&sample, index, pa.centroid, dir, a.to_radians()))
            .fold(0.0f64, f64::max);
        if residual <= baseline + tolerance && best.is_none_or(|b| residual < b.residual) {
            best = Some(SymmetryAxis {
                point: pa.centroid,
                direction: dir,
                residual,
            });
        }
    }
    best
}

/// Error of an estimated pose against the truth.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct PoseError {
    /// Angle of the full rotation error (rad).
    pub rotation: f64,
    /// Angle of the rotation error with the twist about the symmetry axis removed (rad);
    /// equals `rotation` when there is no axis.
    pub tilt: f64,
    /// Rotation error about the symmetry axis (rad): unobservable, reported only.
    pub twist: f64,
    /// Distance the reference point is moved by the error transform.
    pub translation: f64,
}

/// Compare `estimate` with `truth` (both map the same source frame to the target frame).
/// `reference` is where translation error is measured (the axis point when `axis` is given,
/// which a twist about the axis leaves fixed).
pub fn pose_error(
    estimate: &DAffine3,
    truth: &DAffine3,
    axis: Option<&SymmetryAxis>,
    reference: DVec3,
) -> PoseError {
    let e = *estimate * truth.inverse();
    let (_, q, _) = e.to_scale_rotation_translation();
    let q = if q.w < 0.0 { -q } else { q };
    let rotation = 2.0 * q.w.clamp(-1.0, 1.0).acos();
    let (tilt, twist, at) = match axis {
        Some(ax) => {
            let a = ax.direction;
            let v = DVec3::new(q.x, q.y, q.z);
            let proj = a * v.dot(a);
            let tw = DQuat::from_xyzw(proj.x, proj.y, proj.z, q.w);
            let tw = if tw.length_squared() > 0.0 {
                tw.normalize()
            } else {
                DQuat::IDENTITY
            };
            let swing = q * tw.inverse();
            let swing = if swing.w < 0.0 { -swing } else { swing };
            let twist = 2.0 * tw.w.clamp(-1.0, 1.0).acos();
            (2.0 * swing.w.clamp(-1.0, 1.0).acos(), twist, ax.point)
        }
        None => (rotation, 0.0, reference),
    };
    let translation = (e.transform_point3(at) - at).length();
    PoseError {
        rotation,
        tilt,
        twist,
        translation,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64;

    #[test]
    fn cylinder_axis_is_found_and_twist_is_separated() {
        let mut rng = SplitMix64::new(9);
        let pts: Vec<DVec3> = (0..20000)
            .map(|_| {
                let a = rng.uniform() * std::f64::consts::TAU;
                DVec3::new(20.0 * a.cos(), 20.0 * a.sin(), rng.uniform() * 100.0)
            })
            .collect();
        let idx = PointIndex::new(&pts).unwrap();
        let ax = detect_axis(&pts, &idx, 0.5).expect("cylinder is symmetric");
        // PCA of 20 000 random samples finds the axis within a fraction of a degree.
        assert!(ax.direction.dot(DVec3::Z).abs() > 0.9999, "{ax:?}");
        // A cube-ish random blob is not symmetric.
        let blob: Vec<DVec3> = (0..5000)
            .map(|_| {
                DVec3::new(
                    rng.uniform() * 30.0,
                    rng.uniform() * 10.0,
                    rng.uniform() * 3.0,
                )
            })
            .collect();
        let bi = PointIndex::new(&blob).unwrap();
        assert!(detect_axis(&blob, &bi, 0.5).is_none());
        // Error = 0.3 rad twist about the axis + 0.01 rad tilt about an axis perpendicular to it.
        let truth = DAffine3::from_translation(DVec3::new(1.0, 2.0, 3.0));
        let err = DAffine3::from_translation(ax.point)
            * DAffine3::from_quat(
                DQuat::from_axis_angle(ax.direction.any_orthonormal_vector(), 0.01)
                    * DQuat::from_axis_angle(ax.direction, 0.3),
            )
            * DAffine3::from_translation(-ax.point);
        let est = err * truth;
        let pe = pose_error(&est, &truth, Some(&ax), DVec3::ZERO);
        assert!((pe.twist - 0.3).abs() < 1e-9, "{pe:?}");
        assert!((pe.tilt - 0.01).abs() < 1e-9, "{pe:?}");
        assert!(pe.translation < 1e-9);
    }
}
