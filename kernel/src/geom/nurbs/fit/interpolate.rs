//! Global interpolation of points by a B-spline curve (Piegl & Tiller 9.2.1; with end
//! derivatives 9.2.2). Sketches use it for free-form profiles edited through their points.
//!
//! Parameters `ū_k` come from chord lengths or the centripetal rule, scaled to `[0, L]` with
//! `L` the polygon length, so the curve parameter is close to arc length in millimetres and a
//! unit end tangent gives a natural end speed. Knots are placed by averaging (9.8, 9.22) so the
//! collocation matrix is non-singular (Schoenberg-Whitney), then `C(ū_k) = Q_k` is solved with
//! nalgebra's LU.

use nalgebra::DMatrix;

use crate::error::{KernelError, Result};
use crate::geom::nurbs::basis::{ders_basis, find_span, MAX_ORDER};
use crate::geom::nurbs::{CtrlPoint, NurbsCurveG};

/// How data points are assigned curve parameters.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ParamMethod {
    /// Proportional to chord length (9.5): the usual choice.
    #[default]
    ChordLength,
    /// Proportional to the square root of chord length (9.6): better for sharp turns.
    Centripetal,
}

/// Options for [`NurbsCurveG::interpolate`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InterpolateOptions<P> {
    /// Degree of the curve (default 3). Needs at least `degree + 1` unknowns: points plus given
    /// end tangents.
    pub degree: usize,
    /// Parameter assignment (default chord length).
    pub params: ParamMethod,
    /// Derivative at the first point with respect to the curve parameter (which runs over
    /// `[0, polygon length]`), or `None` for a free end.
    pub start_tangent: Option<P>,
    /// Derivative at the last point, likewise.
    pub end_tangent: Option<P>,
}

impl<P> Default for InterpolateOptions<P> {
    fn default() -> Self {
        InterpolateOptions {
            degree: 3,
            params: ParamMethod::ChordLength,
            start_tangent: None,
            end_tangent: None,
        }
    }
}

