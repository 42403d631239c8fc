//! B-spline basis functions and their derivatives (Piegl & Tiller A2.1 and A2.3) on fixed-size
//! stack arrays, so evaluation on the hot path (inversion, tessellation, quadrature) never
//! allocates. Degrees above [`MAX_DEGREE`] are rejected by the constructors.

/// The highest degree the stack-based evaluation supports.
pub const MAX_DEGREE: usize = 15;
/// `MAX_DEGREE + 1`: the number of basis functions non-zero on one knot span.
pub(crate) const MAX_ORDER: usize = MAX_DEGREE + 1;

/// One row of basis values (or one derivative order of them) on a span: entry `j` belongs to
/// control point `span - degree + j`.
pub(crate) type BasisRow = [f64; MAX_ORDER];

/// The knot span index `i` with `knots[i] <= t < knots[i + 1]` (A2.1), clamped to
/// `[degree, n]` where `n + 1` is the number of control points, so `t` at the end of the domain
/// falls in the last span and `t` outside the domain evaluates the end polynomial pieces. A NaN
/// `t` gives the first span (the evaluation then yields NaN).
#[inline]
pub(crate) fn find_span(knots: &[f64], degree: usize, n: usize, t: f64) -> usize {
    if t >= knots[n + 1] {
        return n;
    }
    if t <= knots[degree] {
        return degree;
    }
    // Binary search on the interior knots: the number of knots in (degree, n] that are <= t.
    degree + knots[degree + 1..=n].partition_point(|&k| k <= t)
}

/// The non-zero basis functions at `t` on `span` (A2.2): `n[j]` belongs to control point
/// `span - degree + j`. The value-only fast path (no derivative table).
#[inline]
pub(crate) fn basis_funs(knots: &[f64], degree: usize, span: usize, t: f64, n: &mut BasisRow) {
    let mut left = [0.0f64; MAX_ORDER];
    let mut right = [0.0f64; MAX_ORDER];
    n[0] = 1.0;
    for j in 1..=degree {
        left[j] = t - knots[span + 1 - j];
        right[j] = knots[span + j] - t;
        let mut saved = 0.0;
        for r in 0..j {
            let temp = n[r] / (right[r + 1] + left[j - r]);
            n[r] = saved + right[r + 1] * temp;
            saved = left[j - r] * temp;
        }
        n[j] = saved;
    }
}

