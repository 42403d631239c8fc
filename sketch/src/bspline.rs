//! The interpolating B-spline entity: a C2 cubic through its points at uniform parameters
//! `t_i = i`, with Bessel end tangents (the derivative of the parabola through the first, and
//! the last, three points: `D_0 = (-3 P_0 + 4 P_1 - P_2) / 2`).
//!
//! Why Bessel ends: the end tangent then depends on three points only, so an end tangency
//! constraint is a small local equation, and the curve is still the unique C2 cubic
//! interpolant for those end derivatives. The interior derivatives solve the tridiagonal
//! system `D_{i-1} + 4 D_i + D_{i+1} = 3 (P_{i+1} - P_{i-1})`. The entity keeps its points;
//! [`to_nurbs`] converts to a kernel NURBS only at profile output (exactly: one Bezier span
//! per interval, interior knots of multiplicity 3).

use kernel::geom::NurbsCurve2;
use kernel::math::DVec2;

/// End and interior derivatives at the interpolation points (`points.len() >= 3`).
pub fn derivatives(p: &[DVec2]) -> Vec<DVec2> {
    let n = p.len();
    let mut d = vec![DVec2::ZERO; n];
    d[0] = (-3.0 * p[0] + 4.0 * p[1] - p[2]) * 0.5;
    d[n - 1] = (3.0 * p[n - 1] - 4.0 * p[n - 2] + p[n - 3]) * 0.5;
    if n == 3 {
        // Both end parabolas are the same parabola: its middle derivative is (P2 - P0)/2.
        d[1] = (p[2] - p[0]) * 0.5;
        return d;
    }
    // Thomas algorithm on rows i = 1..n-2: d[i-1] + 4 d[i] + d[i+1] = rhs.
    let m = n - 2;
    let mut c = vec![0.0; m];
    let mut r = vec![DVec2::ZERO; m];
    for k in 0..m {
        let i = k + 1;
        let mut rhs = 3.0 * (p[i + 1] - p[i - 1]);
        if i == 1 {
            rhs -= d[0];
        }
        if i == n - 2 {
            rhs -= d[n - 1];
        }
        let denom = if k == 0 { 4.0 } else { 4.0 - c[k - 1] };
        c[k] = 1.0 / denom;
        r[k] = if k == 0 {
            rhs / denom
        } else {
            (rhs - r[k - 1]) / denom
        };
    }
    for k in (0..m).rev() {
        d[k + 1] = if k + 1 < m {
            r[k] - c[k] * d[k + 2]
        } else {
            r[k]
        };
    }
    d
}

/// The Bezier control points of each span `[i, i + 1]`.
pub fn bezier_spans(p: &[DVec2]) -> Vec<[DVec2; 4]> {
    let d = derivatives(p);
    (0..p.len() - 1)
        .map(|i| [p[i], p[i] + d[i] / 3.0, p[i + 1] - d[i + 1] / 3.0, p[i + 1]])
        .collect()
}

/// Point and first derivative of a cubic Bezier span at `u` in `[0, 1]`.
pub fn bezier_eval(b: &[DVec2; 4], u: f64) -> (DVec2, DVec2) {
    let v = 1.0 - u;
    let p = b[0] * (v * v * v)
        + b[1] * (3.0 * v * v * u)
        + b[2] * (3.0 * v * u * u)
        + b[3] * (u * u * u);
    let d = (b[1] - b[0]) * (3.0 * v * v)
        + (b[2] - b[1]) * (6.0 * v * u)
        + (b[3] - b[2]) * (3.0 * u * u);
    (p, d)
}

/// The spline as a kernel NURBS curve on `[0, n - 1]` (degree 3, knots `0 0 0 0 1 1 1 2 ...`).
pub fn to_nurbs(p: &[DVec2]) -> NurbsCurve2 {
    let spans = bezier_spans(p);
    let mut ctrl = vec![spans[0][0]];
    for s in &spans {
        ctrl.extend_from_slice(&s[1..]);
    }
    let last = spans.len() as f64;
    let mut knots = vec![0.0; 4];
    for i in 1..spans.len() {
        knots.extend_from_slice(&[i as f64; 3]);
    }
    knots.extend_from_slice(&[last; 4]);
    NurbsCurve2 {
        degree: 3,
        knots,
        ctrl,
        weights: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pts() -> Vec<DVec2> {
        [
            [0.0, 0.0],
            [1.0, 2.0],
            [3.0, 2.5],
            [4.0, 0.5],
            [6.0, 1.0],
            [7.5, 3.0],
        ]
        .iter()
        .map(|a| DVec2::new(a[0], a[1]))
        .collect()
    }

    /// Interpolates the points, is C2 across spans, and has the Bessel end tangents.
    #[test]
    fn interpolates_with_c2_joins_and_bessel_ends() {
        let p = pts();
        let s = bezier_spans(&p);
        for (i, b) in s.iter().enumerate() {
            assert!((bezier_eval(b, 0.0).0 - p[i]).length() < 1e-14);
            assert!((bezier_eval(b, 1.0).0 - p[i + 1]).length() < 1e-14);
        }
        for w in s.windows(2) {
            let (a, b) = (&w[0], &w[1]);
            assert!((bezier_eval(a, 1.0).1 - bezier_eval(b, 0.0).1).length() < 1e-12);
            let dd_a = 6.0 * (a[3] - 2.0 * a[2] + a[1]);
            let dd_b = 6.0 * (b[2] - 2.0 * b[1] + b[0]);
            assert!((dd_a - dd_b).length() < 1e-12, "C2 join");
        }
        let d0 = bezier_eval(&s[0], 0.0).1;
        assert!((d0 - (-3.0 * p[0] + 4.0 * p[1] - p[2]) * 0.5).length() < 1e-14);
        // A quadratic is reproduced exactly (Bessel ends are exact on parabolas).
        let q: Vec<DVec2> = (0..5)
            .map(|i| DVec2::new(i as f64, (i * i) as f64))
            .collect();
        let sq = bezier_spans(&q);
        let (pm, _) = bezier_eval(&sq[2], 0.5);
        assert!((pm - DVec2::new(2.5, 6.25)).length() < 1e-13);
        let n = to_nurbs(&p);
        assert_eq!(n.knots.len(), n.ctrl.len() + 4);
    }
}
