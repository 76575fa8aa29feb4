//! Dimension-adaptive sparse grids on the nested Gauss-Patterson rules (Gerstner & Griebel
//! 2003, "Dimension-adaptive tensor-product quadrature", Computing 71, 65-87).
//!
//! # Index sets and the combination technique
//!
//! A multi-index `k` (`k_j >= 1`, the Gauss-Patterson level in dimension `j`, 1..=7) names the
//! tensor rule `U^k = U^{k_1} (x) ... (x) U^{k_d}` and its difference rule
//! `D^k = (U^{k_1} - U^{k_1 - 1}) (x) ... (x) (U^{k_d} - U^{k_d - 1})` (`U^0 = 0`). For a
//! downward-closed set `I` (with `k` it holds every `k - e_j` with `k_j > 1`) the sparse rule
//! is the sum of its difference rules, the same as a combination of tensor rules:
//!
//! ```text
//! A_I = sum_{k in I} D^k = sum_{k in I} c_k U^k,   c_k = sum_{e in {0,1}^d, k + e in I} (-1)^|e|
//! ```
//!
//! The rules being nested, the points of every `U^k` are merged (stable [`PointKey`]s, the
//! node indices in the 127-point rule) and their weights summed with Neumaier compensation; the
//! grid's points are the keys whose per-dimension node levels form an index of `I`. The
//! isotropic set `{ k : |k| - d + 1 <= l }` gives the Smolyak grid of level `l`
//! ([`crate::uq::SparseGrid`]), point for point and weight for weight (`tests/uq_adaptive.rs`).
//!
//! # The refinement (Gerstner & Griebel 2003, §3)
//!
//! The set is split into an old set `O` and an active set `A` of indices whose forward
//! neighbours are not yet in the set. Every active index carries an error indicator; the
//! global error estimate is their sum. One *generation* refines the active index of largest
//! indicator: it moves to `O`, and each forward neighbour `k + e_j` (`k_j < 7`) whose backward
//! neighbours are all in `O` joins `A`. The points new in the generation are the points of the
//! added indices' tensor rules not in any earlier rule (node levels exactly `k`), sorted by
//! key, and follow those of earlier generations: earlier generations are a prefix of the
//! point list, so a study can run generation by generation like level by level. The loop
//! stops when the estimate is at most the tolerance, when the next refinement would take the
//! number of points (model runs) past the budget, or when no index can be refined. Ties
//! between equal indicators go to the lexicographically smallest index, and every sum runs in
//! a fixed order, so the result does not depend on the order or the threads in which a
//! generation's points are evaluated ([`AdaptiveGrid::record`] accepts them in any order).
//!
//! # The error indicator
//!
//! For an active index `k` and outputs `f_o` of current mean `m_o` and standard deviation
//! `s_o` (the quadrature of the whole current set):
//!
//! ```text
//! eta_k = max_o max( |D^k f_o| / s_o,  |D^k (f_o - m_o)^2| / s_o^2 )
//! ```
//!
//! the difference rule's contribution to the mean (in units of the output's spread) and to
//! the variance (relative), the largest over all outputs. Mean and variance, because a
//! study reports both, and Sobol' indices are ratios of partial variances to the variance, so
//! a relative variance error `eps` moves them by about `eps`; scaled, so that outputs in any
//! unit compare and the tolerance is dimensionless; the maximum over outputs, so that one
//! output that still changes is not averaged away by many converged ones, and the estimate
//! does not grow with the number of outputs. (`s_o` is floored at `1e-9 |m_o|`; an output with
//! no spread and zero mean contributes 0.) The root index `(1, ..., 1)` has indicator
//! infinity: it is always refined. As for any such indicator, a direction whose first
//! difference vanishes looks converged: `f = x_1 x_2`, whose `(2, 1)` and `(1, 2)`
//! contributions are zero by symmetry, or Sobol's g-function with `a_1 = 0`, which vanishes on
//! `xi_1 = 0`, where every rule of level 1 in dimension 1 has its points (the refinement then
//! stops with dimension 1 alone refined).
//!
//! # The polynomial chaos of an index set
//!
//! The tensor rule `U^k` integrates exactly every product of two Legendre polynomials of
//! degrees `alpha_j <= h(k_j) = floor(p(k_j) / 2)`, `p` the Gauss-Patterson exactness
//! (1, 5, 11, 23, 47, 95, 191: `h` = 0, 2, 5, 11, 23, 47, 95). The chaos basis is the union of
//! these boxes over `I`. Projecting onto it with the merged weights is not aliasing-free
//! (already for the isotropic level 2 in d = 2, `phi_2(x_1) phi_2(x_2)` is not integrated
//! exactly, whose Gram entry for terms `(2, 0)` and `(0, 2)` is not 0); so the coefficients are
//! the same combination of each tensor rule's own projection onto its box, the sparse
//! pseudo-spectral approximation of Constantine, Eldred & Phipps (2012, "Sparse pseudospectral
//! approximation method", Comput. Methods Appl. Mech. Engrg. 229-232, 1-12):
//!
//! ```text
//! c_alpha = sum_{k in I, alpha <= h(k)} c_k  sum_{x in U^k} w^k_x f(x) Phi_alpha(x)
//! ```
//!
//! It reproduces every polynomial of the basis's span exactly, its mean is the sparse rule's
//! mean, and its Sobol' indices follow from the coefficients as for any chaos
//! ([`crate::uq::sobol`]).

