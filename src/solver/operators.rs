//! The reference-element operator tables of the DG discretisation: the modal Legendre basis
//! `P_0..P_p` and its derivatives at the Gauss-Legendre points of [-1, 1], pre-multiplied by
//! the quadrature weights where the volume integrals need them:
//!
//! ```text
//! bq[k][i]   = P_i(xi_k)                 (values at the points)
//! dq_w[k][i] = w_k P_i'(xi_k)            (int F P_i' dxi = sum_k F(xi_k) dq_w[k][i])
//! bq_w[k][i] = w_k P_i(xi_k)             (int S P_i dxi  = sum_k S(xi_k) bq_w[k][i])
//! ```
//! (dimensionless; the element Jacobian h/2 is applied by the caller). One table per
//! (modes, points) pair in use. Reference: Karniadakis & Sherwin (2005), §2.3 and §4.1.

use crate::numeric::{gauss_legendre, legendre_all};

/// A row-major `NQ x NM` reference operator as a fixed-size array view.
#[inline(always)]
pub(crate) fn fixed<const NM: usize, const NQ: usize>(v: &[f64]) -> &[[f64; NM]; NQ] {
    let (rows, _) = v.as_chunks::<NM>();
    rows.try_into().expect("NQ x NM operator")
}

/// Basis values, weighted derivatives and weighted values of the modal basis at the Gauss
/// points of the reference element, row-major `[k * nm + i]`.
#[derive(Clone, Debug)]
pub(crate) struct RefOp {
    pub nm: usize,
    pub nq: usize,
    /// Quadrature nodes and weights on [-1, 1].
    pub xi: Vec<f64>,
    pub wq: Vec<f64>,
    pub bq: Vec<f64>,
    pub dq_w: Vec<f64>,
    pub bq_w: Vec<f64>,
}

impl RefOp {
    pub(crate) fn new(nm: usize, nq: usize) -> Self {
        let (xi, wq) = gauss_legendre(nq);
        let mut bq = vec![0.0; nq * nm];
        let mut dq_w = vec![0.0; nq * nm];
        let mut bq_w = vec![0.0; nq * nm];
        let mut v = vec![0.0; nm];
        let mut d = vec![0.0; nm];
        for k in 0..nq {
            legendre_all(xi[k], &mut v, &mut d);
            for i in 0..nm {
                bq[k * nm + i] = v[i];
                dq_w[k * nm + i] = d[i] * wq[k];
                bq_w[k * nm + i] = v[i] * wq[k];
            }
        }
        RefOp {
            nm,
            nq,
            xi,
            wq,
            bq,
            dq_w,
            bq_w,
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
