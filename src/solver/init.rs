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
//! total resistance R_T and start every vessel from `p_w = R_T mean(Q_in) + p_v`. Here the same
//! reduction is done by nodal analysis (one linear solve, `G p = b`), which is equivalent for a
//! tree and still correct when vessels merge or outlets have different venous pressures:
//! `p_w` is the pressure of the inlet node. The same solve gives each terminal's mean flow Q_k,
//! from which the capacitor pressures start at `p_C = p_v + Q_k R2`.

use crate::network::{End, Network, Outlet, Start};
use nalgebra::{DMatrix, DVector};

/// Steady (mean-flow) solution of the resistive network.
#[derive(Clone, Debug, PartialEq)]
pub struct MeanFlow {
    /// Pressure at the network inlet [Pa] (the paper's p_w).
    pub inlet_pressure: f64,
    /// `(p_w - p_v) / Q` with the first outlet's venous pressure: the network's total
    /// resistance R_T [Pa s/m^3] when all venous pressures are equal.
    pub total_resistance: f64,
    /// Mean flow through each outlet [m^3/s], in the order of [`Network::outlets`].
    pub outlet_flow: Vec<f64>,
    /// Pressure at each junction [Pa].
    pub junction_pressure: Vec<f64>,
}

/// Poiseuille resistance of vessel `v` [Pa s/m^3].
pub fn vessel_resistance(net: &Network, v: usize) -> f64 {
    let ves = &net.vessels[v];
    let kr = net.blood.friction_coefficient();
    // Composite Simpson on 32 intervals (exact for an untapered vessel).
    let n = 32;
    let h = ves.length_m / n as f64;
    let g = |x: f64| {
        let a = ves.a0_at(x);
        1.0 / (a * a)
    };
    let mut s = g(0.0) + g(ves.length_m);
    for i in 1..n {
        s += if i % 2 == 1 { 4.0 } else { 2.0 } * g(i as f64 * h);
    }
    kr * s * h / 3.0
}

/// Resistance of outlet `k` and the pressure it drains to.
fn outlet_resistance(net: &Network, k: usize) -> (f64, f64) {
    let (v, o) = &net.outlets[k];
    match o {
        Outlet::Windkessel {
            r1, r2, p_venous, ..
        } => (r1 + r2, *p_venous),
        Outlet::Reflection { rt } => {
            let ves = &net.vessels[*v];
            let z0 = ves.impedance_at(ves.length_m, net.blood.rho);
            (z0 * (1.0 + rt) / (1.0 - rt), ves.p_ext_pa)
        }
    }
}

/// Solves the mean-flow problem for an inflow of mean `q_mean` [m^3/s].
pub fn mean_flow(net: &Network, q_mean: f64) -> Result<MeanFlow, String> {
    let nj = net.junctions.len();
    let no = net.outlets.len();
    let n = 1 + nj + no;
    let node_start = |s: Start| match s {
        Start::Inlet => 0,
        Start::Junction(j) => 1 + j,
    };
    let node_end = |e: End| match e {
        End::Junction(j) => 1 + j,
        End::Outlet(k) => 1 + nj + k,
    };
    // A floor on resistances keeps an inviscid network (R_f = 0) solvable: vessels then
    // connect their nodes almost perfectly.
    let r_out_min = (0..no)
        .map(|k| outlet_resistance(net, k).0)
        .filter(|r| r.is_finite() && *r > 0.0)
        .fold(f64::INFINITY, f64::min);
    let floor = if r_out_min.is_finite() {
        1e-9 * r_out_min
    } else {
        1.0
    };
    let mut g = DMatrix::<f64>::zeros(n, n);
    let mut b = DVector::<f64>::zeros(n);
    b[0] = q_mean;
    for (v, ves) in net.vessels.iter().enumerate() {
        let r = vessel_resistance(net, v).max(floor);
        let (i, j) = (node_start(ves.start), node_end(ves.end));
        g[(i, i)] += 1.0 / r;
        g[(j, j)] += 1.0 / r;
        g[(i, j)] -= 1.0 / r;
        g[(j, i)] -= 1.0 / r;
    }
    let mut r_out = Vec::with_capacity(no);
    for k in 0..no {
        let (r, p) = outlet_resistance(net, k);
        let i = 1 + nj + k;
        if r.is_finite() && r > 0.0 {
            g[(i, i)] += 1.0 / r;
            b[i] += p / r;
        }
        r_out.push((r, p));
    }
    let p = g.lu().solve(&b).ok_or_else(|| {
        "the mean-flow problem is singular: no outlet drains the network".to_string()
    })?;
    let outlet_flow = (0..no)
        .map(|k| {
            let (r, pv) = r_out[k];
            if r.is_finite() && r > 0.0 {
                (p[1 + nj + k] - pv) / r
            } else {
                0.0
            }
        })
        .collect();
    let pv0 = r_out.first().map(|x| x.1).unwrap_or(0.0);
    Ok(MeanFlow {
        inlet_pressure: p[0],
        total_resistance: (p[0] - pv0) / q_mean,
        outlet_flow,
        junction_pressure: (0..nj).map(|j| p[1 + j]).collect(),
    })
}

/// Volume compliance of vessel `v` at rest, `int A0 / (rho c0^2) dx` [m^3/Pa] (the area
/// derivative `dA/dp = 2 sqrt(A) / beta` at A = A0).
pub fn vessel_compliance(net: &Network, v: usize) -> f64 {
    let ves = &net.vessels[v];
    let n = 32;
    let h = ves.length_m / n as f64;
    let g = |x: f64| 2.0 * ves.a0_at(x).sqrt() / ves.stiffness.beta_at(x);
    let mut s = g(0.0) + g(ves.length_m);
    for i in 1..n {
        s += if i % 2 == 1 { 4.0 } else { 2.0 } * g(i as f64 * h);
    }
    s * h / 3.0
}

/// Total compliance of the network: every vessel's plus every windkessel's [m^3/Pa].
pub fn total_compliance(net: &Network) -> f64 {
    let c1d: f64 = (0..net.vessels.len())
        .map(|v| vessel_compliance(net, v))
        .sum();
    let cwk: f64 = net
        .outlets
        .iter()
        .map(|(_, o)| match o {
            Outlet::Windkessel { c, .. } => *c,
            Outlet::Reflection { .. } => 0.0,
        })
        .sum();
    c1d + cwk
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
