//! The sparse-grid (Smolyak) interpolant of a completed level, as weights on its points: the
//! warm start of a point of the next level (see [`super::runner`]).
//!
//! With `I^i` the 1D Lagrange interpolant on the `2^i - 1` nodes of the Gauss-Patterson rule of
//! level `i`, the interpolant of level `l` in `d` dimensions is Smolyak's combination (the same
//! coefficients as the quadrature rule of [`crate::uq::sparse_grid`]):
//!
//! ```text
//! A(l, d) f (x) = sum_{ max(l, d) <= |i| <= l + d - 1 } (-1)^q C(d - 1, q) (I^{i_1} (x) ... (x) I^{i_d}) f (x),
//!                 q = l + d - 1 - |i|
//!              = sum_k w_k(x) f(x_k)      over the points x_k of the level-l grid
//! ```
//! (Barthelmann, Novak & Ritter, "High dimensional polynomial interpolation on sparse grids",
//! Adv. Comput. Math. 12 (2000) 273-288, eq. 2 and Lemma 1.) The rules are nested, so every
//! tensor grid of the combination is part of the level-l grid and the interpolant uses exactly
//! its points. It interpolates (`w_k(x_j) = delta_kj` at the grid's points) and is exact for
//! every polynomial in the span of the tensor spaces of the combination: in particular for
//! every polynomial of total degree `<= 2^l - 2` in any one variable alone, plus all products
//! of low-degree terms the grid resolves (a full quadratic needs level 3).
//!
//! Every unknown of a stored periodic state is interpolated with the same weights (each one is
//! treated like a quantity of interest): the weights depend on x alone, so the predicted start
//! of a point is the same bits for any thread count and after a resume.

use crate::uq::quadrature::{gp_key, gp_node, gp_points};
use crate::uq::sparse_grid::{binomial, for_each_index, next_index};
use crate::uq::PointKey;
use std::collections::HashMap;

/// Largest 1D Gauss-Patterson level whose Lagrange interpolant is used (15 nodes): the level-4
/// grid, the donors of a level-5 study (the default level of the built-in inflow and
/// proximal-distal cases' largest studies). Not measured beyond: a degree-30 interpolant would also interpolate the
/// donors' residual transients (up to the periodic tolerance), and the runner falls back to
/// the linear prediction there.
const MAX_1D_LEVEL: usize = 4;

/// The values at `x` of the Lagrange basis polynomials of the nodes of the 1D Gauss-Patterson
/// rule of level `i` (ascending nodes). Exact 1 and 0 when `x` is one of the nodes.
fn lagrange_1d(i: usize, x: f64) -> Vec<f64> {
    let nodes: Vec<f64> = (0..gp_points(i))
        .map(|j| gp_node(gp_key(i, j)).unwrap_or(f64::NAN))
        .collect();
    if let Some(j) = nodes.iter().position(|&n| n == x) {
        let mut v = vec![0.0; nodes.len()];
        v[j] = 1.0;
        return v;
    }
    (0..nodes.len())
        .map(|j| {
            (0..nodes.len())
                .filter(|&m| m != j)
                .map(|m| (x - nodes[m]) / (nodes[j] - nodes[m]))
                .product()
        })
        .collect()
}

