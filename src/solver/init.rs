//! The mean-flow (resistive) problem of the network and the windkessel-informed initial state.
//!
//! Under steady flow every vessel is a Poiseuille resistance and every terminal a resistance to
//! its venous pressure:
//!
//! ```text
//! R_f = K_r int_0^L dx / A0(x)^2        (= 2 (zeta+2) pi mu L / A0^2 untapered)
//! R_out = R1 + R2                        (windkessel)
//! R_out = Z0 (1 + Rt) / (1 - Rt)         (reflection outlet, linear theory; open end if Rt = 1)
//! ```
//! Brault et al. (2017, eq. A_init and its footnote) reduce these in series and parallel to one
//! total resistance R_T and start every vessel from `p_w = R_T mean(Q_in) + p_v`. The same
//! reduction is done by nodal analysis ([`Network::mean_flow`]), which is equivalent for a
//! tree and still correct when vessels merge or outlets have different venous pressures:
//! `p_w` is the pressure of the inlet node. The same solve gives each terminal's mean flow Q_k,
//! from which the capacitor pressures start at `p_C = p_v + Q_k R2`.

pub use crate::network::MeanFlow;
use crate::network::Network;

/// Why the initial state cannot be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InitError {
    /// The nodal mean-flow system of the network has no solution at the mean inflow
    /// `q_mean_m3s` [m^3/s] (e.g. no outlet drains the network); `reason` is the network's
    /// explanation.
    #[error("{reason}")]
    MeanFlow { q_mean_m3s: f64, reason: String },
}

impl From<InitError> for super::SolverError {
    fn from(e: InitError) -> Self {
        super::SolverError::Setup(e.to_string())
    }
}

/// Solves the mean-flow problem at the mean inflow `q_mean` [m^3/s] (see
/// [`Network::mean_flow`]).
pub fn mean_flow(net: &Network, q_mean: f64) -> Result<MeanFlow, InitError> {
    net.mean_flow(q_mean).map_err(|e| InitError::MeanFlow {
        q_mean_m3s: q_mean,
        reason: e.to_string(),
    })
}

/// Total compliance of the network at rest: every vessel's plus every windkessel's [m^3/Pa].
pub fn total_compliance(net: &Network) -> f64 {
    net.volume_compliance() + net.peripheral_compliance()
}

/// Periodic pressure at the start of the cycle of the two-element windkessel
/// `C_T dp/dt = Q_in(t) - (p - p_v)/R_T` of the whole network [Pa].
///
/// ```text
/// p(T) - p_v = a (p(0) - p_v) + b,  a = exp(-T / (R_T C_T)),  b = the response from rest
/// periodic:   p(0) - p_v = b / (1 - a)
/// ```
/// `b` is integrated with the exact exponential integrator on a fine uniform grid (2000
/// steps, trapezoidal in Q).
pub fn windkessel_cycle_start(
    period: f64,
    flow: impl Fn(f64) -> f64,
    r_total: f64,
    c_total: f64,
    p_venous: f64,
) -> f64 {
    let tau = r_total * c_total;
    let n = 2000;
    let dt = period / n as f64;
    let e = (-dt / tau).exp();
    // Exact for piecewise-linear Q: p' = Q/C - p/tau.
    let mut p = 0.0;
    for i in 0..n {
        let (q0, q1) = (flow(i as f64 * dt), flow((i + 1) as f64 * dt));
        // Integral of exp(-(dt - s)/tau) Q(s)/C over the step with Q linear.
        let w1 = tau - tau * tau / dt * (1.0 - e); // weight of q1
        let w0 = tau * (1.0 - e) - w1; // weight of q0
        p = e * p + (w0 * q0 + w1 * q1) / c_total;
    }
    let a = (-period / tau).exp();
    p_venous + p / (1.0 - a)
}