/// Basis functions and their derivatives up to order `nd` at `t` on `span` (A2.3).
/// `ders[k][j]` is the `k`-th derivative of `N_{span - degree + j, degree}`. Rows beyond the
/// degree are zero. Requires `degree <= MAX_DEGREE`, `knots[span] < knots[span + 1]`.
pub(crate) fn ders_basis(knots: &[f64], degree: usize, span: usize, t: f64, ders: &mut [BasisRow]) {
    let p = degree;
    let nd = ders.len().saturating_sub(1);
    let mut ndu = [[0.0f64; MAX_ORDER]; MAX_ORDER];
    let mut left = [0.0f64; MAX_ORDER];
    let mut right = [0.0f64; MAX_ORDER];
    ndu[0][0] = 1.0;
    for j in 1..=p {
        left[j] = t - knots[span + 1 - j];
        right[j] = knots[span + j] - t;
        let mut saved = 0.0;
        for r in 0..j {
            ndu[j][r] = right[r + 1] + left[j - r];
            let temp = ndu[r][j - 1] / ndu[j][r];
            ndu[r][j] = saved + right[r + 1] * temp;
            saved = left[j - r] * temp;
        }
        ndu[j][j] = saved;
    }
    for row in ders.iter_mut() {
        *row = [0.0; MAX_ORDER];
    }
    for j in 0..=p {
        ders[0][j] = ndu[j][p];
    }
    let nk = nd.min(p);
    if nk == 0 {
        return;
    }
    let mut a = [[0.0f64; MAX_ORDER]; 2];
    for r in 0..=p {
        let (mut s1, mut s2) = (0usize, 1usize);
        a[0][0] = 1.0;
        for k in 1..=nk {
            let mut d = 0.0;
            let rk = r as isize - k as isize;
            let pk = (p - k) as isize;
            if r >= k {
                let rk = rk as usize;
                a[s2][0] = a[s1][0] / ndu[pk as usize + 1][rk];
                d = a[s2][0] * ndu[rk][pk as usize];
            }
            let j1: usize = if rk >= -1 { 1 } else { (-rk) as usize };
            let j2: usize = if r as isize - 1 <= pk { k - 1 } else { p - r };
            for j in j1..=j2 {
                let idx = (rk + j as isize) as usize;
                a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk as usize + 1][idx];
                d += a[s2][j] * ndu[idx][pk as usize];
            }
            if r as isize <= pk {
                a[s2][k] = -a[s1][k - 1] / ndu[pk as usize + 1][r];
                d += a[s2][k] * ndu[r][pk as usize];
            }
            ders[k][r] = d;
            std::mem::swap(&mut s1, &mut s2);
        }
    }
    let mut factor = p as f64;
    for k in 1..=nk {
        for j in 0..=p {
            ders[k][j] *= factor;
        }
        factor *= (p - k) as f64;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Cox-de Boor recursion, the textbook definition, as the independent truth.
    fn cox_de_boor(knots: &[f64], i: usize, p: usize, t: f64) -> f64 {
        if p == 0 {
            return if knots[i] <= t && t < knots[i + 1] {
                1.0
            } else {
                0.0
            };
        }
        let mut v = 0.0;
        let d1 = knots[i + p] - knots[i];
        if d1 > 0.0 {
            v += (t - knots[i]) / d1 * cox_de_boor(knots, i, p - 1, t);
        }
        let d2 = knots[i + p + 1] - knots[i + 1];
        if d2 > 0.0 {
            v += (knots[i + p + 1] - t) / d2 * cox_de_boor(knots, i + 1, p - 1, t);
        }
        v
    }

    #[test]
    fn span_search_handles_ends_and_repeated_knots() {
        let k = [0.0, 0.0, 0.0, 1.0, 2.0, 2.0, 3.0, 4.0, 4.0, 4.0];
        let (p, n) = (2, 6);
        assert_eq!(find_span(&k, p, n, 0.0), 2);
        assert_eq!(find_span(&k, p, n, 0.5), 2);
        assert_eq!(find_span(&k, p, n, 1.0), 3);
        assert_eq!(find_span(&k, p, n, 2.0), 5);
        assert_eq!(find_span(&k, p, n, 2.5), 5);
        assert_eq!(find_span(&k, p, n, 4.0), 6);
        assert_eq!(find_span(&k, p, n, 9.0), 6);
        assert_eq!(find_span(&k, p, n, -1.0), 2);
    }

    #[test]
    fn basis_values_match_cox_de_boor_and_derivatives_match_differences() {
        let k = [0.0, 0.0, 0.0, 0.0, 0.7, 1.5, 1.5, 2.2, 3.0, 3.0, 3.0, 3.0];
        let (p, n) = (3, 7);
        for s in 0..40 {
            let t = 0.013 + s as f64 * 0.074;
            let span = find_span(&k, p, n, t);
            let mut d = [[0.0; MAX_ORDER]; 3];
            ders_basis(&k, p, span, t, &mut d);
            let mut sum = 0.0;
            for j in 0..=p {
                let i = span - p + j;
                assert!((d[0][j] - cox_de_boor(&k, i, p, t)).abs() < 1e-14);
                sum += d[0][j];
                let h = 1e-6;
                let fd1 = (cox_de_boor(&k, i, p, t + h) - cox_de_boor(&k, i, p, t - h)) / (2.0 * h);
                let fd2 = (cox_de_boor(&k, i, p, t + h) - 2.0 * cox_de_boor(&k, i, p, t)
                    + cox_de_boor(&k, i, p, t - h))
                    / (h * h);
                if (t - 1.5).abs() > 2.0 * h
                    && (t - 0.7).abs() > 2.0 * h
                    && (t - 2.2).abs() > 2.0 * h
                {
                    assert!((d[1][j] - fd1).abs() < 1e-7, "d1 t={t} j={j}");
                    assert!((d[2][j] - fd2).abs() < 1e-3, "d2 t={t} j={j}");
                }
            }
            assert!((sum - 1.0).abs() < 1e-14, "partition of unity");
            let mut n = [0.0; MAX_ORDER];
            basis_funs(&k, p, span, t, &mut n);
            for j in 0..=p {
                assert!((n[j] - d[0][j]).abs() < 1e-15, "A2.2 agrees with A2.3");
            }
        }
    }
}
