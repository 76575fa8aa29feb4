//! Pseudo-spectral projection onto an orthonormal Legendre chaos, surrogate evaluation,
//! conditional means, sampling and densities.
//!
//! ```text
//! c_alpha = E[u Phi_alpha] ~ sum_k w_k u(xi_k) Phi_alpha(xi_k)         (SPEC §4)
//! C (n_terms x n_out) = Phi^T W U,   Phi[k, alpha] = Phi_alpha(xi_k),  W = diag(w)
//! ```
//!
//! The projection of all outputs is one dense product (faer, `Par::Seq`: parallelism lives at
//! the sample level of a study, and the result does not depend on any thread count).
//!
//! # When a design resolves an order
//!
//! Pseudo-spectral projection is aliasing-free only if the quadrature integrates every product
//! of two basis functions exactly, i.e. if the discrete Gram matrix is the identity:
//!
//! ```text
//! G = Phi^T W Phi,   max_{alpha, beta} |G_alpha,beta - delta_alpha,beta| <= 1e-10
//! ```
//!
//! This is the criterion used ([`GRAM_TOLERANCE`]); [`required_level`] finds the smallest
//! Gauss-Patterson level meeting it for a (dim, order). Example: d = 3, P = 3 needs level 4
//! (SPEC uses level 5); d = 6, P = 3 needs level 4.
//!
//! # Conditional means
//!
//! ```text
//! E[u | xi_i = t] = sum_{alpha : supp(alpha) in {i}} c_alpha phi_{alpha_i}(t)
//! ```
//!
//! # Densities
//!
//! Surrogate samples at uniform random points (SplitMix64, seeded), then a Gaussian kernel
//! density estimate with Silverman's bandwidth `h = 0.9 min(s, IQR / 1.34) n^(-1/5)`
//! (Silverman 1986, eq. 3.31), or a histogram normalised to unit area.

use super::legendre::orthonormal_all;
use super::multi_index::Basis;
use super::rng::SplitMix64;
use super::sobol::{OutputStatistics, TermClasses};
use super::sparse_grid::{Rule, SparseGrid};
use super::UqError;
use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatRef, Par};

/// Largest deviation of the discrete Gram matrix from the identity for which a projection is
/// considered aliasing-free.
pub const GRAM_TOLERANCE: f64 = 1e-10;

/// A basis bound to a design: the weighted design matrix `W Phi`, ready to project outputs.
#[derive(Clone, Debug)]
pub struct Projector {
    basis: Basis,
    weighted_phi: Mat<f64>,
    gram_deviation: f64,
}

impl Projector {
    /// Binds `basis` to a design given as row-major points (`n x dim`) on [-1, 1]^d and
    /// weights summing to 1. Computes the Gram deviation; does not reject an unresolved order
    /// (see [`Projector::ensure_resolved`]).
    pub fn new(basis: Basis, points: &[f64], weights: &[f64]) -> Result<Self, UqError> {
        let d = basis.dim();
        if points.len() != weights.len() * d {
            return Err(UqError::Shape {
                what: "coordinates in the design (points x dimension)",
                expected: weights.len() * d,
                found: points.len(),
            });
        }
        if let Some(x) = points.iter().find(|x| x.is_nan() || x.abs() > 1.0) {
            return Err(UqError::Invalid {
                what: "reference coordinate",
                value: x.to_string(),
                allowed: "within [-1, 1]",
            });
        }
        let phi = basis.design_matrix(points);
        let mut weighted_phi = phi.clone();
        for (k, &w) in weights.iter().enumerate() {
            for t in 0..basis.len() {
                weighted_phi[(k, t)] *= w;
            }
        }
        Ok(Projector::with_map(basis, weighted_phi, &phi))
    }

