//! Non-intrusive uncertainty quantification (SPEC §3, §4).
//!
//! The pipeline a study runs, each step a pure function of its inputs:
//!
//! ```text
//! inputs X_j ~ U(a_j, b_j)  --distribution-->  xi_j in [-1, 1]
//! SparseGrid::new(d, level, Rule::GaussPatterson)   points xi_k, weights w_k (sum 1), keys
//! run the model at each point                        u_k (n_points x n_outputs)
//! Projector::new(Basis::total_degree(d, P), grid)    checks the discrete Gram matrix
//! projector.project(U)                               c_alpha = sum_k w_k u_k phi_alpha(xi_k)
//! pce.statistics()                                   mean, variance, Sobol' indices, correlations
//! ```
//!
//! - [`quadrature`]: Gauss-Legendre and nested Gauss-Patterson rules (Patterson 1968).
//! - [`sparse_grid`]: Smolyak combination of nested rules (Smolyak 1963; Gerstner & Griebel
//!   1998), stable integer keys, level-by-level ordering; Gauss-Legendre tensor grids.
//! - [`adaptive`]: dimension-adaptive sparse grids on the same rules (Gerstner & Griebel
//!   2003): index sets, combination weights, refinement generation by generation, the chaos of
//!   an anisotropic index set.
//! - [`distribution`]: input marginals (uniform, normal, truncated normal, lognormal, beta)
//!   and their isoprobabilistic map to the one reference variable U(-1, 1);
//!   [`special`]: the normal and incomplete-beta functions it needs.
//! - [`legendre`], [`multi_index`]: orthonormal Legendre polynomials, total-degree sets.
//! - [`pce`]: pseudo-spectral projection, surrogate evaluation, sampling, densities.
//! - [`sobol`]: moments, Sobol' indices and correlations from coefficients (Sudret 2008),
//!   the difference of two sets of them (a level's change).
//! - [`holdout`]: a level's chaos evaluated at the points the next level adds (no extra runs);
//!   the discrete Gram test of a range of orders on one grid.
//! - [`kl`]: Karhunen-Loève expansion of a correlation kernel (Ghanem & Spanos 1991).

pub mod adaptive;
pub mod distribution;
mod gauss_patterson_table;
pub mod holdout;
pub mod kl;
pub mod legendre;
pub mod multi_index;
pub mod pce;
pub mod quadrature;
pub mod rng;
pub mod sobol;
pub mod sparse_grid;
pub mod special;

pub use distribution::Distribution;
pub use kl::{KarhunenLoeve, Kernel};
pub use multi_index::Basis;
pub use pce::{Density, Pce, Projector};
pub use sobol::{OutputStatistics, StatisticsDiff};
pub use sparse_grid::{PointKey, Rule, SparseGrid};

/// Errors of the UQ layer. Each names the offending quantity, its value and what is allowed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum UqError {
    #[error("dimension {dim} is not supported: allowed 1..={max}")]
    Dimension { dim: usize, max: usize },
    #[error("level {level} is not supported for the {rule} rule: allowed {min}..={max}")]
    Level {
        level: usize,
        rule: &'static str,
        min: usize,
        max: usize,
    },
    #[error("the grid would have {points} points, more than the limit {limit}")]
    TooManyPoints { points: u128, limit: u128 },
    #[error("{what}: expected {expected}, found {found}")]
    Shape {
        what: &'static str,
        expected: usize,
        found: usize,
    },
    #[error("invalid {what}: {value} ({allowed})")]
    Invalid {
        what: &'static str,
        value: String,
        allowed: &'static str,
    },
    #[error(
        "the design cannot resolve a polynomial chaos of total order {order} in {dim} dimensions: \
         the discrete Gram matrix deviates from the identity by {deviation:.2e} (tolerance \
         {tolerance:.0e}); {advice}"
    )]
    OrderNotResolved {
        dim: usize,
        order: usize,
        deviation: f64,
        tolerance: f64,
        advice: String,
    },
    #[error("eigen-decomposition failed: {0}")]
    Eigen(String),
}
