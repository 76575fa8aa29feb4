//! Input marginals and their map to the reference variable of the polynomial chaos.
//!
//! Every input `X_j` is written as a function of a reference ("germ") variable `xi_j` whose
//! density the quadrature and the polynomial basis are built for. For a uniform input the germ
//! is `xi ~ U(-1, 1)` with the Legendre basis (Xiu & Karniadakis 2002, Wiener-Askey scheme):
//!
//! ```text
//! X = (a + b)/2 + (b - a)/2 * xi,        xi = (2 X - a - b) / (b - a)
//! E[X] = (a + b)/2,  Var[X] = (b - a)^2 / 12
//! ```
//!
//! The KL variables of SPEC §3 (zero mean, unit variance, uniform) are
//! `Distribution::uniform(-sqrt(3), sqrt(3))`, see [`Distribution::unit_uniform`].
//!
//! Other families (e.g. Gaussian with Hermite polynomials) are added as new variants with their
//! own [`Germ`]; the grids and the chaos then dispatch on the germ.

use super::UqError;

/// The reference variable of an input and its polynomial family.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Germ {
    /// `xi ~ U(-1, 1)`, Legendre polynomials, Gauss-Legendre / Gauss-Patterson rules.
    UniformLegendre,
}

/// A marginal distribution of one input.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "family", rename_all = "snake_case")]
pub enum Distribution {
    /// Uniform on [a, b], a < b.
    Uniform { a: f64, b: f64 },
}

impl Distribution {
    /// Uniform on [a, b]; rejects a >= b and non-finite bounds.
    pub fn uniform(a: f64, b: f64) -> Result<Self, UqError> {
        if !(a.is_finite() && b.is_finite() && a < b) {
            return Err(UqError::Invalid {
                what: "uniform bounds",
                value: format!("[{a}, {b}]"),
                allowed: "finite a < b",
            });
        }
        Ok(Distribution::Uniform { a, b })
    }

    /// Uniform with mean `mean` and standard deviation `std` > 0: on mean ± sqrt(3) std.
    pub fn uniform_mean_std(mean: f64, std: f64) -> Result<Self, UqError> {
        let h = 3f64.sqrt() * std;
        Self::uniform(mean - h, mean + h)
    }

    /// Uniform with zero mean and unit variance: on [-sqrt(3), sqrt(3)] (the KL variables).
    pub fn unit_uniform() -> Self {
        let h = 3f64.sqrt();
        Distribution::Uniform { a: -h, b: h }
    }

    /// The reference variable and polynomial family.
    pub fn germ(&self) -> Germ {
        match self {
            Distribution::Uniform { .. } => Germ::UniformLegendre,
        }
    }

    /// Physical value of the reference coordinate `xi`.
    pub fn to_physical(&self, xi: f64) -> f64 {
        match *self {
            Distribution::Uniform { a, b } => 0.5 * (a + b) + 0.5 * (b - a) * xi,
        }
    }

    /// Reference coordinate of the physical value `x`.
    pub fn to_reference(&self, x: f64) -> f64 {
        match *self {
            Distribution::Uniform { a, b } => (2.0 * x - a - b) / (b - a),
        }
    }

    /// Mean of the input.
    pub fn mean(&self) -> f64 {
        match *self {
            Distribution::Uniform { a, b } => 0.5 * (a + b),
        }
    }

    /// Standard deviation of the input.
    pub fn std(&self) -> f64 {
        match *self {
            Distribution::Uniform { a, b } => (b - a) / 12f64.sqrt(),
        }
    }

    /// Support of the input.
    pub fn support(&self) -> (f64, f64) {
        match *self {
            Distribution::Uniform { a, b } => (a, b),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_map_round_trip() {
        // KL variable: U(-sqrt 3, sqrt 3) has mean 0, std 1 (SPEC §3).
        let d = Distribution::unit_uniform();
        assert!(d.mean().abs() < 1e-15);
        assert!((d.std() - 1.0).abs() < 1e-15);
        assert!((d.to_physical(1.0) - 3f64.sqrt()).abs() < 1e-15);
        let u = Distribution::uniform(2.0, 6.0).expect("valid bounds");
        assert_eq!(u.to_physical(-1.0), 2.0);
        assert_eq!(u.to_reference(5.0), 0.5);
        assert!(Distribution::uniform(1.0, 1.0).is_err());
    }
}