mod index_set;

pub use index_set::IndexSet;

use super::pce::Pce;
use super::quadrature::{gp_node, GP_MAX_LEVEL};
use super::sparse_grid::{PointKey, SparseGrid, MAX_POINTS};
use super::UqError;
use index_set::{backward, for_each_tensor_point, new_keys, new_point_count};
use std::collections::{BTreeMap, HashMap};
use std::ops::Range;

/// The stopping parameters of a refinement.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdaptiveSettings {
    /// The global error estimate (sum of active indicators) at which the refinement stops.
    pub tolerance: f64,
    /// The largest number of points (model runs) the grid may have.
    pub budget: usize,
}

impl AdaptiveSettings {
    /// Checked settings: a finite tolerance > 0 and a budget in 1..=[`MAX_POINTS`].
    pub fn new(tolerance: f64, budget: usize) -> Result<Self, UqError> {
        if !(tolerance.is_finite() && tolerance > 0.0) {
            return Err(UqError::Invalid {
                what: "tolerance",
                value: tolerance.to_string(),
                allowed: "a finite number > 0",
            });
        }
        if budget == 0 || budget as u128 > MAX_POINTS {
            return Err(UqError::Invalid {
                what: "budget",
                value: budget.to_string(),
                allowed: "a number of runs in 1..=1000000",
            });
        }
        Ok(AdaptiveSettings { tolerance, budget })
    }
}

/// Why a refinement stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stop {
    /// The global error estimate fell to the tolerance.
    Tolerance,
    /// The next refinement would have taken the grid past the budget.
    Budget,
    /// No active index can be refined (every direction at level 7).
    Exhausted,
}

/// One generation: the refined index (none for the first, the root), the indices it added
/// and the range of its new points in [`AdaptiveGrid::keys`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Generation {
    pub refined: Option<Vec<u8>>,
    pub added: Vec<Vec<u8>>,
    pub points: Range<usize>,
}

/// The points of the generation waiting for model values.
#[derive(Clone, Copy, Debug)]
pub struct Batch<'a> {
    /// Generation number (0 for the root).
    pub generation: usize,
    /// Position of the batch's first point in the grid.
    pub first: usize,
    /// Keys of the batch's points.
    pub keys: &'a [PointKey],
    /// Coordinates on [-1, 1]^d, row-major (`keys.len() x dim`).
    pub points: &'a [f64],
}

impl Batch<'_> {
    /// Number of points.
    pub fn len(&self) -> usize {
        self.keys.len()
    }

    /// True if the batch has no point (never, for a pending generation).
    pub fn is_empty(&self) -> bool {
        self.keys.is_empty()
    }
}

