//! Smolyak sparse grids on nested Gauss-Patterson rules, and Gauss-Legendre tensor grids.
//!
//! # Smolyak's formula
//!
//! With `U^i` the 1D Gauss-Patterson rule of level `i` (`2^i - 1` points, level 1 the midpoint
//! rule), the sparse rule of level `l >= 1` in `d` dimensions is the combination
//!
//! ```text
//! A(l, d) = sum_{ l <= |i| <= l + d - 1 } (-1)^(l + d - 1 - |i|) C(d - 1, l + d - 1 - |i|)
//!                                          U^{i_1} (x) ... (x) U^{i_d},     |i| = i_1 + ... + i_d
//! ```
//!
//! (Smolyak 1963; Wasilkowski & Wozniakowski 1995; Gerstner & Griebel 1998, "Numerical
//! integration using sparse grids", Numer. Algorithms 18, eq. 3.4, here with level 1 as the
//! one-point grid.) Because the rules are nested, the points of all tensor products are merged
//! and their weights summed; some summed weights are negative. A point belongs to the grid iff
//! its per-dimension node levels `k_j` (the level at which each coordinate's node first appears)
//! satisfy `sum_j (k_j - 1) <= l - 1`. This gives the counts of SPEC §3: d = 3, l = 5: 351;
//! d = 4, l = 5: 769; d = 6, l = 4: 545; d = 6, l = 5: 2561. Level `l` integrates every
//! polynomial of total degree `2l - 1` exactly, and many of higher degree (degree 13 for d = 3,
//! l = 5, the tests show).
//!
//! # Keys and order
//!
//! Each point carries a [`PointKey`]: per dimension the index (0..127) of its node in the
//! 127-point Gauss-Patterson rule, whose node set contains every smaller rule. Keys identify
//! points across levels without comparing floats. Points are ordered level by level (first the
//! points of level 1, then those new at level 2, ...), and within a level by key
//! (lexicographic, dimension 1 first). Hence the grid of level `l - 1` is exactly the first
//! `len(l - 1)` points of the grid of level `l`, in the same order (with other weights): a study
//! can run level by level and reuse every point already computed.
//!
//! Weights are normalised to the uniform probability measure on [-1, 1]^d: they sum to 1.
//!
//! # Gauss-Legendre tensor grids
//!
//! `Rule::GaussLegendre` with "level" n is the full tensor product of the n-point
//! Gauss-Legendre rule (n^d points, exact for degree 2n - 1 in each variable), for comparison.
//! Its rules are not nested: keys are node indices in the n-point rule and all points belong
//! to level n.

use super::distribution::Distribution;
use super::quadrature::{gauss_legendre, gp_key, gp_key_level, gp_weights, GP_MAX_LEVEL};
use super::UqError;
use std::collections::HashMap;
use std::fmt;
use std::ops::Range;

/// Largest supported dimension (keys are packed 7 bits per dimension into a `u128`).
pub const MAX_DIM: usize = 18;

/// Largest number of points a grid may have.
pub const MAX_POINTS: u128 = 1_000_000;

/// Largest number of points per dimension of a Gauss-Legendre tensor grid.
pub const GL_MAX_POINTS: usize = 127;

/// The 1D rule family a grid is built from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Rule {
    /// Smolyak sparse grid on nested Gauss-Patterson rules; levels 1..=7.
    GaussPatterson,
    /// Full tensor grid of the n-point Gauss-Legendre rule, n = level in 1..=127.
    GaussLegendre,
}

impl Rule {
    /// Name as used on the command line.
    pub fn name(&self) -> &'static str {
        match self {
            Rule::GaussPatterson => "gauss-patterson",
            Rule::GaussLegendre => "gauss-legendre",
        }
    }
}

/// Stable integer identity of a grid point: per dimension, the index of its node in the
/// 127-point Gauss-Patterson rule (or in the n-point Gauss-Legendre rule of a tensor grid).
/// Displayed and parsed as indices joined by `-`, e.g. `63-31-63`.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct PointKey(Box<[u8]>);

impl PointKey {
    /// Key from node indices.
    pub fn new(indices: &[u8]) -> Self {
        PointKey(indices.into())
    }

