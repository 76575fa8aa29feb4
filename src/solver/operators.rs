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
//! the factor 1/h. `bt` is stored mode-major (`[i][k]`); `dm` and `sm` mode-major over pairs
//! of points (`dm2`, `sm2`, each `[i][pair][2]`; for an odd number of points the last pair
//! repeats the last point with zero weight), so that the volume kernel of `solver::block` sums
//! the even and the odd points of a projection separately and adds the two, in the order the
//! earlier kernel on pairs of points did. One table per (modes, points) pair in use.
//! Reference: Karniadakis & Sherwin (2005), §2.3 and §4.1.

use crate::numeric::{gauss_legendre, legendre_all};

/// The modal basis at the Gauss points of the reference element in the layouts of the module
/// docs (`bq` row-major as `[k * nm + i]`, `bt` mode-major as `[i * nq + k]`; `dm`, `sm`
/// kept only as pairs of points).
#[derive(Clone, Debug)]
pub(crate) struct RefOp {
    pub nm: usize,
    pub nq: usize,
    /// Quadrature nodes and weights on [-1, 1].
    pub xi: Vec<f64>,
    pub wq: Vec<f64>,
    pub bq: Vec<f64>,
    /// `bt[i][k] = P_i(xi_k)` as `[i * nq + k]`.
    pub bt: Vec<f64>,
    /// `dm[k][i] = (2i+1) w_k P_i'(xi_k)`, `sm[k][i] = (2i+1)/2 w_k P_i(xi_k)` on pairs of
    /// points, `[i * ceil(nq / 2) + j]` holding points `2j` and `2j + 1` of mode `i`; for odd
    /// `nq` the second entry of the last pair has zero weight (the last point again).
    pub dm2: Vec<[f64; 2]>,
    pub sm2: Vec<[f64; 2]>,
}

/// Weight table `t` (laid out `[k * nm + i]`) as mode-major pairs of points; a missing last
/// point has weight 0.
fn pairs(t: &[f64], nm: usize, nq: usize) -> Vec<[f64; 2]> {
    let at = |i: usize, k: usize| if k < nq { t[k * nm + i] } else { 0.0 };
    (0..nm)
        .flat_map(|i| (0..nq.div_ceil(2)).map(move |j| [at(i, 2 * j), at(i, 2 * j + 1)]))
        .collect()
}

/// A mode-major table of `NM` rows of `NC` entries as `[[T; NC]; NM]`.
#[inline(always)]
pub(crate) fn fixed_rows<T, const NM: usize, const NC: usize>(t: &[T]) -> &[[T; NC]; NM] {
    let (rows, _) = t.as_chunks::<NC>();
    rows.try_into().expect("NM x NC operator table")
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
            dm2: pairs(&dm, nm, nq),
            sm2: pairs(&sm, nm, nq),
            bt,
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

/// The one table of the (modes, quadrature points, pairs of points) triples the operator is
/// compiled for, handed to the macro `$then`: `p + 1` modes for p = 1..=8, each with `p + 1`,
/// `ceil(3 (p + 1) / 2)` (the default 3/2 rule, `solver::operators::default_nq`) and
/// `2 (p + 1)` Gauss points; the third number is `ceil(points / 2)`, the pairs of points of
/// the volume kernel's projections (checked by a unit test).
#[rustfmt::skip]
macro_rules! supported_pairs {
    ($then:ident) => {
        $then!(
            (2, 2, 1), (2, 3, 2), (2, 4, 2),
            (3, 3, 2), (3, 5, 3), (3, 6, 3),
            (4, 4, 2), (4, 6, 3), (4, 8, 4),
            (5, 5, 3), (5, 8, 4), (5, 10, 5),
            (6, 6, 3), (6, 9, 5), (6, 12, 6),
            (7, 7, 4), (7, 11, 6), (7, 14, 7),
            (8, 8, 4), (8, 12, 6), (8, 16, 8),
            (9, 9, 5), (9, 14, 7), (9, 18, 9)
        )
    };
}
pub(crate) use supported_pairs;

/// The (modes, quadrature points) pairs of the table.
macro_rules! modes_and_points {
    ($(($m:literal, $q:literal, $p:literal)),*) => {
        &[$(($m, $q)),*]
    };
}

/// The (modes, quadrature points) pairs the operator is compiled for (the table
/// `supported_pairs`).
pub(crate) const SUPPORTED: &[(usize, usize)] = supported_pairs!(modes_and_points);

/// Whether the operator is compiled for `order` with `nq` quadrature points.
pub(crate) fn supported(order: usize, nq: usize) -> bool {
    SUPPORTED.contains(&(order + 1, nq))
}

/// The polynomial orders of the table.
pub(crate) fn supported_orders() -> std::ops::RangeInclusive<usize> {
    let orders = SUPPORTED.iter().map(|&(nm, _)| nm - 1);
    orders.clone().min().unwrap_or(1)..=orders.max().unwrap_or(0)
}

/// The quadrature point counts of the table for `order`, as text ("4, 6 or 8").
pub(crate) fn supported_points(order: usize) -> String {
    let points: Vec<String> = SUPPORTED
        .iter()
        .filter(|&&(nm, _)| nm == order + 1)
        .map(|&(_, nq)| nq.to_string())
        .collect();
    match points.split_last() {
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
        None => "none".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reference: the kernel's layout, `ceil(points / 2)` pairs of points, for every row of
    /// the table; and the default 3/2 rule of every order is in it (the order reduction of
    /// short vessels relies on that).
    #[test]
    fn the_table_is_consistent() {
        macro_rules! rows {
            ($(($m:literal, $q:literal, $p:literal)),*) => {
                [$(($m, $q, $p)),*]
            };
        }
        for (nm, nq, np) in supported_pairs!(rows) {
            assert_eq!(np, usize::div_ceil(nq, 2), "({nm}, {nq})");
        }
        for order in supported_orders() {
            assert!(supported(order, default_nq(order + 1)), "order {order}");
        }
        assert_eq!(supported_orders(), 1..=8);
        assert_eq!(supported_points(3), "4, 6 or 8");
    }
}