/// A dimension-adaptive grid being refined, or refined: index sets, points in generation
/// order, model values, indicators.
#[derive(Clone, Debug)]
pub struct AdaptiveGrid {
    settings: AdaptiveSettings,
    /// Old and active indices together (downward closed).
    set: IndexSet,
    /// Indicator of each active index (NaN until its points are evaluated).
    active: BTreeMap<Vec<u8>, f64>,
    keys: Vec<PointKey>,
    points: Vec<f64>,
    position: HashMap<u128, usize>,
    /// Row-major, `keys.len() x n_outputs` (NaN where not yet recorded).
    values: Vec<f64>,
    n_outputs: Option<usize>,
    recorded: Vec<bool>,
    missing: usize,
    weights: Vec<f64>,
    generations: Vec<Generation>,
    estimate: f64,
    stop: Option<Stop>,
}

impl AdaptiveGrid {
    /// A refinement in `dim` dimensions, its first generation (the root point) pending.
    pub fn start(dim: usize, settings: AdaptiveSettings) -> Result<Self, UqError> {
        let settings = AdaptiveSettings::new(settings.tolerance, settings.budget)?;
        let root = vec![1u8; dim];
        let mut grid = AdaptiveGrid {
            settings,
            set: IndexSet::root(dim)?,
            active: BTreeMap::new(),
            keys: Vec::new(),
            points: Vec::new(),
            position: HashMap::new(),
            values: Vec::new(),
            n_outputs: None,
            recorded: Vec::new(),
            missing: 0,
            weights: Vec::new(),
            generations: Vec::new(),
            estimate: f64::INFINITY,
            stop: None,
        };
        grid.open_generation(None, vec![root]);
        Ok(grid)
    }

    /// Refines to the end, evaluating each generation's batch with `eval` (one output vector
    /// per point, in batch order).
    pub fn run<E: From<UqError>>(
        dim: usize,
        settings: AdaptiveSettings,
        mut eval: impl FnMut(&Batch<'_>) -> Result<Vec<Vec<f64>>, E>,
    ) -> Result<Self, E> {
        let mut grid = Self::start(dim, settings)?;
        while let Some(batch) = grid.pending() {
            let first = batch.first;
            let n = batch.len();
            let rows = eval(&batch)?;
            if rows.len() != n {
                return Err(UqError::Shape {
                    what: "output vectors returned for a batch (one per point)",
                    expected: n,
                    found: rows.len(),
                }
                .into());
            }
            for (i, row) in rows.iter().enumerate() {
                grid.record(first + i, row)?;
            }
        }
        Ok(grid)
    }

    /// The points of the pending generation, or `None` once the refinement has stopped.
    pub fn pending(&self) -> Option<Batch<'_>> {
        if self.stop.is_some() {
            return None;
        }
        let g = self.generations.len() - 1;
        let r = self.generations[g].points.clone();
        let d = self.set.dim();
        Some(Batch {
            generation: g,
            first: r.start,
            keys: &self.keys[r.clone()],
            points: &self.points[r.start * d..r.end * d],
        })
    }

    /// Records the model outputs of point `point` of the pending generation (any order);
    /// the last one of a generation updates the indicators and opens the next generation or
    /// stops. Errors name a point outside the pending generation or already recorded, a
    /// wrong number of outputs and a non-finite output.
    pub fn record(&mut self, point: usize, outputs: &[f64]) -> Result<(), UqError> {
        let range = match self.pending() {
            Some(b) => b.first..b.first + b.len(),
            None => 0..0,
        };
        if !range.contains(&point) || self.recorded[point] {
            return Err(UqError::Invalid {
                what: "adaptive grid point",
                value: point.to_string(),
                allowed: "a point of the pending generation not yet recorded",
            });
        }
        let m = self.n_outputs.unwrap_or(outputs.len().max(1));
        if outputs.len() != m {
            return Err(UqError::Shape {
                what: "outputs of a model run",
                expected: m,
                found: outputs.len(),
            });
        }
        if let Some(v) = outputs.iter().find(|v| !v.is_finite()) {
            return Err(UqError::Invalid {
                what: "model output",
                value: v.to_string(),
                allowed: "a finite number",
            });
        }
        self.n_outputs = Some(m);
        if self.values.len() < self.keys.len() * m {
            self.values.resize(self.keys.len() * m, f64::NAN);
        }
        self.values[point * m..(point + 1) * m].copy_from_slice(outputs);
        self.recorded[point] = true;
        self.missing -= 1;
        if self.missing == 0 {
            self.update_indicators();
            self.plan();
        }
        Ok(())
    }

