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
//!
//! Warm starts ([`simulate_from`]) begin at another run's periodic state, moved by the change
//! of the windkessel cycle-start pressure: no fast start-up waves then, and what is left is
//! mostly the slow mode, so the acceleration acts from the first cycle on (a cold start waits
//! for its second cycle, when the start-up waves have gone).

use super::dg::{Discretization, Workspace};
use super::error::SolverError;
use super::init::{
    check_start_state, layout_fingerprint, mean_flow, total_compliance, windkessel_cycle_start,
    MeanFlow, PeriodicState,
};
use super::periodic::first_cycle;
use super::stepper::Stepper;
use super::tube_law::Wall;
use super::{InitialState, SolverConfig};
use crate::inflow::Inflow;
use crate::network::Network;
use crate::numeric::legendre_all;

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
    /// Unknowns: DG coefficients plus the outlets' 0D states.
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
    /// The state at the end of the last cycle (a cycle start), for a warm start of another run.
    pub end_state: PeriodicState,
    /// Whether the run started from a given state ([`simulate_from`]) rather than cold.
    pub warm_start: bool,
}

/// What it takes to sample the state at one recorded point: the element holding the point,
/// the offset of its coefficients in the state the record reads, the basis values `P_i(xi)`
/// there, and the wall at the point.
struct PointSampler {
    el: usize,
    off: usize,
    basis: Vec<f64>,
    wall: Wall,
}

impl PointSampler {
    /// The sampler of the point at `fraction` (clamped to [0, 1]) of vessel `v`'s length, and
    /// that point's axial position [m].
    fn new(disc: &Discretization, net: &Network, v: usize, fraction: f64) -> (Self, f64) {
        let ves = &net.vessels[v];
        let x = fraction.clamp(0.0, 1.0) * ves.length_m;
        let (el, xi) = disc.locate(v, x);
        let mut basis = vec![0.0; disc.nm_of(el)];
        let mut d = vec![0.0; disc.nm_of(el)];
        legendre_all(xi, &mut basis, &mut d);
        let wall = Wall::at(ves, x, net.blood.rho);
        let off = disc.offset(el);
        (
            PointSampler {
                el,
                off,
                basis,
                wall,
            },
            x,
        )
    }
}

/// The record of the cycle being computed: sample times from the cycle start, the inlet flow,
/// the series at every vessel's midpoint (first `n_mid`) and at the extra probes, and the
/// network volume at the cycle start.
pub(super) struct CycleRecord {
    samplers: Vec<PointSampler>,
    pub(super) series: Vec<PointSeries>,
    pub(super) n_mid: usize,
    pub(super) times: Vec<f64>,
    pub(super) inlet_q: Vec<f64>,
    pub(super) volume_start: f64,
}

impl CycleRecord {
    /// Samplers at every midpoint, then at the configured probes (an error names a probe
    /// vessel that does not exist). Nothing is recorded yet.
    pub(super) fn new(
        disc: &Discretization,
        net: &Network,
        cfg: &SolverConfig,
    ) -> Result<Self, SolverError> {
        let mut samplers = Vec::new();
        let mut series = Vec::new();
        for v in 0..net.vessels.len() {
            let (p, x) = PointSampler::new(disc, net, v, 0.5);
            series.push(PointSeries::new(v, x, p.wall));
            samplers.push(p);
        }
        for pr in &cfg.probes {
            if pr.vessel >= net.vessels.len() {
                return Err(SolverError::Setup(format!(
                    "probe vessel index {} does not exist",
                    pr.vessel
                )));
            }
            let (p, x) = PointSampler::new(disc, net, pr.vessel, pr.fraction);
            series.push(PointSeries::new(pr.vessel, x, p.wall));
            samplers.push(p);
        }
        Ok(CycleRecord {
            samplers,
            series,
            n_mid: net.vessels.len(),
            times: Vec::new(),
            inlet_q: Vec::new(),
            volume_start: 0.0,
        })
    }

