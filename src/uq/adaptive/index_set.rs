//! Downward-closed index sets: combination coefficients, merged points and weights, the
//! chaos basis and the sparse pseudo-spectral projection (see [`super`] for the formulas).

use crate::uq::legendre::orthonormal_all;
use crate::uq::multi_index::Basis;
use crate::uq::pce::Pce;
use crate::uq::quadrature::{gp_degree, gp_key, gp_node, gp_weights, GP_MAX_LEVEL};
use crate::uq::sparse_grid::{neumaier_add, new_keys_1d, next_index, PointKey, MAX_DIM};
use crate::uq::UqError;
use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, Par};
use std::collections::{BTreeSet, HashMap};

/// A downward-closed set of multi-indices (`k_j` in 1..=7), in lexicographic order.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct IndexSet {
    dim: usize,
    pub(super) set: BTreeSet<Vec<u8>>,
}

impl IndexSet {
    /// The set `{(1, ..., 1)}`: the one-point grid.
    pub fn root(dim: usize) -> Result<Self, UqError> {
        check_dim(dim)?;
        Ok(IndexSet {
            dim,
            set: BTreeSet::from([vec![1u8; dim]]),
        })
    }

    /// The isotropic set `{ k : |k| - d + 1 <= level }` of the Smolyak grid of a level (1..=7).
    pub fn isotropic(dim: usize, level: usize) -> Result<Self, UqError> {
        check_dim(dim)?;
        if level == 0 || level > GP_MAX_LEVEL {
            return Err(UqError::Level {
                level,
                rule: "gauss-patterson",
                min: 1,
                max: GP_MAX_LEVEL,
            });
        }
        let mut set = BTreeSet::new();
        crate::uq::sparse_grid::for_each_index(dim, 1, level, dim, level + dim - 1, &mut |k| {
            set.insert(k.iter().map(|&v| v as u8).collect());
        });
        Ok(IndexSet { dim, set })
    }

    /// A set from its indices; errors name an index of the wrong length, out of 1..=7, or
    /// whose backward neighbour is missing.
    pub fn from_indices(dim: usize, indices: &[Vec<u8>]) -> Result<Self, UqError> {
        check_dim(dim)?;
        let set: BTreeSet<Vec<u8>> = indices.iter().cloned().collect();
        for k in &set {
            if k.len() != dim {
                return Err(UqError::Shape {
                    what: "components of a grid multi-index",
                    expected: dim,
                    found: k.len(),
                });
            }
            if k.iter().any(|&v| v == 0 || usize::from(v) > GP_MAX_LEVEL) {
                return Err(invalid_index(k, "levels in 1..=7"));
            }
            if backward(k).any(|b| !set.contains(&b)) {
                return Err(invalid_index(
                    k,
                    "a downward-closed set (every k - e_j in it)",
                ));
            }
        }
        if set.is_empty() {
            return Err(UqError::Invalid {
                what: "grid multi-index set",
                value: "empty".into(),
                allowed: "at least the index (1, ..., 1)",
            });
        }
        Ok(IndexSet { dim, set })
    }

    /// Number of dimensions.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Number of indices.
    pub fn len(&self) -> usize {
        self.set.len()
    }

    /// True if the set has no index (never, for a constructed set).
    pub fn is_empty(&self) -> bool {
        self.set.is_empty()
    }

    /// Whether `k` is in the set.
    pub fn contains(&self, k: &[u8]) -> bool {
        self.set.contains(k)
    }

    /// The indices, lexicographically.
    pub fn iter(&self) -> impl Iterator<Item = &[u8]> {
        self.set.iter().map(Vec::as_slice)
    }

    /// The largest level of each dimension.
    pub fn max_levels(&self) -> Vec<u8> {
        (0..self.dim)
            .map(|j| self.set.iter().map(|k| k[j]).max().unwrap_or(1))
            .collect()
    }

