//! NURBS acceptance tests (issue 2): evaluation and derivatives of curves and surfaces of
//! degrees 1..5 (rational and not) against an independent Cox-de Boor evaluation and central
//! finite differences; exact conics; knot insertion, splitting, reversal and interpolation
//! laws.

use std::f64::consts::{PI, TAU};

use glam::{DAffine3, DQuat, DVec2, DVec3};
use kernel::geom::nurbs::{InterpolateOptions, NurbsCurveG, ParamMethod};
use kernel::geom::{Circle, Ellipse, Interval, NurbsCurve, NurbsCurve2, NurbsSurface};
use kernel::math::Frame;

/// Tiny deterministic xorshift64* generator (no rand crate needed).
struct Rng(u64);
impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    /// Uniform in `[0, 1)`.
    fn f(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.f()
    }
    fn v3(&mut self, s: f64) -> DVec3 {
        DVec3::new(self.range(-s, s), self.range(-s, s), self.range(-s, s))
    }
}

/// A clamped knot vector on `[lo, hi]` for `n` control points of degree `p`, with random
/// interior knots (one of them doubled when there is room).
fn knots(rng: &mut Rng, p: usize, n: usize, lo: f64, hi: f64) -> Vec<f64> {
    let ni = n - p - 1;
    let mut inner: Vec<f64> = (0..ni)
        .map(|_| rng.range(lo + 0.05 * (hi - lo), hi - 0.05 * (hi - lo)))
        .collect();
    inner.sort_by(f64::total_cmp);
    if ni >= 2 && p >= 2 {
        inner[1] = inner[0];
    }
    let mut k = vec![lo; p + 1];
    k.extend(inner);
    k.extend(vec![hi; p + 1]);
    k
}

fn random_curve(rng: &mut Rng, p: usize, rational: bool) -> NurbsCurve {
    let n = p + 1 + 3 + (rng.next_u64() % 3) as usize;
    let k = knots(rng, p, n, -1.0, 2.5);
    let ctrl = (0..n).map(|_| rng.v3(5.0)).collect();
    let w = rational.then(|| (0..n).map(|_| rng.range(0.3, 3.0)).collect());
    NurbsCurve::new(p, k, ctrl, w).unwrap()
}

/// Independent truth: the Cox-de Boor recursion (right-continuous; the last knot closed).
fn basis(k: &[f64], i: usize, p: usize, t: f64) -> f64 {
    if p == 0 {
        let last = k[k.len() - 1];
        let inside = k[i] <= t && t < k[i + 1];
        let at_end = t == last && k[i] < k[i + 1] && k[i + 1] == last;
        return if inside || at_end { 1.0 } else { 0.0 };
    }
    let mut v = 0.0;
    if k[i + p] > k[i] {
        v += (t - k[i]) / (k[i + p] - k[i]) * basis(k, i, p - 1, t);
    }
    if k[i + p + 1] > k[i + 1] {
        v += (k[i + p + 1] - t) / (k[i + p + 1] - k[i + 1]) * basis(k, i + 1, p - 1, t);
    }
    v
}

fn cox_point(c: &NurbsCurve, t: f64) -> DVec3 {
    let (mut a, mut w) = (DVec3::ZERO, 0.0);
    for i in 0..c.ctrl.len() {
        let wi = c.weights.as_ref().map_or(1.0, |w| w[i]);
        let b = basis(&c.knots, i, c.degree, t) * wi;
        a += c.ctrl[i] * b;
        w += b;
    }
    a / w
}

/// Fourth-order central difference `(8 (f(t+h) - f(t-h)) - (f(t+2h) - f(t-2h))) / 12h`:
/// truncation error O(h^4), so `h` can be large enough that rounding stays negligible.
fn fd4<V>(f: impl Fn(f64) -> V, t: f64, h: f64) -> V
where
    V: std::ops::Sub<Output = V> + std::ops::Mul<f64, Output = V>,
{
    ((f(t + h) - f(t - h)) * 8.0 - (f(t + 2.0 * h) - f(t - 2.0 * h))) * (1.0 / (12.0 * h))
}