    /// A projector from a given linear map `weighted_phi` (`n x terms`, `c = weighted_phi^T u`)
    /// on the design `points` (row-major, `n x dim`), e.g. the sparse pseudo-spectral map of
    /// an adaptive index set ([`crate::uq::adaptive::IndexSet::projection_matrix`]). Its Gram deviation
    /// is `max |weighted_phi^T Phi - I|`: 0 (to round-off) when the map reproduces the basis.
    pub fn from_map(basis: Basis, weighted_phi: Mat<f64>, points: &[f64]) -> Result<Self, UqError> {
        let n = weighted_phi.nrows();
        if weighted_phi.ncols() != basis.len() {
            return Err(UqError::Shape {
                what: "projection map columns (basis terms)",
                expected: basis.len(),
                found: weighted_phi.ncols(),
            });
        }
        if points.len() != n * basis.dim() {
            return Err(UqError::Shape {
                what: "design points (map rows x dimension)",
                expected: n * basis.dim(),
                found: points.len(),
            });
        }
        let phi = basis.design_matrix(points);
        Ok(Projector::with_map(basis, weighted_phi, &phi))
    }

    /// The projector of the map `weighted_phi` with its Gram deviation
    /// `max |weighted_phi^T phi - I|` against the design matrix `phi`.
    fn with_map(basis: Basis, weighted_phi: Mat<f64>, phi: &Mat<f64>) -> Self {
        let mut gram = Mat::<f64>::zeros(basis.len(), basis.len());
        matmul(
            gram.as_mut(),
            Accum::Replace,
            weighted_phi.transpose(),
            phi.as_ref(),
            1.0,
            Par::Seq,
        );
        let mut dev: f64 = 0.0;
        for a in 0..basis.len() {
            for b in 0..basis.len() {
                let target = if a == b { 1.0 } else { 0.0 };
                dev = dev.max((gram[(a, b)] - target).abs());
            }
        }
        Projector {
            basis,
            weighted_phi,
            gram_deviation: dev,
        }
    }

    /// Binds `basis` to a grid.
    pub fn for_grid(basis: Basis, grid: &SparseGrid) -> Result<Self, UqError> {
        if basis.dim() != grid.dim() {
            return Err(UqError::Shape {
                what: "basis dimension vs grid dimension",
                expected: grid.dim(),
                found: basis.dim(),
            });
        }
        Self::new(basis, grid.points(), grid.weights())
    }

    /// The basis.
    pub fn basis(&self) -> &Basis {
        &self.basis
    }

    /// Number of design points.
    pub fn n_points(&self) -> usize {
        self.weighted_phi.nrows()
    }

    /// `max |G - I|` of the discrete Gram matrix.
    pub fn gram_deviation(&self) -> f64 {
        self.gram_deviation
    }

    /// Errors with [`UqError::OrderNotResolved`] (naming the smallest Gauss-Patterson level
    /// that would do) if the Gram deviation exceeds [`GRAM_TOLERANCE`].
    pub fn ensure_resolved(&self) -> Result<(), UqError> {
        if self.gram_deviation <= GRAM_TOLERANCE {
            return Ok(());
        }
        let (dim, order) = (self.basis.dim(), self.basis.order());
        let advice = match required_level(dim, order) {
            Some(l) => {
                let n = SparseGrid::new(dim, l, Rule::GaussPatterson).map_or(0, |g| g.len());
                format!(
                    "a Gauss-Patterson sparse grid needs level {l} ({n} points) for this order, \
                     or a Gauss-Legendre tensor grid {} points per dimension",
                    order + 1
                )
            }
            None => format!(
                "no Gauss-Patterson level up to 7 resolves it; lower the order or use a \
                 Gauss-Legendre tensor grid with {} points per dimension",
                order + 1
            ),
        };
        Err(UqError::OrderNotResolved {
            dim,
            order,
            deviation: self.gram_deviation,
            tolerance: GRAM_TOLERANCE,
            advice,
        })
    }

    /// Projects `values` (`n_points x n_outputs`, any layout, e.g.
    /// `MatRef::from_row_major_slice`) onto the basis: `C = (W Phi)^T U`, one matmul.
    pub fn project(&self, values: MatRef<'_, f64>) -> Result<Pce, UqError> {
        if values.nrows() != self.n_points() {
            return Err(UqError::Shape {
                what: "rows of the output matrix (one per design point)",
                expected: self.n_points(),
                found: values.nrows(),
            });
        }
        let mut coefficients = Mat::<f64>::zeros(self.basis.len(), values.ncols());
        matmul(
            coefficients.as_mut(),
            Accum::Replace,
            self.weighted_phi.transpose(),
            values,
            1.0,
            Par::Seq,
        );
        Ok(Pce {
            classes: TermClasses::new(&self.basis),
            basis: self.basis.clone(),
            coefficients,
        })
    }
}

