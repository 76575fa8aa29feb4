//! The reference-element operator tables of the DG discretisation: the modal Legendre basis
//! `P_0..P_p` and its derivatives at the Gauss-Legendre points of [-1, 1], pre-multiplied by
//! the quadrature weights where the volume integrals need them:
//!
//! ```text
//! bq[k][i]  = P_i(xi_k)                  (values at the points)
//! bt[i][k]  = P_i(xi_k)                  (the same, transposed: loop over points inside)
//! dm[k][i]  = (2i+1) w_k P_i'(xi_k)      ((2i+1)/h int F P_i' dxi = sum_k F(xi_k) dm[k][i] / h)
//! sm[k][i]  = (2i+1)/2 w_k P_i(xi_k)     ((2i+1)/h (h/2) int S P_i dxi = sum_k S(xi_k) sm[k][i])
//! ```
//! plus, for an even number of points, `bt`, `dm` and `sm` as two-lane vectors over pairs of
//! points (`bt2`, `dm2`, `sm2`, each `[i][pair]`) for the paired volume kernel of
//! `solver::dg` (dimensionless): the inverse mass matrix `(2i+1)/h` of the modal basis is folded in up to
//! the factor 1/h, and each table is laid out so that the loop the right-hand side vectorises
//! runs over its contiguous index. One table per (modes, points) pair in use.
//! Reference: Karniadakis & Sherwin (2005), §2.3 and §4.1.

use crate::numeric::{gauss_legendre, legendre_all};
use wide::f64x2;

/// A row-major `NQ x NM` reference operator as a fixed-size array view.
#[inline(always)]
pub(crate) fn fixed<const NM: usize, const NQ: usize>(v: &[f64]) -> &[[f64; NM]; NQ] {
    let (rows, _) = v.as_chunks::<NM>();
    rows.try_into().expect("NQ x NM operator")
}

/// The modal basis at the Gauss points of the reference element in the layouts of the module
/// docs (row-major: `bq`, `dm`, `sm` as `[k * nm + i]`, `bt` as `[i * nq + k]`).
#[derive(Clone, Debug)]
pub(crate) struct RefOp {
    pub nm: usize,
    pub nq: usize,
    /// Quadrature nodes and weights on [-1, 1].
    pub xi: Vec<f64>,
    pub wq: Vec<f64>,
    pub bq: Vec<f64>,
    /// `bt[i * nq + k] = P_i(xi_k)`.
    pub bt: Vec<f64>,
    /// `dm[k * nm + i] = (2i+1) w_k P_i'(xi_k)`.
    pub dm: Vec<f64>,
    /// `sm[k * nm + i] = (2i+1)/2 w_k P_i(xi_k)`.
    pub sm: Vec<f64>,
    /// For even `nq`: `bt`, `dm`, `sm` on pairs of points, `[i * nq / 2 + j]` holding points
    /// `2j` and `2j + 1` of mode `i` (empty for odd `nq`).
    pub bt2: Vec<f64x2>,
    pub dm2: Vec<f64x2>,
    pub sm2: Vec<f64x2>,
}

/// Table `t` (laid out `[k * nm + i]` if `point_major`, else `[i * nq + k]`) as mode-major
/// pairs of points; empty for an odd number of points.
fn pairs(t: &[f64], nm: usize, nq: usize, point_major: bool) -> Vec<f64x2> {
    if nq % 2 != 0 {
        return Vec::new();
    }
    let at = |i: usize, k: usize| if point_major { t[k * nm + i] } else { t[i * nq + k] };
    (0..nm)
        .flat_map(|i| (0..nq / 2).map(move |j| f64x2::new([at(i, 2 * j), at(i, 2 * j + 1)])))
        .collect()
}

/// Table `t` of `(nm, nq)` pairs as `[[f64x2; NP]; NM]` (NP = nq / 2).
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
            bt,
            dm,
            sm,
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
