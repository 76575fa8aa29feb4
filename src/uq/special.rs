//! Special functions of the input distributions: the standard normal CDF and quantile, and the
//! regularised incomplete beta function and its inverse.
//!
//! ```text
//! Phi(z)     = erfc(-z / sqrt 2) / 2                      (libm's erfc: no cancellation in the tails)
//! Phi^-1(p)  : Abramowitz & Stegun 26.2.23 start (|error| < 4.5e-4), then Halley steps on
//!              Phi(z) - p, z <- z - u / (1 + z u / 2),  u = (Phi(z) - p) sqrt(2 pi) exp(z^2 / 2)
//! I_x(a, b)  = x^a (1 - x)^b / (a B(a, b)) * 1 / (1 + d_1 / (1 + d_2 / (1 + ...)))
//!              d_{2m+1} = -(a + m)(a + b + m) x / ((a + 2m)(a + 2m + 1)),
//!              d_{2m}   = m (b - m) x / ((a + 2m - 1)(a + 2m))
//!              (continued fraction, modified Lentz; for x > (a + 1)/(a + b + 2) through
//!              I_x(a, b) = 1 - I_{1-x}(b, a))
//! I^-1_p(a,b): bisection on [0, 1] to the last bit (I_x is increasing in x)
//! ```
//!
//! References: Abramowitz & Stegun (1964) §26.2.23 and §26.5.8; Lentz (1976), Thompson &
//! Barnett (1986) for the modified Lentz evaluation of continued fractions.

use std::f64::consts::{PI, SQRT_2};

/// Standard normal CDF.
pub fn normal_cdf(z: f64) -> f64 {
    0.5 * libm::erfc(-z / SQRT_2)
}

/// Standard normal density.
pub fn normal_pdf(z: f64) -> f64 {
    (-0.5 * z * z).exp() / (2.0 * PI).sqrt()
}

/// The quantile `z` with `Phi(z) = p` of a lower-tail probability `p` in (0, 1/2]
/// (`z <= 0`); the upper tail follows by symmetry, without the rounding of `1 - p`.
pub fn normal_lower_quantile(p: f64) -> f64 {
    if p <= 0.0 {
        return f64::NEG_INFINITY;
    }
    let p = p.min(0.5);
    let t = (-2.0 * p.ln()).sqrt();
    let mut z = -(t
        - (2.515517 + 0.802853 * t + 0.010328 * t * t)
            / (1.0 + 1.432788 * t + 0.189269 * t * t + 0.001308 * t * t * t));
    for _ in 0..4 {
        let u = (normal_cdf(z) - p) / normal_pdf(z);
        if !u.is_finite() {
            break;
        }
        z -= u / (1.0 + 0.5 * z * u);
    }
    z
}

/// `Phi^-1((1 + xi) / 2)` for `xi` in (-1, 1): the standard normal value of a reference
/// coordinate, each tail computed from its own small probability `(1 - |xi|) / 2`.
pub fn normal_of_reference(xi: f64) -> f64 {
    let z = -normal_lower_quantile(0.5 * (1.0 - xi.abs()));
    if xi < 0.0 {
        -z
    } else {
        z
    }
}

/// The reference coordinate `2 Phi(z) - 1 = erf(z / sqrt 2)` of a standard normal value.
pub fn reference_of_normal(z: f64) -> f64 {
    libm::erf(z / SQRT_2)
}

/// ln B(a, b).
fn ln_beta(a: f64, b: f64) -> f64 {
    libm::lgamma(a) + libm::lgamma(b) - libm::lgamma(a + b)
}

/// The continued fraction of I_x(a, b) (modified Lentz), for x < (a + 1)/(a + b + 2).
fn beta_fraction(a: f64, b: f64, x: f64) -> f64 {
    const TINY: f64 = 1e-300;
    let mut c = 1.0;
    let mut d = 1.0 - (a + b) * x / (a + 1.0);
    if d.abs() < TINY {
        d = TINY;
    }
    d = 1.0 / d;
    let mut h = d;
    for m in 1..=500 {
        let m = m as f64;
        let even = m * (b - m) * x / ((a + 2.0 * m - 1.0) * (a + 2.0 * m));
        for coef in [
            even,
            -(a + m) * (a + b + m) * x / ((a + 2.0 * m) * (a + 2.0 * m + 1.0)),
        ] {
            d = 1.0 + coef * d;
            if d.abs() < TINY {
                d = TINY;
            }
            c = 1.0 + coef / c;
            if c.abs() < TINY {
                c = TINY;
            }
            d = 1.0 / d;
            h *= d * c;
        }
        if (d * c - 1.0).abs() < 1e-16 {
            break;
        }
    }
    h
}

