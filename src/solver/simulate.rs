//! Run a network to its periodic state.
//!
//! Cycles are integrated one after the other; the time step follows the CFL condition of the
//! current state (recomputed every step from the largest `|u| + c` at every element's ends) and
//! is stretched so that every cycle ends exactly on a step. After each cycle the midpoint
//! pressure of every vessel is compared with the previous cycle's on a uniform phase grid; the
//! run stops when the largest difference, relative to that vessel's pulse pressure, is below
//! the tolerance, or at the cycle cap (then `converged` is false).

use super::basis::legendre_all;
use super::dg::{Discretization, OutletKind, Workspace};
use super::error::SolverError;
use super::init::{mean_flow, MeanFlow};
use super::tube_law::Wall;
use super::{InitialState, Integrator, SolverConfig};
use crate::inflow::Inflow;
use crate::network::Network;

/// Time series at one point over the last computed cycle. All series of a [`Simulation`]
/// share its time vector `t`.
#[derive(Clone, Debug, PartialEq)]
pub struct PointSeries {
    pub vessel: usize,
    /// Axial position [m] from the vessel inlet.
    pub x_m: f64,
    /// Pressure [Pa].
    pub p: Vec<f64>,
    /// Velocity [m/s].
    pub u: Vec<f64>,
    /// Area [m^2].
    pub a: Vec<f64>,
    /// Local wave speed c(A) [m/s].
    pub c: Vec<f64>,
    /// The wall at this point (for wave separation and conversions).
    pub wall: Wall,
}

impl PointSeries {
    fn new(vessel: usize, x_m: f64, wall: Wall) -> Self {
        PointSeries {
            vessel,
            x_m,
            p: Vec::new(),
            u: Vec::new(),
            a: Vec::new(),
            c: Vec::new(),
            wall,
        }
    }

    fn clear(&mut self) {
        self.p.clear();
        self.u.clear();
        self.a.clear();
        self.c.clear();
    }

    /// Flow Q = A u [m^3/s].
    pub fn q(&self) -> Vec<f64> {
        self.a.iter().zip(&self.u).map(|(a, u)| a * u).collect()
    }
}

/// A waveform resampled on a uniform phase grid of one cycle.
pub type Waveform = Vec<f64>;

