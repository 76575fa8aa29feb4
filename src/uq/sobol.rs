//! Moments, Sobol' indices and correlations from polynomial-chaos coefficients.
//!
//! For an orthonormal basis `u(xi) ~ sum_alpha c_alpha Phi_alpha(xi)` (Sudret 2008, "Global
//! sensitivity analysis using polynomial chaos expansions", Reliab. Eng. Syst. Saf. 93, §3):
//!
//! ```text
//! E[u] = c_0,                 Var[u] = D = sum_{alpha != 0} c_alpha^2
//! S_i   = sum_{alpha : supp(alpha) = {i}}    c_alpha^2 / D        first order
//! S_ij  = sum_{alpha : supp(alpha) = {i, j}} c_alpha^2 / D        second order (pure interaction)
//! S_Ti  = sum_{alpha : alpha_i > 0}          c_alpha^2 / D        total
//! S^c_ij = S_i + S_j + S_ij                                        closed index of {i, j}
//! rho(u, xi_i) = Cov(u, xi_i) / (std_u std_xi) = c_{e_i} / std_u   (phi_1 = sqrt(3) xi,
//!                                                                  std_xi = 1/sqrt(3))
//! ```
//!
//! `supp(alpha) = { j : alpha_j > 0 }`; the indices are those of the Sobol'-Hoeffding
//! decomposition (Sobol' 1993). The correlation with the physical input `X_i` equals that with
//! `xi_i`, the map being affine and increasing. For an output of zero variance every index and
//! correlation is reported as 0.

use super::multi_index::Basis;
use serde::Serialize;

/// The label of input `x`'s first-order index in tables, CSV headers and legends: `S1_x`.
/// Never a bare `S_x`: in the literature `S_T` is the total index (Homma & Saltelli 1996).
pub fn first_label(x: &str) -> String {
    format!("S1_{x}")
}

/// The label of the second-order index of inputs `x` and `y`: `S2_x_y`.
pub fn second_label(x: &str, y: &str) -> String {
    format!("S2_{x}_{y}")
}

/// The label of input `x`'s total index: `ST_x`.
pub fn total_label(x: &str) -> String {
    format!("ST_{x}")
}

/// Statistics of one output.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OutputStatistics {
    pub mean: f64,
    pub variance: f64,
    pub std: f64,
    /// First-order indices S_i, one per input.
    pub first: Vec<f64>,
    /// Second-order (pure interaction) indices S_ij, `d x d`, symmetric, zero diagonal.
    pub second: Vec<Vec<f64>>,
    /// Total indices S_Ti.
    pub total: Vec<f64>,
    /// Correlation of the output with each input.
    pub correlation: Vec<f64>,
}

impl OutputStatistics {
    /// Closed second-order index of {i, j}: S_i + S_j + S_ij (i != j).
    pub fn closed_second(&self, i: usize, j: usize) -> f64 {
        self.first[i] + self.first[j] + self.second[i][j]
    }
}

/// The class of each basis term, computed once per basis.
#[derive(Clone, Debug)]
pub struct TermClasses {
    dim: usize,
    /// For each term: its support (inputs with alpha_j > 0).
    support: Vec<Vec<usize>>,
    /// Term index of e_i, if the basis has order >= 1.
    linear: Vec<Option<usize>>,
}

impl TermClasses {
    /// Classifies the terms of a basis.
    pub fn new(basis: &Basis) -> Self {
        let dim = basis.dim();
        let support = basis
            .terms()
            .map(|a| (0..dim).filter(|&j| a[j] > 0).collect())
            .collect();
        let linear = (0..dim)
            .map(|i| {
                let mut e = vec![0u8; dim];
                e[i] = 1;
                basis.position(&e)
            })
            .collect();
        TermClasses {
            dim,
            support,
            linear,
        }
    }

    /// Statistics of one output from its coefficients (`coefficients.len()` = number of terms).
    pub fn statistics(&self, coefficients: &[f64]) -> OutputStatistics {
        let d = self.dim;
        let mut first = vec![0.0; d];
        let mut second = vec![vec![0.0; d]; d];
        let mut total = vec![0.0; d];
        let mut variance = 0.0;
        for (c, supp) in coefficients.iter().zip(&self.support).skip(1) {
            let c2 = c * c;
            variance += c2;
            match supp.as_slice() {
                [i] => first[*i] += c2,
                [i, j] => {
                    second[*i][*j] += c2;
                    second[*j][*i] += c2;
                }
                _ => {}
            }
            for &i in supp {
                total[i] += c2;
            }
        }
        let std = variance.sqrt();
        let mut correlation: Vec<f64> = self
            .linear
            .iter()
            .map(|t| t.map_or(0.0, |t| coefficients[t]))
            .collect();
        if variance > 0.0 {
            let inv = 1.0 / variance;
            first.iter_mut().for_each(|v| *v *= inv);
            total.iter_mut().for_each(|v| *v *= inv);
            second.iter_mut().flatten().for_each(|v| *v *= inv);
            correlation.iter_mut().for_each(|v| *v /= std);
        } else {
            correlation.iter_mut().for_each(|v| *v = 0.0);
        }
        OutputStatistics {
            mean: coefficients.first().copied().unwrap_or(0.0),
            variance,
            std,
            first,
            second,
            total,
            correlation,
        }
    }
}

/// Largest absolute differences between the statistics of one output at two levels.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StatisticsDiff {
    pub mean: f64,
    pub std: f64,
    /// `|mean_a - mean_b| / max(|mean_b|, std_b)`: the mean change in units of its scale.
    pub mean_relative: f64,
    /// `|std_a - std_b| / std_b`.
    pub std_relative: f64,
    pub first: f64,
    pub second: f64,
    pub total: f64,
    pub correlation: f64,
}

impl StatisticsDiff {
    /// Differences of `a` (e.g. the coarser level) against `b` (the finer one).
    pub fn between(a: &OutputStatistics, b: &OutputStatistics) -> Self {
        fn max_abs(x: &[f64], y: &[f64]) -> f64 {
            x.iter()
                .zip(y)
                .map(|(p, q)| (p - q).abs())
                .fold(0.0, f64::max)
        }
        let scale = b.mean.abs().max(b.std);
        let rel = |v: f64, s: f64| if s > 0.0 { v / s } else { v };
        let second = a
            .second
            .iter()
            .zip(&b.second)
            .map(|(x, y)| max_abs(x, y))
            .fold(0.0, f64::max);
        StatisticsDiff {
            mean: (a.mean - b.mean).abs(),
            std: (a.std - b.std).abs(),
            mean_relative: rel((a.mean - b.mean).abs(), scale),
            std_relative: rel((a.std - b.std).abs(), b.std),
            first: max_abs(&a.first, &b.first),
            second,
            total: max_abs(&a.total, &b.total),
            correlation: max_abs(&a.correlation, &b.correlation),
        }
    }
}