    /// Node index per dimension.
    pub fn as_slice(&self) -> &[u8] {
        &self.0
    }

    /// The key packed into one integer (7 bits per dimension, dimension 1 most significant).
    pub fn packed(&self) -> u128 {
        pack(&self.0)
    }
}

impl fmt::Display for PointKey {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (j, k) in self.0.iter().enumerate() {
            if j > 0 {
                f.write_str("-")?;
            }
            write!(f, "{k}")?;
        }
        Ok(())
    }
}

impl std::str::FromStr for PointKey {
    type Err = UqError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let v: Result<Vec<u8>, _> = s.split('-').map(|p| p.trim().parse::<u8>()).collect();
        match v {
            Ok(v) if !v.is_empty() && v.iter().all(|&k| k < 127) => Ok(PointKey(v.into())),
            _ => Err(UqError::Invalid {
                what: "point key",
                value: s.to_string(),
                allowed: "node indices 0..=126 joined by '-', e.g. 63-31-63",
            }),
        }
    }
}

fn pack(indices: &[u8]) -> u128 {
    indices
        .iter()
        .fold(0u128, |acc, &k| (acc << 7) | u128::from(k))
}

/// A quadrature grid on [-1, 1]^d with weights for the uniform probability measure.
#[derive(Clone, Debug)]
pub struct SparseGrid {
    dim: usize,
    level: usize,
    rule: Rule,
    /// Row-major, `len() x dim`.
    points: Vec<f64>,
    weights: Vec<f64>,
    keys: Vec<PointKey>,
    first_levels: Vec<usize>,
    /// `level_starts[l - 1]..level_starts[l]` are the points new at level `l`.
    level_starts: Vec<usize>,
}

impl SparseGrid {
    /// Builds the grid of a level. Gauss-Patterson: Smolyak sparse grid, level 1..=7 (level 1
    /// is the one-point grid). Gauss-Legendre: tensor grid with `level` points per dimension.
    pub fn new(dim: usize, level: usize, rule: Rule) -> Result<Self, UqError> {
        if dim == 0 || dim > MAX_DIM {
            return Err(UqError::Dimension { dim, max: MAX_DIM });
        }
        let max = match rule {
            Rule::GaussPatterson => GP_MAX_LEVEL,
            Rule::GaussLegendre => GL_MAX_POINTS,
        };
        if level == 0 || level > max {
            return Err(UqError::Level {
                level,
                rule: rule.name(),
                min: 1,
                max,
            });
        }
        let n = Self::count(dim, level, rule);
        if n > MAX_POINTS {
            return Err(UqError::TooManyPoints {
                points: n,
                limit: MAX_POINTS,
            });
        }
        Ok(match rule {
            Rule::GaussPatterson => smolyak_gp(dim, level),
            Rule::GaussLegendre => tensor_gl(dim, level),
        })
    }

    /// A Gauss-Patterson grid from its parts: keys (with their points, row-major, and
    /// weights) in level order and `level_starts` (`level_starts[l - 1]..level_starts[l]` new
    /// at level `l`, from 0 to `keys.len()`). For the points of an adaptive refinement, its
    /// generations as levels ([`crate::uq::adaptive::AdaptiveGrid::as_grid`]).
    pub(crate) fn from_parts(
        dim: usize,
        keys: Vec<PointKey>,
        points: Vec<f64>,
        weights: Vec<f64>,
        level_starts: Vec<usize>,
    ) -> Self {
        debug_assert_eq!(points.len(), keys.len() * dim);
        debug_assert_eq!(level_starts.last().copied(), Some(keys.len()));
        let mut first_levels = vec![0; keys.len()];
        for l in 1..level_starts.len() {
            first_levels[level_starts[l - 1]..level_starts[l]].fill(l);
        }
        SparseGrid {
            dim,
            level: level_starts.len() - 1,
            rule: Rule::GaussPatterson,
            points,
            weights,
            keys,
            first_levels,
            level_starts,
        }
    }

