//! NURBS curves (2D and 3D, rational, any degree up to [`MAX_DEGREE`]) and surfaces, after
//! Piegl & Tiller, *The NURBS Book* (2nd ed.):
//!
//! - [`basis`]: A2.1 span search, A2.3 basis functions and derivatives (stack arrays);
//! - [`curve`]: validation, A4.2 rational derivatives of any order, A5.1 knot insertion,
//!   splitting by repeated insertion, reversal, sub-curves;
//! - [`curve3`]: 3D-only operations (transform, bounding box, closest point) and the 2D ones;
//! - [`conic`]: exact circles and ellipses as rational quadratics (A7.1);
//! - [`fit::interpolate`]: global interpolation through points (section 9.2.1 and 9.2.2);
//! - [`surface`]: rational surface derivatives to second order (A4.4), knot insertion in `u`
//!   and `v`, splitting, closest point, bounding box, transform.
//!
//! Why NURBS here at all: B-spline profile edges, pcurves that are not lines or conics, and
//! every surface a later fitting or marching step produces are NURBS, and the exporters write
//! them as STEP/IGES B-splines without conversion.

pub mod basis;
pub mod conic;
pub mod curve;
pub mod curve3;
pub mod fit;
pub mod point;
pub mod surface;

pub use basis::MAX_DEGREE;
pub use fit::interpolate::{InterpolateOptions, ParamMethod};
pub use point::CtrlPoint;

/// A NURBS curve with control points of type `P` (`DVec3` or `DVec2`).
/// `knots.len() == ctrl.len() + degree + 1`; `weights` is `None` for a non-rational curve.
///
/// Build it with [`NurbsCurveG::new`], which validates; the fields are public for exporters
/// and serialisation. Evaluating a structurally invalid curve (built field by field) yields NaN
/// rather than panicking.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct NurbsCurveG<P> {
    pub degree: usize,
    pub knots: Vec<f64>,
    pub ctrl: Vec<P>,
    pub weights: Option<Vec<f64>>,
}

/// A 3D NURBS curve.
pub type NurbsCurve = NurbsCurveG<glam::DVec3>;
/// A 2D NURBS curve (pcurves, sketch profiles).
pub type NurbsCurve2 = NurbsCurveG<glam::DVec2>;

/// A NURBS surface; control points row-major: `ctrl[i * nv + j]` with `i` along `u`.
/// Build it with [`NurbsSurface::new`], which validates.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct NurbsSurface {
    pub degree_u: usize,
    pub degree_v: usize,
    pub knots_u: Vec<f64>,
    pub knots_v: Vec<f64>,
    pub nu: usize,
    pub nv: usize,
    pub ctrl: Vec<glam::DVec3>,
    pub weights: Option<Vec<f64>>,
}
