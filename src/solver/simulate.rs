//! Run a network to its periodic state.
//!
//! Cycles are integrated one after the other; the time step follows the CFL condition of the
//! current state (recomputed every step from the largest `|u| + c` at every element's ends) and
//! is stretched so that every cycle ends exactly on a step. After each cycle the midpoint
//! pressure of every vessel is compared with the previous cycle's on a uniform phase grid; the
//! run stops when the largest difference, relative to that vessel's pulse pressure, is below
//! the tolerance, or at the cycle cap (then `converged` is false).
//!
//! Slow-mode acceleration: whatever the start, the last transient to die is the whole
//! network's R_T C_T mode — a pressure offset common to every vessel and capacitor that decays
//! by `a = exp(-T / (R_T C_T))` per cycle (about 0.77 per cycle for the 55-artery network,
//! which would take some 20 cycles to reach 1e-3). With `S = V_1D + sum_k C_k p_C,k` the stored
//! volume at a cycle end and `E` its excess over the periodic state, the mode gives
//! `S_k - S_k-1 = -(1 - a) E_k-1` and `E_k = a E_k-1`, so after each cycle (from the second
//! on) the state is moved by the uniform pressure offset
//!
//! ```text
//! delta = -E_k / C_T = a (S_k - S_k-1) / ((1 - a) C_T)
//! ```
//! (every vessel's area re-projected at `p + delta`, every capacitor at `p_C + delta`), with C_T
//! the compliance of the current state. It changes only the transient, not the periodic state
//! (the fixed point), and convergence is still judged by two consecutive cycles.

use crate::numeric::legendre_all;
use super::dg::{Discretization, OutletKind};
use super::error::SolverError;
use super::init::{mean_flow, MeanFlow};
use super::stepper::Stepper;
use super::tube_law::Wall;
use super::{InitialState, SolverConfig};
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
    /// Vessel right-hand-side evaluations (one vessel each).
    pub rhs_evaluations: usize,
    /// Local-time-stepping stride of each vessel (1 = the finest step).
    pub strides: Vec<usize>,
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
    let mut basis = vec![0.0; disc.nm_of(el)];
    let mut d = vec![0.0; disc.nm_of(el)];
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

/// Stored volume `V_1D + sum C_k p_C,k` [m^3] (capacitor charge relative to 0 Pa).
fn stored_volume(disc: &Discretization, y: &[f64]) -> f64 {
    let mut s = volume(disc, y);
    for o in &disc.outlets {
        if let OutletKind::Windkessel { inv_c, state, .. } = o.kind {
            s += y[state] / inv_c;
        }
    }
    s
}

/// Compliance of the current state, `sum int 2 sqrt(A) / beta dx + sum C_k` [m^3/Pa].
fn state_compliance(disc: &Discretization, net: &Network, y: &[f64]) -> f64 {
    let mut c = 0.0;
    for el in 0..disc.n_el {
        let v = disc.vessel_of[el];
        let op = &disc.ops[disc.op_v[v]];
        let (xi, wq) = (&op.xi, &op.wq);
        let mut b = vec![0.0; op.nm];
        let mut db = vec![0.0; op.nm];
        let ves = &net.vessels[v];
        for (k, &x) in xi.iter().enumerate() {
            legendre_all(x, &mut b, &mut db);
            let (a, _) = disc.eval(y, el, &b);
            let xs = disc.x_left[el] + 0.5 * (1.0 + x) * disc.h[el];
            c += wq[k] * 0.5 * disc.h[el] * 2.0 * a.max(0.0).sqrt() / ves.stiffness.beta_at(xs);
        }
    }
    for o in &disc.outlets {
        if let OutletKind::Windkessel { inv_c, .. } = o.kind {
            c += 1.0 / inv_c;
        }
    }
    c
}