    /// The nonzero combination coefficients `c_k` of `A_I = sum c_k U^k`, lexicographically.
    pub fn combination_coefficients(&self) -> Vec<(&[u8], i64)> {
        fn rec(set: &BTreeSet<Vec<u8>>, v: &mut Vec<u8>, from: usize, sign: i64, c: &mut i64) {
            *c += sign;
            for j in from..v.len() {
                v[j] += 1;
                // downward closed: a missing k + e stops every larger k + e'
                if set.contains(v.as_slice()) {
                    rec(set, v, j + 1, -sign, c);
                }
                v[j] -= 1;
            }
        }
        self.iter()
            .filter_map(|k| {
                let mut c = 0;
                rec(&self.set, &mut k.to_vec(), 0, 1, &mut c);
                (c != 0).then_some((k, c))
            })
            .collect()
    }

    /// Number of points of the merged grid (saturating).
    pub fn point_count(&self) -> usize {
        self.iter()
            .fold(0usize, |n, k| n.saturating_add(new_point_count(k)))
    }

    /// The keys of the merged grid, sorted.
    pub fn keys(&self) -> Vec<PointKey> {
        let mut keys: Vec<PointKey> = self.iter().flat_map(new_keys).collect();
        keys.sort_unstable();
        keys
    }

    /// The combination weights (uniform probability measure, sum 1) of `keys`, which must hold
    /// every point of the grid (0 for a key outside it; an error names an index with a point
    /// missing from the keys).
    pub fn weights_of(&self, keys: &[PointKey]) -> Result<Vec<f64>, UqError> {
        let position = positions(keys);
        let mut weights = vec![0.0; keys.len()];
        let mut compensation = vec![0.0; keys.len()];
        for (k, c) in self.combination_coefficients() {
            let mut missing = false;
            for_each_tensor_point(k, false, &mut |packed, w| match position.get(&packed) {
                Some(&p) => neumaier_add(&mut weights[p], &mut compensation[p], c as f64 * w),
                None => missing = true,
            });
            if missing {
                return Err(invalid_index(
                    k,
                    "an index whose points are all among the keys",
                ));
            }
        }
        Ok(weights
            .iter()
            .zip(&compensation)
            .map(|(w, c)| w + c)
            .collect())
    }

    /// The chaos basis of the set: the union over `k` of the boxes `alpha_j <= h(k_j)`.
    pub fn basis(&self) -> Result<Basis, UqError> {
        let mut terms = BTreeSet::new();
        for k in &self.set {
            for_each_box_term(k, &mut |a| {
                terms.insert(a.to_vec());
            });
        }
        Basis::from_terms(self.dim, &terms.into_iter().collect::<Vec<_>>())
    }

