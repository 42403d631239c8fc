//! Operations that depend on the control point type: transforms, bounding boxes and closest
//! point for 3D curves, translation and closest point for 2D curves.

use glam::{DAffine3, DVec2, DVec3};

use super::{NurbsCurve, NurbsCurve2};
use crate::geom::{project, Aabb, Interval};

/// Seeds per knot span for closest-point search: a degree-`p` piece needs about `p + 2` samples
/// so no basin of the distance function falls between two of them on well-shaped curves.
pub(crate) fn seeds_per_span(degree: usize) -> usize {
    degree + 3
}

impl NurbsCurve {
    /// The curve moved by an affine map (rigid motion, mirror, scaling): control points are
    /// mapped, weights kept, which is exact for rational curves too. The parametrisation is
    /// kept: the image of the point at `t` is the new point at `t`.
    pub fn transformed(&self, t: &DAffine3) -> NurbsCurve {
        NurbsCurve {
            degree: self.degree,
            knots: self.knots.clone(),
            ctrl: self.ctrl.iter().map(|&p| t.transform_point3(p)).collect(),
            weights: self.weights.clone(),
        }
    }

    /// A bounding box of the curve over `range` (clamped to the domain): the box of the control
    /// points of the sub-curve over `range` (the convex hull property, valid for positive
    /// weights). Not tight, always conservative.
    pub fn bbox(&self, range: Interval) -> Aabb {
        let dom = self.domain();
        let (lo, hi) = (dom.clamp(range.lo), dom.clamp(range.hi));
        if lo == dom.lo && hi == dom.hi {
            return Aabb::from_points(self.ctrl.iter().copied());
        }
        if hi <= lo {
            return Aabb::from_points([self.point(lo)]);
        }
        match self.sub_curve(Interval::new(lo, hi)) {
            Ok(c) => Aabb::from_points(c.ctrl.iter().copied()),
            // An invalid curve: the whole control polygon is still a bound of what evaluates.
            Err(_) => Aabb::from_points(self.ctrl.iter().copied()),
        }
    }

    /// The parameter in `range` (clamped to the domain) of the point closest to `p`, and the
    /// distance. Seeds several samples per knot span, polishes the best basins by Newton
    /// ([`project::closest_on_curve_seeded`]).
    pub fn closest(&self, p: DVec3, range: Interval) -> (f64, f64) {
        let seeds = self.seed_params(range, seeds_per_span(self.degree));
        project::closest_on_curve_seeded(&|t| self.derivs2(t), &seeds, p)
    }
}

impl NurbsCurve2 {
    /// The curve translated by `d` (used to shift pcurves by a period across a seam).
    pub fn translated(&self, d: DVec2) -> NurbsCurve2 {
        NurbsCurve2 {
            degree: self.degree,
            knots: self.knots.clone(),
            ctrl: self.ctrl.iter().map(|&p| p + d).collect(),
            weights: self.weights.clone(),
        }
    }

    /// The parameter in `range` (clamped to the domain) of the point closest to `p` and the
    /// distance, as [`NurbsCurve::closest`].
    pub fn closest(&self, p: DVec2, range: Interval) -> (f64, f64) {
        let seeds = self.seed_params(range, seeds_per_span(self.degree));
        let lift = |t: f64| self.derivs2(t).map(|q| q.extend(0.0));
        project::closest_on_curve_seeded(&lift, &seeds, p.extend(0.0))
    }

    /// A bounding rectangle `(min, max)` of the curve over `range`, from the control points of
    /// the sub-curve.
    pub fn bbox(&self, range: Interval) -> (DVec2, DVec2) {
        let pts: Vec<DVec2> = match self.sub_curve(range) {
            Ok(c) => c.ctrl,
            Err(_) => self.ctrl.clone(),
        };
        pts.iter()
            .fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(a, b), &q| {
                (a.min(q), b.max(q))
            })
    }
}