    /// Reads the states the record is given with element `el`'s coefficients at `off(el)`
    /// (by default where the discretisation keeps them).
    pub(super) fn relocate(&mut self, off: impl Fn(usize) -> usize) {
        for p in &mut self.samplers {
            p.off = off(p.el);
        }
    }

    /// Appends one sample of every point: time `t_rel` [s] from the cycle start, inlet flow
    /// `q_in` [m^3/s], and (u, A) from the state `y` (in the order of [`Self::relocate`]);
    /// the pressure and the wave speed, both functions of A, are filled in by
    /// [`Self::derive`] (off the step loop, and the wave speed only for the cycle that is
    /// returned).
    pub(super) fn push(&mut self, y: &[f64], t_rel: f64, q_in: f64) {
        self.times.push(t_rel);
        self.inlet_q.push(q_in);
        for (p, s) in self.samplers.iter().zip(self.series.iter_mut()) {
            let nm = p.basis.len();
            let (ya, yu) = y[p.off..p.off + 2 * nm].split_at(nm);
            let (mut a, mut u) = (0.0, 0.0);
            for ((&ya, &yu), &b) in ya.iter().zip(yu).zip(&p.basis) {
                a += ya * b;
                u += yu * b;
            }
            s.u.push(u);
            s.a.push(a);
        }
    }

    /// Fills the pressure (and, if `wave_speed`, the wave speed) of every sample recorded
    /// since the last call from its area.
    pub(super) fn derive(&mut self, wave_speed: bool) {
        for s in self.series.iter_mut() {
            let wall = s.wall;
            let from = s.p.len();
            s.p.extend(s.a[from..].iter().map(|&a| wall.pressure(a)));
            if wave_speed {
                let from = s.c.len();
                s.c.extend(s.a[from..].iter().map(|&a| wall.wave_speed(a)));
            }
        }
    }

    /// Starts a new cycle's record from the state `y` (in the order of [`Self::relocate`];
    /// its first sample at time 0, inlet flow `q_in`) and notes the network volume at the
    /// start, `volume_start` [m^3].
    pub(super) fn restart(&mut self, y: &[f64], q_in: f64, volume_start: f64) {
        self.times.clear();
        self.inlet_q.clear();
        for s in self.series.iter_mut() {
            s.clear();
        }
        self.push(y, 0.0, q_in);
        self.volume_start = volume_start;
    }

    /// The midpoint pressures of the cycle resampled on `n` uniform phases of `period` [s].
    pub(super) fn midpoint_pressures(&mut self, period: f64, n: usize) -> Vec<Waveform> {
        self.derive(false);
        self.series[..self.n_mid]
            .iter()
            .map(|s| resample(&self.times, &s.p, 0.0, period, n))
            .collect()
    }
}

/// Total volume in the network [m^3]: sum over elements of h * (mean area) = h a_0.
pub(super) fn volume(disc: &Discretization, y: &[f64]) -> f64 {
    (0..disc.n_el)
        .map(|el| disc.element_length(el) * y[disc.offset(el)])
        .sum()
}

/// Stored volume `V_1D + sum C_k p_C,k` [m^3] (capacitor charge relative to 0 Pa).
pub(super) fn stored_volume(disc: &Discretization, y: &[f64]) -> f64 {
    let mut s = volume(disc, y);
    for o in &disc.outlets {
        s += o.kind.stored_volume(&y[o.states.clone()]);
    }
    s
}

/// Compliance of the current state, `sum int 2 sqrt(A) / beta dx + sum C_k` [m^3/Pa].
pub(super) fn state_compliance(disc: &Discretization, net: &Network, y: &[f64]) -> f64 {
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
        c += o.kind.compliance();
    }
    c
}

/// Moves the whole state by a uniform pressure offset `delta` [Pa].
pub(super) fn shift_pressure(disc: &Discretization, net: &Network, y: &mut [f64], delta: f64) {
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
            let wall = Wall::at(ves, x, rho);
            (wall.area(wall.pressure(a) + delta), u)
        });
    }
    for o in &disc.outlets {
        o.kind.shift(&mut y[o.states.clone()], delta);
    }
}

