//! Rigid transform from point correspondences (Kabsch 1976 / Umeyama 1991, no scale): the
//! rotation from the SVD of the cross-covariance, a reflection corrected by flipping the
//! smallest singular direction.

use crate::error::{ReconError, Result};
use glam::{DAffine3, DMat3, DVec3};

/// Ratio of the second to the first singular value of the centred source below which the
/// picked points count as collinear (the rotation about their line is then undetermined).
const COLLINEAR_RATIO: f64 = 1e-9;

/// The rigid motion `T` minimising `sum |T(src_i) - dst_i|^2`.
///
/// # Errors
/// [`ReconError::TooFewPoints`] for fewer than 3 pairs, [`ReconError::AttributeLength`] for
/// unequal lists, [`ReconError::Degenerate`] for collinear or non-finite picks.
pub fn rigid_from_pairs(src: &[DVec3], dst: &[DVec3]) -> Result<DAffine3> {
    if src.len() != dst.len() {
        return Err(ReconError::AttributeLength {
            attribute: "target points",
            expected: src.len(),
            got: dst.len(),
        });
    }
    if src.len() < 3 {
        return Err(ReconError::TooFewPoints {
            operation: "registration from point pairs",
            needed: 3,
            got: src.len(),
        });
    }
    if !src.iter().chain(dst).all(|p| p.is_finite()) {
        return Err(ReconError::Degenerate("non-finite picked point"));
    }
    let n = src.len() as f64;
    let cs = src.iter().copied().sum::<DVec3>() / n;
    let cd = dst.iter().copied().sum::<DVec3>() / n;
    let mut h = nalgebra::Matrix3::<f64>::zeros();
    let mut s_cov = nalgebra::Matrix3::<f64>::zeros();
    for (a, b) in src.iter().zip(dst) {
        let a = *a - cs;
        let b = *b - cd;
        let av = nalgebra::Vector3::new(a.x, a.y, a.z);
        let bv = nalgebra::Vector3::new(b.x, b.y, b.z);
        h += bv * av.transpose();
        s_cov += av * av.transpose();
    }
    let sv = s_cov.symmetric_eigenvalues();
    let mut s: Vec<f64> = sv.iter().copied().collect();
    s.sort_by(|a, b| b.total_cmp(a));
    if s[0] <= 0.0 || s[1] <= COLLINEAR_RATIO * COLLINEAR_RATIO * s[0] {
        return Err(ReconError::Degenerate(
            "picked points are collinear or coincident",
        ));
    }
    let svd = h.svd(true, true);
    let (Some(u), Some(vt)) = (svd.u, svd.v_t) else {
        return Err(ReconError::Internal(
            "SVD did not return singular vectors".into(),
        ));
    };
    let mut d = nalgebra::Matrix3::<f64>::identity();
    if (u * vt).determinant() < 0.0 {
        // The smallest singular value is last in nalgebra's ordering? Not guaranteed: find it.
        let k = (0..3)
            .min_by(|&i, &j| svd.singular_values[i].total_cmp(&svd.singular_values[j]))
            .unwrap_or(2);
        d[(k, k)] = -1.0;
    }
    let r = u * d * vt;
    let m = DMat3::from_cols(
        DVec3::new(r[(0, 0)], r[(1, 0)], r[(2, 0)]),
        DVec3::new(r[(0, 1)], r[(1, 1)], r[(2, 1)]),
        DVec3::new(r[(0, 2)], r[(1, 2)], r[(2, 2)]),
    );
    Ok(DAffine3::from_mat3_translation(m, cd - m * cs))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_a_known_motion_exactly() {
        let src = [
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(10.0, 0.0, 0.0),
            DVec3::new(0.0, 5.0, 0.0),
            DVec3::new(1.0, 2.0, 3.0),
        ];
        let t = DAffine3::from_rotation_translation(
            glam::DQuat::from_axis_angle(DVec3::new(0.3, -1.0, 0.2).normalize(), 2.5),
            DVec3::new(12.0, -7.0, 5.0),
        );
        let dst: Vec<DVec3> = src.iter().map(|p| t.transform_point3(*p)).collect();
        let got = rigid_from_pairs(&src, &dst).unwrap();
        assert!(got.abs_diff_eq(t, 1e-12));
        // Three points (the minimum) in a plane: still exact, and never a mirror.
        let got3 = rigid_from_pairs(&src[..3], &dst[..3]).unwrap();
        assert!(got3.abs_diff_eq(t, 1e-12));
        assert!((got3.matrix3.determinant() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn collinear_and_short_inputs_are_refused() {
        let line = [DVec3::ZERO, DVec3::X, DVec3::X * 2.0];
        assert!(matches!(
            rigid_from_pairs(&line, &line),
            Err(ReconError::Degenerate(_))
        ));
        assert!(matches!(
            rigid_from_pairs(&line[..2], &line[..2]),
            Err(ReconError::TooFewPoints { .. })
        ));
    }
}