/// Linear resampling of `(t, v)` at `n` uniform phases `t0 + k T / n`, k = 0..n.
pub fn resample(t: &[f64], v: &[f64], t0: f64, period: f64, n: usize) -> Waveform {
    let mut out = Vec::with_capacity(n);
    let mut j = 0;
    for k in 0..n {
        let s = t0 + period * k as f64 / n as f64;
        while j + 2 < t.len() && t[j + 1] < s {
            j += 1;
        }
        let (ta, tb) = (t[j], t[(j + 1).min(t.len() - 1)]);
        let w = if tb > ta {
            ((s - ta) / (tb - ta)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        out.push(v[j] + w * (v[(j + 1).min(v.len() - 1)] - v[j]));
    }
    out
}

/// The result of a run.
#[derive(Clone, Debug)]
pub struct Simulation {
    /// Cycles computed.
    pub cycles: usize,
    /// Whether the periodic tolerance was met before the cycle cap.
    pub converged: bool,
    /// Last cycle-to-cycle change (largest over vessels, relative to pulse pressure).
    pub periodic_error: f64,
    /// The change after each cycle (from the second on).
    pub periodic_history: Vec<f64>,
    pub period_s: f64,
    pub elements: usize,
    /// Unknowns: DG coefficients plus windkessel pressures.
    pub unknowns: usize,
    pub steps_last_cycle: usize,
    pub steps_total: usize,
    pub rhs_evaluations: usize,
    /// The mean-flow solution used for the start (and R_T).
    pub mean_flow: MeanFlow,
    /// Times of the last cycle's samples, from its start [s] (first 0, last T).
    pub t: Vec<f64>,
    /// Midpoint series of every vessel, in network order.
    pub midpoints: Vec<PointSeries>,
    /// Series at the configured extra probes.
    pub probes: Vec<PointSeries>,
    /// Upwind inlet flow over the last cycle [m^3/s].
    pub inlet_q: Vec<f64>,
    /// Volume balance of the last cycle [m^3]: network volume at its start and end, volume in
    /// through the inlet, out through all outlets (exact discrete fluxes of the integrator).
    pub volume_start: f64,
    pub volume_end: f64,
    pub volume_in: f64,
    pub volume_out: f64,
}

struct Probe {
    el: usize,
    basis: Vec<f64>,
    wall: Wall,
}

fn make_probe(disc: &Discretization, net: &Network, v: usize, fraction: f64) -> (Probe, f64) {
    let ves = &net.vessels[v];
    let x = fraction.clamp(0.0, 1.0) * ves.length_m;
    let (el, xi) = disc.locate(v, x);
    let mut basis = vec![0.0; disc.nm];
    let mut d = vec![0.0; disc.nm];
    legendre_all(xi, &mut basis, &mut d);
    let wall = Wall::new(
        ves.stiffness.beta_at(x),
        ves.a0_at(x),
        ves.p_ext_pa,
        net.blood.rho,
    );
    (Probe { el, basis, wall }, x)
}

fn record(disc: &Discretization, y: &[f64], probes: &[Probe], out: &mut [PointSeries]) {
    for (p, s) in probes.iter().zip(out.iter_mut()) {
        let (a, u) = disc.eval(y, p.el, &p.basis);
        s.p.push(p.wall.pressure(a));
        s.u.push(u);
        s.a.push(a);
        s.c.push(p.wall.wave_speed(a));
    }
}

/// Total volume in the network [m^3]: sum over elements of h * (mean area) = h a_0.
fn volume(disc: &Discretization, y: &[f64]) -> f64 {
    (0..disc.n_el)
        .map(|el| disc.element_length(el) * y[disc.offset(el)])
        .sum()
}

/// Stability limit of the explicit integrators for upwind DG of order p, as the largest
/// `lambda dt / h` (lambda = |u| + c). Measured on the 55-artery network (see the README);
/// close to the classical `1 / (2p + 1)` scaling of RK-DG (Cockburn & Shu 2001).
fn stability_limit(order: usize, integrator: Integrator) -> f64 {
    let base = 1.0 / (2.0 * order as f64 + 1.0);
    match integrator {
        Integrator::Ab2 => 0.45 * base,
        Integrator::Rk3 => 0.9 * base,
    }
}

fn stable_dt(disc: &Discretization, ws: &Workspace, limit: f64) -> f64 {
    let mut dt = f64::INFINITY;
    for el in 0..disc.n_el {
        dt = dt.min(disc.element_length(el) / ws.lambda[el]);
    }
    limit * dt
}

/// Runs the network to its periodic state. See [`simulate_with`] for cancellation.
pub fn simulate(
    net: &Network,
    inflow: &Inflow,
    cfg: &SolverConfig,
) -> Result<Simulation, SolverError> {
    simulate_with(net, inflow, cfg, &|| false)
}

/// Runs the network to its periodic state; `cancelled()` is polled every few hundred steps
/// and ends the run with [`SolverError::Cancelled`] when it returns true.
pub fn simulate_with(
    net: &Network,
    inflow: &Inflow,
    cfg: &SolverConfig,
    cancelled: &dyn Fn() -> bool,
) -> Result<Simulation, SolverError> {
    if !(cfg.cfl > 0.0 && cfg.cfl <= 1.0) {
        return Err(SolverError::Setup(format!(
            "cfl = {} is out of range: allowed (0, 1]",
            cfg.cfl
        )));
    }
    if cfg.max_cycles == 0 || cfg.samples_per_cycle < 2 {
        return Err(SolverError::Setup(
            "max_cycles must be at least 1 and samples_per_cycle at least 2".into(),
        ));
    }
    let disc = Discretization::new(net, cfg)?;
    let period = inflow.period();
    let mf = mean_flow(net, inflow.mean()).map_err(SolverError::Setup)?;

    // Initial state.
    let mut y = vec![0.0; disc.n_state];
    for (v, ves) in net.vessels.iter().enumerate() {
        let rho = net.blood.rho;
        disc.project(v, &mut y, |x| {
            let wall = Wall::new(ves.stiffness.beta_at(x), ves.a0_at(x), ves.p_ext_pa, rho);
            let a = match cfg.init {
                InitialState::Windkessel => wall.area(mf.inlet_pressure),
                InitialState::Plain => ves.a0_at(x),
            };
            (a, 0.0)
        });
    }
    for (k, o) in disc.outlets.iter().enumerate() {
        if let OutletKind::Windkessel {
            inv_r2,
            p_venous,
            state,
            ..
        } = o.kind
        {
            y[state] = match cfg.init {
                InitialState::Windkessel => p_venous + mf.outlet_flow[k] / inv_r2,
                InitialState::Plain => p_venous,
            };
        }
    }

    // Probes: every midpoint, then the extra ones.
    let mut probes = Vec::new();
    let mut series = Vec::new();
    for v in 0..net.vessels.len() {
        let (p, x) = make_probe(&disc, net, v, 0.5);
        series.push(PointSeries::new(v, x, p.wall));
        probes.push(p);
    }
    for pr in &cfg.probes {
        if pr.vessel >= net.vessels.len() {
            return Err(SolverError::Setup(format!(
                "probe vessel index {} does not exist",
                pr.vessel
            )));
        }
        let (p, x) = make_probe(&disc, net, pr.vessel, pr.fraction);
        series.push(PointSeries::new(pr.vessel, x, p.wall));
        probes.push(p);
    }
    let n_mid = net.vessels.len();

    let mut ws = disc.workspace();
    let mut f_cur = vec![0.0; disc.n_state];
    let mut f_prev = vec![0.0; disc.n_state];
    let mut y_tmp = vec![0.0; disc.n_state];
    let mut f_tmp = vec![0.0; disc.n_state];
    let mut f_tmp2 = vec![0.0; disc.n_state];
    let limit = stability_limit(cfg.order, cfg.integrator) * cfg.cfl;
    let n_out = disc.outlets.len();

    let mut t = 0.0;
    let mut times = vec![0.0];
    let mut inlet_q = Vec::new();
    record(&disc, &y, &probes, &mut series);
    let mut prev_cycle: Option<Vec<Waveform>> = None;
    let mut history = Vec::new();
    let mut steps_total = 0usize;
    let mut rhs_evals = 0usize;
    let mut have_prev = false;
    let mut dt_prev = 0.0;
    let (mut qin_prev, mut qout_prev) = (0.0, 0.0);
    let mut cycles = 0;
    let mut converged = false;
    let mut periodic_error = f64::INFINITY;
    let mut steps_cycle = 0;
    let mut vol_start = volume(&disc, &y);
    let (mut vol_in, mut vol_out) = (0.0, 0.0);

    for cycle in 1..=cfg.max_cycles {
        let t_end = cycle as f64 * period;
        let t_start = t;
        steps_cycle = 0;
        while t < t_end - 1e-9 * period {
            disc.rhs(t, inflow, &y, &mut f_cur, &mut ws)?;
            rhs_evals += 1;
            let qin = ws.inlet_q;
            let qout: f64 = ws.outlet_q.iter().sum();
            let dt_cfl = stable_dt(&disc, &ws, limit);
            if !(dt_cfl.is_finite() && dt_cfl > 0.0) {
                return Err(SolverError::Setup(format!(
                    "time step {dt_cfl} s is not positive"
                )));
            }
            let remaining = t_end - t;
            let n_rem = (remaining / dt_cfl).ceil().max(1.0);
            let dt = remaining / n_rem;
            let (din, dout);
            match (cfg.integrator, have_prev) {
                (Integrator::Ab2, true) => {
                    let w = dt / dt_prev;
                    let (c1, c0) = (1.0 + 0.5 * w, -0.5 * w);
                    for i in 0..disc.n_state {
                        y[i] += dt * (c1 * f_cur[i] + c0 * f_prev[i]);
                    }
                    din = dt * (c1 * qin + c0 * qin_prev);
                    dout = dt * (c1 * qout + c0 * qout_prev);
                }
                (Integrator::Ab2, false) => {
                    // Heun start-up step.
                    for i in 0..disc.n_state {
                        y_tmp[i] = y[i] + dt * f_cur[i];
                    }
                    disc.rhs(t + dt, inflow, &y_tmp, &mut f_tmp, &mut ws)?;
                    rhs_evals += 1;
                    for i in 0..disc.n_state {
                        y[i] += 0.5 * dt * (f_cur[i] + f_tmp[i]);
                    }
                    din = 0.5 * dt * (qin + ws.inlet_q);
                    dout = 0.5 * dt * (qout + ws.outlet_q.iter().sum::<f64>());
                }
                (Integrator::Rk3, _) => {
                    for i in 0..disc.n_state {
                        y_tmp[i] = y[i] + dt * f_cur[i];
                    }
                    disc.rhs(t + dt, inflow, &y_tmp, &mut f_tmp, &mut ws)?;
                    let (qin2, qout2) = (ws.inlet_q, ws.outlet_q.iter().sum::<f64>());
                    for i in 0..disc.n_state {
                        y_tmp[i] = 0.75 * y[i] + 0.25 * (y_tmp[i] + dt * f_tmp[i]);
                    }
                    disc.rhs(t + 0.5 * dt, inflow, &y_tmp, &mut f_tmp2, &mut ws)?;
                    let (qin3, qout3) = (ws.inlet_q, ws.outlet_q.iter().sum::<f64>());
                    for i in 0..disc.n_state {
                        y[i] = y[i] / 3.0 + 2.0 / 3.0 * (y_tmp[i] + dt * f_tmp2[i]);
                    }
                    rhs_evals += 2;
                    din = dt * (qin + qin2 + 4.0 * qin3) / 6.0;
                    dout = dt * (qout + qout2 + 4.0 * qout3) / 6.0;
                }
            }
            vol_in += din;
            vol_out += dout;
            std::mem::swap(&mut f_prev, &mut f_cur);
            qin_prev = qin;
            qout_prev = qout;
            have_prev = true;
            dt_prev = dt;
            t += dt;
            steps_cycle += 1;
            steps_total += 1;
            inlet_q.push(din / dt);
            times.push(t - t_start);
            record(&disc, &y, &probes, &mut series);
            if steps_total % 512 == 0 && cancelled() {
                return Err(SolverError::Cancelled);
            }
        }
        t = t_end;
        cycles = cycle;
        let _ = n_out;
        // Periodicity check on the midpoint pressures.
        let cur: Vec<Waveform> = series[..n_mid]
            .iter()
            .map(|s| resample(&times, &s.p, 0.0, period, cfg.samples_per_cycle))
            .collect();
        if let Some(prev) = &prev_cycle {
            let mut err: f64 = 0.0;
            for (c, p) in cur.iter().zip(prev) {
                let (mx, mn) = c
                    .iter()
                    .fold((f64::MIN, f64::MAX), |(a, b), &v| (a.max(v), b.min(v)));
                let pp = (mx - mn).max(1e-9 * mx.abs()).max(1e-12);
                let d = c
                    .iter()
                    .zip(p)
                    .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
                err = err.max(d / pp);
            }
            periodic_error = err;
            history.push(err);
            if err < cfg.periodic_tolerance {
                converged = true;
            }
        }
        if converged || cycle == cfg.max_cycles {
            break;
        }
        if cancelled() {
            return Err(SolverError::Cancelled);
        }
        prev_cycle = Some(cur);
        // Start the next cycle's record from the current state.
        times.clear();
        times.push(0.0);
        inlet_q.clear();
        for s in series.iter_mut() {
            s.clear();
        }
        record(&disc, &y, &probes, &mut series);
        vol_start = volume(&disc, &y);
        vol_in = 0.0;
        vol_out = 0.0;
    }
    let volume_end = volume(&disc, &y);
    let probes_out = series.split_off(n_mid);
    Ok(Simulation {
        cycles,
        converged,
        periodic_error,
        periodic_history: history,
        period_s: period,
        elements: disc.n_el,
        unknowns: disc.n_state,
        steps_last_cycle: steps_cycle,
        steps_total,
        rhs_evaluations: rhs_evals,
        mean_flow: mf,
        t: times,
        midpoints: series,
        probes: probes_out,
        inlet_q,
        volume_start: vol_start,
        volume_end,
        volume_in: vol_in,
        volume_out: vol_out,
    })
}
