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
//! (dimensionless): the inverse mass matrix `(2i+1)/h` of the modal basis is folded in up to
//! the factor 1/h, and each table is laid out so that the loop the right-hand side vectorises
//! runs over its contiguous index. One table per (modes, points) pair in use.
//! Reference: Karniadakis & Sherwin (2005), §2.3 and §4.1.

use crate::numeric::{gauss_legendre, legendre_all};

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