/// Distance from `t` to the nearest knot.
fn knot_gap(knots: &[f64], t: f64) -> f64 {
    knots
        .iter()
        .map(|k| (k - t).abs())
        .fold(f64::INFINITY, f64::min)
}

fn away_from_knots(knots: &[f64], t: f64, h: f64) -> bool {
    knots.iter().all(|k| (k - t).abs() > 4.0 * h)
}

#[test]
fn curve_point_and_derivatives_match_cox_de_boor_and_finite_differences() {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let (mut worst_p, mut worst_d1, mut worst_d2, mut worst_d3) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for p in 1..=5 {
        for rational in [false, true] {
            for _ in 0..4 {
                let c = random_curve(&mut rng, p, rational);
                let dom = c.domain();
                let h = 1e-4 * dom.len();
                for _ in 0..60 {
                    let t = rng.range(dom.lo + 5.0 * h, dom.hi - 5.0 * h);
                    let [x, d1, d2] = c.derivs2(t);
                    worst_p = worst_p.max((x - cox_point(&c, t)).length());
                    assert!((c.point(t) - x).length() < 1e-12);
                    // The step stays well inside the knot span (derivatives jump at knots and
                    // rational pieces can bend sharply in short spans).
                    let h = h.min(0.05 * knot_gap(&c.knots, t));
                    if h < 1e-7 * dom.len() {
                        continue;
                    }
                    let fd1 = fd4(|s| c.point(s), t, h);
                    let fd2 = fd4(|s| c.derivs2(s)[1], t, h);
                    let all = c.derivs(t, 3);
                    let fd3 = fd4(|s| c.derivs(s, 2)[2], t, h);
                    let rel = |a: DVec3, b: DVec3| (a - b).length() / (1.0 + b.length());
                    worst_d1 = worst_d1.max(rel(d1, fd1));
                    worst_d2 = worst_d2.max(rel(d2, fd2));
                    worst_d3 = worst_d3.max(rel(all[3], fd3));
                    assert!((all[1] - d1).length() <= 1e-10 * (1.0 + d1.length()));
                    assert!((all[2] - d2).length() <= 1e-10 * (1.0 + d2.length()));
                }
            }
        }
    }
    println!(
        "curve: point {worst_p:e}, d1 {worst_d1:e}, d2 {worst_d2:e}, d3 {worst_d3:e} (relative)"
    );
    assert!(worst_p < 1e-12, "point vs Cox-de Boor {worst_p:e}");
    assert!(worst_d1 < 1e-6, "d1 vs FD {worst_d1:e}");
    assert!(worst_d2 < 1e-6, "d2 vs FD {worst_d2:e}");
    assert!(worst_d3 < 1e-5, "d3 vs FD {worst_d3:e}");
}

#[test]
fn curve_2d_derivatives_match_finite_differences() {
    let mut rng = Rng(77);
    for p in 1..=5 {
        let c3 = random_curve(&mut rng, p, true);
        let c = NurbsCurve2::new(
            p,
            c3.knots.clone(),
            c3.ctrl.iter().map(|q| q.truncate()).collect(),
            c3.weights.clone(),
        )
        .unwrap();
        let dom = c.domain();
        let h = 1e-4 * dom.len();
        for _ in 0..50 {
            let t = rng.range(dom.lo + 5.0 * h, dom.hi - 5.0 * h);
            // The 2D curve is the xy projection of the 3D one (projection is affine).
            let [x, d1, d2] = c.derivs2(t);
            let [y, e1, e2] = c3.derivs2(t);
            assert!((x - y.truncate()).length() < 1e-12);
            assert!((d1 - e1.truncate()).length() < 1e-9 * (1.0 + e1.length()));
            assert!((d2 - e2.truncate()).length() < 1e-9 * (1.0 + e2.length()));
            if away_from_knots(&c.knots, t, h) {
                let fd1 = fd4(|s| c.point(s), t, h);
                assert!((d1 - fd1).length() < 1e-7 * (1.0 + d1.length()));
            }
        }
    }
}