    /// Adds a generation: the indices `added` (admissible, not in the set) and their new
    /// points, sorted by key.
    fn open_generation(&mut self, refined: Option<Vec<u8>>, added: Vec<Vec<u8>>) {
        let start = self.keys.len();
        let mut new: Vec<PointKey> = added.iter().flat_map(|k| new_keys(k)).collect();
        new.sort_unstable();
        for key in new {
            self.position.insert(key.packed(), self.keys.len());
            self.points.extend(
                key.as_slice()
                    .iter()
                    .map(|&i| gp_node(i).expect("keys index the 127-point rule")),
            );
            self.keys.push(key);
        }
        for k in &added {
            self.set.set.insert(k.clone());
            self.active.insert(k.clone(), f64::NAN);
        }
        let end = self.keys.len();
        self.recorded.resize(end, false);
        self.missing = end - start;
        self.generations.push(Generation {
            refined,
            added,
            points: start..end,
        });
    }

    /// Recomputes the weights, every active indicator and the global estimate.
    fn update_indicators(&mut self) {
        self.weights = self
            .set
            .weights_of(&self.keys)
            .expect("every point of the set is in the grid");
        let m = self.n_outputs.unwrap_or(0);
        let mut mean = vec![0.0; m];
        for (w, row) in self.weights.iter().zip(self.values.chunks_exact(m)) {
            mean.iter_mut().zip(row).for_each(|(s, &v)| *s += w * v);
        }
        let mut var = vec![0.0; m];
        for (w, row) in self.weights.iter().zip(self.values.chunks_exact(m)) {
            for ((s, &v), mu) in var.iter_mut().zip(row).zip(&mean) {
                *s += w * (v - mu) * (v - mu);
            }
        }
        let scale: Vec<f64> = var
            .iter()
            .zip(&mean)
            .map(|(v, mu)| v.max(0.0).sqrt().max(1e-9 * mu.abs()))
            .collect();
        let root = vec![1u8; self.set.dim()];
        let keys: Vec<Vec<u8>> = self.active.keys().cloned().collect();
        for k in keys {
            let eta = if k == root {
                f64::INFINITY
            } else {
                self.indicator(&k, &mean, &scale)
            };
            self.active.insert(k, eta);
        }
        self.estimate = self.active.values().sum();
    }

    /// `eta_k` of the module docs.
    fn indicator(&self, k: &[u8], mean: &[f64], scale: &[f64]) -> f64 {
        let m = mean.len();
        let mut d_mean = vec![0.0; m];
        let mut d_var = vec![0.0; m];
        for_each_tensor_point(k, true, &mut |packed, w| {
            let p = self.position[&packed];
            let row = &self.values[p * m..(p + 1) * m];
            for o in 0..m {
                let c = row[o] - mean[o];
                d_mean[o] += w * row[o];
                d_var[o] += w * c * c;
            }
        });
        let ratio = |x: f64, s: f64| if s > 0.0 { x.abs() / s } else { 0.0 };
        (0..m)
            .map(|o| ratio(d_mean[o], scale[o]).max(ratio(d_var[o], scale[o] * scale[o])))
            .fold(0.0, f64::max)
    }

    /// Stops, or opens the next generation by refining the active index of largest indicator.
    fn plan(&mut self) {
        loop {
            if self.estimate <= self.settings.tolerance {
                self.stop = Some(Stop::Tolerance);
                return;
            }
            // largest indicator; on ties the first (lexicographically smallest) index
            let best = self
                .active
                .iter()
                .fold(None::<(&Vec<u8>, f64)>, |best, (k, &eta)| match best {
                    Some((_, b)) if eta.total_cmp(&b).is_le() => best,
                    _ => Some((k, eta)),
                })
                .map(|(k, _)| k.clone());
            let Some(k) = best else {
                self.stop = Some(Stop::Exhausted);
                return;
            };
            let neighbours = self.admissible_forward(&k);
            let new: usize = neighbours
                .iter()
                .fold(0usize, |n, f| n.saturating_add(new_point_count(f)));
            if self.keys.len().saturating_add(new) > self.settings.budget {
                self.stop = Some(Stop::Budget);
                return;
            }
            self.active.remove(&k);
            if neighbours.is_empty() {
                // nothing to add in any direction: the index retires to the old set
                self.estimate = self.active.values().sum();
                continue;
            }
            self.open_generation(Some(k), neighbours);
            return;
        }
    }

