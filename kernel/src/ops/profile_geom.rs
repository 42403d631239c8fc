//! Exact geometric facts about profile segments (2D curves over a range) that profile
//! validation and the sweeps share: length, Green's-theorem area, knot spans and the
//! arc-angle helper of circles. (End points and reversal live on the profile types.)

use glam::DVec2;

use super::profile::ProfileSegment;
use crate::geom::{Curve2, Interval};
use crate::props::quadrature;

/// Relative accuracy asked of adaptive quadrature (rational B-spline areas, conic lengths).
const QUAD_RTOL: f64 = 1e-14;

/// 2D cross product `a.x b.y - a.y b.x`.
#[inline]
pub fn cross(a: DVec2, b: DVec2) -> f64 {
    a.x * b.y - a.y * b.x
}

/// The distinct knot values of a NURBS curve inside `range`, with the range ends: the pieces
/// on which the curve is one polynomial (or rational) arc.
pub fn spans(knots: &[f64], range: Interval) -> Vec<f64> {
    let mut b = vec![range.lo];
    for &k in knots {
        if k > range.lo && k < range.hi && b.last().is_some_and(|&l| k > l) {
            b.push(k);
        }
    }
    b.push(range.hi);
    b
}

/// Arc length of the segment: exact for lines and circles, quadrature otherwise.
pub fn length(seg: &ProfileSegment) -> f64 {
    let r = seg.range;
    match &seg.curve {
        Curve2::Line { dir, .. } => dir.length() * r.len(),
        Curve2::Circle { radius, .. } => radius * r.len(),
        Curve2::Ellipse { .. } => {
            quadrature::integrate_1d(|t| seg.curve.derivs(t).d1.length(), r.lo, r.hi, QUAD_RTOL)
        }
        Curve2::Nurbs(n) => spans(&n.knots, r)
            .windows(2)
            .map(|w| {
                quadrature::integrate_1d(|t| seg.curve.derivs(t).d1.length(), w[0], w[1], QUAD_RTOL)
            })
            .sum(),
    }
}

/// `1/2 ∫ (x dy - y dx)` along the segment (Green's theorem): summed over a closed loop it is
/// the signed area enclosed, positive for a counter-clockwise loop. Closed form for lines and
/// conics; for B-splines Gauss-Legendre per knot span, exact for polynomial curves (the
/// integrand has degree `2p - 1`) and adaptive for rational ones.
pub fn green_area(seg: &ProfileSegment) -> f64 {
    let r = seg.range;
    match &seg.curve {
        Curve2::Line { .. } => 0.5 * cross(seg.start(), seg.end()),
        Curve2::Circle {
            center,
            x,
            y,
            radius,
        } => {
            // p = c + q(t), ∫ p × p' = c × (q1 - q0) + r² (x × y) Δt.
            0.5 * (cross(*center, seg.end() - seg.start())
                + radius * radius * cross(*x, *y) * r.len())
        }
        Curve2::Ellipse {
            center,
            x,
            y,
            major,
            minor,
        } => {
            0.5 * (cross(*center, seg.end() - seg.start())
                + major * minor * cross(*x, *y) * r.len())
        }
        Curve2::Nurbs(n) => {
            let f = |t: f64| {
                let d = seg.curve.derivs(t);
                cross(d.p, d.d1)
            };
            let mut total = 0.0;
            let (gx, gw) = quadrature::gauss_legendre(n.degree + 1);
            for w in spans(&n.knots, r).windows(2) {
                total += if n.weights.is_none() {
                    let (h, c) = (0.5 * (w[1] - w[0]), 0.5 * (w[1] + w[0]));
                    gx.iter()
                        .zip(&gw)
                        .map(|(xi, wi)| wi * f(c + h * xi))
                        .sum::<f64>()
                        * h
                } else {
                    quadrature::integrate_1d(f, w[0], w[1], QUAD_RTOL)
                };
            }
            0.5 * total
        }
    }
}

/// For a circle `center + r (cos t x + sin t y)`: the parameter of direction `p - center`,
/// shifted by whole turns to lie in `[range.lo - slack, range.hi + slack]` if it can, else
/// `None`.
pub fn circle_param_in(
    center: DVec2,
    x: DVec2,
    y: DVec2,
    p: DVec2,
    range: Interval,
    slack: f64,
) -> Option<f64> {
    let d = p - center;
    let a = d.dot(y).atan2(d.dot(x));
    let tau = std::f64::consts::TAU;
    let k = ((range.lo - slack - a) / tau).ceil();
    let t = a + k * tau;
    (t <= range.hi + slack).then_some(t)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{PI, TAU};

    fn seg(curve: Curve2, lo: f64, hi: f64) -> ProfileSegment {
        ProfileSegment {
            source: "s".into(),
            curve,
            range: Interval::new(lo, hi),
        }
    }

    #[test]
    fn circle_area_and_length_closed_form() {
        let s = seg(Curve2::circle_ccw(DVec2::new(3.0, -1.0), 2.0), 0.0, TAU);
        assert!((green_area(&s) - PI * 4.0).abs() < 1e-12);
        assert!((length(&s) - TAU * 2.0).abs() < 1e-12);
        let r = s.reversed();
        assert!((green_area(&r) + PI * 4.0).abs() < 1e-12);
        assert!(r.start().distance(s.end()) < 1e-12 && r.end().distance(s.start()) < 1e-12);
    }

    #[test]
    fn ellipse_area_and_reversal_keep_points() {
        let e = Curve2::Ellipse {
            center: DVec2::new(1.0, 2.0),
            x: DVec2::X,
            y: DVec2::Y,
            major: 3.0,
            minor: 1.5,
        };
        let s = seg(e, 0.3, 0.3 + TAU);
        assert!((green_area(&s) - PI * 3.0 * 1.5).abs() < 1e-12);
        let r = s.reversed();
        assert!((green_area(&r) + green_area(&s)).abs() < 1e-12);
        // Ramanujan's second approximation (error ~ 3 h^5 / 2^17) for this mild ellipse.
        let (a, b) = (3.0f64, 1.5f64);
        let h = ((a - b) / (a + b)).powi(2);
        let ram = PI * (a + b) * (1.0 + 3.0 * h / (10.0 + (4.0 - 3.0 * h).sqrt()));
        assert!(
            (length(&s) - ram).abs() / ram < 1e-6,
            "{} vs {ram}",
            length(&s)
        );
    }

    #[test]
    fn square_signed_area_by_lines() {
        let pts = [
            DVec2::new(0.0, 0.0),
            DVec2::new(2.0, 0.0),
            DVec2::new(2.0, 3.0),
            DVec2::new(0.0, 3.0),
        ];
        let mut a = 0.0;
        for i in 0..4 {
            let (p, q) = (pts[i], pts[(i + 1) % 4]);
            a += green_area(&seg(Curve2::line(p, q - p), 0.0, 1.0));
        }
        assert!((a - 6.0).abs() < 1e-14);
    }
}
