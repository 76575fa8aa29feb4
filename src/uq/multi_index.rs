//! Total-degree multi-index sets and the tensor Legendre basis they define.
//!
//! ```text
//! A(d, P) = { alpha in N^d : |alpha| = alpha_1 + ... + alpha_d <= P },   #A = C(d + P, P)
//! Phi_alpha(xi) = prod_j phi_{alpha_j}(xi_j)      (phi_n orthonormal Legendre, see `legendre`)
//! E[Phi_alpha Phi_beta] = delta_alpha,beta        for xi ~ U(-1, 1)^d
//! ```
//!
//! Order: graded lexicographic — by total degree, then lexicographically decreasing
//! (`alpha` before `beta` if the first differing component is larger in `alpha`). So term 0 is
//! the constant and terms `1..=d` are `e_1, ..., e_d` (the linear term in each input).
//! Counts: (d, P) = (3, 3): 20, (4, 3): 35, (6, 3): 84.

use super::legendre::orthonormal_all;
use super::UqError;

/// Largest total order accepted.
pub const MAX_ORDER: usize = 30;

/// A total-degree orthonormal Legendre basis.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Basis {
    dim: usize,
    order: usize,
    /// Row-major `n_terms x dim`.
    indices: Vec<u8>,
}

impl Basis {
    /// All multi-indices of total degree <= `order` in `dim` variables, graded lex order.
    pub fn total_degree(dim: usize, order: usize) -> Result<Self, UqError> {
        if dim == 0 || dim > super::sparse_grid::MAX_DIM {
            return Err(UqError::Dimension {
                dim,
                max: super::sparse_grid::MAX_DIM,
            });
        }
        if order > MAX_ORDER {
            return Err(UqError::Invalid {
                what: "polynomial order",
                value: order.to_string(),
                allowed: "0..=30",
            });
        }
        let mut indices = Vec::new();
        let mut alpha = vec![0u8; dim];
        for deg in 0..=order {
            push_degree(&mut indices, &mut alpha, 0, deg);
        }
        Ok(Basis {
            dim,
            order,
            indices,
        })
    }

    /// A basis of any set of multi-indices containing the constant term (e.g. the
    /// anisotropic set of an adaptive grid, [`crate::uq::adaptive`]), put in the graded lex
    /// order of [`Basis::total_degree`]; [`Basis::order`] is then the largest total degree.
    /// Errors name a wrong length, a missing constant term or a repeated term.
    pub fn from_terms(dim: usize, terms: &[Vec<u8>]) -> Result<Self, UqError> {
        if dim == 0 || dim > super::sparse_grid::MAX_DIM {
            return Err(UqError::Dimension {
                dim,
                max: super::sparse_grid::MAX_DIM,
            });
        }
        if let Some(t) = terms.iter().find(|t| t.len() != dim) {
            return Err(UqError::Shape {
                what: "components of a basis multi-index",
                expected: dim,
                found: t.len(),
            });
        }
        let degree = |t: &[u8]| t.iter().map(|&a| usize::from(a)).sum::<usize>();
        let mut sorted: Vec<&Vec<u8>> = terms.iter().collect();
        // graded lex: by total degree, then lexicographically decreasing
        sorted.sort_by(|a, b| degree(a).cmp(&degree(b)).then_with(|| b.cmp(a)));
        let invalid = |value: String, allowed| UqError::Invalid {
            what: "basis multi-index set",
            value,
            allowed,
        };
        if sorted.first().is_none_or(|t| degree(t) != 0) {
            return Err(invalid(
                format!("{} terms", terms.len()),
                "a set that contains the constant term 0",
            ));
        }
        if let Some(w) = sorted.windows(2).find(|w| w[0] == w[1]) {
            return Err(invalid(format!("{:?} twice", w[0]), "each term once"));
        }
        let order = sorted.last().map_or(0, |t| degree(t));
        Ok(Basis {
            dim,
            order,
            indices: sorted.into_iter().flatten().copied().collect(),
        })
    }

