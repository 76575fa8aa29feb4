//! Input marginals and their map to the reference variable of the polynomial chaos.
//!
//! # One reference variable: an isoprobabilistic transform
//!
//! Every input `X_j`, whatever its family, is written as a function of one reference ("germ")
//! variable `xi_j ~ U(-1, 1)` through its CDF `F_j` (the marginal case of the Rosenblatt
//! transform, Rosenblatt 1952; Sudret 2008 §2):
//!
//! ```text
//! X = F^-1((1 + xi) / 2),        xi = 2 F(X) - 1
//! uniform U(a, b)              X = (a + b)/2 + (b - a)/2 xi                    (linear, exact)
//! normal N(m, s^2)             X = m + s Phi^-1((1 + xi)/2)
//! truncated normal on [a, b]   X = m + s Phi^-1(Phi(alpha) + (1 + xi)/2 (Phi(beta) - Phi(alpha))),
//!                              alpha = (a - m)/s, beta = (b - m)/s
//! lognormal LN(mu, sigma^2)    X = exp(mu + sigma Phi^-1((1 + xi)/2))
//! beta(p, q) on [a, b]         X = a + (b - a) I^-1_{(1 + xi)/2}(p, q)
//! ```
//!
//! The chaos is then always Legendre in xi and the quadrature always the nested Gauss-Patterson
//! sparse grid, for every family. Why not the Askey scheme (Hermite for the normal, Jacobi for
//! the beta; Xiu & Karniadakis 2002)? The whole study pipeline — the grids' keys and their
//! level-by-level reuse of runs, the sparse-grid interpolant of the warm start, the hold-out
//! errors, the surrogate, the scans, the workbench's axes — works on one bounded reference cube
//! [-1, 1]^d, and Gauss-Patterson rules nest for every input on it, so a normal input reuses
//! its points across levels without a second nested family (the Genz-Keister rules a Hermite
//! germ would need). The price is convergence: for a normal or lognormal input the map
//! `Phi^-1` is singular at xi = ±1, so a smooth model's chaos converges algebraically rather
//! than spectrally in that input (`tests/uq_distributions.rs` measures it against exact Sobol'
//! indices), and the grid never reaches beyond the image of the outermost Gauss-Patterson node
//! (`xi = ±0.999982`, ±4.29 standard deviations of a normal input, at level 7; see
//! [`Distribution::support`]). The same holds for the beta with shapes away from 1.
//!
//! Correlated inputs are not offered: a Gaussian copula (Nataf transform) would make the
//! inputs dependent functions of several xi, and the Sobol' indices of the chaos would no
//! longer be those of independent inputs (Sudret 2008 assumes independence); the case files
//! keep each input on its own.
//!
//! The KL variables of SPEC §3 (zero mean, unit variance, uniform) are
//! `Distribution::uniform(-sqrt(3), sqrt(3))`, see [`Distribution::unit_uniform`].
//!
//! References: M. Rosenblatt, Ann. Math. Stat. 23 (1952) 470-472; B. Sudret, Reliab. Eng.
//! Syst. Saf. 93 (2008) 964-979; D. Xiu & G. Karniadakis, SIAM J. Sci. Comput. 24 (2002) 619.

use super::quadrature::{gp_node, GP_MAX_POINTS};
use super::special::{
    beta_of_reference, incomplete_beta, normal_cdf, normal_lower_quantile, normal_of_reference,
    normal_pdf, reference_of_normal,
};
use super::UqError;

/// The reference variable of an input and its polynomial family.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Germ {
    /// `xi ~ U(-1, 1)`, Legendre polynomials, Gauss-Legendre / Gauss-Patterson rules.
    UniformLegendre,
}

/// A marginal distribution of one input.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "family", rename_all = "snake_case")]
pub enum Distribution {
    /// Uniform on [a, b], a < b.
    Uniform { a: f64, b: f64 },
    /// Normal with mean and standard deviation std > 0.
    Normal { mean: f64, std: f64 },
    /// The normal N(mean, std^2) conditioned on [a, b].
    TruncatedNormal { mean: f64, std: f64, a: f64, b: f64 },
    /// `exp(N(mu, sigma^2))`.
    Lognormal { mu: f64, sigma: f64 },
    /// Beta with shapes p, q > 0 on [a, b] (density ~ (x - a)^(p-1) (b - x)^(q-1)).
    Beta { p: f64, q: f64, a: f64, b: f64 },
}

fn invalid(what: &'static str, value: String, allowed: &'static str) -> UqError {
    UqError::Invalid {
        what,
        value,
        allowed,
    }
}

fn finite_positive(x: f64) -> bool {
    x.is_finite() && x > 0.0
}

/// The outermost node of the 127-point Gauss-Patterson rule: no grid point lies beyond it.
fn outermost_node() -> f64 {
    gp_node((GP_MAX_POINTS - 1) as u8).unwrap_or(1.0)
}