impl<P: CtrlPoint> NurbsCurveG<P> {
    /// The non-rational curve of `opts.degree` through `points` in order: `C(t_k) = Q_k` at
    /// the data parameters, first point at `t = 0`, last at `t = L` (the polygon length).
    ///
    /// # Errors
    /// [`KernelError::InvalidParameter`] for a bad degree, too few points for it, or a
    /// non-finite point or tangent; [`KernelError::Degenerate`] when two consecutive points
    /// coincide or the system is singular.
    pub fn interpolate(points: &[P], opts: &InterpolateOptions<P>) -> Result<Self> {
        let p = opts.degree;
        if !(1..=super::super::MAX_DEGREE).contains(&p) {
            return Err(KernelError::InvalidParameter {
                what: "interpolation degree",
                value: p.to_string(),
            });
        }
        if let Some(q) = points
            .iter()
            .chain(opts.start_tangent.iter())
            .chain(opts.end_tangent.iter())
            .find(|q| !q.all_finite())
        {
            return Err(KernelError::InvalidParameter {
                what: "interpolation input",
                value: format!("{q:?}"),
            });
        }
        let ds = opts.start_tangent.is_some() as usize;
        if p < 2 && (opts.start_tangent.is_some() || opts.end_tangent.is_some()) {
            return Err(KernelError::InvalidParameter {
                what: "interpolation end tangent",
                value: format!("given for degree {p} (needs degree >= 2)"),
            });
        }
        let de = opts.end_tangent.is_some() as usize;
        let n_ctrl = points.len() + ds + de;
        if points.len() < 2 || n_ctrl < p + 1 {
            return Err(KernelError::InvalidParameter {
                what: "interpolation point count",
                value: format!(
                    "{} points and {} tangents for degree {p} (need {} unknowns)",
                    points.len(),
                    ds + de,
                    p + 1
                ),
            });
        }
        let ub = parameters(points, opts.params)?;
        let n = points.len() - 1;
        let total = ub[n];
        // Interior knots by averaging p consecutive parameters; the window start shifts by one
        // for each end derivative given (9.8 without, 9.22 with both).
        let interior = n_ctrl - p - 1;
        // Window start: 1 for free ends (9.8), 0 when a start derivative is given (9.22); an
        // end derivative alone mirrors the start-only case.
        let start = 1 - ds;
        let mut knots = vec![0.0; p + 1];
        for j in 0..interior {
            let s = start + j;
            let sum: f64 = ub[s..s + p].iter().sum();
            knots.push(sum / p as f64);
        }
        knots.extend(std::iter::repeat_n(total, p + 1));

        let mut a = DMatrix::<f64>::zeros(n_ctrl, n_ctrl);
        let mut rhs = DMatrix::<f64>::zeros(n_ctrl, P::DIM);
        let mut row = 0;
        let put_rhs = |rhs: &mut DMatrix<f64>, r: usize, q: P| {
            for d in 0..P::DIM {
                rhs[(r, d)] = q.coord(d);
            }
        };
        let mut basis = [[0.0; MAX_ORDER]; 1];
        for (k, q) in points.iter().enumerate() {
            let span = find_span(&knots, p, n_ctrl - 1, ub[k]);
            ders_basis(&knots, p, span, ub[k], &mut basis);
            for j in 0..=p {
                a[(row, span - p + j)] = basis[0][j];
            }
            put_rhs(&mut rhs, row, *q);
            row += 1;
            if k == 0 {
                if let Some(d0) = opts.start_tangent {
                    // C'(0) = p / (u_{p+1} - u_0) (P1 - P0).
                    a[(row, 0)] = -1.0;
                    a[(row, 1)] = 1.0;
                    put_rhs(&mut rhs, row, d0 * (knots[p + 1] / p as f64));
                    row += 1;
                }
            }
            if k + 1 == n {
                if let Some(dn) = opts.end_tangent {
                    // C'(L) = p / (u_m - u_{m-p-1}) (P_last - P_{last-1}).
                    let m = knots.len() - 1;
                    a[(row, n_ctrl - 2)] = -1.0;
                    a[(row, n_ctrl - 1)] = 1.0;
                    put_rhs(
                        &mut rhs,
                        row,
                        dn * ((knots[m] - knots[m - p - 1]) / p as f64),
                    );
                    row += 1;
                }
            }
        }
        let lu = a.lu();
        let x = lu
            .solve(&rhs)
            .ok_or_else(|| KernelError::Degenerate("interpolation system is singular".into()))?;
        let ctrl: Vec<P> = (0..n_ctrl).map(|i| P::from_coords(|d| x[(i, d)])).collect();
        if ctrl.iter().any(|c| !c.all_finite()) {
            return Err(KernelError::Degenerate(
                "interpolation system is singular".into(),
            ));
        }
        NurbsCurveG::new(p, knots, ctrl, None)
    }

    /// The data parameters [`NurbsCurveG::interpolate`] assigns to `points` (first 0, last the
    /// polygon length).
    ///
    /// # Errors
    /// [`KernelError::Degenerate`] when consecutive points coincide.
    pub fn interpolation_parameters(points: &[P], method: ParamMethod) -> Result<Vec<f64>> {
        parameters(points, method)
    }
}

fn parameters<P: CtrlPoint>(points: &[P], method: ParamMethod) -> Result<Vec<f64>> {
    let chords: Vec<f64> = points.windows(2).map(|w| w[0].dist2(w[1]).sqrt()).collect();
    if let Some(i) = chords.iter().position(|&c| !(c > 0.0)) {
        return Err(KernelError::Degenerate(format!(
            "interpolation points {i} and {} coincide",
            i + 1
        )));
    }
    let total: f64 = chords.iter().sum();
    let weight = |c: f64| match method {
        ParamMethod::ChordLength => c,
        ParamMethod::Centripetal => c.sqrt(),
    };
    let wsum: f64 = chords.iter().map(|&c| weight(c)).sum();
    let mut ub = Vec::with_capacity(points.len());
    let mut acc = 0.0;
    ub.push(0.0);
    for &c in &chords {
        acc += weight(c);
        ub.push(acc / wsum * total);
    }
    // Exact end value regardless of rounding in the running sum.
    let last = ub.len() - 1;
    ub[last] = total;
    Ok(ub)
}