    /// The chaos of outputs given at `keys` (row-major `values`, `keys.len() x n_outputs`;
    /// every point of the grid among the keys): the combination of each tensor rule's
    /// projection onto its box (see the module docs).
    pub fn project(
        &self,
        keys: &[PointKey],
        values: &[f64],
        n_outputs: usize,
    ) -> Result<Pce, UqError> {
        let m = n_outputs;
        if values.len() != keys.len() * m {
            return Err(UqError::Shape {
                what: "output values (points x outputs)",
                expected: keys.len() * m,
                found: values.len(),
            });
        }
        let position = positions(keys);
        let basis = self.basis()?;
        let row: HashMap<&[u8], usize> = basis.terms().enumerate().map(|(t, a)| (a, t)).collect();
        let mut coefficients = Mat::<f64>::zeros(basis.len(), m);
        for (k, c) in self.combination_coefficients() {
            let mut pts = Vec::new();
            let mut missing = None;
            for_each_tensor_point(k, false, &mut |packed, w| match position.get(&packed) {
                Some(&p) => pts.push((p, w)),
                None => missing = Some(packed),
            });
            if missing.is_some() {
                return Err(invalid_index(k, "an index whose points all have values"));
            }
            let mut terms = Vec::new();
            for_each_box_term(k, &mut |a| terms.push(row[a]));
            let p1 = k.iter().map(|&v| half_degree(v)).max().unwrap_or(0) + 1;
            let mut phi = vec![0.0; self.dim * p1];
            let weighted =
                Mat::<f64>::from_fn(pts.len(), m, |i, o| pts[i].1 * values[pts[i].0 * m + o]);
            let mut design = Mat::<f64>::zeros(pts.len(), terms.len());
            for (i, &(p, _)) in pts.iter().enumerate() {
                for (j, &node) in keys[p].as_slice().iter().enumerate() {
                    let x = gp_node(node).expect("keys index the 127-point rule");
                    orthonormal_all(x, &mut phi[j * p1..(j + 1) * p1]);
                }
                for (col, &t) in terms.iter().enumerate() {
                    design[(i, col)] = basis
                        .term(t)
                        .iter()
                        .enumerate()
                        .map(|(j, &a)| phi[j * p1 + usize::from(a)])
                        .product();
                }
            }
            let mut local = Mat::<f64>::zeros(terms.len(), m);
            matmul(
                local.as_mut(),
                Accum::Replace,
                design.transpose(),
                weighted.as_ref(),
                1.0,
                Par::Seq,
            );
            for (col, &t) in terms.iter().enumerate() {
                for o in 0..m {
                    coefficients[(t, o)] += c as f64 * local[(col, o)];
                }
            }
        }
        Pce::from_coefficients(basis, coefficients)
    }
}

impl IndexSet {
    /// The linear map of [`IndexSet::project`]: the basis and the `keys.len() x terms` matrix
    /// `M` with `c_alpha = sum_x M[x, alpha] f(x)` (every point of the set among the keys),
    /// so that a study projects through the same [`crate::uq::pce::Projector`] as for an
    /// isotropic grid. Equal to [`IndexSet::project`] up to the order of the sums.
    pub fn projection_matrix(&self, keys: &[PointKey]) -> Result<(Basis, Mat<f64>), UqError> {
        let position = positions(keys);
        let basis = self.basis()?;
        let row: HashMap<&[u8], usize> = basis.terms().enumerate().map(|(t, a)| (a, t)).collect();
        let mut m = Mat::<f64>::zeros(keys.len(), basis.len());
        for (k, c) in self.combination_coefficients() {
            let mut pts = Vec::new();
            let mut missing = false;
            for_each_tensor_point(k, false, &mut |packed, w| match position.get(&packed) {
                Some(&p) => pts.push((p, w)),
                None => missing = true,
            });
            if missing {
                return Err(invalid_index(
                    k,
                    "an index whose points are all among the keys",
                ));
            }
            let mut terms = Vec::new();
            for_each_box_term(k, &mut |a| terms.push(row[a]));
            let p1 = k.iter().map(|&v| half_degree(v)).max().unwrap_or(0) + 1;
            let mut phi = vec![0.0; self.dim * p1];
            for &(p, w) in &pts {
                for (j, &node) in keys[p].as_slice().iter().enumerate() {
                    let x = gp_node(node).expect("keys index the 127-point rule");
                    orthonormal_all(x, &mut phi[j * p1..(j + 1) * p1]);
                }
                for &t in &terms {
                    let v: f64 = basis
                        .term(t)
                        .iter()
                        .enumerate()
                        .map(|(j, &a)| phi[j * p1 + usize::from(a)])
                        .product();
                    m[(p, t)] += c as f64 * w * v;
                }
            }
        }
        Ok((basis, m))
    }
}

fn positions(keys: &[PointKey]) -> HashMap<u128, usize> {
    keys.iter()
        .enumerate()
        .map(|(i, k)| (k.packed(), i))
        .collect()
}

