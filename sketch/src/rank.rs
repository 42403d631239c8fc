//! Rank analysis of the Jacobian at the solution: degrees of freedom, redundant equations
//! with the constraints they depend on, and the directions in which each entity can still
//! move.
//!
//! Rows (one per equation, normalised to unit length so the test is scale-free) are
//! orthogonalised in declaration order by modified Gram-Schmidt with re-orthogonalisation
//! (numerically a QR factorisation of `J^T` without pivoting). A row whose remainder is below
//! [`RANK_TOL`] lies in the span of earlier rows: it is redundant, and back-substitution
//! through the triangular factor gives the combination of earlier rows it equals, i.e. the
//! exact set of constraints it is redundant with. Declaration order makes the later
//! constraint of a dependent set the one reported, deterministically.
//!
//! The row space `Q` also gives the free motions: the unknowns of an entity can move along
//! the range of `I - Q_e^T Q_e` (the projection of the null space onto its parameters).

use nalgebra::{DMatrix, SymmetricEigen};
use nalgebra_sparse::CsrMatrix;

/// Relative size below which an orthogonalised row counts as dependent.
pub const RANK_TOL: f64 = 1e-9;
/// Eigenvalue of the projected null space above which an entity direction counts as free.
const FREE_TOL: f64 = 1e-9;
/// Relative coefficient above which an earlier row belongs to a dependency.
const COEF_TOL: f64 = 1e-8;

/// A redundant equation and the earlier independent equations it is a combination of.
#[derive(Clone, Debug)]
pub(crate) struct Dependency {
    pub row: usize,
    pub depends_on: Vec<usize>,
}

/// The result of the rank analysis.
pub(crate) struct Rank {
    pub rank: usize,
    pub redundant: Vec<Dependency>,
    /// Orthonormal basis of the row space (`rank` rows of length `n`).
    pub basis: Vec<Vec<f64>>,
}

/// Analyses the Jacobian `jac` (rows = equations in declaration order).
pub(crate) fn analyse(jac: &CsrMatrix<f64>) -> Rank {
    let n = jac.ncols();
    let mut basis: Vec<Vec<f64>> = Vec::new();
    // r_cols[k]: coefficients of independent row k on q_0..q_k (upper-triangular R by columns).
    let mut r_cols: Vec<Vec<f64>> = Vec::new();
    let mut independent: Vec<usize> = Vec::new();
    let mut redundant = Vec::new();
    for row in 0..jac.nrows() {
        let r = jac.row(row);
        let norm = r.values().iter().map(|v| v * v).sum::<f64>().sqrt();
        if norm == 0.0 {
            redundant.push(Dependency {
                row,
                depends_on: Vec::new(),
            });
            continue;
        }
        let mut w = vec![0.0; n];
        for (c, v) in r.col_indices().iter().zip(r.values()) {
            w[*c] = v / norm;
        }
        let mut coef = vec![0.0; basis.len()];
        for _pass in 0..2 {
            for (k, q) in basis.iter().enumerate() {
                let d: f64 = q.iter().zip(&w).map(|(a, b)| a * b).sum();
                if d != 0.0 {
                    coef[k] += d;
                    w.iter_mut().zip(q).for_each(|(x, y)| *x -= d * y);
                }
            }
        }
        let rest = w.iter().map(|v| v * v).sum::<f64>().sqrt();
        if rest < RANK_TOL {
            // u = Q c = U R^{-1} c: back-substitute for the coefficients on earlier rows.
            let k = basis.len();
            let mut a = coef.clone();
            for i in (0..k).rev() {
                a[i] /= r_cols[i][i];
                let ai = a[i];
                for j in 0..i {
                    a[j] -= r_cols[i][j] * ai;
                }
            }
            let amax = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            let depends_on = (0..k)
                .filter(|&i| a[i].abs() > COEF_TOL * amax.max(1e-300))
                .map(|i| independent[i])
                .collect();
            redundant.push(Dependency { row, depends_on });
        } else {
            w.iter_mut().for_each(|x| *x /= rest);
            coef.push(rest);
            r_cols.push(coef);
            basis.push(w);
            independent.push(row);
        }
    }
    Rank {
        rank: basis.len(),
        redundant,
        basis,
    }
}

/// The free motions of a set of unknown columns: the orthonormal directions (over those
/// columns) the solution can still move along.
pub(crate) fn free_directions(rank: &Rank, cols: &[usize]) -> Vec<Vec<f64>> {
    let k = cols.len();
    if k == 0 {
        return Vec::new();
    }
    let mut m = DMatrix::<f64>::identity(k, k);
    for q in &rank.basis {
        for i in 0..k {
            for j in 0..k {
                m[(i, j)] -= q[cols[i]] * q[cols[j]];
            }
        }
    }
    let eig = SymmetricEigen::new(m);
    let mut out: Vec<(f64, Vec<f64>)> = (0..k)
        .filter(|&i| eig.eigenvalues[i] > FREE_TOL)
        .map(|i| {
            let mut v: Vec<f64> = eig.eigenvectors.column(i).iter().copied().collect();
            // Deterministic sign: largest component positive.
            let big = v
                .iter()
                .copied()
                .fold(0.0f64, |a, b| if b.abs() > a.abs() { b } else { a });
            if big < 0.0 {
                v.iter_mut().for_each(|x| *x = -*x);
            }
            (eig.eigenvalues[i], v)
        })
        .collect();
    out.sort_by(|a, b| b.0.total_cmp(&a.0));
    out.into_iter().map(|(_, v)| v).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra_sparse::CooMatrix;

    fn csr(rows: &[&[f64]]) -> CsrMatrix<f64> {
        let mut c = CooMatrix::new(rows.len(), rows[0].len());
        for (i, r) in rows.iter().enumerate() {
            for (j, v) in r.iter().enumerate() {
                if *v != 0.0 {
                    c.push(i, j, *v);
                }
            }
        }
        CsrMatrix::from(&c)
    }

    /// A row equal to 2 r0 - 3 r2 is redundant with exactly rows 0 and 2.
    #[test]
    fn finds_the_dependency_of_a_combination() {
        let r0 = [1.0, 2.0, 0.0, 0.0];
        let r1 = [0.0, 1.0, 1.0, 0.0];
        let r2 = [0.0, 0.0, 3.0, 1.0];
        let r3: Vec<f64> = (0..4).map(|i| 2.0 * r0[i] - 3.0 * r2[i]).collect();
        let rk = analyse(&csr(&[&r0, &r1, &r2, &r3]));
        assert_eq!(rk.rank, 3);
        assert_eq!(rk.redundant.len(), 1);
        assert_eq!(rk.redundant[0].row, 3);
        assert_eq!(rk.redundant[0].depends_on, vec![0, 2]);
        // Null space of the 3 rows is one direction; project onto all columns.
        let dirs = free_directions(&rk, &[0, 1, 2, 3]);
        assert_eq!(dirs.len(), 1);
        for r in [r0, r1, r2] {
            let d: f64 = r.iter().zip(&dirs[0]).map(|(a, b)| a * b).sum();
            assert!(d.abs() < 1e-12);
        }
    }
}
