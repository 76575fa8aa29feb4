//! Legendre polynomials and the Gauss-Legendre rule: the one implementation the solver (its
//! modal DG basis) and the UQ engine (orthonormal chaos, quadrature, KL Nyström) share.
//!
//! A leaf module: it imports nothing from the crate, so both siblings may use it.
//!
//! ```text
//! Bonnet recurrence:  P_0 = 1, P_1 = x, (k+1) P_{k+1} = (2k+1) x P_k - k P_{k-1}
//! derivative:         P'_0 = 0, P'_1 = 1, P'_{k+1} = P'_{k-1} + (2k+1) P_k
//! orthogonality:      int_{-1}^{1} P_i P_j dx = 2/(2i+1) delta_ij,  P_i(1) = 1,  P_i(-1) = (-1)^i
//! Gauss-Legendre:     nodes x_i = the n roots of P_n, weights w_i = 2 / ((1 - x_i^2) P_n'(x_i)^2),
//!                     int_{-1}^{1} f dx = sum_i w_i f(x_i) for polynomials of degree <= 2n - 1
//! ```
//! (all dimensionless, on the reference interval [-1, 1]).
//!
//! References: Abramowitz & Stegun (1964), §22.7, §22.8 and §25.4.29; Karniadakis & Sherwin,
//! *Spectral/hp element methods for CFD*, 2nd ed. (2005), §2.3.

/// One step of the Bonnet recurrence: `P_{k+1}(x)` from `P_{k-1}(x)` and `P_k(x)` (k >= 1).
#[inline(always)]
pub fn legendre_next(k: usize, x: f64, p_prev: f64, p: f64) -> f64 {
    let kf = k as f64;
    ((2.0 * kf + 1.0) * x * p - kf * p_prev) / (kf + 1.0)
}

/// One step of the derivative recurrence: `P'_{k+1}(x)` from `P'_{k-1}(x)` and `P_k(x)`.
#[inline(always)]
pub fn legendre_derivative_next(k: usize, d_prev: f64, p: f64) -> f64 {
    d_prev + (2.0 * k as f64 + 1.0) * p
}

/// `P_n(x)` and `P_n'(x)`.
pub fn legendre(n: usize, x: f64) -> (f64, f64) {
    if n == 0 {
        return (1.0, 0.0);
    }
    let (mut p0, mut p1) = (1.0, x);
    let (mut d0, mut d1) = (0.0, 1.0);
    for k in 1..n {
        let p2 = legendre_next(k, x, p0, p1);
        let d2 = legendre_derivative_next(k, d0, p1);
        p0 = p1;
        p1 = p2;
        d0 = d1;
        d1 = d2;
    }
    (p1, d1)
}

/// Values `P_0(x) .. P_{n-1}(x)` into `v` (length n).
pub fn legendre_values(x: f64, v: &mut [f64]) {
    let n = v.len();
    if n == 0 {
        return;
    }
    v[0] = 1.0;
    if n == 1 {
        return;
    }
    v[1] = x;
    for k in 1..n - 1 {
        v[k + 1] = legendre_next(k, x, v[k - 1], v[k]);
    }
}

/// Values `P_0(x) .. P_{n-1}(x)` into `v` and their derivatives into `d` (both length n;
/// the shorter length is used if they differ).
pub fn legendre_all(x: f64, v: &mut [f64], d: &mut [f64]) {
    let n = v.len().min(d.len());
    if n == 0 {
        return;
    }
    v[0] = 1.0;
    d[0] = 0.0;
    if n == 1 {
        return;
    }
    v[1] = x;
    d[1] = 1.0;
    for k in 1..n - 1 {
        v[k + 1] = legendre_next(k, x, v[k - 1], v[k]);
        d[k + 1] = legendre_derivative_next(k, d[k - 1], v[k]);
    }
}

