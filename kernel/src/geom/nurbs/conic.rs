//! Exact circles and ellipses as rational quadratic NURBS (Piegl & Tiller A7.1), for exporters
//! and for operations that only handle NURBS (interpolating, fitting, future sweeps).
//!
//! **Parametrisation caveat.** A rational quadratic arc is not parametrised by angle. These
//! constructors split the arc into equal sub-arcs of at most 90 degrees and put a double knot
//! at every joint, with knot values equal to the angles of the joints, so the NURBS parameter
//! `t` equals the circle's angle (the ellipse's eccentric angle) at the arc ends and at every
//! joint, and nowhere else in general: in between, the point at `t` lies on the circle but at
//! an angle that differs from `t` (by up to about 0.6 degrees on a 90-degree sub-arc). Anything
//! that needs the same parameter as the analytic [`Circle`] (pcurves, "same parameter" edges)
//! must keep the analytic curve or reparametrise.

use glam::DVec3;
use std::f64::consts::{FRAC_PI_2, TAU};

use super::NurbsCurve;
use crate::error::{KernelError, Result};
use crate::geom::{Circle, Ellipse, Interval};

/// Slack on the sub-arc count so an arc of exactly 90, 180 or 360 degrees is not split into one
/// sub-arc more than needed because of rounding in `range.len()`.
const ARC_COUNT_SLACK: f64 = 1e-12;

impl NurbsCurve {
    /// The arc of `circle` over the angle range `range` (`lo < hi`, `hi - lo <= 2 pi`) as an
    /// exact rational quadratic. See the module docs for the parametrisation caveat.
    ///
    /// # Errors
    /// [`KernelError::InvalidParameter`] for an empty, infinite or more-than-full-turn range or
    /// a non-positive radius.
    pub fn from_circle_arc(circle: &Circle, range: Interval) -> Result<NurbsCurve> {
        if !(circle.radius > 0.0 && circle.radius.is_finite()) {
            return Err(KernelError::InvalidParameter {
                what: "circle radius",
                value: circle.radius.to_string(),
            });
        }
        let f = &circle.frame;
        conic_arc(f.origin, f.x * circle.radius, f.y * circle.radius, range)
    }

    /// The arc of `ellipse` over the eccentric-angle range `range` as an exact rational
    /// quadratic (the affine image of the circle construction). Same caveat and errors as
    /// [`NurbsCurve::from_circle_arc`].
    ///
    /// # Errors
    /// As [`NurbsCurve::from_circle_arc`], for either semi-axis.
    pub fn from_ellipse_arc(ellipse: &Ellipse, range: Interval) -> Result<NurbsCurve> {
        for (what, r) in [
            ("ellipse major radius", ellipse.major),
            ("ellipse minor radius", ellipse.minor),
        ] {
            if !(r > 0.0 && r.is_finite()) {
                return Err(KernelError::InvalidParameter {
                    what,
                    value: r.to_string(),
                });
            }
        }
        let f = &ellipse.frame;
        conic_arc(f.origin, f.x * ellipse.major, f.y * ellipse.minor, range)
    }
}

/// The arc `center + ax cos t + by sin t`, `t` in `range`, as a rational quadratic with knots at
/// the sub-arc joint angles.
fn conic_arc(center: DVec3, ax: DVec3, by: DVec3, range: Interval) -> Result<NurbsCurve> {
    let sweep = range.len();
    if !(range.is_finite() && sweep > 0.0 && sweep <= TAU * (1.0 + ARC_COUNT_SLACK)) {
        return Err(KernelError::InvalidParameter {
            what: "conic arc range",
            value: format!("[{}, {}]", range.lo, range.hi),
        });
    }
    let full = (sweep - TAU).abs() <= TAU * ARC_COUNT_SLACK;
    let narcs = ((sweep / FRAC_PI_2) * (1.0 - ARC_COUNT_SLACK))
        .ceil()
        .max(1.0) as usize;
    let dt = sweep / narcs as f64;
    let w1 = (0.5 * dt).cos();
    let at = |t: f64| center + ax * t.cos() + by * t.sin();
    let mut ctrl = Vec::with_capacity(2 * narcs + 1);
    let mut weights = Vec::with_capacity(2 * narcs + 1);
    let mut knots = vec![range.lo; 3];
    ctrl.push(at(range.lo));
    weights.push(1.0);
    for i in 0..narcs {
        let t0 = range.lo + i as f64 * dt;
        let t1 = if i + 1 == narcs { range.hi } else { t0 + dt };
        let tm = t0 + 0.5 * dt;
        ctrl.push(center + (ax * tm.cos() + by * tm.sin()) * (1.0 / w1));
        weights.push(w1);
        ctrl.push(if full && i + 1 == narcs {
            ctrl[0]
        } else {
            at(t1)
        });
        weights.push(1.0);
        if i + 1 < narcs {
            knots.push(t1);
            knots.push(t1);
        }
    }
    knots.extend([range.hi; 3]);
    NurbsCurve::new(2, knots, ctrl, Some(weights))
}
