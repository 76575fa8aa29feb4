//! One-dimensional quadrature rules on [-1, 1]: Gauss-Legendre and the nested Gauss-Patterson
//! (Kronrod-Patterson) family with 1, 3, 7, 15, 31, 63 and 127 points.
//!
//! Weights are for `int_{-1}^{1} f(x) dx` (they sum to 2); the sparse grids divide them by 2 to
//! integrate against the uniform probability measure.
//!
//! # Gauss-Legendre
//!
//! ```text
//! nodes:   the n roots of P_n, by Newton from x ~ -cos(pi (i + 3/4) / (n + 1/2)), i = 0..n
//!          (the one implementation of the crate, in `crate::numeric`)
//! weights: w_i = 2 / ((1 - x_i^2) P_n'(x_i)^2)
//! exact for polynomials of degree <= 2n - 1
//! ```
//!
//! # Gauss-Patterson
//!
//! Patterson (1968) extends an n-point rule with nodes `x_1..x_n` by n + 1 new nodes, the roots
//! of a polynomial `q` of degree n + 1 that is orthogonal to every polynomial of degree <= n with
//! respect to the (sign-changing) weight `pi_n(x) = prod_i (x - x_i)`:
//!
//! ```text
//! q(x) = sum_{j=0}^{n+1} a_j P_j(x),  a_{n+1} = 1,
//! sum_{j=0}^{n} a_j G_kj = -G_{k,n+1}   (k = 0..n),   G_kj = int_{-1}^{1} pi_n P_j P_k dx
//! ```
//!
//! The 2n + 1 point interpolatory rule on old and new nodes then integrates every polynomial of
//! degree 3n + 1 exactly (3n + 2 by symmetry when n is odd). Starting from the midpoint rule
//! this gives 1, 3, 7, 15, 31, 63, 127 points exact to degree 1, 5, 11, 23, 47, 95, 191. New and
//! old nodes interlace, so each new node is bracketed between two consecutive old nodes (or an
//! end point) and found by safeguarded Newton iteration; `G` is integrated exactly by a
//! Gauss-Legendre rule, and the weights solve the moment equations in the Legendre basis
//!
//! ```text
//! sum_i w_i P_k(z_i) = 2 delta_k0,   k = 0..2n   (well conditioned for these nodes)
//! ```
//!
//! The construction is run once, offline, in 110-digit arithmetic by the generator
//! `src/uq/gauss_patterson_table.py` (mpmath), whose residuals are below 1e-89; the f64 values
//! nearest to its results are tabulated in `gauss_patterson_table.rs`. (The same construction in
//! f64 loses 1e-9 on the 127-point rule: the system for `a` is badly conditioned there, which is
//! why the table is computed in high precision.) Only the 127 nodes of the largest rule are
//! stored: node `j` of the rule of level `i` is node `(j + 1) 2^(7 - i) - 1` of the 127-point
//! rule, so nesting is exact bit for bit. `tests/uq_quadrature.rs` proves exactness to the
//! degrees above (Legendre moments and monomials, relative error 1e-13; observed <= 1.3e-15)
//! and failure one degree beyond. For the 127-point rule the degree-192 error is only 1.6e-21
//! (110-digit value), invisible in f64, so its failure is shown at degree 204 (1.6e-9).
//!
//! References: T. N. L. Patterson, "The optimum addition of points to quadrature formulae",
//! Math. Comp. 22 (1968) 847-856; A. S. Kronrod, "Nodes and weights of quadrature formulas"
//! (1965); Abramowitz & Stegun (1964) §25.4.29 for Gauss-Legendre.

use super::gauss_patterson_table::*;

/// Number of Gauss-Patterson rules available (levels 1..=7: 1 to 127 points).
pub const GP_MAX_LEVEL: usize = 7;

/// Number of nodes of the largest Gauss-Patterson rule; its node set contains all smaller rules.
pub const GP_MAX_POINTS: usize = 127;

/// A one-dimensional quadrature rule on [-1, 1]: nodes sorted increasingly, weights summing to 2.
#[derive(Clone, Debug, PartialEq)]
pub struct Rule1d {
    pub nodes: Vec<f64>,
    pub weights: Vec<f64>,
}