/// Smallest Gauss-Patterson level (1..=7) whose sparse grid resolves a total-order `order`
/// chaos in `dim` variables by the Gram criterion, or `None`.
pub fn required_level(dim: usize, order: usize) -> Option<usize> {
    let basis = Basis::total_degree(dim, order).ok()?;
    (1..=7).find(|&l| {
        SparseGrid::new(dim, l, Rule::GaussPatterson)
            .and_then(|g| Projector::for_grid(basis.clone(), &g))
            .is_ok_and(|p| p.gram_deviation() <= GRAM_TOLERANCE)
    })
}

/// A polynomial chaos expansion of several outputs on one basis.
#[derive(Clone, Debug)]
pub struct Pce {
    basis: Basis,
    classes: TermClasses,
    /// `n_terms x n_outputs`.
    coefficients: Mat<f64>,
}

impl Pce {
    /// A chaos from given coefficients (`n_terms x n_outputs`).
    pub fn from_coefficients(basis: Basis, coefficients: Mat<f64>) -> Result<Self, UqError> {
        if coefficients.nrows() != basis.len() {
            return Err(UqError::Shape {
                what: "rows of the coefficient matrix (one per basis term)",
                expected: basis.len(),
                found: coefficients.nrows(),
            });
        }
        Ok(Pce {
            classes: TermClasses::new(&basis),
            basis,
            coefficients,
        })
    }

    /// The basis.
    pub fn basis(&self) -> &Basis {
        &self.basis
    }

    /// Coefficients, `n_terms x n_outputs`.
    pub fn coefficients(&self) -> MatRef<'_, f64> {
        self.coefficients.as_ref()
    }

    /// Number of outputs.
    pub fn n_outputs(&self) -> usize {
        self.coefficients.ncols()
    }

    fn column(&self, output: usize) -> Vec<f64> {
        self.coefficients.col(output).iter().copied().collect()
    }

    /// Mean of an output (`c_0`).
    pub fn mean(&self, output: usize) -> f64 {
        self.coefficients[(0, output)]
    }

    /// Statistics of one output.
    pub fn output_statistics(&self, output: usize) -> OutputStatistics {
        self.classes.statistics(&self.column(output))
    }

    /// Statistics of every output, in column order.
    pub fn statistics(&self) -> Vec<OutputStatistics> {
        (0..self.n_outputs())
            .map(|o| self.output_statistics(o))
            .collect()
    }

    /// Surrogate values at row-major points (`n x dim`, on [-1, 1]^d): `n x n_outputs`.
    pub fn evaluate(&self, points: &[f64]) -> Mat<f64> {
        let phi = self.basis.design_matrix(points);
        let mut out = Mat::<f64>::zeros(phi.nrows(), self.n_outputs());
        matmul(
            out.as_mut(),
            Accum::Replace,
            phi.as_ref(),
            self.coefficients.as_ref(),
            1.0,
            Par::Seq,
        );
        out
    }

    /// Surrogate value of one output at one point.
    pub fn evaluate_output(&self, output: usize, xi: &[f64]) -> f64 {
        let phi = self.basis.evaluate(xi);
        phi.iter()
            .enumerate()
            .map(|(t, p)| p * self.coefficients[(t, output)])
            .sum()
    }

    /// `E[u | xi_input = t]` for each `t` in `ts` (reference coordinates in [-1, 1]).
    pub fn conditional_mean(&self, output: usize, input: usize, ts: &[f64]) -> Vec<f64> {
        let terms: Vec<(usize, usize)> = self
            .basis
            .terms()
            .enumerate()
            .filter(|(_, a)| a.iter().enumerate().all(|(j, &v)| j == input || v == 0))
            .map(|(t, a)| (t, usize::from(a[input])))
            .collect();
        let mut phi = vec![0.0; self.basis.order() + 1];
        ts.iter()
            .map(|&x| {
                orthonormal_all(x, &mut phi);
                terms
                    .iter()
                    .map(|&(t, deg)| self.coefficients[(t, output)] * phi[deg])
                    .sum()
            })
            .collect()
    }

    /// `n` surrogate samples of one output at independent uniform points of [-1, 1]^d drawn
    /// from SplitMix64 seeded with `seed`.
    pub fn sample(&self, output: usize, n: usize, seed: u64) -> Vec<f64> {
        let d = self.basis.dim();
        let mut rng = SplitMix64::new(seed);
        let coef = self.column(output);
        let mut xi = vec![0.0; d];
        let mut scratch = vec![0.0; d * (self.basis.order() + 1)];
        let mut phi = vec![0.0; self.basis.len()];
        (0..n)
            .map(|_| {
                xi.iter_mut().for_each(|x| *x = rng.next_symmetric());
                self.basis.evaluate_into(&xi, &mut scratch, &mut phi);
                phi.iter().zip(&coef).map(|(p, c)| p * c).sum()
            })
            .collect()
    }
}