    /// Number of points of a grid, without building it (saturates at `u128::MAX`).
    ///
    /// ```text
    /// Gauss-Patterson: #{ keys : sum_j (k_j - 1) <= level - 1 },  with 1 node new at 1D level 1
    ///                  and 2^(k-1) new at 1D level k >= 2 (dynamic programming over dimensions)
    /// Gauss-Legendre:  level^dim
    /// ```
    pub fn count(dim: usize, level: usize, rule: Rule) -> u128 {
        match rule {
            Rule::GaussLegendre => (level as u128).checked_pow(dim as u32).unwrap_or(u128::MAX),
            Rule::GaussPatterson => {
                if level == 0 {
                    return 0;
                }
                let budget = level - 1;
                // ways[b]: number of key prefixes using exactly b of the budget
                let mut ways = vec![0u128; budget + 1];
                ways[0] = 1;
                for _ in 0..dim {
                    let mut next = vec![0u128; budget + 1];
                    for (b, &w) in ways.iter().enumerate() {
                        for extra in 0..=budget - b {
                            let new_nodes = if extra == 0 { 1 } else { 1u128 << extra };
                            next[b + extra] =
                                next[b + extra].saturating_add(w.saturating_mul(new_nodes));
                        }
                    }
                    ways = next;
                }
                ways.iter().fold(0u128, |a, &w| a.saturating_add(w))
            }
        }
    }

    /// Map from key to position, for a study matching computed points to this grid.
    pub fn key_index(&self) -> HashMap<PointKey, usize> {
        self.keys
            .iter()
            .cloned()
            .enumerate()
            .map(|(i, k)| (k, i))
            .collect()
    }

    /// Number of dimensions.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Level (Gauss-Patterson) or points per dimension (Gauss-Legendre).
    pub fn level(&self) -> usize {
        self.level
    }

    /// The rule family.
    pub fn rule(&self) -> Rule {
        self.rule
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.weights.len()
    }

    /// True if the grid has no point (never, for a constructed grid).
    pub fn is_empty(&self) -> bool {
        self.weights.is_empty()
    }

    /// All points, row-major (`len() x dim()`), on [-1, 1]^d.
    pub fn points(&self) -> &[f64] {
        &self.points
    }

    /// The points as a `len() x dim()` matrix view.
    pub fn points_mat(&self) -> faer::MatRef<'_, f64> {
        faer::MatRef::from_row_major_slice(&self.points, self.len(), self.dim)
    }

    /// Point `k` (its `dim()` coordinates).
    pub fn point(&self, k: usize) -> &[f64] {
        &self.points[k * self.dim..(k + 1) * self.dim]
    }

    /// Weights for the uniform probability measure on [-1, 1]^d (sum 1; some may be negative).
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// Stable keys, one per point.
    pub fn keys(&self) -> &[PointKey] {
        &self.keys
    }

    /// The level at which each point first appears (the grid's own level for Gauss-Legendre).
    pub fn first_levels(&self) -> &[usize] {
        &self.first_levels
    }

    /// Index range of the points that are new at level `l` (empty outside 1..=level()).
    /// The grid of level `l` is the prefix `0..new_at_level(l).end`.
    pub fn new_at_level(&self, l: usize) -> Range<usize> {
        if l == 0 || l > self.level {
            return 0..0;
        }
        self.level_starts[l - 1]..self.level_starts[l]
    }

    /// Position of a key in this grid.
    pub fn index_of(&self, key: &PointKey) -> Option<usize> {
        self.keys.iter().position(|k| k == key)
    }

    /// The points mapped to physical units, row-major, one distribution per dimension.
    pub fn physical_points(&self, inputs: &[Distribution]) -> Result<Vec<f64>, UqError> {
        if inputs.len() != self.dim {
            return Err(UqError::Shape {
                what: "number of input distributions",
                expected: self.dim,
                found: inputs.len(),
            });
        }
        Ok(self
            .points
            .chunks_exact(self.dim)
            .flat_map(|p| p.iter().zip(inputs).map(|(&x, d)| d.to_physical(x)))
            .collect())
    }
}

