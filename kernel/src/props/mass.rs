//! Volume, area, centroid and inertia of a body from its exact surfaces.
//!
//! Divergence theorem on the closed boundary, with `y = x - c` measured from a reference point
//! `c` near the body (the mean of its vertices, which keeps the integrands small and the
//! cancellation between faces mild):
//!
//! ```text
//! V        = 1/3 ∮ y·n dA         (div y = 3)
//! ∫ y dV   = 1/4 ∮ y (y·n) dA     (div (y_i y) = 4 y_i)
//! ∫ y yᵀ dV = 1/5 ∮ y yᵀ (y·n) dA  (div (y_i y_j y) = 5 y_i y_j)
//! ```
//!
//! On a face, `n dA = s (Su × Sv) du dv` with `s` the face sense, and [`super::green`] turns the
//! integral over the trimmed `(u, v)` domain into boundary integrals which already carry `s`;
//! the area integrand `|Su × Sv|` is multiplied by `s` once more. Density is 1, so the mass is
//! the volume and the inertia tensors are in mm^5.

use glam::{DMat3, DVec3};

use super::green::{face_loop_integral, Quad};
use super::options::PropsOptions;
use super::quadrature::GaussRule;
use crate::body::Body;
use crate::error::{KernelError, Result};
use crate::geom::SurfaceDerivs;
use crate::topo::{FaceId, ShellId};

/// Mass properties of a body (unit density).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MassProps {
    /// Enclosed volume (mm³); negative when the faces point inwards.
    pub volume: f64,
    /// Boundary area (mm²).
    pub area: f64,
    /// Centre of the volume (mm).
    pub centroid: DVec3,
    /// Inertia tensor `∫ (|r|² E - r rᵀ) dV` about the centroid (mm⁵).
    pub inertia_centroid: DMat3,
    /// Inertia tensor about the world origin (mm⁵).
    pub inertia_origin: DMat3,
    /// Estimated relative error (largest over volume, area, centroid / size and the second
    /// moments), from comparing [`PropsOptions::order`] with the reference order; `None` when
    /// no reference order was asked.
    pub rel_error_estimate: Option<f64>,
    /// How many times the pieces were halved to reach `rtol`.
    pub refinements: u32,
}

/// Raw integrals about the reference point.
#[derive(Clone, Copy, Debug, Default)]
struct Raw {
    area: f64,
    volume: f64,
    /// `∫ y dV`.
    first: DVec3,
    /// `∫ y yᵀ dV`.
    second: DMat3,
}

const N: usize = 11;

fn integrand(c: DVec3) -> impl Fn(&SurfaceDerivs) -> [f64; N] {
    move |d: &SurfaceDerivs| {
        let n = d.normal_raw();
        let y = d.p - c;
        let yn = y.dot(n);
        let a = yn * 0.25;
        let b = yn * 0.2;
        [
            n.length(),
            yn / 3.0,
            y.x * a,
            y.y * a,
            y.z * a,
            y.x * y.x * b,
            y.y * y.y * b,
            y.z * y.z * b,
            y.x * y.y * b,
            y.y * y.z * b,
            y.z * y.x * b,
        ]
    }
}

fn face_sign(body: &Body, f: FaceId) -> f64 {
    if body.topo.face(f).reversed {
        -1.0
    } else {
        1.0
    }
}

fn raw(body: &Body, faces: &[FaceId], rule: &GaussRule, refine: usize, c: DVec3) -> Raw {
    let q = Quad { rule, refine };
    let f = integrand(c);
    let mut v = [0.0; N];
    let mut area = 0.0;
    for &face in faces {
        let r = face_loop_integral(body, face, &q, &f);
        area += face_sign(body, face) * r[0];
        for k in 1..N {
            v[k] += r[k];
        }
    }
    let (xx, yy, zz, xy, yz, zx) = (v[5], v[6], v[7], v[8], v[9], v[10]);
    Raw {
        area,
        volume: v[1],
        first: DVec3::new(v[2], v[3], v[4]),
        second: DMat3::from_cols(
            DVec3::new(xx, xy, zx),
            DVec3::new(xy, yy, yz),
            DVec3::new(zx, yz, zz),
        ),
    }
}

fn mat_max_abs(m: &DMat3) -> f64 {
    m.to_cols_array().iter().fold(0.0f64, |a, x| a.max(x.abs()))
}

