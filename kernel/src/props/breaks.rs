//! Where to cut integration intervals so that Gauss-Legendre converges fast.
//!
//! Gauss-Legendre with `n` points is exact for polynomials of degree `2n - 1` and converges
//! geometrically for analytic integrands whose variation over the piece is small. Our integrands
//! are polynomials in the position and the normal of the surface, so along a parameter they are
//! low-degree polynomials (planes; cylinder and cone `v`), trigonometric polynomials (periodic
//! and angular directions: cut into pieces of at most [`ANGLE_STEP`]) or piecewise rational
//! (NURBS: cut at the knots, where the integrand is only finitely smooth).

use std::f64::consts::FRAC_PI_4;

use glam::DVec2;

use crate::geom::{Curve, Curve2, Interval, Surface};

/// The longest angular piece (rad). Over `pi/4` a trigonometric polynomial of degree 6 (the
/// third moments on a sphere) is integrated to ~1e-16 relative by a 12-point rule.
pub const ANGLE_STEP: f64 = FRAC_PI_4;

/// The most cuts of one interval by a uniform step; beyond it (a parameter range of many
/// thousand turns, which no valid face has) the interval is left whole.
pub const MAX_CUTS: usize = 100_000;

/// Break points of an integrand along one parameter.
#[derive(Clone, Debug, PartialEq)]
pub enum Breaks {
    /// A polynomial of low degree: no cut needed.
    None,
    /// Analytic with this characteristic step: cut at multiples of `step`.
    Uniform(f64),
    /// Piecewise: cut at these sorted distinct values (NURBS knots).
    Knots(Vec<f64>),
}

impl Breaks {
    /// The cut points strictly inside `(a, b)` (`a < b`), sorted, with each resulting piece
    /// further split into `refine` equal parts.
    pub fn cuts(&self, a: f64, b: f64, refine: usize) -> Vec<f64> {
        if !(a.is_finite() && b.is_finite() && b > a) {
            return Vec::new(); // nothing to cut (and no endless loop on NaN)
        }
        let eps = 1e-13 * (b - a).abs().max(a.abs()).max(b.abs()).max(1.0);
        let mut pts = vec![a];
        match self {
            Breaks::None => {}
            Breaks::Uniform(step) if !(*step > 0.0) || (b - a) / step > MAX_CUTS as f64 => {}
            Breaks::Uniform(step) => {
                let k0 = (a / step).floor() as i64 + 1;
                let mut k = k0;
                loop {
                    let x = k as f64 * step;
                    if x >= b - eps {
                        break;
                    }
                    if x > a + eps {
                        pts.push(x);
                    }
                    k += 1;
                }
            }
            Breaks::Knots(ks) => {
                pts.extend(ks.iter().copied().filter(|&x| x > a + eps && x < b - eps))
            }
        }
        pts.push(b);
        if refine <= 1 {
            return pts[1..pts.len() - 1].to_vec();
        }
        let mut out = Vec::with_capacity(pts.len() * refine);
        for w in pts.windows(2) {
            for j in 0..refine {
                let x = w[0] + (w[1] - w[0]) * j as f64 / refine as f64;
                if j > 0 || w[0] != a {
                    out.push(x);
                }
            }
        }
        out
    }

    /// A length below which a piece needs no further cut (infinite for `None`).
    pub fn step(&self) -> f64 {
        match self {
            Breaks::None => f64::INFINITY,
            Breaks::Uniform(s) => *s,
            Breaks::Knots(ks) => ks
                .windows(2)
                .map(|w| w[1] - w[0])
                .filter(|d| *d > 0.0)
                .fold(f64::INFINITY, f64::min),
        }
    }
}

/// Calls `f(p, q)` for every piece of [`pieces`]`(breaks, a, b, refine)` (in some order, each
/// oriented from `a` towards `b`), without allocating
/// in the common cases (no breaks, or uniform breaks without refinement): the inner integrals
/// run this once per boundary node.
pub fn for_each_piece(breaks: &Breaks, a: f64, b: f64, refine: usize, mut f: impl FnMut(f64, f64)) {
    if a == b {
        return;
    }
    let (lo, hi) = if a < b { (a, b) } else { (b, a) };
    let mut emit = |p: f64, q: f64| if a < b { f(p, q) } else { f(q, p) };
    match breaks {
        Breaks::None if refine <= 1 => emit(lo, hi),
        Breaks::Uniform(step)
            if refine <= 1
                && lo.is_finite()
                && hi.is_finite()
                && *step > 0.0
                && (hi - lo) / step <= MAX_CUTS as f64 =>
        {
            // The same cut points as `Breaks::cuts`.
            let eps = 1e-13 * (hi - lo).max(lo.abs()).max(hi.abs()).max(1.0);
            let mut prev = lo;
            let mut k = (lo / step).floor() as i64 + 1;
            loop {
                let x = k as f64 * step;
                if x >= hi - eps {
                    break;
                }
                if x > lo + eps {
                    emit(prev, x);
                    prev = x;
                }
                k += 1;
            }
            emit(prev, hi);
        }
        _ => {
            for (p, q) in pieces(breaks, a, b, refine) {
                f(p, q);
            }
        }
    }
}