/// The run-level settings `simulate_with` checks itself (the mesh checks its own).
pub(super) fn check_config(cfg: &SolverConfig) -> Result<(), SolverError> {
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
    Ok(())
}

/// Phase 1, the initial state (see [`InitialState`]): every vessel's area projected at the
/// start pressure `p_start` (the mean-flow inlet pressure p_w, or the whole-network
/// windkessel's end-diastolic pressure), at rest; every outlet's 0D states at the steady flow
/// `s Q_k` (capacitors at `p_v + s Q_k R2`, inductors carrying `s Q_k`) with
/// `s = (p_start - p_v) / (p_w - p_v)` scaling the mean-flow pressure drop to the start
/// pressure. `Plain`: `A = A0`, outlet states at rest (capacitors at `p_v`).
pub(super) fn initial_state(
    disc: &Discretization,
    net: &Network,
    cfg: &SolverConfig,
    mf: &MeanFlow,
    (pv0, p_diastolic): (f64, f64),
) -> Vec<f64> {
    let p_start = match cfg.init {
        InitialState::Windkessel | InitialState::Plain => mf.inlet_pressure,
        InitialState::Diastolic => p_diastolic,
    };
    let start_scale = if mf.inlet_pressure > pv0 {
        (p_start - pv0) / (mf.inlet_pressure - pv0)
    } else {
        1.0
    };
    let mut y = vec![0.0; disc.n_state];
    for (v, ves) in net.vessels.iter().enumerate() {
        let rho = net.blood.rho;
        disc.project(v, &mut y, |x| {
            let wall = Wall::at(ves, x, rho);
            let a = match cfg.init {
                InitialState::Windkessel | InitialState::Diastolic => wall.area(p_start),
                InitialState::Plain => ves.a0_at(x),
            };
            (a, 0.0)
        });
    }
    for (k, o) in disc.outlets.iter().enumerate() {
        let x = &mut y[o.states.clone()];
        match cfg.init {
            InitialState::Windkessel | InitialState::Diastolic => {
                o.kind.steady_states(start_scale * mf.outlet_flow[k], x)
            }
            InitialState::Plain => o.kind.rest_states(x),
        }
    }
    y
}

/// The venous pressure of the mean-flow problem, `p_v = p_w - R_T mean(Q)`, and the whole
/// network's two-element windkessel pressure at the cycle start (end-diastole) [Pa]: the
/// `Diastolic` start, and the scale of a warm start's pressure offset.
pub(super) fn start_pressures(net: &Network, inflow: &Inflow, mf: &MeanFlow) -> (f64, f64) {
    let pv = mf.inlet_pressure - mf.total_resistance * inflow.mean();
    let p0 = windkessel_cycle_start(
        inflow.period(),
        |t| inflow.flow(t),
        mf.total_resistance,
        total_compliance(net),
        pv,
    );
    (pv, p0)
}

/// Phase 1, a warm start: the given state `s` (checked against the discretisation), moved by
/// the uniform pressure offset `p0 - s.p_estimate_pa` (see [`shift_pressure`]), the change of
/// the whole-network windkessel's cycle-start pressure between the donor's inputs and these.
///
/// The state is taken as it is at its cycle start (t = 0 mod T_donor) and used as this run's
/// state at t = 0, whatever the two periods: both are the state at the same phase, the start
/// of systole after the diastolic run-off, when the network is closest to rest at its
/// diastolic pressure. Stretching the state's time would mean nothing (a state has no time
/// axis); what the period changes first is the diastolic pressure level (a longer diastole
/// drains more), and that is what the offset corrects.
pub(super) fn warm_state(
    disc: &Discretization,
    net: &Network,
    s: &PeriodicState,
    p0: f64,
) -> Result<Vec<f64>, SolverError> {
    check_start_state(disc, s)?;
    let mut y = s.y.clone();
    let delta = p0 - s.p_estimate_pa;
    if delta != 0.0 {
        shift_pressure(disc, net, &mut y, delta);
    }
    Ok(y)
}