fn random_surface(rng: &mut Rng, pu: usize, pv: usize, rational: bool) -> NurbsSurface {
    let nu = pu + 2 + (rng.next_u64() % 3) as usize;
    let nv = pv + 2 + (rng.next_u64() % 3) as usize;
    let ku = knots(rng, pu, nu, 0.0, 1.0);
    let kv = knots(rng, pv, nv, -2.0, 3.0);
    let mut ctrl = Vec::new();
    for i in 0..nu {
        for j in 0..nv {
            ctrl.push(DVec3::new(i as f64 * 2.0, j as f64 * 1.5, 0.0) + rng.v3(1.0));
        }
    }
    let w = rational.then(|| (0..nu * nv).map(|_| rng.range(0.4, 2.5)).collect());
    NurbsSurface::new(pu, pv, ku, kv, nu, nv, ctrl, w).unwrap()
}

fn cox_surface(s: &NurbsSurface, u: f64, v: f64) -> DVec3 {
    let (mut a, mut w) = (DVec3::ZERO, 0.0);
    for i in 0..s.nu {
        let bu = basis(&s.knots_u, i, s.degree_u, u);
        if bu == 0.0 {
            continue;
        }
        for j in 0..s.nv {
            let wij = s.weights.as_ref().map_or(1.0, |w| w[i * s.nv + j]);
            let b = bu * basis(&s.knots_v, j, s.degree_v, v) * wij;
            a += s.ctrl[i * s.nv + j] * b;
            w += b;
        }
    }
    a / w
}

#[test]
fn surface_point_and_derivatives_match_cox_de_boor_and_finite_differences() {
    let mut rng = Rng(12345);
    let (mut wp, mut w1, mut w2) = (0.0f64, 0.0f64, 0.0f64);
    for pu in 1..=5 {
        for pv in [1, 2, 3, 4, 5] {
            for rational in [false, true] {
                let s = random_surface(&mut rng, pu, pv, rational);
                let (ur, vr) = (s.domain_u(), s.domain_v());
                let (hu, hv) = (1e-4 * ur.len(), 1e-4 * vr.len());
                for _ in 0..25 {
                    let u = rng.range(ur.lo + 5.0 * hu, ur.hi - 5.0 * hu);
                    let v = rng.range(vr.lo + 5.0 * hv, vr.hi - 5.0 * hv);
                    let d = s.derivs(u, v);
                    wp = wp.max((d[0] - cox_surface(&s, u, v)).length());
                    assert!((s.point(u, v) - d[0]).length() < 1e-12);
                    let hu = hu.min(0.05 * knot_gap(&s.knots_u, u));
                    let hv = hv.min(0.05 * knot_gap(&s.knots_v, v));
                    if hu < 1e-7 * ur.len() || hv < 1e-7 * vr.len() {
                        continue;
                    }
                    let rel = |a: DVec3, b: DVec3| (a - b).length() / (1.0 + b.length());
                    let du = fd4(|x| s.point(x, v), u, hu);
                    let dv = fd4(|y| s.point(u, y), v, hv);
                    let duu = fd4(|x| s.derivs(x, v)[1], u, hu);
                    let duv = fd4(|y| s.derivs(u, y)[1], v, hv);
                    let dvu = fd4(|x| s.derivs(x, v)[2], u, hu);
                    let dvv = fd4(|y| s.derivs(u, y)[2], v, hv);
                    w1 = w1.max(rel(d[1], du)).max(rel(d[2], dv));
                    w2 = w2
                        .max(rel(d[3], duu))
                        .max(rel(d[4], duv))
                        .max(rel(d[4], dvu))
                        .max(rel(d[5], dvv));
                }
            }
        }
    }
    println!("surface: point {wp:e}, first {w1:e}, second {w2:e} (relative)");
    assert!(wp < 1e-12, "point vs Cox-de Boor {wp:e}");
    assert!(w1 < 1e-7, "first derivatives vs FD {w1:e}");
    assert!(w2 < 1e-7, "second derivatives vs FD {w2:e}");
}

fn tilted_frame(origin: DVec3) -> Frame {
    let q = DQuat::from_euler(glam::EulerRot::XYZ, 0.3, -0.7, 1.1);
    Frame {
        origin,
        x: q * DVec3::X,
        y: q * DVec3::Y,
        z: q * DVec3::Z,
    }
}