/// The weights `w_k(x)` of the Smolyak interpolant of level `level` at `x` (see the module
/// docs), one per key of `keys`, the points of the level-`level` Gauss-Patterson grid in
/// `x.len()` dimensions (any order). Refused, with the reason, when a point of the combination
/// is not among `keys` (the level is not complete), when the level needs a 1D rule above
/// [`MAX_1D_LEVEL`], or when the weights are not finite.
pub fn smolyak_weights(x: &[f64], level: usize, keys: &[PointKey]) -> Result<Vec<f64>, String> {
    let dim = x.len();
    if level == 0 || dim == 0 {
        return Err(format!(
            "level {level} in {dim} dimensions: nothing to interpolate"
        ));
    }
    if level > MAX_1D_LEVEL {
        return Err(format!(
            "a level-{level} interpolant needs 1D rules of {} nodes (at most {} used)",
            gp_points(level),
            gp_points(MAX_1D_LEVEL)
        ));
    }
    let index: HashMap<&[u8], usize> = keys
        .iter()
        .enumerate()
        .map(|(k, key)| (key.as_slice(), k))
        .collect();
    // lag[j][i - 1]: the 1D basis values of dimension j at level i.
    let lag: Vec<Vec<Vec<f64>>> = x
        .iter()
        .map(|&xj| (1..=level).map(|i| lagrange_1d(i, xj)).collect())
        .collect();
    let mut w = vec![0.0; keys.len()];
    let mut missing: Option<Vec<u8>> = None;
    let q_max = level + dim - 1;
    for_each_index(dim, 1, level, level.max(dim), q_max, &mut |is| {
        let s: usize = is.iter().sum();
        let q = q_max - s;
        let c = binomial(dim - 1, q) as f64 * if q.is_multiple_of(2) { 1.0 } else { -1.0 };
        let mut idx = vec![0usize; dim];
        let mut key = vec![0u8; dim];
        loop {
            let mut v = c;
            for j in 0..dim {
                v *= lag[j][is[j] - 1][idx[j]];
                key[j] = gp_key(is[j], idx[j]);
            }
            if v != 0.0 {
                match index.get(key.as_slice()) {
                    Some(&k) => w[k] += v,
                    None => missing = missing.take().or(Some(key.clone())),
                }
            }
            // The next point of the tensor grid.
            if !next_index(&mut idx, |j| gp_points(is[j])) {
                return;
            }
        }
    });
    if let Some(key) = missing {
        return Err(format!(
            "point {} of the level-{level} grid has no state",
            PointKey::new(&key)
        ));
    }
    if let Some(k) = w.iter().position(|v| !v.is_finite()) {
        return Err(format!("weight of point {} is {}", keys[k], w[k]));
    }
    Ok(w)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::uq::{Rule, SparseGrid};

    /// Reference: the interpolation property and polynomial exactness of Smolyak's formula
    /// (Barthelmann, Novak & Ritter 2000, Lemma 1 and Prop. 1). On the level-3 grid in 3
    /// dimensions the weights at a grid point are the unit vector of that point, they sum to 1
    /// anywhere, and they reproduce `1 + x - 2 y z + 0.5 x^2 + y^6 - x y` (every term in the
    /// grid's space: degree <= 6 in one variable, total degree 2 in two) at off-grid points to
    /// 1e-12; a term outside the space (`x^2 y^2 z^2`) is not reproduced (error > 1e-3), so the
    /// check can fail.
    #[test]
    fn interpolates_and_reproduces_the_grid_polynomials() {
        let grid = SparseGrid::new(3, 3, Rule::GaussPatterson).expect("grid");
        let keys = grid.keys();
        let f = |p: &[f64]| {
            let (x, y, z) = (p[0], p[1], p[2]);
            1.0 + x - 2.0 * y * z + 0.5 * x * x + y.powi(6) - x * y
        };
        let g = |p: &[f64]| (p[0] * p[1] * p[2]).powi(2);
        for k in [0, 3, grid.len() - 1] {
            let w = smolyak_weights(grid.point(k), 3, keys).expect("weights");
            for (j, &v) in w.iter().enumerate() {
                let want = if j == k { 1.0 } else { 0.0 };
                assert!((v - want).abs() < 1e-14, "point {k}: w[{j}] = {v}");
            }
        }
        let mut worst_g: f64 = 0.0;
        for x in [[0.3, -0.55, 0.81], [-0.9, 0.12, 0.47], [0.66, 0.66, -0.2]] {
            let w = smolyak_weights(&x, 3, keys).expect("weights");
            let sum: f64 = w.iter().sum();
            assert!((sum - 1.0).abs() < 1e-12, "sum {sum}");
            let at = |h: &dyn Fn(&[f64]) -> f64| -> f64 {
                (0..grid.len()).map(|k| w[k] * h(grid.point(k))).sum()
            };
            assert!(
                (at(&f) - f(&x)).abs() < 1e-12,
                "{x:?}: {} vs {}",
                at(&f),
                f(&x)
            );
            worst_g = worst_g.max((at(&g) - g(&x)).abs());
        }
        assert!(worst_g > 1e-3, "x^2 y^2 z^2 reproduced to {worst_g}");
    }

    /// An incomplete level or a level beyond the largest 1D rule used is refused by name.
    #[test]
    fn incomplete_levels_are_refused() {
        let grid = SparseGrid::new(2, 2, Rule::GaussPatterson).expect("grid");
        let keys = &grid.keys()[..grid.len() - 1];
        let e = smolyak_weights(&[0.1, 0.2], 2, keys);
        assert!(e.is_err_and(|e| e.contains("has no state")));
        let e = smolyak_weights(&[0.1, 0.2], 5, grid.keys());
        assert!(e.is_err_and(|e| e.contains("31 nodes")));
    }
}