    /// The forward neighbours `k + e_j` (`k_j < 7`) whose backward neighbours are all old
    /// (in the set and not active), `k` counted as old.
    fn admissible_forward(&self, k: &[u8]) -> Vec<Vec<u8>> {
        let is_old = |b: &[u8]| b == k || (self.set.contains(b) && !self.active.contains_key(b));
        (0..k.len())
            .filter(|&j| usize::from(k[j]) < GP_MAX_LEVEL)
            .map(|j| {
                let mut f = k.to_vec();
                f[j] += 1;
                f
            })
            .filter(|f| !self.set.contains(f) && backward(f).all(|b| is_old(&b)))
            .collect()
    }

    /// Number of dimensions.
    pub fn dim(&self) -> usize {
        self.set.dim()
    }

    /// The stopping parameters.
    pub fn settings(&self) -> AdaptiveSettings {
        self.settings
    }

    /// Why the refinement stopped, or `None` while a generation is pending.
    pub fn stop(&self) -> Option<Stop> {
        self.stop
    }

    /// Old and active indices together.
    pub fn index_set(&self) -> &IndexSet {
        &self.set
    }

    /// The active indices and their indicators (NaN while being evaluated).
    pub fn active(&self) -> &BTreeMap<Vec<u8>, f64> {
        &self.active
    }

    /// The global error estimate: the sum of the active indicators.
    pub fn error_estimate(&self) -> f64 {
        self.estimate
    }

    /// The generations so far.
    pub fn generations(&self) -> &[Generation] {
        &self.generations
    }

    /// Number of points (model runs), including a pending generation's.
    pub fn len(&self) -> usize {
        self.keys.len()
    }

    /// True if the grid has no point (never).
    pub fn is_empty(&self) -> bool {
        self.keys.is_empty()
    }

    /// Keys in generation order.
    pub fn keys(&self) -> &[PointKey] {
        &self.keys
    }

    /// Coordinates on [-1, 1]^d, row-major, in generation order.
    pub fn points(&self) -> &[f64] {
        &self.points
    }

    /// The model outputs recorded so far, row-major (`len() x n_outputs`).
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// Combination weights of the evaluated set (sum 1), in generation order; empty before
    /// the first generation is evaluated, and without a pending generation's points.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// The points so far (a pending generation's included) as a grid whose levels are the
    /// generations (generation `g` is level `g + 1`), with the combination weights of the
    /// whole set: what a study matches its records against.
    pub fn as_grid(&self) -> SparseGrid {
        let mut starts = vec![0];
        starts.extend(self.generations.iter().map(|g| g.points.end));
        let weights = self
            .set
            .weights_of(&self.keys)
            .expect("every point of the set is in the grid");
        SparseGrid::from_parts(
            self.dim(),
            self.keys.clone(),
            self.points.clone(),
            weights,
            starts,
        )
    }

    /// The chaos of the evaluated set (see the module docs), for every output.
    pub fn pce(&self) -> Result<Pce, UqError> {
        if self.weights.is_empty() {
            return Err(UqError::Invalid {
                what: "adaptive grid",
                value: "no evaluated generation".into(),
                allowed: "a chaos after the first generation's runs",
            });
        }
        let (m, n) = (self.n_outputs.unwrap_or(0), self.weights.len());
        self.evaluated_set()
            .project(&self.keys[..n], &self.values[..n * m], m)
    }

    /// The set whose points all have values: without a pending generation's indices.
    fn evaluated_set(&self) -> IndexSet {
        let mut set = self.set.clone();
        if self.stop.is_none() {
            if let Some(g) = self.generations.last() {
                for k in &g.added {
                    set.set.remove(k);
                }
            }
        }
        set
    }
}