#[test]
fn circles_and_ellipses_are_exact_rational_quadratics() {
    let frame = tilted_frame(DVec3::new(1.0, -2.0, 0.5));
    let circle = Circle { frame, radius: 2.5 };
    let ellipse = Ellipse {
        frame,
        major: 3.0,
        minor: 1.25,
    };
    let mut worst_c = 0.0f64;
    let mut worst_e = 0.0f64;
    for (lo, hi) in [
        (0.0, TAU),
        (0.3, 0.3 + TAU),
        (-1.0, -1.0 + 200f64.to_radians()),
        (0.5, 0.5 + 1.5 * PI),
        (2.0, 2.0 + 350f64.to_radians()),
        (0.1, 0.8),
        (0.0, PI),
    ] {
        let range = Interval::new(lo, hi);
        let nc = NurbsCurve::from_circle_arc(&circle, range).unwrap();
        let ne = NurbsCurve::from_ellipse_arc(&ellipse, range).unwrap();
        assert_eq!(nc.domain(), range);
        // Arc ends and sub-arc joints sit at the angles (the documented parameter caveat).
        for t in [lo, hi] {
            assert!((nc.point(t) - circle.point(t)).length() < 1e-12);
            assert!((ne.point(t) - ellipse.point(t)).length() < 1e-12);
        }
        for k in nc.knots.iter() {
            assert!((nc.point(*k) - circle.point(*k)).length() < 1e-12);
        }
        for i in 0..=1000 {
            let t = range.lerp(i as f64 / 1000.0);
            let l = frame.to_local(nc.point(t));
            worst_c = worst_c
                .max((l.x.hypot(l.y) - circle.radius).abs())
                .max(l.z.abs());
            let [_, d1, _] = nc.derivs2(t);
            // The tangent is perpendicular to the radius.
            assert!(d1.dot(nc.point(t) - frame.origin).abs() < 1e-10 * d1.length());
            let m = frame.to_local(ne.point(t));
            let implicit = (m.x / ellipse.major).powi(2) + (m.y / ellipse.minor).powi(2) - 1.0;
            worst_e = worst_e.max(implicit.abs()).max(m.z.abs());
        }
        // The arc covers the whole range: its angles increase monotonically from lo to hi.
        let mut prev = lo;
        for i in 1..=400 {
            let l = frame.to_local(nc.point(range.lerp(i as f64 / 400.0)));
            let mut a = l.y.atan2(l.x);
            a += ((prev - a) / TAU).round() * TAU;
            assert!(a > prev - 1e-12, "angle decreased at {i}");
            prev = a;
        }
        assert!((prev - hi).abs() < 1e-9);
    }
    println!("circle radial error {worst_c:e}; ellipse implicit error {worst_e:e}");
    assert!(worst_c < 1e-12, "circle {worst_c:e}");
    assert!(worst_e < 1e-12, "ellipse {worst_e:e}");
    assert!(NurbsCurve::from_circle_arc(&circle, Interval::new(0.0, 7.0)).is_err());
    assert!(NurbsCurve::from_circle_arc(&circle, Interval::new(1.0, 1.0)).is_err());
    assert!(
        NurbsCurve::from_circle_arc(&Circle { frame, radius: 0.0 }, Interval::new(0.0, 1.0))
            .is_err()
    );
}

#[test]
fn knot_insertion_and_splitting_leave_curves_unchanged() {
    let mut rng = Rng(4242);
    let mut worst = 0.0f64;
    for p in 1..=5 {
        for rational in [false, true] {
            let c = random_curve(&mut rng, p, rational);
            let dom = c.domain();
            for _ in 0..5 {
                let t = rng.range(dom.lo + 0.01, dom.hi - 0.01);
                let times = 1 + (rng.next_u64() % p as u64) as usize;
                let ci = c.insert_knot(t, times).unwrap();
                ci.validate().unwrap();
                assert_eq!(
                    ci.ctrl.len(),
                    c.ctrl.len() + times.min(p - c.multiplicity(t))
                );
                let (a, b) = c.split(t).unwrap();
                assert_eq!(a.domain(), Interval::new(dom.lo, t));
                assert_eq!(b.domain(), Interval::new(t, dom.hi));
                for i in 0..=200 {
                    let s = dom.lerp(i as f64 / 200.0);
                    let x = c.point(s);
                    worst = worst.max((ci.point(s) - x).length());
                    let part = if s <= t { &a } else { &b };
                    worst = worst.max((part.point(s) - x).length());
                }
                // The bounding box of a sub-range holds every point of it.
                let r = Interval::new(t - 0.3 * (t - dom.lo), t);
                let bb = c.bbox(r).inflated(1e-12);
                for i in 0..=50 {
                    assert!(bb.contains(c.point(r.lerp(i as f64 / 50.0))));
                }
            }
        }
    }
    println!("insertion/split worst deviation {worst:e}");
    assert!(worst < 1e-12, "{worst:e}");
    let c = random_curve(&mut rng, 3, true);
    assert!(c.split(c.domain().lo).is_err());
    assert!(c.insert_knot(c.domain().hi + 1.0, 1).is_err());
}

