//! Karhunen-Loève expansion of a correlation kernel on an interval, by the Nyström method.
//!
//! ```text
//! Fredholm eigenproblem (second kind):  int_a^b k(x, y) r_i(y) dy = lambda_i r_i(x)
//! Gaussian kernel:                      k(x, y) = exp(-(x - y)^2 / (2 Cl^2))
//! Nyström on n Gauss-Legendre nodes y_j with weights w_j:
//!     sum_j w_j k(y_l, y_j) r(y_j) = lambda r(y_l)
//! symmetrised with v_j = sqrt(w_j) r(y_j):   B v = lambda v,   B_lj = sqrt(w_l) k(y_l, y_j) sqrt(w_j)
//! eigenfunctions anywhere (Nyström interpolation):  r_i(x) = (1/lambda_i) sum_j w_j k(x, y_j) r_i(y_j)
//! orthonormal:  int_a^b r_i r_j dx = delta_ij   (exactly so in the discrete inner product)
//! trace:        sum_i lambda_i = int_a^b k(x, x) dx = b - a  (for a correlation kernel)
//! field:        c(x, xi) = mu(x) + sigma(x) sum_{i=1..m} sqrt(lambda_i) r_i(x) xi_i
//! ```
//!
//! With `xi_i` of zero mean and unit variance, `Var c(x) = sigma(x)^2 sum_i lambda_i r_i(x)^2`,
//! and the fraction of the field's variance (integrated over the interval) kept by m modes is
//! `sum_{i<=m} lambda_i / (b - a)`.
//!
//! Sign convention: each eigenfunction is made positive at the left end of the interval (or,
//! if it nearly vanishes there, at its largest-magnitude node), so results are reproducible.
//!
//! Reference: R. G. Ghanem & P. D. Spanos, "Stochastic Finite Elements: A Spectral Approach"
//! (1991), ch. 2; SPEC §3 (Cl = l/3, m = 3, xi_i ~ U(-sqrt 3, sqrt 3)).

use super::quadrature::gauss_legendre_on;
use super::UqError;
use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::{self_adjoint_evd, self_adjoint_evd_scratch, ComputeEigenvectors};
use faer::{Mat, Par};

/// A correlation kernel (closed set: add variants as needed).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Kernel {
    /// `exp(-(x - y)^2 / (2 Cl^2))`, `Cl` > 0 the correlation length.
    Gaussian { corr_length: f64 },
    /// `exp(-|x - y| / Cl)`.
    Exponential { corr_length: f64 },
}

impl Kernel {
    /// `k(x, y)`.
    pub fn eval(&self, x: f64, y: f64) -> f64 {
        match *self {
            Kernel::Gaussian { corr_length } => {
                let z = (x - y) / corr_length;
                (-0.5 * z * z).exp()
            }
            Kernel::Exponential { corr_length } => (-(x - y).abs() / corr_length).exp(),
        }
    }

    fn corr_length(&self) -> f64 {
        match *self {
            Kernel::Gaussian { corr_length } | Kernel::Exponential { corr_length } => corr_length,
        }
    }
}

/// A discretised Karhunen-Loève expansion on [a, b].
#[derive(Clone, Debug)]
pub struct KarhunenLoeve {
    kernel: Kernel,
    a: f64,
    b: f64,
    nodes: Vec<f64>,
    weights: Vec<f64>,
    /// Eigenvalues, decreasing.
    eigenvalues: Vec<f64>,
    /// `modes[i][j] = r_i(y_j)`, for the modes kept (all n).
    modes: Vec<Vec<f64>>,
}