fn check_dim(dim: usize) -> Result<(), UqError> {
    if dim == 0 || dim > MAX_DIM {
        return Err(UqError::Dimension { dim, max: MAX_DIM });
    }
    Ok(())
}

fn invalid_index(k: &[u8], allowed: &'static str) -> UqError {
    UqError::Invalid {
        what: "grid multi-index",
        value: format!("{k:?}"),
        allowed,
    }
}

/// The backward neighbours `k - e_j` (`k_j > 1`).
pub(super) fn backward(k: &[u8]) -> impl Iterator<Item = Vec<u8>> + '_ {
    (0..k.len()).filter(|&j| k[j] > 1).map(move |j| {
        let mut b = k.to_vec();
        b[j] -= 1;
        b
    })
}

/// Number of points whose node levels are exactly `k`: prod_j (1 if k_j = 1 else 2^(k_j - 1)).
pub(super) fn new_point_count(k: &[u8]) -> usize {
    k.iter().fold(1usize, |n, &v| {
        n.saturating_mul(if v == 1 { 1 } else { 1 << (v - 1) })
    })
}

/// The keys whose node levels are exactly `k`, lexicographically.
pub(super) fn new_keys(k: &[u8]) -> Vec<PointKey> {
    let per_dim: Vec<Vec<u8>> = k.iter().map(|&v| new_keys_1d(v.into())).collect();
    let mut idx = vec![0usize; k.len()];
    let mut out = Vec::with_capacity(new_point_count(k));
    loop {
        let key: Vec<u8> = idx.iter().zip(&per_dim).map(|(&i, n)| n[i]).collect();
        out.push(PointKey::new(&key));
        if !next_index(&mut idx, |j| per_dim[j].len()) {
            return out;
        }
    }
}

/// 1D weights (uniform probability measure) of the rule of a level, or of its difference
/// rule `U^l - U^(l-1)` (node `j` of rule `l` is node `(j - 1) / 2` of rule `l - 1` if odd).
fn rule_weights(level: u8, difference: bool) -> Vec<f64> {
    let l = usize::from(level);
    let w = gp_weights(l).expect("levels are within 1..=7");
    let coarse = if difference && l > 1 {
        gp_weights(l - 1)
    } else {
        None
    };
    (0..w.len())
        .map(|j| {
            let c = match coarse {
                Some(c) if j % 2 == 1 => c[(j - 1) / 2],
                _ => 0.0,
            };
            0.5 * (w[j] - c)
        })
        .collect()
}

/// Calls `f(packed key, weight)` for every point of the tensor rule `U^k` (or of `D^k`), last
/// dimension fastest.
pub(super) fn for_each_tensor_point(k: &[u8], difference: bool, f: &mut impl FnMut(u128, f64)) {
    let ws: Vec<Vec<f64>> = k.iter().map(|&v| rule_weights(v, difference)).collect();
    let mut idx = vec![0usize; k.len()];
    loop {
        let mut w = 1.0;
        let mut packed = 0u128;
        for (j, &i) in idx.iter().enumerate() {
            w *= ws[j][i];
            packed = (packed << 7) | u128::from(gp_key(k[j].into(), i));
        }
        f(packed, w);
        if !next_index(&mut idx, |j| ws[j].len()) {
            return;
        }
    }
}

/// Largest Legendre degree whose square the 1D rule of a level integrates exactly.
fn half_degree(level: u8) -> usize {
    gp_degree(level.into()) / 2
}

/// Calls `f(alpha)` for every multi-degree of the box `alpha_j <= h(k_j)`.
fn for_each_box_term(k: &[u8], f: &mut impl FnMut(&[u8])) {
    let mut a = vec![0usize; k.len()];
    let mut a8 = vec![0u8; k.len()];
    loop {
        a8.iter_mut().zip(&a).for_each(|(t, &v)| *t = v as u8);
        f(&a8);
        if !next_index(&mut a, |j| half_degree(k[j]) + 1) {
            return;
        }
    }
}
