//! Legendre polynomials: the classical ones (`P_n(1) = 1`) and the basis orthonormal for the
//! uniform probability measure on [-1, 1].
//!
//! ```text
//! Bonnet recurrence:  (n + 1) P_{n+1}(x) = (2n + 1) x P_n(x) - n P_{n-1}(x),  P_0 = 1, P_1 = x
//! derivative:         P'_{n+1}(x) = P'_{n-1}(x) + (2n + 1) P_n(x)
//! orthogonality:      int_{-1}^{1} P_m P_n dx = 2 / (2n + 1) delta_mn
//! orthonormal basis:  phi_n(x) = sqrt(2n + 1) P_n(x),   E[phi_m phi_n] = delta_mn  for xi ~ U(-1, 1)
//! ```
//!
//! Reference: Abramowitz & Stegun (1964), §22.7 and §22.8. The recurrences themselves are
//! [`crate::numeric`]'s (one implementation for the solver and the UQ engine).

use crate::numeric::{legendre_derivative_next, legendre_next, legendre_values};

/// Fills `out[k] = phi_k(x) = sqrt(2k + 1) P_k(x)` (orthonormal for the uniform probability
/// measure on [-1, 1]) for `k = 0..out.len()`.
pub fn orthonormal_all(x: f64, out: &mut [f64]) {
    legendre_values(x, out);
    for (k, v) in out.iter_mut().enumerate() {
        *v *= ((2 * k + 1) as f64).sqrt();
    }
}

/// Value and derivative of a Legendre series `q(x) = sum_k a_k P_k(x)`.
pub fn series_with_derivative(a: &[f64], x: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (1.0, x);
    let (mut d0, mut d1) = (0.0, 1.0);
    let mut q = 0.0;
    let mut dq = 0.0;
    for (k, &ak) in a.iter().enumerate() {
        let (pk, dk) = match k {
            0 => (1.0, 0.0),
            1 => (x, 1.0),
            _ => {
                let p2 = legendre_next(k - 1, x, p0, p1);
                let d2 = legendre_derivative_next(k - 1, d0, p1);
                p0 = p1;
                p1 = p2;
                d0 = d1;
                d1 = d2;
                (p2, d2)
            }
        };
        q += ak * pk;
        dq += ak * dk;
    }
    (q, dq)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numeric::legendre;

    #[test]
    fn closed_forms() {
        // P_3 = (5x^3 - 3x)/2 (Abramowitz & Stegun Table 22.9); phi_3 = sqrt(7) P_3.
        let x: f64 = 0.3;
        let p3 = legendre(3, x).0;
        assert!((p3 - (5.0 * x.powi(3) - 3.0 * x) / 2.0).abs() < 1e-15);
        let mut v = [0.0; 4];
        orthonormal_all(x, &mut v);
        assert!((v[3] - 7f64.sqrt() * p3).abs() < 1e-15);
        // q = P_3: derivative (15 x^2 - 3)/2.
        let (q, dq) = series_with_derivative(&[0.0, 0.0, 0.0, 1.0], x);
        assert!((q - p3).abs() < 1e-15);
        assert!((dq - (15.0 * x * x - 3.0) / 2.0).abs() < 1e-14);
    }
}