/// The relative difference of two evaluations, scaled per quantity.
fn rel_diff(a: &Raw, b: &Raw, size: f64) -> f64 {
    let dv = (a.volume - b.volume).abs() / a.volume.abs().max(f64::MIN_POSITIVE);
    let da = (a.area - b.area).abs() / a.area.abs().max(f64::MIN_POSITIVE);
    let ca = a.first / a.volume;
    let cb = b.first / b.volume;
    // The part size: the vertices' extent, or the volume's and area's own scales when the
    // vertices do not span the part (a torus has one vertex).
    let size = size.max(a.volume.abs().cbrt()).max(a.area.abs().sqrt());
    let dc = (ca - cb).length() / size.max(f64::MIN_POSITIVE);
    let ds = mat_max_abs(&(a.second - b.second)) / mat_max_abs(&a.second).max(f64::MIN_POSITIVE);
    dv.max(da).max(dc).max(ds)
}

fn check_faces(body: &Body, faces: &[FaceId]) -> Result<()> {
    if faces.is_empty() {
        return Err(KernelError::InvalidParameter {
            what: "mass properties of a body without faces",
            value: "0 faces".into(),
        });
    }
    for &f in faces {
        if body.topo.face(f).loops.is_empty() {
            return Err(KernelError::InvalidParameter {
                what: "face without loops (unbounded domain)",
                value: body.face_name(f).to_string(),
            });
        }
    }
    Ok(())
}

/// The evaluation at `opts.order`, refined until the estimate meets `rtol`; returns the raw
/// integrals, the estimate and the number of refinements.
fn integrate(
    body: &Body,
    faces: &[FaceId],
    opts: &PropsOptions,
    c: DVec3,
    size: f64,
) -> (Raw, Option<f64>, u32) {
    let rule = GaussRule::new(opts.order);
    let reference = opts.reference_order.map(GaussRule::new);
    let mut refine = 1usize;
    let mut level = 0u32;
    loop {
        let r = raw(body, faces, &rule, refine, c);
        let Some(ref_rule) = &reference else {
            return (r, None, level);
        };
        let r2 = raw(body, faces, ref_rule, refine, c);
        let est = rel_diff(&r, &r2, size);
        if !(est > opts.rtol) || level >= opts.max_refinements {
            return (r, Some(est), level);
        }
        refine *= 2;
        level += 1;
    }
}

fn reference_point(body: &Body) -> (DVec3, f64) {
    let n = body.vertices.len();
    if n == 0 {
        return (DVec3::ZERO, 0.0);
    }
    let c = body.vertices.iter().map(|v| v.point).sum::<DVec3>() / n as f64;
    let size = crate::geom::Aabb::from_points(body.vertices.iter().map(|v| v.point)).diagonal();
    (c, size)
}

fn inertia(second: DMat3) -> DMat3 {
    let tr = second.x_axis.x + second.y_axis.y + second.z_axis.z;
    DMat3::from_diagonal(DVec3::splat(tr)) - second
}

fn outer(a: DVec3, b: DVec3) -> DMat3 {
    DMat3::from_cols(a * b.x, a * b.y, a * b.z)
}

/// Volume, area, centroid and inertia of `body` by Gauss quadrature on its exact surfaces over
/// the trimmed `(u, v)` domains. The body should pass `kernel::check` (a closed, consistently
/// oriented boundary); for an open shell the numbers are not meaningful.
///
/// # Errors
/// `InvalidParameter` for bad options, a body without faces or a face without loops;
/// `Degenerate` when the volume is zero or not finite (no centroid).
///
/// # Examples
/// ```
/// use kernel::math::DVec3;
/// use kernel::props::{mass_properties, PropsOptions};
/// let size = DVec3::new(1.0, 2.0, 3.0);
/// let (b, _) = kernel::ops::make_box("b", DVec3::ZERO, size, &kernel::Tolerance::default())?;
/// let m = mass_properties(&b, &PropsOptions::default())?;
/// assert!((m.volume - 6.0).abs() < 1e-12 && (m.area - 22.0).abs() < 1e-12);
/// assert!((m.centroid - 0.5 * size).length() < 1e-12);
/// assert!(m.rel_error_estimate.unwrap() < 1e-10);
/// # Ok::<(), kernel::KernelError>(())
/// ```
pub fn mass_properties(body: &Body, opts: &PropsOptions) -> Result<MassProps> {
    opts.validate()?;
    let faces: Vec<FaceId> = body.topo.face_ids().collect();
    check_faces(body, &faces)?;
    let (c, size) = reference_point(body);
    let size = size.max(1e-300);
    let (r, est, refinements) = integrate(body, &faces, opts, c, size);
    if !r.volume.is_finite() || r.volume == 0.0 || !r.area.is_finite() {
        return Err(KernelError::Degenerate(format!(
            "volume {} and area {} of the body",
            r.volume, r.area
        )));
    }
    let d = r.first / r.volume;
    let about_centroid = r.second - outer(d, d) * r.volume;
    let centroid = c + d;
    let about_origin = about_centroid + outer(centroid, centroid) * r.volume;
    Ok(MassProps {
        volume: r.volume,
        area: r.area,
        centroid,
        inertia_centroid: inertia(about_centroid),
        inertia_origin: inertia(about_origin),
        rel_error_estimate: est,
        refinements,
    })
}

