//! Rigid motions and mirrors of bodies, keeping every persistent name.
//!
//! Points and curves move as they are (parametrisation kept). Each surface moves with
//! [`Surface::transformed`], which may re-parametrise it by a [`crate::geom::surface::UvMap`];
//! every pcurve of that face is mapped by it ([`crate::geom::Curve2::mapped`]) so pcurves stay on
//! their edges. A face flips its sense when the map says its natural normal no longer points
//! out ([`crate::geom::surface::UvMap::flips_normal`]).
//!
//! Under a mirror, the loop convention ("interior on the left in (u, v) for a face that agrees
//! with its surface") would break on every face whatever the map: mirrors reverse the
//! orientation of the boundary seen from outside. So every loop is reversed — coedge order
//! reversed and every coedge's sense toggled — which keeps each edge's two uses opposite.
//! Topology ids are unchanged, so edge and vertex names (derived from faces, by creation
//! order) are unchanged too.

use glam::{DAffine3, DMat3, DQuat, DVec3};

use crate::body::Body;
use crate::error::{KernelError, Result};
use crate::geom::{Line, Plane};
use crate::math::is_mirror;
use crate::Tolerance;

/// `body` moved by `t`, a rigid motion or a mirror (an orthogonal linear part).
///
/// # Errors
/// `InvalidParameter` when `t` is not finite, or scales or shears: the largest entry of
/// `MᵀM - I` times the body's size must stay within `tol.linear` (points would otherwise move
/// off their true images by more than the tolerance).
pub fn transformed(body: &Body, t: &DAffine3, tol: &Tolerance) -> Result<Body> {
    check_orthogonal(body, t, tol)?;
    let mirror = is_mirror(t);
    let mut out = body.clone();
    for v in &mut out.vertices {
        v.point = t.transform_point3(v.point);
    }
    for e in &mut out.edges {
        if let Some(c) = &e.curve {
            e.curve = Some(c.transformed(t));
        }
    }
    for f in body.topo.face_ids() {
        let (s, map) = body.surface(f).transformed(t);
        out.surfaces[f.index()] = s;
        if map.flips_normal(mirror) {
            out.topo.faces[f.index()].reversed = !out.topo.faces[f.index()].reversed;
        }
        if !map.is_identity() {
            for &l in &body.topo.face(f).loops {
                for &c in &body.topo.lp(l).coedges {
                    out.pcurves[c.index()] = body.pcurve(c).mapped(&map);
                }
            }
        }
    }
    if mirror {
        for lp in &mut out.topo.loops {
            lp.coedges.reverse();
            for &c in &lp.coedges {
                out.topo.coedges[c.index()].reversed = !out.topo.coedges[c.index()].reversed;
            }
        }
    }
    Ok(out)
}

fn check_orthogonal(body: &Body, t: &DAffine3, tol: &Tolerance) -> Result<()> {
    let m = t.matrix3;
    if !m.is_finite() || !t.translation.is_finite() {
        return Err(KernelError::InvalidParameter {
            what: "transform",
            value: format!("{t:?}"),
        });
    }
    let e = m.transpose() * m - DMat3::IDENTITY;
    let err = [e.x_axis, e.y_axis, e.z_axis]
        .iter()
        .map(|c| c.abs().max_element())
        .fold(0.0, f64::max);
    let size = body.bbox().diagonal().max(1.0);
    if err * size > tol.linear {
        return Err(KernelError::InvalidParameter {
            what: "transform (not a rigid motion or mirror)",
            value: format!("|MᵀM - I| = {err:e}"),
        });
    }
    Ok(())
}

/// `body` translated by `d`.
///
/// # Errors
/// `InvalidParameter` when `d` is not finite.
pub fn translate(body: &Body, d: DVec3, tol: &Tolerance) -> Result<Body> {
    transformed(body, &DAffine3::from_translation(d), tol)
}

/// `body` rotated by `angle` (radians, right-handed) about the line `axis`.
///
/// # Errors
/// `Degenerate` when the axis direction is zero; `InvalidParameter` when not finite.
pub fn rotate(body: &Body, axis: &Line, angle: f64, tol: &Tolerance) -> Result<Body> {
    let a = axis
        .dir
        .try_normalize()
        .ok_or_else(|| KernelError::Degenerate(format!("rotation axis {}", axis.dir)))?;
    if !angle.is_finite() {
        return Err(KernelError::InvalidParameter {
            what: "rotation angle",
            value: format!("{angle}"),
        });
    }
    let r = DAffine3::from_quat(DQuat::from_axis_angle(a, angle));
    let t = DAffine3::from_translation(axis.origin) * r * DAffine3::from_translation(-axis.origin);
    transformed(body, &t, tol)
}

/// The affine map of the reflection in `plane` (`p -> p - 2 ((p - o)·n) n`).
pub fn mirror_map(plane: &Plane) -> DAffine3 {
    let n = plane.frame.z;
    let o = plane.frame.origin;
    let m = DMat3::IDENTITY - 2.0 * DMat3::from_cols(n * n.x, n * n.y, n * n.z);
    DAffine3 {
        matrix3: m,
        translation: 2.0 * o.dot(n) * n,
    }
}

/// `body` mirrored in `plane`.
///
/// # Errors
/// `InvalidParameter` when the plane's normal is not unit.
pub fn mirror(body: &Body, plane: &Plane, tol: &Tolerance) -> Result<Body> {
    transformed(body, &mirror_map(plane), tol)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Frame;

    #[test]
    fn mirror_map_reflects_points() {
        let f = Frame::from_z(DVec3::new(1.0, 2.0, 3.0), DVec3::new(1.0, 1.0, 0.0)).unwrap();
        let m = mirror_map(&Plane { frame: f });
        let p = DVec3::new(4.0, -1.0, 2.0);
        let q = m.transform_point3(p);
        // The midpoint lies on the plane and the segment is along the normal.
        assert!((0.5 * (p + q) - f.origin).dot(f.z).abs() < 1e-13);
        assert!((q - p).cross(f.z).length() < 1e-13);
        assert!(m.matrix3.determinant() < 0.0);
    }

    #[test]
    fn scaling_is_rejected() {
        let (b, _) =
            crate::ops::make_box("b", DVec3::ZERO, DVec3::ONE, &Tolerance::default()).unwrap();
        let t = DAffine3::from_scale(DVec3::splat(1.001));
        assert!(matches!(
            transformed(&b, &t, &Tolerance::default()),
            Err(KernelError::InvalidParameter { .. })
        ));
    }
}