/// The pieces `[a = x0, x1, ..., xk = b]` of `[a, b]` (any order of `a`, `b`) cut by `breaks`.
pub fn pieces(breaks: &Breaks, a: f64, b: f64, refine: usize) -> Vec<(f64, f64)> {
    if a == b {
        return Vec::new();
    }
    let (lo, hi) = if a < b { (a, b) } else { (b, a) };
    let mut pts = vec![lo];
    pts.extend(breaks.cuts(lo, hi, refine));
    pts.push(hi);
    let mut out: Vec<(f64, f64)> = pts.windows(2).map(|w| (w[0], w[1])).collect();
    if a > b {
        out.reverse();
        for p in &mut out {
            *p = (p.1, p.0);
        }
    }
    out
}

fn distinct(ks: &[f64]) -> Vec<f64> {
    let mut v: Vec<f64> = ks.to_vec();
    v.dedup();
    v
}

/// Break points of a 3D curve along its parameter.
pub fn curve_breaks(c: &Curve) -> Breaks {
    match c {
        Curve::Line(_) => Breaks::None,
        Curve::Circle(_) | Curve::Ellipse(_) => Breaks::Uniform(ANGLE_STEP),
        Curve::Nurbs(n) => Breaks::Knots(distinct(&n.knots)),
    }
}

/// Break points of a surface along `u` and along `v`.
pub fn surface_breaks(s: &Surface) -> (Breaks, Breaks) {
    let a = || Breaks::Uniform(ANGLE_STEP);
    match s {
        Surface::Plane(_) => (Breaks::None, Breaks::None),
        Surface::Cylinder(_) | Surface::Cone(_) => (a(), Breaks::None),
        Surface::Sphere(_) | Surface::Torus(_) => (a(), a()),
        Surface::Nurbs(n) => (
            Breaks::Knots(distinct(&n.knots_u)),
            Breaks::Knots(distinct(&n.knots_v)),
        ),
        Surface::Revolution(r) => (a(), curve_breaks(&r.curve)),
        Surface::Extrusion(e) => (curve_breaks(&e.curve), Breaks::None),
    }
}

/// The pieces of a pcurve's parameter range `range` (traversed upwards) such that on each the
/// integrand along the pcurve is smooth and slowly varying: a line is cut where it crosses the
/// surface's break lines; a conic at multiples of [`ANGLE_STEP`] of its own angle; a NURBS
/// pcurve at its knots; curved pieces are further split so that their `(u, v)` extent stays
/// below the surface's steps. Every piece is then split into `refine` parts.
pub fn pcurve_pieces(
    pc: &Curve2,
    range: Interval,
    ub: &Breaks,
    vb: &Breaks,
    refine: usize,
) -> Vec<(f64, f64)> {
    let (a, b) = (range.lo, range.hi);
    if !(b > a) {
        return Vec::new();
    }
    match pc {
        Curve2::Line { origin, dir } => {
            let mut ts = vec![a, b];
            let mut add = |br: &Breaks, o: f64, d: f64| {
                if d == 0.0 {
                    return;
                }
                let (x0, x1) = (o + d * a, o + d * b);
                let (lo, hi) = if x0 < x1 { (x0, x1) } else { (x1, x0) };
                for x in br.cuts(lo, hi, 1) {
                    ts.push((x - o) / d);
                }
            };
            add(ub, origin.x, dir.x);
            add(vb, origin.y, dir.y);
            split_sorted(ts, refine)
        }
        _ => {
            let own = match pc {
                Curve2::Nurbs(n) => Breaks::Knots(distinct(&n.knots)),
                _ => Breaks::Uniform(ANGLE_STEP),
            };
            let (us, vs) = (ub.step(), vb.step());
            let mut out = Vec::new();
            for (p, q) in pieces(&own, a, b, 1) {
                // The uv extent from a few samples (the piece is short, so this is close).
                let pts: Vec<DVec2> = (0..=4)
                    .map(|k| pc.point(p + (q - p) * k as f64 / 4.0))
                    .collect();
                let ext = |f: fn(DVec2) -> f64| {
                    let (lo, hi) = pts
                        .iter()
                        .map(|&x| f(x))
                        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| {
                            (l.min(x), h.max(x))
                        });
                    hi - lo
                };
                let m = ((ext(|x| x.x) / us)
                    .ceil()
                    .max((ext(|x| x.y) / vs).ceil())
                    .max(1.0) as usize)
                    .min(1024)
                    * refine;
                for j in 0..m {
                    out.push((
                        p + (q - p) * j as f64 / m as f64,
                        p + (q - p) * (j + 1) as f64 / m as f64,
                    ));
                }
            }
            out
        }
    }
}