/// Phase 3, the periodicity check: the smallest pulse pressure `max - min` over the midpoint
/// waveforms of a cycle [Pa] (the scale of the acceleration's threshold).
pub(super) fn smallest_pulse_pressure(cur: &[Waveform]) -> f64 {
    cur.iter()
        .map(|c| {
            let (mx, mn) = c
                .iter()
                .fold((f64::MIN, f64::MAX), |(a, b), &v| (a.max(v), b.min(v)));
            mx - mn
        })
        .fold(f64::INFINITY, f64::min)
}

/// Phase 3, the periodicity check: the largest change between two cycles' midpoint pressures
/// on the phase grid, relative to each vessel's pulse pressure
/// `max_v max_k |p_v,k - p'_v,k| / max(PP_v, 1e-9 |max p_v|, 1e-12 Pa)` (dimensionless).
pub(super) fn periodic_change(cur: &[Waveform], prev: &[Waveform]) -> f64 {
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
    err
}

/// A run in progress: the discretised network, its state and integrator, and the record of
/// the current cycle.
struct Run<'a> {
    net: &'a Network,
    inflow: &'a Inflow,
    cfg: &'a SolverConfig,
    disc: Discretization,
    period: f64,
    mf: MeanFlow,
    /// Windkessel cycle-start pressure estimate of this run [Pa] ([`start_pressures`]).
    p_estimate: f64,
    warm: bool,
    y: Vec<f64>,
    ws: Workspace,
    stepper: Stepper,
    record: CycleRecord,
    /// Simulated time [s].
    t: f64,
    steps_total: usize,
}

impl<'a> Run<'a> {
    /// Meshes the network, solves the mean flow, sets the initial state (phase 1), places the
    /// samplers, sizes the local time steps from the initial state and records its first
    /// sample.
    fn start(
        net: &'a Network,
        inflow: &'a Inflow,
        cfg: &'a SolverConfig,
        warm: Option<&PeriodicState>,
    ) -> Result<Self, SolverError> {
        let disc = Discretization::new(net, cfg)?;
        let period = inflow.period();
        let mf = mean_flow(net, inflow.mean())?;
        let (pv, p_estimate) = start_pressures(net, inflow, &mf);
        let y = match warm {
            Some(s) => warm_state(&disc, net, s, p_estimate)?,
            None => initial_state(&disc, net, cfg, &mf, (pv, p_estimate)),
        };
        let mut record = CycleRecord::new(&disc, net, cfg)?;
        let mut ws = disc.workspace();
        // One evaluation of every vessel fills the element time scales for the strides.
        let mut scratch = vec![0.0; disc.n_state];
        for v in 0..net.vessels.len() {
            disc.vessel_rhs(v, 0.0, inflow, &y, &mut scratch, &mut ws)?;
        }
        let mut stepper = Stepper::new(&disc, &ws, cfg.lts_levels);
        stepper.check_outlets(&disc, &ws, cfg.cfl)?;
        stepper.load(&y);
        record.relocate(|el| stepper.offset(el));
        record.restart(stepper.state(), inflow.flow(0.0), volume(&disc, &y));
        Ok(Run {
            net,
            inflow,
            cfg,
            disc,
            period,
            mf,
            p_estimate,
            warm: warm.is_some(),
            y,
            ws,
            stepper,
            record,
            t: 0.0,
            steps_total: 0,
        })
    }