impl KarhunenLoeve {
    /// Nyström discretisation with `n_nodes` Gauss-Legendre nodes on [a, b].
    pub fn new(kernel: Kernel, a: f64, b: f64, n_nodes: usize) -> Result<Self, UqError> {
        if !(a.is_finite() && b.is_finite() && a < b) {
            return Err(UqError::Invalid {
                what: "KL interval",
                value: format!("[{a}, {b}]"),
                allowed: "finite a < b",
            });
        }
        let cl = kernel.corr_length();
        if !(cl.is_finite() && cl > 0.0) {
            return Err(UqError::Invalid {
                what: "correlation length",
                value: cl.to_string(),
                allowed: "finite and > 0",
            });
        }
        if !(1..=2000).contains(&n_nodes) {
            return Err(UqError::Invalid {
                what: "number of Nyström nodes",
                value: n_nodes.to_string(),
                allowed: "1..=2000",
            });
        }
        let rule = gauss_legendre_on(n_nodes, a, b);
        let n = n_nodes;
        let sw: Vec<f64> = rule.weights.iter().map(|w| w.sqrt()).collect();
        let bmat = Mat::<f64>::from_fn(n, n, |l, j| {
            sw[l] * kernel.eval(rule.nodes[l], rule.nodes[j]) * sw[j]
        });
        let mut s = Diag::<f64>::zeros(n);
        let mut u = Mat::<f64>::zeros(n, n);
        let par = Par::Seq;
        let mut mem = MemBuffer::new(self_adjoint_evd_scratch::<f64>(
            n,
            ComputeEigenvectors::Yes,
            par,
            Default::default(),
        ));
        self_adjoint_evd(
            bmat.as_ref(),
            s.as_mut(),
            Some(u.as_mut()),
            par,
            MemStack::new(&mut mem),
            Default::default(),
        )
        .map_err(|e| UqError::Eigen(format!("{e:?}")))?;
        // faer sorts eigenvalues increasingly: reverse.
        let mut eigenvalues = Vec::with_capacity(n);
        let mut modes = Vec::with_capacity(n);
        for c in (0..n).rev() {
            eigenvalues.push(s[c]);
            let mut r: Vec<f64> = (0..n).map(|j| u[(j, c)] / sw[j]).collect();
            let big = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let pivot = if r[0].abs() > 1e-6 * big {
                r[0]
            } else {
                r.iter()
                    .copied()
                    .fold(0.0f64, |m, v| if v.abs() > m.abs() { v } else { m })
            };
            if pivot < 0.0 {
                r.iter_mut().for_each(|v| *v = -*v);
            }
            modes.push(r);
        }
        Ok(KarhunenLoeve {
            kernel,
            a,
            b,
            nodes: rule.nodes,
            weights: rule.weights,
            eigenvalues,
            modes,
        })
    }

    /// The kernel.
    pub fn kernel(&self) -> Kernel {
        self.kernel
    }

    /// The interval.
    pub fn interval(&self) -> (f64, f64) {
        (self.a, self.b)
    }

    /// All Nyström eigenvalues, decreasing (the smallest may be ~1e-16 or slightly negative
    /// for a smooth kernel: round-off).
    pub fn eigenvalues(&self) -> &[f64] {
        &self.eigenvalues
    }

    /// Trace of the kernel operator, `int_a^b k(x, x) dx` (= b - a for a correlation kernel).
    pub fn trace(&self) -> f64 {
        self.nodes
            .iter()
            .zip(&self.weights)
            .map(|(&x, &w)| w * self.kernel.eval(x, x))
            .sum()
    }

    /// Fraction of the variance kept by the first `m` modes: `sum_{i<m} lambda_i / trace`.
    pub fn variance_fraction(&self, m: usize) -> f64 {
        self.eigenvalues.iter().take(m).sum::<f64>() / self.trace()
    }

    /// Eigenfunction `r_i` (0-based, by decreasing eigenvalue) at any `x` in [a, b], by Nyström
    /// interpolation. Returns NaN for `i` out of range.
    pub fn eigenfunction(&self, i: usize, x: f64) -> f64 {
        let (Some(&lambda), Some(r)) = (self.eigenvalues.get(i), self.modes.get(i)) else {
            return f64::NAN;
        };
        let s: f64 = self
            .nodes
            .iter()
            .zip(&self.weights)
            .zip(r)
            .map(|((&y, &w), &rv)| w * self.kernel.eval(x, y) * rv)
            .sum();
        s / lambda
    }

    /// Eigenfunction values at the Nyström nodes.
    pub fn mode_at_nodes(&self, i: usize) -> Option<&[f64]> {
        self.modes.get(i).map(|v| v.as_slice())
    }

    /// The Nyström nodes and weights.
    pub fn nodes(&self) -> (&[f64], &[f64]) {
        (&self.nodes, &self.weights)
    }

    /// `sum_{i < xi.len()} sqrt(lambda_i) r_i(x) xi_i`: the standardised fluctuation at x.
    pub fn fluctuation(&self, x: f64, xi: &[f64]) -> f64 {
        xi.iter()
            .enumerate()
            .map(|(i, &z)| self.eigenvalues[i].max(0.0).sqrt() * self.eigenfunction(i, x) * z)
            .sum()
    }

    /// The field `mu + sigma sum_i sqrt(lambda_i) r_i(x) xi_i` at x, with `mu = mu(x)`,
    /// `sigma = sigma(x)` given by the caller; `xi.len()` modes (at most the node count).
    pub fn realise(&self, x: f64, mu: f64, sigma: f64, xi: &[f64]) -> Result<f64, UqError> {
        if xi.len() > self.eigenvalues.len() {
            return Err(UqError::Shape {
                what: "number of KL variables (at most the Nyström node count)",
                expected: self.eigenvalues.len(),
                found: xi.len(),
            });
        }
        Ok(mu + sigma * self.fluctuation(x, xi))
    }

    /// Pointwise variance of the truncated standardised field, `sum_{i<m} lambda_i r_i(x)^2`.
    pub fn truncated_variance(&self, x: f64, m: usize) -> f64 {
        (0..m.min(self.eigenvalues.len()))
            .map(|i| self.eigenvalues[i] * self.eigenfunction(i, x).powi(2))
            .sum()
    }
}