/// A density on a grid of abscissae.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Density {
    pub x: Vec<f64>,
    pub density: Vec<f64>,
}

impl Density {
    /// Gaussian kernel density estimate on `n_grid` equispaced points spanning the samples
    /// +- 3 bandwidths, Silverman's bandwidth. Empty for fewer than 2 samples or non-finite
    /// values; a constant sample gives a single spike of bandwidth 1e-12 |x|.
    pub fn kde(samples: &[f64], n_grid: usize) -> Density {
        let n = samples.len();
        if n < 2 || n_grid < 2 || samples.iter().any(|x| !x.is_finite()) {
            return Density {
                x: Vec::new(),
                density: Vec::new(),
            };
        }
        let mut sorted = samples.to_vec();
        sorted.sort_by(f64::total_cmp);
        let mean = sorted.iter().sum::<f64>() / n as f64;
        let s =
            (sorted.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1) as f64).sqrt();
        let q = |p: f64| sorted[((n - 1) as f64 * p).round() as usize];
        let iqr = q(0.75) - q(0.25);
        let spread = if iqr > 0.0 { s.min(iqr / 1.34) } else { s };
        let mut h = 0.9 * spread * (n as f64).powf(-0.2);
        if h <= 0.0 {
            h = 1e-12 * mean.abs().max(1e-300);
        }
        let (lo, hi) = (sorted[0] - 3.0 * h, sorted[n - 1] + 3.0 * h);
        let x: Vec<f64> = (0..n_grid)
            .map(|i| lo + (hi - lo) * i as f64 / (n_grid - 1) as f64)
            .collect();
        let norm = 1.0 / (n as f64 * h * (2.0 * std::f64::consts::PI).sqrt());
        let density = x
            .iter()
            .map(|&xg| {
                sorted
                    .iter()
                    .map(|&xs| {
                        let z = (xg - xs) / h;
                        (-0.5 * z * z).exp()
                    })
                    .sum::<f64>()
                    * norm
            })
            .collect();
        Density { x, density }
    }

    /// Histogram with `bins` equal bins over the sample range, normalised to unit area;
    /// `x` holds the bin centres.
    pub fn histogram(samples: &[f64], bins: usize) -> Density {
        let finite: Vec<f64> = samples.iter().copied().filter(|x| x.is_finite()).collect();
        if finite.is_empty() || bins == 0 {
            return Density {
                x: Vec::new(),
                density: Vec::new(),
            };
        }
        let lo = finite.iter().copied().fold(f64::INFINITY, f64::min);
        let mut hi = finite.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        if hi <= lo {
            hi = lo + 1.0;
        }
        let width = (hi - lo) / bins as f64;
        let mut counts = vec![0usize; bins];
        for &v in &finite {
            let b = (((v - lo) / width) as usize).min(bins - 1);
            counts[b] += 1;
        }
        let norm = 1.0 / (finite.len() as f64 * width);
        Density {
            x: (0..bins).map(|b| lo + (b as f64 + 0.5) * width).collect(),
            density: counts.iter().map(|&c| c as f64 * norm).collect(),
        }
    }
}
