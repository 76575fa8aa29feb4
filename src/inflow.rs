//! Cardiac inflow models Q_inlet(t) [m^3/s] imposed at the root of the network.
//!
//! - [`Stevens`]: the three-parameter pulsatile form of Stevens et al. (2003) used by
//!   Brault, Dumas & Lucor (2017), with the mean-preserving normalisation (see below).
//! - [`Table`]: a periodic table, linearly interpolated.
//! - [`Fourier`]: `Q(t) = a0 + sum_n a_n sin(2 pi n t / T + phi_n)`.

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Why an inflow could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InflowError {
    #[error("{field} = {value} is out of range: {allowed}")]
    OutOfRange {
        field: &'static str,
        value: f64,
        allowed: String,
    },
    #[error(
        "no phase angle phi in (0, pi/2] gives q_max = {q_max_ml_s:.3} ml/s with q_mean = {q_mean_ml_s:.3} ml/s \
         (n = {n}): the ratio q_max/q_mean must be at least {min_ratio:.4} (it is {ratio:.4})"
    )]
    NoPhase {
        q_mean_ml_s: f64,
        q_max_ml_s: f64,
        n: u32,
        ratio: f64,
        min_ratio: f64,
    },
    #[error("inflow table: {0}")]
    Table(String),
}

/// Stevens-type inflow
///
/// ```text
/// Q(t) = K * Qmean * sin^n(w s) cos(w s - phi),   s = t mod T,  w = pi / T
/// K    = sqrt(pi) Gamma((n+3)/2) / (Gamma((n+2)/2) sin(phi))
/// ```
///
/// Over one period the mean of `sin^n(w s) cos(w s - phi)` is
/// `sin(phi) Gamma((n+2)/2) / (sqrt(pi) Gamma((n+3)/2))`, so this K makes the cycle mean exactly
/// Qmean. (Brault et al. print `Gamma((1+n)/2)` in the denominator; with it the mean would be about
/// 2.6 Qmean. See SPEC §2.) The phase phi is the one for which the peak of Q equals Qmax. With
/// `theta = w s`, the peak satisfies `cos(2 theta - phi) = -(n-1)/(n+1) cos(phi)`, so the peak
/// time is known in closed form and phi is found by bisection on the monotone map
/// phi -> Qmax/Qmean.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Stevens {
    pub period_s: f64,
    pub q_mean: f64,
    pub q_max: f64,
    pub n: u32,
    /// Solved phase angle [rad].
    pub phi: f64,
    /// Normalisation constant K (dimensionless).
    pub k: f64,
}

/// Peak phase theta* of sin^n(theta) cos(theta - phi) on (0, pi).
fn stevens_peak_theta(n: f64, phi: f64) -> f64 {
    0.5 * (phi + (-(n - 1.0) / (n + 1.0) * phi.cos()).acos())
}

/// Normalisation constant K(phi).
fn stevens_k(n: f64, phi: f64) -> f64 {
    let lg = libm::lgamma((n + 3.0) / 2.0) - libm::lgamma((n + 2.0) / 2.0);
    PI.sqrt() * lg.exp() / phi.sin()
}

/// Peak-to-mean ratio Qmax/Qmean for a phase phi.
fn stevens_ratio(n: f64, phi: f64) -> f64 {
    let th = stevens_peak_theta(n, phi);
    stevens_k(n, phi) * th.sin().powf(n) * (th - phi).cos()
}

impl Stevens {
    /// The default exponent n = 13 (Brault et al.).
    pub const DEFAULT_N: u32 = 13;

    /// The same inflow shape (exponent n) with a new period [s], mean and peak [m^3/s]; `None`
    /// keeps the current value. Returns a clone when nothing changes (no phase to solve).
    pub fn with_values(
        &self,
        period_s: Option<f64>,
        q_mean: Option<f64>,
        q_max: Option<f64>,
    ) -> Result<Self, InflowError> {
        let t = period_s.unwrap_or(self.period_s);
        let qm = q_mean.unwrap_or(self.q_mean);
        let qx = q_max.unwrap_or(self.q_max);
        if (t, qm, qx) == (self.period_s, self.q_mean, self.q_max) {
            return Ok(self.clone());
        }
        Stevens::new(t, qm, qx, self.n)
    }

    /// Builds the inflow for a period `period_s` [s], mean `q_mean` and peak `q_max` [m^3/s].
    pub fn new(period_s: f64, q_mean: f64, q_max: f64, n: u32) -> Result<Self, InflowError> {
        if !(period_s.is_finite() && period_s > 0.0) {
            return Err(InflowError::OutOfRange {
                field: "period_s",
                value: period_s,
                allowed: "a positive number of seconds".into(),
            });
        }
        if !(q_mean.is_finite() && q_mean > 0.0) {
            return Err(InflowError::OutOfRange {
                field: "q_mean_ml_s",
                value: q_mean * 1e6,
                allowed: "a positive flow in ml/s".into(),
            });
        }
        if !(q_max.is_finite() && q_max > 0.0) {
            return Err(InflowError::OutOfRange {
                field: "q_max_ml_s",
                value: q_max * 1e6,
                allowed: "a positive flow in ml/s".into(),
            });
        }
        if !(1..=200).contains(&n) {
            return Err(InflowError::OutOfRange {
                field: "n",
                value: n as f64,
                allowed: "an integer exponent from 1 to 200".into(),
            });
        }
        let nf = n as f64;
        let ratio = q_max / q_mean;
        let min_ratio = stevens_ratio(nf, PI / 2.0);
        if ratio < min_ratio {
            return Err(InflowError::NoPhase {
                q_mean_ml_s: q_mean * 1e6,
                q_max_ml_s: q_max * 1e6,
                n,
                ratio,
                min_ratio,
            });
        }
        // The ratio decreases monotonically from +inf (phi -> 0) to min_ratio (phi = pi/2).
        let (mut lo, mut hi) = (1e-12_f64, PI / 2.0);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if stevens_ratio(nf, mid) > ratio {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi - lo < 1e-15 {
                break;
            }
        }
        let phi = 0.5 * (lo + hi);
        Ok(Stevens {
            period_s,
            q_mean,
            q_max,
            n,
            phi,
            k: stevens_k(nf, phi),
        })
    }