impl Distribution {
    /// Uniform on [a, b]; rejects a >= b and non-finite bounds.
    pub fn uniform(a: f64, b: f64) -> Result<Self, UqError> {
        if !(a.is_finite() && b.is_finite() && a < b) {
            return Err(invalid(
                "uniform bounds",
                format!("[{a}, {b}]"),
                "finite a < b",
            ));
        }
        Ok(Distribution::Uniform { a, b })
    }

    /// Uniform with mean `mean` and standard deviation `std` > 0: on mean ± sqrt(3) std.
    pub fn uniform_mean_std(mean: f64, std: f64) -> Result<Self, UqError> {
        let h = 3f64.sqrt() * std;
        Self::uniform(mean - h, mean + h)
    }

    /// Uniform with zero mean and unit variance: on [-sqrt(3), sqrt(3)] (the KL variables).
    pub fn unit_uniform() -> Self {
        let h = 3f64.sqrt();
        Distribution::Uniform { a: -h, b: h }
    }

    /// Normal N(mean, std^2), std > 0.
    pub fn normal(mean: f64, std: f64) -> Result<Self, UqError> {
        if !(mean.is_finite() && finite_positive(std)) {
            return Err(invalid(
                "normal parameters",
                format!("mean {mean}, std {std}"),
                "a finite mean and a finite std > 0",
            ));
        }
        Ok(Distribution::Normal { mean, std })
    }

    /// The normal N(mean, std^2) truncated to [a, b], a < b, with at least 1e-12 of the
    /// normal's probability inside.
    pub fn truncated_normal(mean: f64, std: f64, a: f64, b: f64) -> Result<Self, UqError> {
        Self::normal(mean, std)?;
        if !(a.is_finite() && b.is_finite() && a < b) {
            return Err(invalid(
                "truncation bounds",
                format!("[{a}, {b}]"),
                "finite a < b",
            ));
        }
        let d = Distribution::TruncatedNormal { mean, std, a, b };
        if !(d.mass() > 1e-12) {
            return Err(invalid(
                "truncation bounds",
                format!("[{a}, {b}] for mean {mean}, std {std}"),
                "bounds that keep a probability > 1e-12 of the normal inside",
            ));
        }
        Ok(d)
    }

    /// The lognormal with mean `mean` > 0 and standard deviation `std` > 0 (of X itself):
    /// `sigma^2 = ln(1 + (std/mean)^2)`, `mu = ln(mean) - sigma^2 / 2`.
    pub fn lognormal_mean_std(mean: f64, std: f64) -> Result<Self, UqError> {
        if !(finite_positive(mean) && finite_positive(std)) {
            return Err(invalid(
                "lognormal mean and std",
                format!("mean {mean}, std {std}"),
                "a mean > 0 and a std > 0",
            ));
        }
        let s2 = (std / mean).powi(2).ln_1p();
        Ok(Distribution::Lognormal {
            mu: mean.ln() - 0.5 * s2,
            sigma: s2.sqrt(),
        })
    }

    /// Beta with shapes p, q > 0 on [a, b], a < b.
    pub fn beta(p: f64, q: f64, a: f64, b: f64) -> Result<Self, UqError> {
        if !(finite_positive(p) && finite_positive(q)) {
            return Err(invalid("beta shapes", format!("({p}, {q})"), "shapes > 0"));
        }
        if !(a.is_finite() && b.is_finite() && a < b) {
            return Err(invalid(
                "beta bounds",
                format!("[{a}, {b}]"),
                "finite a < b",
            ));
        }
        Ok(Distribution::Beta { p, q, a, b })
    }

