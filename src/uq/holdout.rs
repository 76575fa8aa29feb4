//! Hold-out errors of a polynomial chaos on nested grids, and which orders a grid integrates
//! exactly.
//!
//! # Hold-out error
//!
//! The Gauss-Patterson Smolyak grids are nested: the grid of level l + 1 is the grid of level l
//! plus new points (`SparseGrid::new_at_level(l + 1)`). The chaos fitted at level l never saw
//! those points, so its residual there is an out-of-sample error that costs no extra run:
//!
//! ```text
//! r_k  = u_l(xi_k) - y_k                   k in the points new at level l + 1
//! RMS  = sqrt( (1/n_new) sum_k r_k^2 )     per output, in the output's unit
//! ```
//!
//! The points are not a sample of the input measure (a sparse grid's new points sit on
//! low-dimensional faces near the axes), so the RMS is an indicator of the L2 error, not an
//! estimate of it: it is zero to round-off exactly when the function lies in the span of the
//! basis on those points (Gerstner & Griebel 1998 use the same surplus idea for adaptivity).
//! [`crate::study::convergence`] scales it by the output's standard deviation.
//!
//! # Exact integration of the basis
//!
//! Pseudo-spectral projection on order P is aliasing-free only when the grid integrates every
//! product of two basis functions exactly, i.e. the discrete Gram matrix is the identity to
//! [`GRAM_TOLERANCE`] ([`super::pce`]). [`gram_checks`] reports that test for a range of
//! orders at one grid, for the tables that say where a level stops resolving an order.

use super::multi_index::Basis;
use super::pce::{Pce, Projector, GRAM_TOLERANCE};
use super::sparse_grid::SparseGrid;
use super::UqError;
use faer::MatRef;
use serde::Serialize;
use std::ops::RangeInclusive;

/// Root-mean-square residual of every output of `pce` at held-out points: `points` row-major
/// (`n x dim`, on [-1, 1]^d), `values` `n x n_outputs` (the model's outputs there). A
/// non-finite value gives a non-finite RMS for its output (never silently dropped). Errors
/// when the shapes disagree or no point is given.
pub fn holdout_rms(
    pce: &Pce,
    points: &[f64],
    values: MatRef<'_, f64>,
) -> Result<Vec<f64>, UqError> {
    let d = pce.basis().dim();
    if points.len() != values.nrows() * d {
        return Err(UqError::Shape {
            what: "coordinates of the hold-out points (points x dimension)",
            expected: values.nrows() * d,
            found: points.len(),
        });
    }
    if values.ncols() != pce.n_outputs() {
        return Err(UqError::Shape {
            what: "columns of the hold-out values (one per output of the chaos)",
            expected: pce.n_outputs(),
            found: values.ncols(),
        });
    }
    if values.nrows() == 0 {
        return Err(UqError::Invalid {
            what: "hold-out set",
            value: "0 points".into(),
            allowed: "at least one point",
        });
    }
    let predicted = pce.evaluate(points);
    let n = values.nrows() as f64;
    Ok((0..values.ncols())
        .map(|o| {
            let ss: f64 = (0..values.nrows())
                .map(|k| (predicted[(k, o)] - values[(k, o)]).powi(2))
                .sum();
            (ss / n).sqrt()
        })
        .collect())
}

/// The discrete Gram test of one total order on one grid.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct GramCheck {
    pub order: usize,
    /// Terms of the total-degree basis.
    pub terms: usize,
    /// `max |G - I|`.
    pub deviation: f64,
    /// `deviation <= GRAM_TOLERANCE`: the grid integrates every product of two basis functions
    /// exactly, so the projection is aliasing-free.
    pub exact: bool,
}

/// The Gram test of every order in `orders` on `grid`.
pub fn gram_checks(
    grid: &SparseGrid,
    orders: RangeInclusive<usize>,
) -> Result<Vec<GramCheck>, UqError> {
    orders
        .map(|p| {
            let basis = Basis::total_degree(grid.dim(), p)?;
            let terms = basis.len();
            let deviation = Projector::for_grid(basis, grid)?.gram_deviation();
            Ok(GramCheck {
                order: p,
                terms,
                deviation,
                exact: deviation <= GRAM_TOLERANCE,
            })
        })
        .collect()
}