    /// Phase 2, one cycle: integrates from the current time to the end of cycle `cycle` in
    /// macro steps of the CFL-limited size, stretched so that the cycle ends exactly on a
    /// step, recording every step. The stepper holds the state meanwhile (loaded from `y`
    /// before the cycle, stored back after it). Returns the fine steps taken; `cancelled()`
    /// is polled about every 512 fine steps.
    fn integrate_cycle(
        &mut self,
        cycle: usize,
        cancelled: &dyn Fn() -> bool,
    ) -> Result<usize, SolverError> {
        let (period, macro_len) = (self.period, self.stepper.schedule.macro_len);
        let t_end = cycle as f64 * period;
        let t_start = self.t;
        let mut steps_cycle = 0;
        while self.t < t_end - 1e-9 * period {
            let dt_cfl =
                self.stepper.fine_dt(&self.disc, &self.ws, self.cfg.cfl) * macro_len as f64;
            if !(dt_cfl.is_finite() && dt_cfl > 0.0) {
                return Err(SolverError::Setup(format!(
                    "time step {dt_cfl} s is not positive"
                )));
            }
            let remaining = t_end - self.t;
            let n_rem = (remaining / dt_cfl).ceil().max(1.0);
            let big = remaining / n_rem;
            let delta = big / macro_len as f64;
            self.stepper.macro_step(
                &self.disc,
                std::slice::from_ref(self.inflow),
                self.t,
                delta,
                &mut self.ws,
            )?;
            self.t += big;
            let q_in = self.inflow.flow(self.t);
            self.record
                .push(self.stepper.state(), self.t - t_start, q_in);
            steps_cycle += macro_len;
            self.steps_total += macro_len;
            if self.steps_total % 512 < macro_len && cancelled() {
                return Err(SolverError::Cancelled);
            }
        }
        self.t = t_end;
        self.stepper.store(&mut self.y);
        Ok(steps_cycle)
    }

    /// Phase 4, acceleration: removes the slow whole-network R_T C_T mode (see the module
    /// docs). `stored` holds the stored volume at every cycle end so far (its last entry is
    /// this cycle's and is updated after a shift); the shift is skipped when it is below a
    /// tenth of the tolerance times the smallest pulse pressure `pulse_scale` [Pa].
    fn remove_slow_mode(&mut self, stored: &mut [f64], pulse_scale: f64) {
        let run = (&self.disc, self.net, self.cfg);
        remove_slow_mode(
            run,
            (self.period, &self.mf),
            &mut self.y,
            stored,
            pulse_scale,
        );
    }
}

/// [`Run::remove_slow_mode`] of the state `y` of a run of `net` on `disc` with `cfg`, period
/// `period` [s] and mean-flow solution `mf` (also for a run of a batch, `solver::batch`).
pub(super) fn remove_slow_mode(
    (disc, net, cfg): (&Discretization, &Network, &SolverConfig),
    (period, mf): (f64, &MeanFlow),
    y: &mut [f64],
    stored: &mut [f64],
    pulse_scale: f64,
) {
    let k = stored.len() - 1;
    // Slow-mode estimate from this cycle's change of stored volume.
    let c_total = state_compliance(disc, net, y);
    let a = (-period / (mf.total_resistance * c_total)).exp();
    let ds = stored[k] - stored[k - 1];
    let delta = a * ds / ((1.0 - a) * c_total);
    if delta.abs() > 0.1 * cfg.periodic_tolerance * pulse_scale {
        shift_pressure(disc, net, y, delta);
        stored[k] = stored_volume(disc, y);
    }
}

/// What the cycle loop of [`simulate_with`] found.
#[derive(Clone, Debug)]
pub(super) struct Outcome {
    pub(super) cycles: usize,
    pub(super) converged: bool,
    pub(super) periodic_error: f64,
    pub(super) history: Vec<f64>,
    pub(super) steps_last_cycle: usize,
}