    /// Flow [m^3/s] at time t [s].
    pub fn flow(&self, t: f64) -> f64 {
        let s = t.rem_euclid(self.period_s);
        let th = PI * s / self.period_s;
        self.k * self.q_mean * th.sin().powi(self.n as i32) * (th - self.phi).cos()
    }

    /// Time of the peak within a cycle [s].
    pub fn peak_time(&self) -> f64 {
        stevens_peak_theta(self.n as f64, self.phi) * self.period_s / PI
    }
}

/// A periodic table of flow samples, linearly interpolated.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Table {
    pub period_s: f64,
    /// Sample times in `[0, period_s]`, strictly increasing.
    pub t_s: Vec<f64>,
    /// Flow samples [m^3/s].
    pub q: Vec<f64>,
}

impl Table {
    /// Builds a table; the period is `period_s`, or the last sample time when `None`.
    pub fn new(t_s: Vec<f64>, q: Vec<f64>, period_s: Option<f64>) -> Result<Self, InflowError> {
        if t_s.len() != q.len() {
            return Err(InflowError::Table(format!(
                "{} times but {} flow values",
                t_s.len(),
                q.len()
            )));
        }
        if t_s.len() < 2 {
            return Err(InflowError::Table("needs at least two samples".into()));
        }
        if let Some(i) = t_s
            .windows(2)
            .position(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
        {
            return Err(InflowError::Table(format!(
                "times must increase strictly: t[{}] = {} is followed by t[{}] = {}",
                i,
                t_s[i],
                i + 1,
                t_s[i + 1]
            )));
        }
        if let Some(i) = q.iter().position(|v| !v.is_finite()) {
            return Err(InflowError::Table(format!(
                "flow[{i}] is not a finite number"
            )));
        }
        let last = *t_s.last().unwrap_or(&0.0);
        let period_s = period_s.unwrap_or(last);
        if period_s.partial_cmp(&t_s[0]) != Some(std::cmp::Ordering::Greater) || period_s < last {
            return Err(InflowError::Table(format!(
                "period {period_s} s must be positive and at least the last sample time {last} s"
            )));
        }
        Ok(Table { period_s, t_s, q })
    }

    /// Flow [m^3/s] at time t [s]; between the last sample and the period it interpolates to
    /// the first sample of the next cycle.
    pub fn flow(&self, t: f64) -> f64 {
        let s = t.rem_euclid(self.period_s);
        let n = self.t_s.len();
        let (t0, tl) = (self.t_s[0], self.t_s[n - 1]);
        if s < t0 || s > tl {
            // Wrap-around interval from the last sample to the first one of the next cycle.
            let span = self.period_s - tl + t0;
            if span <= 0.0 {
                return self.q[0];
            }
            let d = if s > tl {
                s - tl
            } else {
                s + self.period_s - tl
            };
            return self.q[n - 1] + (self.q[0] - self.q[n - 1]) * d / span;
        }
        crate::network::interp_linear(&self.t_s, &self.q, s)
    }
}

/// Fourier series `Q(t) = a0 + sum_{k>=1} a_k sin(2 pi k t / T + phi_k)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Fourier {
    pub period_s: f64,
    /// `a0` [m^3/s].
    pub mean: f64,
    /// `(a_k [m^3/s], phi_k [rad])` for k = 1, 2, ...
    pub harmonics: Vec<(f64, f64)>,
}

impl Fourier {
    /// Flow [m^3/s] at time t [s].
    pub fn flow(&self, t: f64) -> f64 {
        let w = 2.0 * PI * t / self.period_s;
        self.harmonics
            .iter()
            .enumerate()
            .fold(self.mean, |acc, (k, &(a, ph))| {
                acc + a * ((k as f64 + 1.0) * w + ph).sin()
            })
    }
}

/// Any of the inflow models.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Inflow {
    Stevens(Stevens),
    Table(Table),
    Fourier(Fourier),
}

impl Inflow {
    /// Flow [m^3/s] at time t [s].
    pub fn flow(&self, t: f64) -> f64 {
        match self {
            Inflow::Stevens(s) => s.flow(t),
            Inflow::Table(s) => s.flow(t),
            Inflow::Fourier(s) => s.flow(t),
        }
    }

    /// Cardiac period T [s].
    pub fn period(&self) -> f64 {
        match self {
            Inflow::Stevens(s) => s.period_s,
            Inflow::Table(s) => s.period_s,
            Inflow::Fourier(s) => s.period_s,
        }
    }

    /// Cycle-mean flow [m^3/s]: exact for Stevens and Fourier, a 4096-point midpoint sum for tables.
    pub fn mean(&self) -> f64 {
        match self {
            Inflow::Stevens(s) => s.q_mean,
            Inflow::Fourier(s) => s.mean,
            Inflow::Table(tb) => {
                let n = 4096;
                let h = tb.period_s / n as f64;
                (0..n).map(|i| tb.flow((i as f64 + 0.5) * h)).sum::<f64>() / n as f64
            }
        }
    }
}