/// The regularised incomplete beta function I_x(a, b), a, b > 0, x in [0, 1].
pub fn incomplete_beta(a: f64, b: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let front = (a * x.ln() + b * (1.0 - x).ln() - ln_beta(a, b)).exp();
    if x < (a + 1.0) / (a + b + 2.0) {
        front * beta_fraction(a, b, x) / a
    } else {
        1.0 - front * beta_fraction(b, a, 1.0 - x) / b
    }
}

/// The x in [0, 1] with I_x(a, b) = p (bisection to the last representable bit).
pub fn incomplete_beta_inverse(a: f64, b: f64, p: f64) -> f64 {
    if p <= 0.0 {
        return 0.0;
    }
    if p >= 1.0 {
        return 1.0;
    }
    let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if incomplete_beta(a, b, mid) < p {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// `I^-1_{(1 + xi)/2}(a, b)` for `xi` in [-1, 1]: the upper half through the complement
/// `I_x(a, b) = 1 - I_{1-x}(b, a)`, so that each tail is inverted from its own small
/// probability `(1 -+ xi) / 2`.
pub fn beta_of_reference(a: f64, b: f64, xi: f64) -> f64 {
    if xi > 0.0 {
        1.0 - incomplete_beta_inverse(b, a, 0.5 * (1.0 - xi))
    } else {
        incomplete_beta_inverse(a, b, 0.5 * (1.0 + xi))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_quantiles() {
        // Reference: Phi^-1(0.975) = 1.959963984540054, Phi^-1(1e-10) = -6.361340902404056
        // (Abramowitz & Stegun Table 26.5 and its high-precision values), to 1e-13.
        assert!((normal_of_reference(0.95) - 1.959_963_984_540_054).abs() < 1e-13);
        assert!((normal_lower_quantile(1e-10) + 6.361_340_902_404_056).abs() < 1e-12);
        for xi in [-0.999, -0.3, 0.0, 0.42, 0.9999] {
            let back = reference_of_normal(normal_of_reference(xi));
            assert!((back - xi).abs() < 1e-14, "{xi}: {back}");
        }
    }

    #[test]
    fn incomplete_beta_closed_forms() {
        // Reference: I_x(1, b) = 1 - (1 - x)^b and I_x(2, 2) = 3 x^2 - 2 x^3 (integer
        // parameters, A&S 26.5.7), to 1e-14.
        for x in [0.01, 0.3, 0.5, 0.77, 0.99] {
            let e1 = 1.0 - (1.0f64 - x).powf(3.5);
            assert!((incomplete_beta(1.0, 3.5, x) - e1).abs() < 1e-14, "{x}");
            let e2 = 3.0 * x * x - 2.0 * x * x * x;
            assert!((incomplete_beta(2.0, 2.0, x) - e2).abs() < 1e-14, "{x}");
        }
        // Round trip in the reference coordinate, the tails included (absolute 1e-14).
        for xi in [-0.999, -0.5, 0.0, 0.5, 0.999, 1.0 - 2e-12] {
            let back = 2.0 * incomplete_beta(2.0, 5.0, beta_of_reference(2.0, 5.0, xi)) - 1.0;
            assert!((back - xi).abs() < 1e-14, "{xi}: {back}");
        }
        // Each tail inverted from its own probability: 1 - I_x(2, 5) = P(Bin(6, x) <= 1) =
        // (1 - x)^5 (1 + 5 x) (A&S 26.5.24 for integer shapes): the upper-tail probability
        // 1e-12 is met to 1e-9 relative (through 1 - I it would be lost to rounding).
        let xi = 1.0 - 2e-12;
        // The tail the rounded xi stands for (1 - 2e-12 is not exact in f64).
        let q = 0.5 * (1.0 - xi);
        let x = beta_of_reference(2.0, 5.0, xi);
        let tail = (1.0 - x).powi(5) * (1.0 + 5.0 * x);
        assert!((tail / q - 1.0).abs() < 1e-9, "{x}: {tail} vs {q}");
    }
}