impl Run<'_> {
    /// The result of the run after its last cycle.
    fn finish(self, out: Outcome) -> Simulation {
        let volume_end = volume(&self.disc, &self.y);
        let end_state = PeriodicState {
            period_s: self.period,
            p_estimate_pa: self.p_estimate,
            layout: layout_fingerprint(&self.disc),
            y: self.y,
        };
        let mut rec = self.record;
        rec.derive(true);
        let probes = rec.series.split_off(rec.n_mid);
        Simulation {
            cycles: out.cycles,
            converged: out.converged,
            periodic_error: out.periodic_error,
            periodic_history: out.history,
            period_s: self.period,
            elements: self.disc.n_el,
            unknowns: self.disc.n_state,
            steps_last_cycle: out.steps_last_cycle,
            steps_total: self.steps_total,
            rhs_evaluations: self.stepper.rhs_evaluations,
            strides: self.stepper.schedule.stride.clone(),
            mean_flow: self.mf,
            t: rec.times,
            midpoints: rec.series,
            probes,
            inlet_q: rec.inlet_q,
            volume_start: rec.volume_start,
            volume_end,
            volume_in: self.stepper.vol_in[0],
            volume_out: self.stepper.vol_out[0],
            end_state,
            warm_start: self.warm,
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
///
/// The phases (private functions of this module): the initial state (`Run::start`,
/// `initial_state`), then per cycle the integration (`Run::integrate_cycle`), the
/// periodicity check on the midpoint pressures (`periodic_change`) and, from the second
/// cycle on, the slow-mode acceleration (`Run::remove_slow_mode`).
pub fn simulate_with(
    net: &Network,
    inflow: &Inflow,
    cfg: &SolverConfig,
    cancelled: &dyn Fn() -> bool,
) -> Result<Simulation, SolverError> {
    simulate_from(net, inflow, cfg, None, cancelled)
}

/// [`simulate_with`] from a given start: `Some(state)` starts from the periodic state of
/// another run (a warm start, see `warm_state`), `None` from `cfg.init` (cold). The cycle
/// loop, the periodicity check and its tolerance are the same either way, except that a
/// warm-started run may also stop after its first cycle when its end state repeats its start
/// (`cfg.first_cycle_test`, on by default: `solver::periodic`); otherwise it stops when two
/// of its own consecutive cycles agree.
/// A state that does not fit this run's discretisation is [`SolverError::StartState`], before
/// any step is taken.
pub fn simulate_from(
    net: &Network,
    inflow: &Inflow,
    cfg: &SolverConfig,
    start: Option<&PeriodicState>,
    cancelled: &dyn Fn() -> bool,
) -> Result<Simulation, SolverError> {
    check_config(cfg)?;
    let mut run = Run::start(net, inflow, cfg, start)?;
    let mut out = Outcome {
        cycles: 0,
        converged: false,
        periodic_error: f64::INFINITY,
        history: Vec::new(),
        steps_last_cycle: 0,
    };
    let mut prev_cycle: Option<Vec<Waveform>> = None;
    let mut stored: Vec<f64> = vec![stored_volume(&run.disc, &run.y)];
    let y_start = run.y.clone();
    for cycle in 1..=cfg.max_cycles {
        out.steps_last_cycle = run.integrate_cycle(cycle, cancelled)?;
        out.cycles = cycle;
        let cur = run
            .record
            .midpoint_pressures(run.period, cfg.samples_per_cycle);
        let pulse_scale = smallest_pulse_pressure(&cur);
        if let Some(prev) = &prev_cycle {
            let err = periodic_change(&cur, prev);
            out.periodic_error = err;
            out.history.push(err);
            if err < cfg.periodic_tolerance {
                out.converged = true;
            }
        } else {
            let run_of = (&run.disc, net);
            first_cycle((cfg, run.warm), run_of, (&y_start, &run.y), &cur, &mut out);
        }
        if out.converged || cycle == cfg.max_cycles {
            break;
        }
        if cancelled() {
            return Err(SolverError::Cancelled);
        }
        prev_cycle = Some(cur);
        stored.push(stored_volume(&run.disc, &run.y));
        if cfg.accelerate && (cycle >= 2 || run.warm) {
            run.remove_slow_mode(&mut stored, pulse_scale);
        }
        // Start the next cycle's record from the current state.
        run.stepper.load(&run.y);
        let volume_start = volume(&run.disc, &run.y);
        run.record
            .restart(run.stepper.state(), inflow.flow(run.t), volume_start);
        run.stepper.vol_in[0] = 0.0;
        run.stepper.vol_out[0] = 0.0;
    }
    Ok(run.finish(out))
}
