//! NURBS curves (2D and 3D, rational, any degree) and surfaces, after Piegl & Tiller,
//! *The NURBS Book*: A2.1 span search, A2.3 basis derivatives, A4.2 rational derivatives,
//! A5.1 knot insertion, splitting by repeated insertion, reversal, point inversion.
//!
//! PLACEHOLDER: the algorithms are being written; the types and signatures are final.

use glam::{DAffine3, DVec2, DVec3};

use crate::geom::{Aabb, Interval};

/// A NURBS curve with control points of type `P` (`DVec3` or `DVec2`).
/// `knots.len() == ctrl.len() + degree + 1`; `weights` is `None` for a non-rational curve.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct NurbsCurveG<P> {
    pub degree: usize,
    pub knots: Vec<f64>,
    pub ctrl: Vec<P>,
    pub weights: Option<Vec<f64>>,
}

pub type NurbsCurve = NurbsCurveG<DVec3>;
pub type NurbsCurve2 = NurbsCurveG<DVec2>;

impl<P: Copy> NurbsCurveG<P> {
    pub fn domain(&self) -> Interval {
        Interval::new(self.knots[self.degree], self.knots[self.knots.len() - self.degree - 1])
    }
}

impl NurbsCurve {
    pub fn point(&self, t: f64) -> DVec3 {
        self.derivs2(t)[0]
    }
    /// Point, first and second derivative.
    pub fn derivs2(&self, _t: f64) -> [DVec3; 3] {
        todo!("nurbs")
    }
    pub fn closest(&self, _p: DVec3, _range: Interval) -> (f64, f64) {
        todo!("nurbs")
    }
    pub fn bbox(&self, _range: Interval) -> Aabb {
        todo!("nurbs")
    }
    pub fn transformed(&self, _t: &DAffine3) -> NurbsCurve {
        todo!("nurbs")
    }
}

impl NurbsCurve2 {
    pub fn derivs2(&self, _t: f64) -> [DVec2; 3] {
        todo!("nurbs")
    }
    pub fn translated(&self, _d: DVec2) -> NurbsCurve2 {
        todo!("nurbs")
    }
}

/// A NURBS surface; control points row-major: `ctrl[i * nv + j]` with `i` along `u`.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct NurbsSurface {
    pub degree_u: usize,
    pub degree_v: usize,
    pub knots_u: Vec<f64>,
    pub knots_v: Vec<f64>,
    pub nu: usize,
    pub nv: usize,
    pub ctrl: Vec<DVec3>,
    pub weights: Option<Vec<f64>>,
}

impl NurbsSurface {
    pub fn domain_u(&self) -> Interval {
        Interval::new(self.knots_u[self.degree_u], self.knots_u[self.knots_u.len() - self.degree_u - 1])
    }
    pub fn domain_v(&self) -> Interval {
        Interval::new(self.knots_v[self.degree_v], self.knots_v[self.knots_v.len() - self.degree_v - 1])
    }
    /// `[S, Su, Sv, Suu, Suv, Svv]` at `(u, v)`.
    pub fn derivs(&self, _u: f64, _v: f64) -> [DVec3; 6] {
        todo!("nurbs")
    }
    pub fn closest(&self, _p: DVec3) -> DVec2 {
        todo!("nurbs")
    }
    pub fn bbox(&self) -> Aabb {
        todo!("nurbs")
    }
    pub fn transformed(&self, _t: &DAffine3) -> NurbsSurface {
        todo!("nurbs")
    }
}