fn split_sorted(mut ts: Vec<f64>, refine: usize) -> Vec<(f64, f64)> {
    ts.sort_by(f64::total_cmp);
    ts.dedup_by(|x, y| (*x - *y).abs() <= 1e-14 * x.abs().max(1.0));
    let mut out = Vec::with_capacity(ts.len() * refine);
    for w in ts.windows(2) {
        for j in 0..refine {
            let r = refine as f64;
            out.push((
                w[0] + (w[1] - w[0]) * j as f64 / r,
                w[0] + (w[1] - w[0]) * (j + 1) as f64 / r,
            ));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn uniform_cuts_fall_on_multiples_of_the_step() {
        let b = Breaks::Uniform(FRAC_PI_4);
        let c = b.cuts(0.0, 2.0 * PI, 1);
        assert_eq!(c.len(), 7);
        for (k, x) in c.iter().enumerate() {
            assert!((x - (k + 1) as f64 * FRAC_PI_4).abs() < 1e-15);
        }
        assert_eq!(b.cuts(0.1, 0.2, 1), Vec::<f64>::new());
        assert_eq!(b.cuts(0.0, 1.0, 2).len(), 3); // pi/4 cut, then each half split
    }

    #[test]
    fn pieces_cover_the_interval_in_the_given_direction() {
        let b = Breaks::Knots(vec![0.0, 0.5, 1.0]);
        let p = pieces(&b, 1.0, 0.0, 1);
        assert_eq!(p, vec![(1.0, 0.5), (0.5, 0.0)]);
        assert!(pieces(&Breaks::None, 2.0, 2.0, 3).is_empty());
        // Non-finite ends give no cuts rather than an endless loop.
        assert!(Breaks::Uniform(FRAC_PI_4).cuts(f64::NAN, 1.0, 1).is_empty());
        assert!(Breaks::Uniform(FRAC_PI_4)
            .cuts(0.0, f64::INFINITY, 1)
            .is_empty());
    }

    #[test]
    fn for_each_piece_agrees_with_pieces() {
        let cases = [
            (Breaks::None, 0.3, -2.0, 1),
            (Breaks::Uniform(FRAC_PI_4), 0.0, 2.0 * PI, 1),
            (Breaks::Uniform(FRAC_PI_4), 5.0, -1.0, 1),
            (Breaks::Uniform(FRAC_PI_4), 0.1, 3.0, 2),
            (Breaks::Knots(vec![0.0, 0.25, 1.0]), 0.0, 1.0, 1),
        ];
        for (b, lo, hi, r) in cases {
            let mut got = Vec::new();
            for_each_piece(&b, lo, hi, r, |p, q| got.push((p, q)));
            // Same pieces with the same orientation; the order may differ for a reversed
            // interval (it does not matter for a sum).
            let mut want = pieces(&b, lo, hi, r);
            got.sort_by(|x, y| x.0.total_cmp(&y.0));
            want.sort_by(|x, y| x.0.total_cmp(&y.0));
            assert_eq!(got, want, "{b:?} {lo} {hi} {r}");
        }
    }

    #[test]
    fn line_pcurve_is_cut_where_it_crosses_break_lines() {
        // A diagonal line in uv from (0, 0) to (pi, pi/2) with u and v both angular.
        let pc = Curve2::line(DVec2::ZERO, DVec2::new(PI, PI / 2.0));
        let a = Breaks::Uniform(FRAC_PI_4);
        let p = pcurve_pieces(&pc, Interval::new(0.0, 1.0), &a, &a, 1);
        // u crosses pi/4, pi/2, 3pi/4 at t = 1/4, 1/2, 3/4; v crosses pi/4 at t = 1/2.
        assert_eq!(p.len(), 4);
        assert!((p[0].1 - 0.25).abs() < 1e-15 && (p[3].0 - 0.75).abs() < 1e-15);
    }
}