#[test]
fn surface_knot_insertion_and_splitting_leave_surfaces_unchanged() {
    let mut rng = Rng(999);
    let mut worst = 0.0f64;
    for (pu, pv) in [(1, 2), (2, 3), (3, 3), (5, 4)] {
        let s = random_surface(&mut rng, pu, pv, true);
        let (ur, vr) = (s.domain_u(), s.domain_v());
        let (tu, tv) = (ur.lerp(0.37), vr.lerp(0.61));
        let a = s
            .insert_knot_u(tu, 2)
            .unwrap()
            .insert_knot_v(tv, 1)
            .unwrap();
        a.validate().unwrap();
        let (l, r) = s.split_u(tu).unwrap();
        let (b, t) = s.split_v(tv).unwrap();
        for i in 0..=30 {
            for j in 0..=30 {
                let (u, v) = (ur.lerp(i as f64 / 30.0), vr.lerp(j as f64 / 30.0));
                let x = s.point(u, v);
                worst = worst.max((a.point(u, v) - x).length());
                worst = worst.max(((if u <= tu { &l } else { &r }).point(u, v) - x).length());
                worst = worst.max(((if v <= tv { &b } else { &t }).point(u, v) - x).length());
                assert!(s.bbox().contains(x));
            }
        }
    }
    println!("surface insertion/split worst deviation {worst:e}");
    assert!(worst < 1e-12, "{worst:e}");
}

#[test]
fn reversal_maps_t_to_lo_plus_hi_minus_t() {
    let mut rng = Rng(31337);
    for p in 1..=5 {
        let c = random_curve(&mut rng, p, p % 2 == 0);
        let r = c.reversed();
        let d = c.domain();
        assert_eq!(r.domain(), d);
        for i in 0..=100 {
            let t = d.lerp(i as f64 / 100.0);
            let [x, d1, d2] = c.derivs2(t);
            let [y, e1, e2] = r.derivs2(d.lo + d.hi - t);
            assert!((x - y).length() < 1e-12);
            if away_from_knots(&c.knots, t, 1e-9) {
                assert!((d1 + e1).length() < 1e-9 * (1.0 + d1.length()));
                assert!((d2 - e2).length() < 1e-8 * (1.0 + d2.length()));
            }
        }
        let rr = r.reversed();
        assert_eq!(rr.ctrl, c.ctrl);
        assert!(rr
            .knots
            .iter()
            .zip(&c.knots)
            .all(|(a, b)| (a - b).abs() < 1e-14));
    }
}

#[test]
fn transforms_map_points() {
    let mut rng = Rng(5);
    let c = random_curve(&mut rng, 3, true);
    let s = random_surface(&mut rng, 2, 3, true);
    let t = DAffine3::from_scale_rotation_translation(
        DVec3::new(1.0, -1.0, 2.0),
        DQuat::from_rotation_y(0.4),
        DVec3::new(3.0, 1.0, -2.0),
    );
    let (ct, st) = (c.transformed(&t), s.transformed(&t));
    for i in 0..=20 {
        let x = c.domain().lerp(i as f64 / 20.0);
        assert!((ct.point(x) - t.transform_point3(c.point(x))).length() < 1e-12);
        let (u, v) = (s.domain_u().lerp(i as f64 / 20.0), s.domain_v().lerp(0.3));
        assert!((st.point(u, v) - t.transform_point3(s.point(u, v))).length() < 1e-12);
    }
    let c2 = NurbsCurve2::new(
        2,
        vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0],
        vec![DVec2::ZERO, DVec2::X, DVec2::ONE],
        Some(vec![1.0, 0.5, 1.0]),
    )
    .unwrap();
    let moved = c2.translated(DVec2::new(TAU, 0.0));
    assert!((moved.point(0.4) - c2.point(0.4) - DVec2::new(TAU, 0.0)).length() < 1e-15);
}

