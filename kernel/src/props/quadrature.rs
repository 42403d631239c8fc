//! Gauss-Legendre quadrature rules and adaptive 1D integration.

/// Nodes and weights of the `n`-point Gauss-Legendre rule on `[-1, 1]` (Newton on the Legendre
/// polynomial; accurate to machine precision for `n <= 100`).
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    let m = n.div_ceil(2);
    for i in 0..m {
        let mut z = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut pp = 0.0;
        for _ in 0..100 {
            let mut p1 = 1.0;
            let mut p2 = 0.0;
            for j in 0..n {
                let p3 = p2;
                p2 = p1;
                p1 = ((2 * j + 1) as f64 * z * p2 - j as f64 * p3) / (j + 1) as f64;
            }
            pp = n as f64 * (z * p1 - p2) / (z * z - 1.0);
            let z1 = z;
            z = z1 - p1 / pp;
            if (z - z1).abs() < 1e-16 {
                break;
            }
        }
        x[i] = -z;
        x[n - 1 - i] = z;
        w[i] = 2.0 / ((1.0 - z * z) * pp * pp);
        w[n - 1 - i] = w[i];
    }
    (x, w)
}

/// Integrates `f` over `[a, b]` adaptively (Gauss 10 vs 20 points) to relative tolerance `rtol`.
pub fn integrate_1d<F: Fn(f64) -> f64>(f: F, a: f64, b: f64, rtol: f64) -> f64 {
    let (x10, w10) = gauss_legendre(10);
    let (x20, w20) = gauss_legendre(20);
    let rule = |lo: f64, hi: f64, x: &[f64], w: &[f64]| {
        let h = 0.5 * (hi - lo);
        let c = 0.5 * (hi + lo);
        x.iter()
            .zip(w)
            .map(|(xi, wi)| wi * f(c + h * xi))
            .sum::<f64>()
            * h
    };
    let mut stack = vec![(a, b, 0usize)];
    let mut total = 0.0;
    while let Some((lo, hi, depth)) = stack.pop() {
        let coarse = rule(lo, hi, &x10, &w10);
        let fine = rule(lo, hi, &x20, &w20);
        if (fine - coarse).abs() <= rtol * fine.abs().max(1e-300) || depth > 30 {
            total += fine;
        } else {
            let m = 0.5 * (lo + hi);
            stack.push((lo, m, depth + 1));
            stack.push((m, hi, depth + 1));
        }
    }
    total
}

/// A Gauss-Legendre rule with its nodes and weights computed once, for integrators that apply
/// the same rule on many sub-intervals.
#[derive(Clone, Debug, PartialEq)]
pub struct GaussRule {
    /// Nodes on `[-1, 1]`.
    pub nodes: Vec<f64>,
    /// Weights matching `nodes` (they sum to 2).
    pub weights: Vec<f64>,
}

impl GaussRule {
    /// The `n`-point rule (exact for polynomials of degree `2n - 1`).
    pub fn new(n: usize) -> GaussRule {
        let (nodes, weights) = gauss_legendre(n);
        GaussRule { nodes, weights }
    }

    /// The number of points.
    pub fn order(&self) -> usize {
        self.nodes.len()
    }

    /// The rule's nodes mapped to `[a, b]` with their weights scaled by the interval length.
    pub fn mapped(&self, a: f64, b: f64) -> impl Iterator<Item = (f64, f64)> + '_ {
        let h = 0.5 * (b - a);
        let c = 0.5 * (b + a);
        self.nodes
            .iter()
            .zip(&self.weights)
            .map(move |(x, w)| (c + h * x, w * h))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rule_is_exact_for_polynomials_up_to_degree_2n_minus_1() {
        for n in [1usize, 2, 5, 12, 20] {
            let r = GaussRule::new(n);
            let deg = 2 * n - 1;
            // Integral of x^deg + x^(deg-1) over [0, 2].
            let got: f64 = r
                .mapped(0.0, 2.0)
                .map(|(x, w)| w * (x.powi(deg as i32) + x.powi(deg as i32 - 1)))
                .sum();
            let exact =
                2f64.powi(deg as i32 + 1) / (deg as f64 + 1.0) + 2f64.powi(deg as i32) / deg as f64;
            assert!(
                (got - exact).abs() <= 1e-13 * exact,
                "n={n}: {got} vs {exact}"
            );
        }
    }

    #[test]
    fn weights_sum_to_two() {
        for n in [3usize, 8, 16, 40] {
            let s: f64 = GaussRule::new(n).weights.iter().sum();
            assert!((s - 2.0).abs() < 1e-14, "n={n}: {s}");
        }
    }

    #[test]
    fn adaptive_integrates_a_peaked_function() {
        // Integral of 1 / (1 + 100 x^2) over [-1, 1] = 2 atan(10) / 10.
        let got = integrate_1d(|x| 1.0 / (1.0 + 100.0 * x * x), -1.0, 1.0, 1e-13);
        let exact = 2.0 * 10f64.atan() / 10.0;
        assert!((got - exact).abs() < 1e-12 * exact, "{got} vs {exact}");
    }
}