impl Rule1d {
    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// True if the rule has no node.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// `sum_i w_i f(x_i)`, an approximation of `int_{-1}^{1} f(x) dx`.
    pub fn integrate(&self, f: impl Fn(f64) -> f64) -> f64 {
        self.nodes
            .iter()
            .zip(&self.weights)
            .map(|(&x, &w)| w * f(x))
            .sum()
    }
}

/// Number of points of the Gauss-Patterson rule of a level (1-based): 1, 3, 7, ..., 127.
pub fn gp_points(level: usize) -> usize {
    (1usize << level) - 1
}

/// Polynomial degree integrated exactly by the Gauss-Patterson rule of a level:
/// 1, 5, 11, 23, 47, 95, 191 (`3 * 2^(level-1) - 1`).
pub fn gp_degree(level: usize) -> usize {
    if level == 1 {
        1
    } else {
        3 * (1usize << (level - 1)) - 1
    }
}

/// Level (1-based) at which node `key` (an index into the 127-point rule) first appears:
/// the nodes of level `i` are the keys `(j + 1) 2^(7 - i) - 1`, `j = 0..2^i - 1`.
pub fn gp_key_level(key: u8) -> usize {
    GP_MAX_LEVEL - (u32::from(key) + 1).trailing_zeros() as usize
}

/// Key (index into the 127-point rule) of node `j` (0-based, ascending) of the rule of a level.
pub fn gp_key(level: usize, j: usize) -> u8 {
    // Infallible for level <= 7 and j < 2^level - 1: the value is at most 126.
    (((j + 1) << (GP_MAX_LEVEL - level)) - 1) as u8
}

/// Node of index `key` (0..127) of the 127-point Gauss-Patterson rule; `None` beyond.
pub fn gp_node(key: u8) -> Option<f64> {
    GP_NODES_127.get(usize::from(key)).copied()
}

/// Weights (summing to 2, ascending nodes) of the Gauss-Patterson rule of a level (1..=7).
pub fn gp_weights(level: usize) -> Option<&'static [f64]> {
    let w: &'static [f64] = match level {
        1 => &GP_WEIGHTS_1,
        2 => &GP_WEIGHTS_3,
        3 => &GP_WEIGHTS_7,
        4 => &GP_WEIGHTS_15,
        5 => &GP_WEIGHTS_31,
        6 => &GP_WEIGHTS_63,
        7 => &GP_WEIGHTS_127,
        _ => return None,
    };
    Some(w)
}

/// The Gauss-Patterson rule of a level (1..=7), or `None` outside that range.
pub fn gauss_patterson(level: usize) -> Option<Rule1d> {
    let weights = gp_weights(level)?.to_vec();
    let nodes = (0..weights.len())
        .map(|j| GP_NODES_127[usize::from(gp_key(level, j))])
        .collect();
    Some(Rule1d { nodes, weights })
}

/// The n-point Gauss-Legendre rule (n >= 1): [`crate::numeric::gauss_legendre`] as a
/// [`Rule1d`].
pub fn gauss_legendre(n: usize) -> Rule1d {
    let (nodes, weights) = crate::numeric::gauss_legendre(n);
    Rule1d { nodes, weights }
}

/// Gauss-Legendre rule mapped to [a, b] (weights sum to b - a).
pub fn gauss_legendre_on(n: usize, a: f64, b: f64) -> Rule1d {
    let r = gauss_legendre(n);
    let h = 0.5 * (b - a);
    Rule1d {
        nodes: r.nodes.iter().map(|&x| a + h * (x + 1.0)).collect(),
        weights: r.weights.iter().map(|&w| h * w).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn key_levels() {
        assert_eq!(gp_key_level(63), 1);
        assert_eq!(gp_key_level(31), 2);
        assert_eq!(gp_key_level(95), 2);
        assert_eq!(gp_key_level(0), 7);
        assert_eq!(gp_key(1, 0), 63);
        assert_eq!(gp_key(7, 126), 126);
    }
}