/// The signed volume enclosed by one shell (positive when its faces point outwards).
///
/// # Errors
/// As [`mass_properties`], except that a zero volume is returned, not an error.
pub fn shell_signed_volume(body: &Body, shell: ShellId, opts: &PropsOptions) -> Result<f64> {
    opts.validate()?;
    let faces = body.topo.shell(shell).faces.clone();
    check_faces(body, &faces)?;
    let (c, size) = reference_point(body);
    let (r, _, _) = integrate(body, &faces, opts, c, size.max(1e-300));
    Ok(r.volume)
}

/// The area of one face with [`PropsOptions::default`].
///
/// # Errors
/// `InvalidParameter` when the face has no loops.
pub fn face_area(body: &Body, face: FaceId) -> Result<f64> {
    face_area_with(body, face, &PropsOptions::default())
}

/// The area of one face, integrated with `opts` (refined to `opts.rtol` like the body's).
///
/// # Errors
/// `InvalidParameter` for bad options or when the face has no loops.
pub fn face_area_with(body: &Body, face: FaceId, opts: &PropsOptions) -> Result<f64> {
    opts.validate()?;
    check_faces(body, &[face])?;
    let area = |rule: &GaussRule, refine: usize| {
        let q = Quad { rule, refine };
        face_sign(body, face)
            * face_loop_integral(body, face, &q, &|d: &SurfaceDerivs| {
                [d.normal_raw().length()]
            })[0]
    };
    let rule = GaussRule::new(opts.order);
    let reference = opts.reference_order.map(GaussRule::new);
    let mut refine = 1;
    for _ in 0..=opts.max_refinements {
        let a = area(&rule, refine);
        match &reference {
            Some(r) if (a - area(r, refine)).abs() > opts.rtol * a.abs() => refine *= 2,
            _ => return Ok(a),
        }
    }
    Ok(area(&rule, refine))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Frame;
    use crate::ops;
    use crate::Tolerance;
    use std::f64::consts::PI;

    #[test]
    fn unit_cube_moments() {
        let (b, _) = ops::make_box("b", DVec3::ZERO, DVec3::ONE, &Tolerance::default()).unwrap();
        let m = mass_properties(&b, &PropsOptions::default()).unwrap();
        assert!((m.volume - 1.0).abs() < 1e-14);
        assert!((m.area - 6.0).abs() < 1e-14);
        assert!((m.centroid - DVec3::splat(0.5)).length() < 1e-14);
        // Cube about its centre: I = V (1 + 1) / 12 on the diagonal, no products.
        let i = m.inertia_centroid;
        assert!((i.x_axis.x - 1.0 / 6.0).abs() < 1e-14 && i.y_axis.x.abs() < 1e-14);
        // About the corner (origin): I_xx = 2/3, I_xy = -1/4.
        assert!((m.inertia_origin.x_axis.x - 2.0 / 3.0).abs() < 1e-14);
        assert!((m.inertia_origin.y_axis.x + 0.25).abs() < 1e-14);
    }

    #[test]
    fn cylinder_face_areas() {
        let (b, _) =
            ops::make_cylinder("c", Frame::WORLD, 2.0, 5.0, &Tolerance::default()).unwrap();
        let want = [2.0 * PI * 2.0 * 5.0, PI * 4.0, PI * 4.0];
        for (f, w) in b.topo.face_ids().zip(want) {
            let a = face_area(&b, f).unwrap();
            assert!((a - w).abs() < 1e-12 * w, "{a} vs {w}");
        }
    }

    #[test]
    fn bad_options_are_rejected() {
        let (b, _) = ops::make_box("b", DVec3::ZERO, DVec3::ONE, &Tolerance::default()).unwrap();
        for o in [
            PropsOptions {
                order: 0,
                ..Default::default()
            },
            PropsOptions {
                reference_order: Some(12),
                ..Default::default()
            },
            PropsOptions {
                rtol: f64::NAN,
                ..Default::default()
            },
        ] {
            assert!(matches!(
                mass_properties(&b, &o),
                Err(KernelError::InvalidParameter { .. })
            ));
        }
        assert!(mass_properties(&Body::new(), &PropsOptions::default()).is_err());
        // Non-finite geometry gives an error, not a hang or a NaN result.
        let mut nan = b.clone();
        if let crate::geom::Surface::Plane(p) = &mut nan.surfaces[0] {
            p.frame.origin.x = f64::NAN;
        }
        let pc = &mut nan.pcurves[0];
        *pc = pc.translated(glam::DVec2::new(f64::NAN, 0.0));
        assert!(matches!(
            mass_properties(&nan, &PropsOptions::default()),
            Err(KernelError::Degenerate(_))
        ));
    }
}