/// Gauss-Legendre nodes (ascending) and weights of the `n`-point rule on [-1, 1] (weights sum
/// to 2), exact for polynomials of degree `2n - 1`. Each root is found by Newton's method on
/// `P_n` (value and derivative by the recurrences above) from the Tricomi-style guess
/// `x ~ -cos(pi (i + 3/4) / (n + 1/2))` for the i-th root counted from -1; accurate to a few
/// ulps (tested to n = 200). `n = 0` gives the empty rule.
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    let nf = n as f64;
    for i in 0..n {
        let mut z = -(std::f64::consts::PI * (i as f64 + 0.75) / (nf + 0.5)).cos();
        for _ in 0..100 {
            let (p, dp) = legendre(n, z);
            let dz = p / dp;
            z -= dz;
            if dz.abs() < 1e-16 {
                break;
            }
        }
        let (_, dp) = legendre(n, z);
        x[i] = z;
        w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
    (x, w)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The 5-point rule against Abramowitz & Stegun Table 25.4 (nodes and weights to 1e-15).
    #[test]
    fn five_point_rule_matches_the_table() {
        let (x, w) = gauss_legendre(5);
        let nodes = [0.906_179_845_938_664, 0.538_469_310_105_683, 0.0];
        let weights = [
            0.236_926_885_056_189_1,
            0.478_628_670_499_366_5,
            0.568_888_888_888_888_9,
        ];
        for k in 0..3 {
            assert!(
                (x[4 - k] - nodes[k]).abs() < 1e-15,
                "node {k}: {}",
                x[4 - k]
            );
            assert!((x[k] + nodes[k]).abs() < 1e-15, "node {k}: {}", x[k]);
            assert!((w[4 - k] - weights[k]).abs() < 1e-15, "weight {k}");
            assert!((w[k] - weights[k]).abs() < 1e-15, "weight {k}");
        }
        assert!(x.windows(2).all(|p| p[0] < p[1]), "ascending");
        assert!(gauss_legendre(0).0.is_empty());
    }

    /// Exact moments int_{-1}^{1} x^k dx = 2/(k+1) for even k, 0 for odd k, up to degree 2n - 1;
    /// at degree 2n the Gauss error is 2^{2n+1} (n!)^4 / ((2n+1) ((2n)!)^2) (A & S 25.4.30).
    #[test]
    fn exact_to_degree_2n_minus_1() {
        for n in 1..=12 {
            let (x, w) = gauss_legendre(n);
            let moment = |k: usize| -> f64 {
                x.iter()
                    .zip(&w)
                    .map(|(xi, wi)| wi * xi.powi(k as i32))
                    .sum()
            };
            for k in 0..2 * n {
                let exact = if k % 2 == 0 {
                    2.0 / (k as f64 + 1.0)
                } else {
                    0.0
                };
                let q = moment(k);
                assert!((q - exact).abs() < 1e-14, "n={n} k={k}: {q} vs {exact}");
            }
            let k = 2 * n;
            let nf = n as f64;
            let ln_err = (2.0 * nf + 1.0) * 2f64.ln() + 4.0 * libm::lgamma(nf + 1.0)
                - (2.0 * nf + 1.0).ln()
                - 2.0 * libm::lgamma(2.0 * nf + 1.0);
            let err = (2.0 / (k as f64 + 1.0) - moment(k)).abs();
            assert!(
                (err / ln_err.exp() - 1.0).abs() < 1e-3,
                "n={n}: error {err:e}"
            );
        }
        // Large rules (the KL Nyström and its tests use up to 200 points): weights sum to 2.
        for n in [64, 128, 200] {
            let (_, w) = gauss_legendre(n);
            assert!((w.iter().sum::<f64>() - 2.0).abs() < 1e-13, "n={n}");
        }
    }

    /// Orthogonality int P_i P_j = 2/(2i+1) delta_ij (Karniadakis & Sherwin eq. 2.3.4), the end
    /// values P_i(1) = 1, P_i'(1) = i (i+1)/2, and the closed forms of A & S Table 22.9.
    #[test]
    fn orthogonality_end_values_and_closed_forms() {
        let (x, w) = gauss_legendre(10);
        let mut v = vec![0.0; 8];
        let mut d = vec![0.0; 8];
        let mut m = [[0.0; 8]; 8];
        for (xi, wi) in x.iter().zip(&w) {
            legendre_all(*xi, &mut v, &mut d);
            for i in 0..8 {
                for j in 0..8 {
                    m[i][j] += wi * v[i] * v[j];
                }
            }
        }
        for (i, row) in m.iter().enumerate() {
            for (j, mij) in row.iter().enumerate() {
                let e = if i == j {
                    2.0 / (2.0 * i as f64 + 1.0)
                } else {
                    0.0
                };
                assert!((mij - e).abs() < 1e-14);
            }
        }
        legendre_all(1.0, &mut v, &mut d);
        for (i, vi) in v.iter().enumerate() {
            assert!((vi - 1.0).abs() < 1e-15);
            assert!((d[i] - (i * (i + 1)) as f64 / 2.0).abs() < 1e-12);
        }
        let x: f64 = 0.3;
        let (p3, d3) = legendre(3, x);
        assert!((legendre(2, x).0 - (3.0 * x * x - 1.0) / 2.0).abs() < 1e-15);
        assert!((p3 - (5.0 * x.powi(3) - 3.0 * x) / 2.0).abs() < 1e-15);
        assert!((d3 - (15.0 * x * x - 3.0) / 2.0).abs() < 1e-14);
        let mut only = [0.0; 4];
        legendre_values(x, &mut only);
        legendre_all(x, &mut v[..4], &mut d[..4]);
        assert_eq!(&only[..], &v[..4]);
    }
}