/// Calls `f` with every vector `v` in `lo..=hi` per component, with component sum in
/// `sum_lo..=sum_hi`, in lexicographic order (the Smolyak combination's tensor rules; also
/// used by `study::interpolant`).
pub(crate) fn for_each_index(
    dim: usize,
    lo: usize,
    hi: usize,
    sum_lo: usize,
    sum_hi: usize,
    f: &mut impl FnMut(&[usize]),
) {
    fn rec(
        v: &mut Vec<usize>,
        dim: usize,
        lo: usize,
        hi: usize,
        sum: usize,
        bounds: (usize, usize),
        f: &mut impl FnMut(&[usize]),
    ) {
        if v.len() == dim {
            if sum >= bounds.0 && sum <= bounds.1 {
                f(v);
            }
            return;
        }
        let remaining = dim - v.len() - 1;
        for i in lo..=hi {
            if sum + i + remaining * lo > bounds.1 {
                break;
            }
            v.push(i);
            rec(v, dim, lo, hi, sum + i, bounds, f);
            v.pop();
        }
    }
    let mut v = Vec::with_capacity(dim);
    rec(&mut v, dim, lo, hi, 0, (sum_lo, sum_hi), f);
}

/// Advances the multi-index `idx` (component j in `0..len(j)`, the last fastest) to the next
/// point of its tensor grid; `false` once every point has been visited.
pub(crate) fn next_index(idx: &mut [usize], len: impl Fn(usize) -> usize) -> bool {
    for j in (0..idx.len()).rev() {
        idx[j] += 1;
        if idx[j] < len(j) {
            return true;
        }
        idx[j] = 0;
    }
    false
}

pub(crate) fn binomial(n: usize, k: usize) -> u64 {
    (0..k).fold(1u64, |acc, i| acc * (n - i) as u64 / (i + 1) as u64)
}

/// Keys new at 1D level `k`: the single midpoint for k = 1, else the even positions of rule k
/// (also used by [`super::adaptive`]).
pub(crate) fn new_keys_1d(k: usize) -> Vec<u8> {
    if k == 1 {
        vec![gp_key(1, 0)]
    } else {
        (0..(1usize << k) - 1)
            .step_by(2)
            .map(|j| gp_key(k, j))
            .collect()
    }
}

/// The Smolyak grid of `dim` dimensions and `level` on the nested Gauss-Patterson rules:
/// its point set (level by level) and its combined weights.
fn smolyak_gp(dim: usize, level: usize) -> SparseGrid {
    let (keys, first_levels, level_starts) = gp_point_set(dim, level);
    let weights = smolyak_weights(dim, level, &keys);
    let points = keys
        .iter()
        .flat_map(|k| k.0.iter().map(|&i| super::quadrature::gp_node(i)))
        .map(|x| x.expect("keys index the 127-point rule"))
        .collect();
    debug_assert!(keys
        .iter()
        .all(|k| { k.0.iter().map(|&i| gp_key_level(i) - 1).sum::<usize>() < level }));
    SparseGrid {
        dim,
        level,
        rule: Rule::GaussPatterson,
        points,
        weights,
        keys,
        first_levels,
        level_starts,
    }
}

/// Step 1: the point set, level by level (the points new at level `l` have 1D node levels
/// `k_j >= 1` with `sum (k_j - 1) = l - 1`), sorted by key within a level. Returns the keys,
/// the level at which each key first appears, and the start of each level in the keys.
fn gp_point_set(dim: usize, level: usize) -> (Vec<PointKey>, Vec<usize>, Vec<usize>) {
    let new_1d: Vec<Vec<u8>> = (0..=GP_MAX_LEVEL)
        .map(|k| if k == 0 { Vec::new() } else { new_keys_1d(k) })
        .collect();
    let mut keys: Vec<PointKey> = Vec::new();
    let mut first_levels = Vec::new();
    let mut level_starts = vec![0usize];
    for l in 1..=level {
        let mut this_level: Vec<PointKey> = Vec::new();
        // per-dimension node levels k_j >= 1 with sum (k_j - 1) = l - 1
        for_each_index(dim, 1, l, l - 1 + dim, l - 1 + dim, &mut |ks| {
            let mut idx = vec![0usize; dim];
            loop {
                let key: Vec<u8> = (0..dim).map(|j| new_1d[ks[j]][idx[j]]).collect();
                this_level.push(PointKey(key.into()));
                if !next_index(&mut idx, |j| new_1d[ks[j]].len()) {
                    return;
                }
            }
        });
        this_level.sort_unstable();
        first_levels.extend(std::iter::repeat_n(l, this_level.len()));
        keys.extend(this_level);
        level_starts.push(keys.len());
    }
    (keys, first_levels, level_starts)
}