/// Moves the whole state by a uniform pressure offset `delta` [Pa].
fn shift_pressure(disc: &Discretization, net: &Network, y: &mut [f64], delta: f64) {
    let old = y.to_vec();
    for (v, ves) in net.vessels.iter().enumerate() {
        let rho = net.blood.rho;
        disc.project(v, y, |x| {
            let (el, xi) = disc.locate(v, x);
            let nm = disc.nm_of(el);
            let mut b = vec![0.0; nm];
            let mut db = vec![0.0; nm];
            legendre_all(xi, &mut b, &mut db);
            let (a, u) = disc.eval(&old, el, &b);
            let wall = Wall::new(ves.stiffness.beta_at(x), ves.a0_at(x), ves.p_ext_pa, rho);
            (wall.area(wall.pressure(a) + delta), u)
        });
    }
    for o in &disc.outlets {
        if let OutletKind::Windkessel { state, .. } = o.kind {
            y[state] += delta;
        }
    }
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
    let p_start = match cfg.init {
        InitialState::Windkessel | InitialState::Plain => mf.inlet_pressure,
        InitialState::Diastolic => {
            let pv = mf.inlet_pressure - mf.total_resistance * inflow.mean();
            super::init::windkessel_cycle_start(
                period,
                |t| inflow.flow(t),
                mf.total_resistance,
                super::init::total_compliance(net),
                pv,
            )
        }
    };
    let pv0 = mf.inlet_pressure - mf.total_resistance * inflow.mean();
    let start_scale = if mf.inlet_pressure > pv0 {
        (p_start - pv0) / (mf.inlet_pressure - pv0)
    } else {
        1.0
    };
    let mut y = vec![0.0; disc.n_state];
    for (v, ves) in net.vessels.iter().enumerate() {
        let rho = net.blood.rho;
        disc.project(v, &mut y, |x| {
            let wall = Wall::new(ves.stiffness.beta_at(x), ves.a0_at(x), ves.p_ext_pa, rho);
            let a = match cfg.init {
                InitialState::Windkessel | InitialState::Diastolic => wall.area(p_start),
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
                InitialState::Windkessel | InitialState::Diastolic => {
                    p_venous + start_scale * mf.outlet_flow[k] / inv_r2
                }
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
    // One evaluation of every vessel fills the element time scales for the strides.
    let mut scratch = vec![0.0; disc.n_state];
    for v in 0..net.vessels.len() {
        disc.vessel_rhs(v, 0.0, inflow, &y, &mut scratch, &mut ws)?;
    }
    let mut stepper = Stepper::new(&disc, &ws, cfg.lts_levels);

    let mut t = 0.0;
    let mut times = vec![0.0];
    let mut inlet_q = vec![inflow.flow(0.0)];
    record(&disc, &y, &probes, &mut series);
    let mut prev_cycle: Option<Vec<Waveform>> = None;
    let mut history = Vec::new();
    let mut steps_total = 0usize;
    let mut cycles = 0;
    let mut converged = false;
    let mut periodic_error = f64::INFINITY;
    let mut steps_cycle = 0;
    let mut vol_start = volume(&disc, &y);
    let mut stored: Vec<f64> = vec![stored_volume(&disc, &y)];

    for cycle in 1..=cfg.max_cycles {
        let t_end = cycle as f64 * period;
        let t_start = t;
        steps_cycle = 0;
        while t < t_end - 1e-9 * period {
            let dt_cfl = stepper.fine_dt(&disc, &ws, cfg.cfl) * stepper.macro_len as f64;
            if !(dt_cfl.is_finite() && dt_cfl > 0.0) {
                return Err(SolverError::Setup(format!(
                    "time step {dt_cfl} s is not positive"
                )));
            }
            let remaining = t_end - t;
            let n_rem = (remaining / dt_cfl).ceil().max(1.0);
            let big = remaining / n_rem;
            let delta = big / stepper.macro_len as f64;
            stepper.macro_step(&disc, inflow, &mut y, t, delta, &mut ws)?;
            t += big;
            times.push(t - t_start);
            inlet_q.push(inflow.flow(t));
            record(&disc, &y, &probes, &mut series);
            steps_cycle += stepper.macro_len;
            steps_total += stepper.macro_len;
            if steps_total % 512 < stepper.macro_len && cancelled() {
                return Err(SolverError::Cancelled);
            }
        }
        t = t_end;
        cycles = cycle;
        // Periodicity check on the midpoint pressures.
        let cur: Vec<Waveform> = series[..n_mid]
            .iter()
            .map(|s| resample(&times, &s.p, 0.0, period, cfg.samples_per_cycle))
            .collect();
        let pulse_scale = cur
            .iter()
            .map(|c| {
                let (mx, mn) = c
                    .iter()
                    .fold((f64::MIN, f64::MAX), |(a, b), &v| (a.max(v), b.min(v)));
                mx - mn
            })
            .fold(f64::INFINITY, f64::min);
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
        stored.push(stored_volume(&disc, &y));
        let k = stored.len() - 1;
        if cfg.accelerate && cycle >= 2 {
            // Slow-mode estimate from this cycle's change of stored volume.
            let c_total = state_compliance(&disc, net, &y);
            let a = (-period / (mf.total_resistance * c_total)).exp();
            let ds = stored[k] - stored[k - 1];
            let delta = a * ds / ((1.0 - a) * c_total);
            if delta.abs() > 0.1 * cfg.periodic_tolerance * pulse_scale {
                shift_pressure(&disc, net, &mut y, delta);
                stored[k] = stored_volume(&disc, &y);
            }
        }
        // Start the next cycle's record from the current state.
        times.clear();
        times.push(0.0);
        inlet_q.clear();
        inlet_q.push(inflow.flow(t));
        for s in series.iter_mut() {
            s.clear();
        }
        record(&disc, &y, &probes, &mut series);
        vol_start = volume(&disc, &y);
        stepper.vol_in = 0.0;
        stepper.vol_out = 0.0;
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
        rhs_evaluations: stepper.rhs_evaluations,
        strides: stepper.stride.clone(),
        mean_flow: mf,
        t: times,
        midpoints: series,
        probes: probes_out,
        inlet_q,
        volume_start: vol_start,
        volume_end,
        volume_in: stepper.vol_in,
        volume_out: stepper.vol_out,
    })
}
