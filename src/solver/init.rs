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