/// Step 2, the Smolyak combination: the weight of every point (in the order of `keys`) is
/// the sum over the tensor rules `i` with `level <= |i| <= level + dim - 1` of
/// `(-1)^q C(dim - 1, q) prod_j w_{i_j}` (q = level + dim - 1 - |i|, weights for the uniform
/// probability measure), accumulated with Neumaier-compensated sums.
fn smolyak_weights(dim: usize, level: usize, keys: &[PointKey]) -> Vec<f64> {
    let index: HashMap<u128, usize> = keys
        .iter()
        .enumerate()
        .map(|(i, k)| (k.packed(), i))
        .collect();
    // 2. Smolyak combination: accumulate the weights of each tensor rule.
    // Neumaier-compensated sums: the combination coefficients alternate in sign, and the
    // compensation keeps the summed weights accurate to a few ulps.
    let mut weights = vec![0.0; keys.len()];
    let mut compensation = vec![0.0; keys.len()];
    let q_max = level + dim - 1;
    let scale = 0.5f64.powi(dim as i32);
    for_each_index(dim, 1, level, level.max(dim), q_max, &mut |is| {
        let s: usize = is.iter().sum();
        let q = q_max - s;
        let c = binomial(dim - 1, q) as f64 * if q.is_multiple_of(2) { 1.0 } else { -1.0 };
        let ws: Vec<&[f64]> = is
            .iter()
            .map(|&i| gp_weights(i).expect("1D levels are within 1..=7"))
            .collect();
        let mut idx = vec![0usize; dim];
        loop {
            let mut w = c * scale;
            let mut packed = 0u128;
            for j in 0..dim {
                w *= ws[j][idx[j]];
                packed = (packed << 7) | u128::from(gp_key(is[j], idx[j]));
            }
            let k = index[&packed];
            neumaier_add(&mut weights[k], &mut compensation[k], w);
            if !next_index(&mut idx, |j| ws[j].len()) {
                return;
            }
        }
    });
    for (w, c) in weights.iter_mut().zip(&compensation) {
        *w += c;
    }
    weights
}

/// One step of a Neumaier-compensated sum: adds `t` to `sum`, the lost low-order part to
/// `compensation` (the result is `sum + compensation`); shared with [`super::adaptive`].
pub(crate) fn neumaier_add(sum: &mut f64, compensation: &mut f64, t: f64) {
    let s = *sum;
    let next = s + t;
    *compensation += if s.abs() >= t.abs() {
        (s - next) + t
    } else {
        (t - next) + s
    };
    *sum = next;
}

fn tensor_gl(dim: usize, n: usize) -> SparseGrid {
    let r = gauss_legendre(n);
    let total = n.pow(dim as u32);
    let mut points = Vec::with_capacity(total * dim);
    let mut weights = Vec::with_capacity(total);
    let mut keys = Vec::with_capacity(total);
    let mut idx = vec![0usize; dim];
    let scale = 0.5f64.powi(dim as i32);
    'outer: loop {
        let mut w = scale;
        for &i in &idx {
            points.push(r.nodes[i]);
            w *= r.weights[i];
        }
        weights.push(w);
        keys.push(PointKey(idx.iter().map(|&i| i as u8).collect()));
        let mut j = dim;
        loop {
            if j == 0 {
                break 'outer;
            }
            j -= 1;
            idx[j] += 1;
            if idx[j] < n {
                break;
            }
            idx[j] = 0;
        }
    }
    let mut level_starts = vec![0; n];
    level_starts.push(total);
    SparseGrid {
        dim,
        level: n,
        rule: Rule::GaussLegendre,
        points,
        weights,
        keys,
        first_levels: vec![n; total],
        level_starts,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn key_display_round_trip() {
        let k = PointKey::new(&[63, 31, 0]);
        assert_eq!(k.to_string(), "63-31-0");
        assert_eq!("63-31-0".parse::<PointKey>(), Ok(k));
        assert!("63-x".parse::<PointKey>().is_err());
        assert!("127".parse::<PointKey>().is_err());
    }
}
