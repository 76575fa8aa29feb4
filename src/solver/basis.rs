//! Legendre modal basis and Gauss-Legendre quadrature on the reference element [-1, 1].
//!
//! ```text
//! P_0 = 1, P_1 = x, (k+1) P_{k+1} = (2k+1) x P_k - k P_{k-1}
//! P_k'(x) from (1 - x^2) P_k' = k (P_{k-1} - x P_k), or recursively P_{k+1}' = P_{k-1}' + (2k+1) P_k
//! int_{-1}^{1} P_i P_j dx = 2/(2i+1) delta_ij,  P_i(1) = 1,  P_i(-1) = (-1)^i
//! ```
//! Reference: Karniadakis & Sherwin, *Spectral/hp element methods for CFD*, 2nd ed. (2005), §2.3.

/// Values `P_0(x) .. P_{n-1}(x)` and derivatives written into `v` and `d` (length n).
pub fn legendre_all(x: f64, v: &mut [f64], d: &mut [f64]) {
    let n = v.len();
    debug_assert_eq!(d.len(), n);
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
        let kf = k as f64;
        v[k + 1] = ((2.0 * kf + 1.0) * x * v[k] - kf * v[k - 1]) / (kf + 1.0);
        d[k + 1] = d[k - 1] + (2.0 * kf + 1.0) * v[k];
    }
}

/// `P_n(x)` and `P_n'(x)`.
pub fn legendre(n: usize, x: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (1.0, x);
    let (mut d0, mut d1) = (0.0, 1.0);
    if n == 0 {
        return (1.0, 0.0);
    }
    for k in 1..n {
        let kf = k as f64;
        let p2 = ((2.0 * kf + 1.0) * x * p1 - kf * p0) / (kf + 1.0);
        let d2 = d0 + (2.0 * kf + 1.0) * p1;
        p0 = p1;
        p1 = p2;
        d0 = d1;
        d1 = d2;
    }
    (p1, d1)
}

/// Gauss-Legendre nodes (ascending) and weights of the `n`-point rule on [-1, 1], exact for
/// polynomials of degree `2n - 1`. Newton iteration on `P_n` from Chebyshev-like initial guesses;
/// accurate to a few ulps for the small n an element uses.
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    let nf = n as f64;
    for i in 0..n {
        // Tricomi-style initial guess for the (n - i)-th root, which gives ascending order.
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

    /// Reference: exact moments int_{-1}^{1} x^k dx = 2/(k+1) for even k, 0 for odd k.
    #[test]
    fn gauss_legendre_is_exact_to_degree_2n_minus_1() {
        for n in 1..=12 {
            let (x, w) = gauss_legendre(n);
            for k in 0..2 * n {
                let q: f64 = x
                    .iter()
                    .zip(&w)
                    .map(|(xi, wi)| wi * xi.powi(k as i32))
                    .sum();
                let exact = if k % 2 == 0 {
                    2.0 / (k as f64 + 1.0)
                } else {
                    0.0
                };
                assert!((q - exact).abs() < 1e-14, "n={n} k={k}: {q} vs {exact}");
            }
            // One degree higher is not integrated exactly: the Gauss error on x^{2n} is
            // 2^{2n+1} (n!)^4 / ((2n+1) ((2n)!)^2) (Abramowitz & Stegun 25.4.30).
            let k = 2 * n;
            let q: f64 = x
                .iter()
                .zip(&w)
                .map(|(xi, wi)| wi * xi.powi(k as i32))
                .sum();
            let nf = n as f64;
            let ln_err = (2.0 * nf + 1.0) * 2f64.ln() + 4.0 * libm::lgamma(nf + 1.0)
                - (2.0 * nf + 1.0).ln()
                - 2.0 * libm::lgamma(2.0 * nf + 1.0);
            let err = (2.0 / (k as f64 + 1.0) - q).abs();
            assert!(
                (err / ln_err.exp() - 1.0).abs() < 1e-3,
                "n={n}: error {err:e}"
            );
        }
    }

    /// Reference: orthogonality int P_i P_j = 2/(2i+1) delta_ij (Karniadakis & Sherwin eq. 2.3.4).
    #[test]
    fn legendre_orthogonality_and_endpoint_values() {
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
            // P_i'(1) = i (i+1) / 2
            assert!((d[i] - (i * (i + 1)) as f64 / 2.0).abs() < 1e-12);
        }
    }
}
