//! NURBS surfaces: validation, rational derivatives to second order (A4.4) without heap
//! allocation, knot insertion and splitting in `u` and `v` (A5.3 as row-wise A5.1), closest
//! point (grid seeded per knot span, Newton from `project`), bounding box and transform.

use glam::{DAffine3, DVec2, DVec3, DVec4};

use super::basis::{basis_funs, ders_basis, find_span, BasisRow, MAX_DEGREE, MAX_ORDER};
use super::curve::{insert_knot_h, validate_knots, validate_weights};
use super::NurbsSurface;
use crate::error::{KernelError, Result};
use crate::geom::{project, Aabb, Interval};

/// Grid samples per knot span and direction for closest-point seeding.
fn seeds_per_span(degree: usize) -> usize {
    degree + 2
}
/// Cap on grid samples per direction, so a surface with many spans stays affordable; the
/// Newton polish then covers the gaps.
const MAX_SEEDS_PER_DIR: usize = 96;

impl NurbsSurface {
    /// A validated surface; `ctrl[i * nv + j]` with `i` along `u`, `nu * nv` points.
    ///
    /// # Errors
    /// [`KernelError::InvalidParameter`] on a bad degree, knot vector, control point count,
    /// non-finite control point or a weight that is not finite and positive.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        degree_u: usize,
        degree_v: usize,
        knots_u: Vec<f64>,
        knots_v: Vec<f64>,
        nu: usize,
        nv: usize,
        ctrl: Vec<DVec3>,
        weights: Option<Vec<f64>>,
    ) -> Result<NurbsSurface> {
        let s = NurbsSurface {
            degree_u,
            degree_v,
            knots_u,
            knots_v,
            nu,
            nv,
            ctrl,
            weights,
        };
        s.validate()?;
        Ok(s)
    }

    /// The checks of [`NurbsSurface::new`] on an existing value.
    ///
    /// # Errors
    /// As [`NurbsSurface::new`].
    pub fn validate(&self) -> Result<()> {
        if self.ctrl.len() != self.nu * self.nv {
            return Err(KernelError::InvalidParameter {
                what: "NURBS surface control points",
                value: format!(
                    "{} points for a {} x {} net",
                    self.ctrl.len(),
                    self.nu,
                    self.nv
                ),
            });
        }
        validate_knots(
            "NURBS surface u knots",
            self.degree_u,
            &self.knots_u,
            self.nu,
        )?;
        validate_knots(
            "NURBS surface v knots",
            self.degree_v,
            &self.knots_v,
            self.nv,
        )?;
        validate_weights(
            "NURBS surface weights",
            self.weights.as_deref(),
            self.ctrl.len(),
        )?;
        if let Some(p) = self.ctrl.iter().find(|p| !p.is_finite()) {
            return Err(KernelError::InvalidParameter {
                what: "NURBS surface control point",
                value: format!("{p:?}"),
            });
        }
        Ok(())
    }

    /// The `u` parameter domain.
    pub fn domain_u(&self) -> Interval {
        Interval::new(
            self.knots_u[self.degree_u],
            self.knots_u[self.knots_u.len() - self.degree_u - 1],
        )
    }
    /// The `v` parameter domain.
    pub fn domain_v(&self) -> Interval {
        Interval::new(
            self.knots_v[self.degree_v],
            self.knots_v[self.knots_v.len() - self.degree_v - 1],
        )
    }

    #[inline]
    fn evaluable(&self) -> bool {
        (1..=MAX_DEGREE).contains(&self.degree_u)
            && (1..=MAX_DEGREE).contains(&self.degree_v)
            && self.nu > self.degree_u
            && self.nv > self.degree_v
            && self.ctrl.len() == self.nu * self.nv
            && self.knots_u.len() == self.nu + self.degree_u + 1
            && self.knots_v.len() == self.nv + self.degree_v + 1
            && self
                .weights
                .as_ref()
                .is_none_or(|w| w.len() == self.ctrl.len())
    }

    #[inline]
    fn hom(&self, idx: usize) -> DVec4 {
        let w = self.weights.as_ref().map_or(1.0, |w| w[idx]);
        (self.ctrl[idx] * w).extend(w)
    }

    /// Homogeneous derivatives `A_kl` (with the weight in `w`) for `k + l <= order`, `order
    /// <= 2`, in the order `[00, 10, 01, 20, 11, 02]`.
    #[inline]
    fn hom_derivs(&self, u: f64, v: f64, order: usize) -> [DVec4; 6] {
        let (pu, pv) = (self.degree_u, self.degree_v);
        let su = find_span(&self.knots_u, pu, self.nu - 1, u);
        let sv = find_span(&self.knots_v, pv, self.nv - 1, v);
        let mut nu_d: [BasisRow; 3] = [[0.0; MAX_ORDER]; 3];
        let mut nv_d: [BasisRow; 3] = [[0.0; MAX_ORDER]; 3];
        ders_basis(&self.knots_u, pu, su, u, &mut nu_d[..=order]);
        ders_basis(&self.knots_v, pv, sv, v, &mut nv_d[..=order]);
        // temp[l][i] = sum_j Nv^(l)_j Pw[i][j] for the rows i of the span.
        let mut temp = [[DVec4::ZERO; MAX_ORDER]; 3];
        for i in 0..=pu {
            let row = (su - pu + i) * self.nv + (sv - pv);
            for j in 0..=pv {
                let h = self.hom(row + j);
                for l in 0..=order {
                    temp[l][i] += h * nv_d[l][j];
                }
            }
        }
        let mut out = [DVec4::ZERO; 6];
        const KL: [(usize, usize); 6] = [(0, 0), (1, 0), (0, 1), (2, 0), (1, 1), (0, 2)];
        for (o, &(k, l)) in KL.iter().enumerate() {
            if k + l > order {
                continue;
            }
            let mut acc = DVec4::ZERO;
            for i in 0..=pu {
                acc += temp[l][i] * nu_d[k][i];
            }
            out[o] = acc;
        }
        out
    }

    /// The point at `(u, v)`.
    pub fn point(&self, u: f64, v: f64) -> DVec3 {
        if !self.evaluable() {
            return DVec3::NAN;
        }
        let (pu, pv) = (self.degree_u, self.degree_v);
        let (su, nu_b) = self.basis_u(u);
        let (sv, nv_b) = self.basis_v(v);
        self.tensor_point(su, &nu_b, sv, &nv_b, pu, pv)
    }

    /// Span and basis values along `u`.
    #[inline]
    fn basis_u(&self, u: f64) -> (usize, BasisRow) {
        let s = find_span(&self.knots_u, self.degree_u, self.nu - 1, u);
        let mut n = [0.0; MAX_ORDER];
        basis_funs(&self.knots_u, self.degree_u, s, u, &mut n);
        (s, n)
    }

    /// Span and basis values along `v`.
    #[inline]
    fn basis_v(&self, v: f64) -> (usize, BasisRow) {
        let s = find_span(&self.knots_v, self.degree_v, self.nv - 1, v);
        let mut n = [0.0; MAX_ORDER];
        basis_funs(&self.knots_v, self.degree_v, s, v, &mut n);
        (s, n)
    }

    #[inline]
    fn tensor_point(
        &self,
        su: usize,
        nu_b: &BasisRow,
        sv: usize,
        nv_b: &BasisRow,
        pu: usize,
        pv: usize,
    ) -> DVec3 {
        let mut acc = DVec4::ZERO;
        for i in 0..=pu {
            let row = (su - pu + i) * self.nv + (sv - pv);
            let mut t = DVec4::ZERO;
            for j in 0..=pv {
                t += self.hom(row + j) * nv_b[j];
            }
            acc += t * nu_b[i];
        }
        acc.truncate() / acc.w
    }

    /// The points of the grid `us x vs`, row-major (`pts[i * vs.len() + j]`), with the basis
    /// functions computed once per row and column.
    pub fn grid_points(&self, us: &[f64], vs: &[f64]) -> Vec<DVec3> {
        if !self.evaluable() {
            return vec![DVec3::NAN; us.len() * vs.len()];
        }
        let bu: Vec<(usize, BasisRow)> = us.iter().map(|&u| self.basis_u(u)).collect();
        let bv: Vec<(usize, BasisRow)> = vs.iter().map(|&v| self.basis_v(v)).collect();
        let mut out = Vec::with_capacity(us.len() * vs.len());
        for (su, nu_b) in &bu {
            for (sv, nv_b) in &bv {
                out.push(self.tensor_point(*su, nu_b, *sv, nv_b, self.degree_u, self.degree_v));
            }
        }
        out
    }

    /// `[S, Su, Sv, Suu, Suv, Svv]` at `(u, v)` (A4.4 for rational surfaces).
    pub fn derivs(&self, u: f64, v: f64) -> [DVec3; 6] {
        if !self.evaluable() {
            return [DVec3::NAN; 6];
        }
        let h = self.hom_derivs(u, v, 2);
        let (a, w): ([DVec3; 6], [f64; 6]) = (h.map(|x| x.truncate()), h.map(|x| x.w));
        let inv = 1.0 / w[0];
        let s = a[0] * inv;
        let su = (a[1] - w[1] * s) * inv;
        let sv = (a[2] - w[2] * s) * inv;
        let suu = (a[3] - 2.0 * w[1] * su - w[3] * s) * inv;
        let suv = (a[4] - w[1] * sv - w[2] * su - w[4] * s) * inv;
        let svv = (a[5] - 2.0 * w[2] * sv - w[5] * s) * inv;
        [s, su, sv, suu, suv, svv]
    }

    /// The parameters of the point of the surface closest to `p` (over the whole domain).
    /// Seeds a grid with a few samples per knot span, polishes the best basins by Newton.
    pub fn closest(&self, p: DVec3) -> DVec2 {
        let (ur, vr) = (self.domain_u(), self.domain_v());
        if !self.evaluable() {
            return DVec2::new(ur.lo, vr.lo);
        }
        let us = grid_params(&self.knots_u, self.degree_u, self.nu);
        let vs = grid_params(&self.knots_v, self.degree_v, self.nv);
        let pts = self.grid_points(&us, &vs);
        project::closest_on_surface_points(&|u, v| self.derivs(u, v), &us, &vs, &pts, ur, vr, p)
    }

    /// A bounding box: the box of the control points (convex hull property, positive weights).
    pub fn bbox(&self) -> Aabb {
        Aabb::from_points(self.ctrl.iter().copied())
    }

    /// The surface moved by an affine map: control points mapped, weights kept (exact).
    pub fn transformed(&self, t: &DAffine3) -> NurbsSurface {
        NurbsSurface {
            ctrl: self.ctrl.iter().map(|&p| t.transform_point3(p)).collect(),
            ..self.clone()
        }
    }

    /// The surface with the `u` knot `u` inserted `times` more times (capped at multiplicity
    /// `degree_u`); pointwise unchanged.
    ///
    /// # Errors
    /// [`KernelError::InvalidParameter`] when `u` is not strictly inside the `u` domain.
    pub fn insert_knot_u(&self, u: f64, times: usize) -> Result<NurbsSurface> {
        self.validate()?;
        self.insert_dir(true, u, times)
    }

    /// As [`NurbsSurface::insert_knot_u`] in `v`.
    ///
    /// # Errors
    /// [`KernelError::InvalidParameter`] when `v` is not strictly inside the `v` domain.
    pub fn insert_knot_v(&self, v: f64, times: usize) -> Result<NurbsSurface> {
        self.validate()?;
        self.insert_dir(false, v, times)
    }

    fn insert_dir(&self, along_u: bool, t: f64, times: usize) -> Result<NurbsSurface> {
        let (p, knots, dom) = if along_u {
            (self.degree_u, &self.knots_u, self.domain_u())
        } else {
            (self.degree_v, &self.knots_v, self.domain_v())
        };
        if !(t > dom.lo && t < dom.hi) {
            return Err(KernelError::InvalidParameter {
                what: "surface knot to insert",
                value: format!("{t} outside ({}, {})", dom.lo, dom.hi),
            });
        }
        let s = knots.iter().filter(|&&k| k == t).count();
        let r = times.min(p.saturating_sub(s));
        if r == 0 {
            return Ok(self.clone());
        }
        let (nu, nv) = (self.nu, self.nv);
        let (lines, len) = if along_u { (nv, nu) } else { (nu, nv) };
        let idx = |line: usize, k: usize| {
            if along_u {
                k * nv + line
            } else {
                line * nv + k
            }
        };
        let mut new_knots = Vec::new();
        let mut cols: Vec<Vec<DVec4>> = Vec::with_capacity(lines);
        for line in 0..lines {
            let pw: Vec<DVec4> = (0..len).map(|k| self.hom(idx(line, k))).collect();
            let (kn, q) = insert_knot_h(p, knots, &pw, t, r);
            new_knots = kn;
            cols.push(q);
        }
        let new_len = len + r;
        let (nnu, nnv) = if along_u {
            (new_len, nv)
        } else {
            (nu, new_len)
        };
        let mut ctrl = vec![DVec3::ZERO; nnu * nnv];
        let mut weights = vec![0.0; nnu * nnv];
        for (line, q) in cols.iter().enumerate() {
            for (k, h) in q.iter().enumerate() {
                let at = if along_u {
                    k * nnv + line
                } else {
                    line * nnv + k
                };
                ctrl[at] = h.truncate() / h.w;
                weights[at] = h.w;
            }
        }
        let mut out = NurbsSurface {
            nu: nnu,
            nv: nnv,
            ctrl,
            weights: self.weights.as_ref().map(|_| weights),
            ..self.clone()
        };
        if along_u {
            out.knots_u = new_knots;
        } else {
            out.knots_v = new_knots;
        }
        Ok(out)
    }

    /// The two surfaces on either side of the iso-line `u = t` (`[lo, t]` first).
    ///
    /// # Errors
    /// [`KernelError::InvalidParameter`] when `t` is not strictly inside the `u` domain.
    pub fn split_u(&self, t: f64) -> Result<(NurbsSurface, NurbsSurface)> {
        self.split_dir(true, t)
    }

    /// The two surfaces on either side of the iso-line `v = t` (`[lo, t]` first).
    ///
    /// # Errors
    /// [`KernelError::InvalidParameter`] when `t` is not strictly inside the `v` domain.
    pub fn split_v(&self, t: f64) -> Result<(NurbsSurface, NurbsSurface)> {
        self.split_dir(false, t)
    }

    fn split_dir(&self, along_u: bool, t: f64) -> Result<(NurbsSurface, NurbsSurface)> {
        let p = if along_u {
            self.degree_u
        } else {
            self.degree_v
        };
        let s = if along_u {
            self.insert_knot_u(t, p)?
        } else {
            self.insert_knot_v(t, p)?
        };
        let knots = if along_u { &s.knots_u } else { &s.knots_v };
        let a = knots
            .iter()
            .position(|&k| k == t)
            .ok_or_else(|| KernelError::Internal("split knot not found".into()))?;
        let mut lk = knots[..a + p].to_vec();
        lk.push(t);
        let mut rk = vec![t];
        rk.extend_from_slice(&knots[a..]);
        // Lines 0..a go left, a-1.. go right (the line at `t` is shared).
        let pick = |from: usize, to: usize| -> NurbsSurface {
            let (nu, nv) = if along_u {
                (to - from, s.nv)
            } else {
                (s.nu, to - from)
            };
            let mut ctrl = Vec::with_capacity(nu * nv);
            let mut w = Vec::with_capacity(nu * nv);
            for i in 0..nu {
                for j in 0..nv {
                    let (si, sj) = if along_u {
                        (i + from, j)
                    } else {
                        (i, j + from)
                    };
                    ctrl.push(s.ctrl[si * s.nv + sj]);
                    w.push(s.weights.as_ref().map_or(1.0, |ws| ws[si * s.nv + sj]));
                }
            }
            NurbsSurface {
                nu,
                nv,
                ctrl,
                weights: s.weights.as_ref().map(|_| w),
                ..s.clone()
            }
        };
        let len = if along_u { s.nu } else { s.nv };
        let mut left = pick(0, a);
        let mut right = pick(a - 1, len);
        if along_u {
            left.knots_u = lk;
            right.knots_u = rk;
        } else {
            left.knots_v = lk;
            right.knots_v = rk;
        }
        Ok((left, right))
    }
}

/// Seed parameters along one direction: a few per non-empty knot span, capped in total.
fn grid_params(knots: &[f64], p: usize, n: usize) -> Vec<f64> {
    let spans: Vec<(f64, f64)> = knots[p..=n]
        .windows(2)
        .filter(|w| w[1] > w[0])
        .map(|w| (w[0], w[1]))
        .collect();
    let per = seeds_per_span(p).min((MAX_SEEDS_PER_DIR / spans.len().max(1)).max(1));
    let mut out = Vec::with_capacity(spans.len() * per + 1);
    for &(a, b) in &spans {
        for k in 0..per {
            out.push(a + (b - a) * (k as f64 / per as f64));
        }
    }
    out.push(knots[n + 1]);
    out
}