    /// Number of variables.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Total order P.
    pub fn order(&self) -> usize {
        self.order
    }

    /// Number of terms, C(d + P, P).
    pub fn len(&self) -> usize {
        self.indices.len() / self.dim
    }

    /// True if the basis has no term (never).
    pub fn is_empty(&self) -> bool {
        self.indices.is_empty()
    }

    /// Multi-index of term `t`.
    pub fn term(&self, t: usize) -> &[u8] {
        &self.indices[t * self.dim..(t + 1) * self.dim]
    }

    /// Iterator over the multi-indices.
    pub fn terms(&self) -> impl Iterator<Item = &[u8]> {
        self.indices.chunks_exact(self.dim)
    }

    /// Index of a multi-index in the basis.
    pub fn position(&self, alpha: &[u8]) -> Option<usize> {
        self.terms().position(|t| t == alpha)
    }

    /// Fills `out[t] = Phi_t(xi)` for every term; `xi.len() == dim()`, `out.len() == len()`.
    /// `scratch` must hold `dim() * (order() + 1)` values.
    pub fn evaluate_into(&self, xi: &[f64], scratch: &mut [f64], out: &mut [f64]) {
        let p1 = self.order + 1;
        for (j, &x) in xi.iter().enumerate() {
            orthonormal_all(x, &mut scratch[j * p1..(j + 1) * p1]);
        }
        for (o, alpha) in out.iter_mut().zip(self.terms()) {
            *o = alpha
                .iter()
                .enumerate()
                .map(|(j, &a)| scratch[j * p1 + usize::from(a)])
                .product();
        }
    }

    /// `Phi_t(xi)` for every term.
    pub fn evaluate(&self, xi: &[f64]) -> Vec<f64> {
        let mut scratch = vec![0.0; self.dim * (self.order + 1)];
        let mut out = vec![0.0; self.len()];
        self.evaluate_into(xi, &mut scratch, &mut out);
        out
    }

    /// Design matrix `Phi[k, t] = Phi_t(xi_k)` for row-major points (`n x dim`).
    pub fn design_matrix(&self, points: &[f64]) -> faer::Mat<f64> {
        let n = points.len() / self.dim;
        let mut m = faer::Mat::<f64>::zeros(n, self.len());
        let mut scratch = vec![0.0; self.dim * (self.order + 1)];
        let mut row = vec![0.0; self.len()];
        for (k, xi) in points.chunks_exact(self.dim).enumerate() {
            self.evaluate_into(xi, &mut scratch, &mut row);
            for (t, &v) in row.iter().enumerate() {
                m[(k, t)] = v;
            }
        }
        m
    }
}

/// Pushes, in lexicographically decreasing order, all alpha with alpha[..j] fixed and
/// alpha[j..] summing to `rest`.
fn push_degree(out: &mut Vec<u8>, alpha: &mut [u8], j: usize, rest: usize) {
    let d = alpha.len();
    if j == d - 1 {
        alpha[j] = rest as u8;
        out.extend_from_slice(alpha);
        return;
    }
    for a in (0..=rest).rev() {
        alpha[j] = a as u8;
        push_degree(out, alpha, j + 1, rest - a);
    }
    alpha[j] = 0;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_and_order() {
        // C(d + P, P): (3,3) 20, (4,3) 35, (6,3) 84 (issue text, SPEC §3 table).
        for (d, p, n) in [(3, 3, 20), (4, 3, 35), (6, 3, 84), (1, 5, 6)] {
            assert_eq!(Basis::total_degree(d, p).expect("valid").len(), n);
        }
        let b = Basis::total_degree(2, 2).expect("valid");
        let terms: Vec<&[u8]> = b.terms().collect();
        assert_eq!(
            terms,
            vec![&[0, 0][..], &[1, 0], &[0, 1], &[2, 0], &[1, 1], &[0, 2]]
        );
    }
}