    /// The family's name in case files.
    pub fn family(&self) -> &'static str {
        match self {
            Distribution::Uniform { .. } => "uniform",
            Distribution::Normal { .. } => "normal",
            Distribution::TruncatedNormal { .. } => "truncated_normal",
            Distribution::Lognormal { .. } => "lognormal",
            Distribution::Beta { .. } => "beta",
        }
    }

    /// The reference variable and polynomial family (one for every family: see the module
    /// docs).
    pub fn germ(&self) -> Germ {
        match self {
            Distribution::Uniform { .. }
            | Distribution::Normal { .. }
            | Distribution::TruncatedNormal { .. }
            | Distribution::Lognormal { .. }
            | Distribution::Beta { .. } => Germ::UniformLegendre,
        }
    }

    /// Phi(beta) - Phi(alpha) of a truncated normal (1 for the others).
    fn mass(&self) -> f64 {
        match *self {
            Distribution::TruncatedNormal { mean, std, a, b } => {
                let (al, be) = ((a - mean) / std, (b - mean) / std);
                // Each difference from the tail it is small in.
                if al > 0.0 {
                    normal_cdf(-al) - normal_cdf(-be)
                } else {
                    normal_cdf(be) - normal_cdf(al)
                }
            }
            Distribution::Uniform { .. }
            | Distribution::Normal { .. }
            | Distribution::Lognormal { .. }
            | Distribution::Beta { .. } => 1.0,
        }
    }

    /// Physical value of the reference coordinate `xi` in [-1, 1].
    pub fn to_physical(&self, xi: f64) -> f64 {
        match *self {
            Distribution::Uniform { a, b } => 0.5 * (a + b) + 0.5 * (b - a) * xi,
            Distribution::Normal { mean, std } => mean + std * normal_of_reference(xi),
            Distribution::Lognormal { mu, sigma } => (mu + sigma * normal_of_reference(xi)).exp(),
            Distribution::TruncatedNormal { mean, std, a, b } => {
                let (al, be) = ((a - mean) / std, (b - mean) / std);
                let u = 0.5 * (1.0 + xi);
                let z = self.mass();
                // Invert the smaller of the two tail probabilities.
                let low = normal_cdf(al) + u * z;
                let up = normal_cdf(-be) + (1.0 - u) * z;
                let zz = if low <= up {
                    normal_lower_quantile(low)
                } else {
                    -normal_lower_quantile(up)
                };
                (mean + std * zz).clamp(a, b)
            }
            Distribution::Beta { p, q, a, b } => a + (b - a) * beta_of_reference(p, q, xi),
        }
    }

    /// Reference coordinate of the physical value `x`.
    pub fn to_reference(&self, x: f64) -> f64 {
        match *self {
            Distribution::Uniform { a, b } => (2.0 * x - a - b) / (b - a),
            Distribution::Normal { mean, std } => reference_of_normal((x - mean) / std),
            Distribution::Lognormal { mu, sigma } => {
                if x <= 0.0 {
                    -1.0
                } else {
                    reference_of_normal((x.ln() - mu) / sigma)
                }
            }
            Distribution::TruncatedNormal { mean, std, a, b } => {
                let al = (a - mean) / std;
                let zz = (x.clamp(a, b) - mean) / std;
                2.0 * (normal_cdf(zz) - normal_cdf(al)) / self.mass() - 1.0
            }
            Distribution::Beta { p, q, a, b } => {
                2.0 * incomplete_beta(p, q, ((x - a) / (b - a)).clamp(0.0, 1.0)) - 1.0
            }
        }
    }

    /// Mean of the input.
    pub fn mean(&self) -> f64 {
        match *self {
            Distribution::Uniform { a, b } => 0.5 * (a + b),
            Distribution::Normal { mean, .. } => mean,
            Distribution::Lognormal { mu, sigma } => (mu + 0.5 * sigma * sigma).exp(),
            Distribution::TruncatedNormal { mean, std, a, b } => {
                let (al, be) = ((a - mean) / std, (b - mean) / std);
                mean + std * (normal_pdf(al) - normal_pdf(be)) / self.mass()
            }
            Distribution::Beta { p, q, a, b } => a + (b - a) * p / (p + q),
        }
    }

    /// Standard deviation of the input.
    pub fn std(&self) -> f64 {
        match *self {
            Distribution::Uniform { a, b } => (b - a) / 12f64.sqrt(),
            Distribution::Normal { std, .. } => std,
            Distribution::Lognormal { mu, sigma } => {
                ((sigma * sigma).exp_m1() * (2.0 * mu + sigma * sigma).exp()).sqrt()
            }
            Distribution::TruncatedNormal { mean, std, a, b } => {
                let (al, be) = ((a - mean) / std, (b - mean) / std);
                let z = self.mass();
                let (pa, pb) = (normal_pdf(al), normal_pdf(be));
                // phi(+-inf) = 0 and +-inf * 0 is taken as 0.
                let t = |x: f64, p: f64| if p == 0.0 { 0.0 } else { x * p };
                let r = (pa - pb) / z;
                (std * std * (1.0 + (t(al, pa) - t(be, pb)) / z - r * r)).sqrt()
            }
            Distribution::Beta { p, q, a, b } => {
                let s = p + q;
                (b - a) * (p * q / (s * s * (s + 1.0))).sqrt()
            }
        }
    }

    /// The smallest interval that holds every grid point: the support for the bounded
    /// families, and for the normal and the lognormal the images of the outermost
    /// Gauss-Patterson node `xi = ±0.999982` (mean ± 4.29 std for a normal), which no grid of
    /// any level passes.
    pub fn support(&self) -> (f64, f64) {
        match *self {
            Distribution::Uniform { a, b }
            | Distribution::TruncatedNormal { a, b, .. }
            | Distribution::Beta { a, b, .. } => (a, b),
            Distribution::Normal { .. } | Distribution::Lognormal { .. } => {
                let x = outermost_node();
                (self.to_physical(-x), self.to_physical(x))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_map_round_trip() {
        // KL variable: U(-sqrt 3, sqrt 3) has mean 0, std 1 (SPEC §3).
        let d = Distribution::unit_uniform();
        assert!(d.mean().abs() < 1e-15);
        assert!((d.std() - 1.0).abs() < 1e-15);
        assert!((d.to_physical(1.0) - 3f64.sqrt()).abs() < 1e-15);
        let u = Distribution::uniform(2.0, 6.0).expect("valid bounds");
        assert_eq!(u.to_physical(-1.0), 2.0);
        assert_eq!(u.to_reference(5.0), 0.5);
        assert!(Distribution::uniform(1.0, 1.0).is_err());
    }
}
