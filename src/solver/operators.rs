//! The reference-element operator tables of the DG discretisation: the modal Legendre basis
//! `P_0..P_p` and its derivatives at the Gauss-Legendre points of [-1, 1], pre-multiplied by
//! the quadrature weights where the volume integrals need them:
//!
//! ```text
//! bq[k][i]  = P_i(xi_k)                  (values at the points)
//! bt[i][k]  = P_i(xi_k)                  (the same, mode-major)
//! dm[k][i]  = (2i+1) w_k P_i'(xi_k)      ((2i+1)/h int F P_i' dxi = sum_k F(xi_k) dm[k][i] / h)
//! sm[k][i]  = (2i+1)/2 w_k P_i(xi_k)     ((2i+1)/h (h/2) int S P_i dxi = sum_k S(xi_k) sm[k][i])
//! ```
//! (dimensionless): the inverse mass matrix `(2i+1)/h` of the modal basis is folded in up to
//! the factor 1/h. `bt`, `dm` and `sm` are stored as two-lane vectors over pairs of points
//! (`bt2`, `dm2`, `sm2`, each `[i][pair]`; for an odd number of points the last pair repeats
//! the last point with zero weight) for the paired volume kernel of `solver::dg`. One table
//! per (modes, points) pair in use.
//! Reference: Karniadakis & Sherwin (2005), §2.3 and §4.1.

use crate::numeric::{gauss_legendre, legendre_all};
use wide::f64x2;

/// The modal basis at the Gauss points of the reference element in the layouts of the module
/// docs (`bq` row-major as `[k * nm + i]`; `bt`, `dm`, `sm` kept only as pairs of points).
#[derive(Clone, Debug)]
pub(crate) struct RefOp {
    pub nm: usize,
    pub nq: usize,
    /// Quadrature nodes and weights on [-1, 1].
    pub xi: Vec<f64>,
    pub wq: Vec<f64>,
    pub bq: Vec<f64>,
    /// `bt[i][k] = P_i(xi_k)`, `dm[k][i] = (2i+1) w_k P_i'(xi_k)`, `sm[k][i] = (2i+1)/2 w_k
    /// P_i(xi_k)` on pairs of points, `[i * ceil(nq / 2) + j]` holding points `2j` and
    /// `2j + 1` of mode `i`; for odd `nq` the second lane of the last pair is the last point
    /// again, with zero weight in `dm2` and `sm2` (so it adds nothing).
    pub bt2: Vec<f64x2>,
    pub dm2: Vec<f64x2>,
    pub sm2: Vec<f64x2>,
}

/// Table `t` (laid out `[k * nm + i]` if `weighted`, else `[i * nq + k]`) as mode-major pairs
/// of points; a missing last point is the last point again, with weight 0 if `weighted`.
fn pairs(t: &[f64], nm: usize, nq: usize, weighted: bool) -> Vec<f64x2> {
    let at = |i: usize, k: usize| match (k < nq, weighted) {
        (true, true) => t[k * nm + i],
        (true, false) => t[i * nq + k],
        (false, true) => 0.0,
        (false, false) => t[i * nq + nq - 1],
    };
    (0..nm)
        .flat_map(|i| {
            (0..nq.div_ceil(2)).map(move |j| f64x2::new([at(i, 2 * j), at(i, 2 * j + 1)]))
        })
        .collect()
}

/// Table `t` of `(nm, nq)` pairs as `[[f64x2; NP]; NM]` (NP = ceil(nq / 2)).
#[inline(always)]
pub(crate) fn fixed_pairs<const NM: usize, const NP: usize>(t: &[f64x2]) -> &[[f64x2; NP]; NM] {
    let (rows, _) = t.as_chunks::<NP>();
    rows.try_into().expect("NM x NP paired operator")
}

impl RefOp {
    pub(crate) fn new(nm: usize, nq: usize) -> Self {
        let (xi, wq) = gauss_legendre(nq);
        let mut bq = vec![0.0; nq * nm];
        let mut bt = vec![0.0; nq * nm];
        let mut dm = vec![0.0; nq * nm];
        let mut sm = vec![0.0; nq * nm];
        let mut v = vec![0.0; nm];
        let mut d = vec![0.0; nm];
        for k in 0..nq {
            legendre_all(xi[k], &mut v, &mut d);
            for i in 0..nm {
                bq[k * nm + i] = v[i];
                let m = 2.0 * i as f64 + 1.0;
                bt[i * nq + k] = v[i];
                dm[k * nm + i] = m * d[i] * wq[k];
                sm[k * nm + i] = 0.5 * m * v[i] * wq[k];
            }
        }
        RefOp {
            nm,
            nq,
            bt2: pairs(&bt, nm, nq, false),
            dm2: pairs(&dm, nm, nq, true),
            sm2: pairs(&sm, nm, nq, true),
            xi,
            wq,
            bq,
        }
    }
}

/// The default number of Gauss points for `nm` modes: the 3/2 over-integration rule.
pub(crate) fn default_nq(nm: usize) -> usize {
    (3 * nm).div_ceil(2)
}

/// The (modes, quadrature points) pairs the operator is compiled for: `order + 1` modes in
/// 2..=9 with `nm`, `ceil(3 nm / 2)` or `2 nm` points.
pub fn supported(order: usize, nq: usize) -> bool {
    let nm = order + 1;
    (2..=9).contains(&nm) && (nq == nm || nq == default_nq(nm) || nq == 2 * nm)
}