fn check_interpolation<P>(
    points: &[P],
    opts: &InterpolateOptions<P>,
    dist: impl Fn(P, P) -> f64,
) -> f64
where
    P: kernel::geom::nurbs::CtrlPoint,
{
    let c = NurbsCurveG::interpolate(points, opts).unwrap();
    let ub = NurbsCurveG::interpolation_parameters(points, opts.params).unwrap();
    assert_eq!(c.degree, opts.degree);
    let mut worst = 0.0f64;
    for (q, &t) in points.iter().zip(&ub) {
        worst = worst.max(dist(c.point(t), *q));
    }
    let d = c.domain();
    if let Some(t0) = opts.start_tangent {
        worst = worst.max(dist(c.derivs2(d.lo)[1], t0));
    }
    if let Some(t1) = opts.end_tangent {
        worst = worst.max(dist(c.derivs2(d.hi)[1], t1));
    }
    worst
}

#[test]
fn interpolation_passes_through_its_points() {
    let mut rng = Rng(2024);
    let mut worst = 0.0f64;
    for p in 1..=5 {
        for params in [ParamMethod::ChordLength, ParamMethod::Centripetal] {
            for tangents in [false, true] {
                if tangents && p < 2 {
                    continue;
                }
                let n = p + 1 + (rng.next_u64() % 6) as usize;
                // A wavy sequence of points with uneven spacing.
                let mut x = 0.0;
                let pts3: Vec<DVec3> = (0..n)
                    .map(|_| {
                        x += rng.range(0.2, 3.0);
                        DVec3::new(x, rng.range(-2.0, 2.0), rng.range(-1.0, 1.0))
                    })
                    .collect();
                let t0 = DVec3::new(1.0, 0.5, 0.0).normalize();
                let t1 = DVec3::new(0.6, -0.8, 0.0);
                let o3 = InterpolateOptions {
                    degree: p,
                    params,
                    start_tangent: tangents.then_some(t0),
                    end_tangent: tangents.then_some(t1),
                };
                worst = worst.max(check_interpolation(&pts3, &o3, |a, b| a.distance(b)));
                let pts2: Vec<DVec2> = pts3.iter().map(|q| q.truncate()).collect();
                let o2 = InterpolateOptions {
                    degree: p,
                    params,
                    start_tangent: tangents.then_some(t0.truncate()),
                    end_tangent: None,
                };
                worst = worst.max(check_interpolation(&pts2, &o2, |a, b| a.distance(b)));
                let o2e = InterpolateOptions {
                    start_tangent: None,
                    end_tangent: tangents.then_some(t1.truncate()),
                    ..o2
                };
                worst = worst.max(check_interpolation(&pts2, &o2e, |a, b| a.distance(b)));
            }
        }
    }
    println!("interpolation worst residual {worst:e}");
    assert!(worst < 1e-12, "{worst:e}");
    // Errors, not panics, on bad input.
    let two = [DVec3::ZERO, DVec3::X];
    assert!(NurbsCurve::interpolate(&two, &InterpolateOptions::default()).is_err());
    assert!(NurbsCurve::interpolate(
        &[DVec3::ZERO, DVec3::ZERO, DVec3::X, DVec3::Y],
        &InterpolateOptions::default()
    )
    .is_err());
    assert!(NurbsCurve::interpolate(
        &[DVec3::ZERO, DVec3::NAN, DVec3::X, DVec3::Y],
        &InterpolateOptions::default()
    )
    .is_err());
    let line = NurbsCurve::interpolate(
        &two,
        &InterpolateOptions {
            degree: 1,
            ..Default::default()
        },
    )
    .unwrap();
    assert!((line.point(0.5) - DVec3::new(0.5, 0.0, 0.0)).length() < 1e-15);
}
