//! Several runs integrated in lockstep: K networks of the same shape (the same mesh, e.g. K
//! points of a study's grid) and the same period, each with its own walls, outlets, inflow
//! and start, stepped together as one discretisation of K disconnected copies
//! (`solver::union`). One pass of the blocked operator (`solver::block`) then evaluates the
//! elements of all K copies that share an order and a local time step, [`super::lanes`]
//! lanes at a time, and the stepper's per-group and per-step overhead is paid once for K.
//!
//! The schedule is the batch's: one time step for all, the smallest any copy's CFL condition
//! allows (the stiffest lane sets it), and local-time-stepping strides from the batch's
//! smallest element time scale. Everything else is each run's own, as in
//! [`super::simulate_from`]: the start (cold or warm), the record of each cycle, the
//! periodicity check on its midpoint pressures against its own previous cycle with the same
//! tolerance, and the slow-mode acceleration.
//!
//! A run is finished at the cycle at which its own periodicity test passes (or at the cycle
//! cap), and leaves the batch: the batch is rebuilt from the runs
//! left (their states at the cycle end; the multirate history restarts with a forward-Euler
//! step, as at a run's start, and the strides follow the stiffest run left). So a converged
//! run costs nothing more, and the ones left may take larger steps (measured: keeping the
//! converged runs in the batch until every run is periodic cost 13-14 % more CPU time in a
//! level-3 study, README, Performance).
//!
//! Results: each run's periodic state is the one it reaches alone; its waveforms differ from
//! those of the run alone by the time-discretisation error of the different step (and by
//! where within the tolerance the periodicity test stops), not bit for bit
//! (`tests/solver_batch.rs` measures the difference against the periodic tolerance).

use super::dg::{Discretization, Workspace};
use super::error::SolverError;
use super::init::{layout_fingerprint, mean_flow, MeanFlow, PeriodicState};
use super::periodic::first_cycle;
use super::simulate::{
    check_config, initial_state, periodic_change, remove_slow_mode, smallest_pulse_pressure,
    start_pressures, stored_volume, volume, warm_state, CycleRecord, Outcome, Simulation, Waveform,
};
use super::stepper::Stepper;
use super::SolverConfig;
use crate::inflow::Inflow;
use crate::network::Network;

/// One run of a batch: the network, its inflow and its start (`None`: cold, from the
/// configuration's `init`; `Some`: warm, as [`super::simulate_from`] takes it).
#[derive(Clone, Copy, Debug)]
pub struct BatchRun<'a> {
    pub net: &'a Network,
    pub inflow: &'a Inflow,
    pub start: Option<&'a PeriodicState>,
}

/// Runs every run of `runs` to its periodic state in lockstep (see the module docs), with the
/// numerical settings `cfg`; the results in the order of `runs`. The runs must share the
/// period (exactly) and the shape of their discretisations (vessels, elements, orders,
/// outlets, blood): otherwise a [`SolverError::Setup`] names the first run that differs. Any
/// run's failure (a non-physical state, a refused start) fails the batch with that error;
/// `cancelled()` is polled every few hundred steps.
pub fn simulate_batch(
    runs: &[BatchRun<'_>],
    cfg: &SolverConfig,
    cancelled: &dyn Fn() -> bool,
) -> Result<Vec<Simulation>, SolverError> {
    check_config(cfg)?;
    let Some(first) = runs.first() else {
        return Ok(Vec::new());
    };
    let period = first.inflow.period();
    if let Some(k) = runs
        .iter()
        .position(|r| r.inflow.period().to_bits() != period.to_bits())
    {
        return Err(SolverError::Setup(format!(
            "batch member {k} has the period {} s, member 0 {period} s: the runs of a batch \
             step in lockstep and must share the period",
            runs[k].inflow.period()
        )));
    }
    let mut members = runs
        .iter()
        .map(|r| Member::start(r, cfg))
        .collect::<Result<Vec<_>, _>>()?;
    let mut t = 0.0;
    let mut pack = Pack::new(&mut members, (0..runs.len()).collect(), cfg, t)?;
    for cycle in 1..=cfg.max_cycles {
        let steps = pack.integrate_cycle(&mut members, (cycle, period), &mut t, cfg, cancelled)?;
        let mut left = Vec::with_capacity(pack.lanes.len());
        for &m in &pack.lanes {
            if !members[m].end_cycle((cycle, period, steps), cfg) {
                left.push(m);
            }
        }
        if left.is_empty() {
            break;
        }
        if cancelled() {
            return Err(SolverError::Cancelled);
        }
        if left.len() < pack.lanes.len() {
            pack = Pack::new(&mut members, left, cfg, t)?;
        } else {
            pack.reload(&mut members, t);
        }
    }
    members
        .into_iter()
        .map(|m| {
            m.result
                .ok_or_else(|| SolverError::Setup("a batch run did not finish".into()))
        })
        .collect()
}

/// One run of a batch: its own discretisation (for its record, checks and result), start
/// data, state at the last cycle end, record and periodicity history.
struct Member<'a> {
    net: &'a Network,
    inflow: &'a Inflow,
    disc: Discretization,
    mf: MeanFlow,
    p_estimate: f64,
    warm: bool,
    y: Vec<f64>,
    /// The start state (the first-cycle test, `solver::periodic`).
    y_start: Vec<f64>,
    record: CycleRecord,
    out: Outcome,
    prev: Option<Vec<Waveform>>,
    /// Stored volume at every cycle end so far (the slow-mode acceleration).
    stored: Vec<f64>,
    steps_total: usize,
    rhs_evaluations: usize,
    /// Volume in and out over the last cycle [m^3].
    volume_in: f64,
    volume_out: f64,
    strides: Vec<usize>,
    result: Option<Simulation>,
}

impl<'a> Member<'a> {
    /// Phase 1 of `simulate_from` for one run: mesh, mean flow, start state, samplers.
    fn start(r: &BatchRun<'a>, cfg: &SolverConfig) -> Result<Self, SolverError> {
        let (net, inflow) = (r.net, r.inflow);
        let disc = Discretization::new(net, cfg)?;
        let mf = mean_flow(net, inflow.mean())?;
        let (pv, p_estimate) = start_pressures(net, inflow, &mf);
        let y = match r.start {
            Some(s) => warm_state(&disc, net, s, p_estimate)?,
            None => initial_state(&disc, net, cfg, &mf, (pv, p_estimate)),
        };
        let record = CycleRecord::new(&disc, net, cfg)?;
        let stored = vec![stored_volume(&disc, &y)];
        Ok(Member {
            net,
            inflow,
            disc,
            mf,
            p_estimate,
            warm: r.start.is_some(),
            y_start: y.clone(),
            y,
            record,
            out: Outcome {
                cycles: 0,
                converged: false,
                periodic_error: f64::INFINITY,
                history: Vec::new(),
                steps_last_cycle: 0,
            },
            prev: None,
            stored,
            steps_total: 0,
            rhs_evaluations: 0,
            volume_in: 0.0,
            volume_out: 0.0,
            strides: Vec::new(),
            result: None,
        })
    }

    /// After cycle `cycle` (of `period` [s], `steps` fine steps): the periodicity check and,
    /// if the run goes on, the slow-mode acceleration, as in `simulate_from`. Returns whether
    /// the run is finished (its result is then built).
    fn end_cycle(
        &mut self,
        (cycle, period, steps): (usize, f64, usize),
        cfg: &SolverConfig,
    ) -> bool {
        self.out.steps_last_cycle = steps;
        self.out.cycles = cycle;
        let cur = self
            .record
            .midpoint_pressures(period, cfg.samples_per_cycle);
        let pulse_scale = smallest_pulse_pressure(&cur);
        if let Some(prev) = &self.prev {
            let err = periodic_change(&cur, prev);
            self.out.periodic_error = err;
            self.out.history.push(err);
            if err < cfg.periodic_tolerance {
                self.out.converged = true;
            }
        } else {
            let (run, ys) = ((&self.disc, self.net), (&self.y_start[..], &self.y[..]));
            first_cycle((cfg, self.warm), run, ys, &cur, &mut self.out);
        }
        if self.out.converged || cycle == cfg.max_cycles {
            self.finish(period);
            return true;
        }
        self.prev = Some(cur);
        self.stored.push(stored_volume(&self.disc, &self.y));
        if cfg.accelerate && (cycle >= 2 || self.warm) {
            let run = (&self.disc, self.net, cfg);
            let (y, stored) = (&mut self.y, &mut self.stored);
            remove_slow_mode(run, (period, &self.mf), y, stored, pulse_scale);
        }
        false
    }

    /// The run's result after its last cycle (`Run::finish` of `simulate`).
    fn finish(&mut self, period: f64) {
        let rec = &mut self.record;
        rec.derive(true);
        let mut midpoints = std::mem::take(&mut rec.series);
        let probes = midpoints.split_off(rec.n_mid);
        self.result = Some(Simulation {
            cycles: self.out.cycles,
            converged: self.out.converged,
            periodic_error: self.out.periodic_error,
            periodic_history: std::mem::take(&mut self.out.history),
            period_s: period,
            elements: self.disc.n_el,
            unknowns: self.disc.n_state,
            steps_last_cycle: self.out.steps_last_cycle,
            steps_total: self.steps_total,
            rhs_evaluations: self.rhs_evaluations,
            strides: std::mem::take(&mut self.strides),
            mean_flow: self.mf.clone(),
            t: std::mem::take(&mut rec.times),
            midpoints,
            probes,
            inlet_q: std::mem::take(&mut rec.inlet_q),
            volume_start: rec.volume_start,
            volume_end: volume(&self.disc, &self.y),
            volume_in: self.volume_in,
            volume_out: self.volume_out,
            end_state: PeriodicState {
                period_s: period,
                p_estimate_pa: self.p_estimate,
                layout: layout_fingerprint(&self.disc),
                y: std::mem::take(&mut self.y),
            },
            warm_start: self.warm,
        });
    }
}

/// The runs stepping together now (`lanes`: their indices among the members), as one
/// discretisation of side-by-side copies, with its workspace, stepper and state.
struct Pack {
    lanes: Vec<usize>,
    disc: Discretization,
    inflows: Vec<Inflow>,
    ws: Workspace,
    stepper: Stepper,
    y: Vec<f64>,
    /// Fine steps taken by this pack.
    steps: usize,
}

impl Pack {
    /// The pack of the members `lanes` at time `t` [s], from their states: strides from their
    /// element time scales, every record relocated to the pack's state and restarted.
    fn new(
        members: &mut [Member<'_>],
        lanes: Vec<usize>,
        cfg: &SolverConfig,
        t: f64,
    ) -> Result<Self, SolverError> {
        let parts: Vec<&Discretization> = lanes.iter().map(|&m| &members[m].disc).collect();
        let disc = Discretization::union(&parts)?;
        let inflows: Vec<Inflow> = lanes.iter().map(|&m| members[m].inflow.clone()).collect();
        let y: Vec<f64> = lanes.iter().flat_map(|&m| members[m].y.clone()).collect();
        let mut ws = disc.workspace();
        // One evaluation of every vessel fills the element time scales for the strides.
        let mut scratch = vec![0.0; disc.n_state];
        for v in 0..disc.n_vessels() {
            disc.vessel_rhs_of(v, t, &inflows, &y, &mut scratch, &mut ws)?;
        }
        let stepper = Stepper::new(&disc, &ws, cfg.lts_levels);
        stepper.check_outlets(&disc, &ws, cfg.cfl)?;
        let (n_el, nv) = (parts[0].n_el, parts[0].n_vessels());
        for (p, &m) in lanes.iter().enumerate() {
            let member = &mut members[m];
            member.record.relocate(|el| stepper.offset(p * n_el + el));
            member.strides = stepper.schedule.stride[p * nv..(p + 1) * nv].to_vec();
        }
        let mut pack = Pack {
            lanes,
            disc,
            inflows,
            ws,
            stepper,
            y,
            steps: 0,
        };
        pack.reload(members, t);
        Ok(pack)
    }

    /// Loads the members' states (after their cycle-end changes) into the stepper and starts
    /// their next cycle's records at time `t` [s].
    fn reload(&mut self, members: &mut [Member<'_>], t: f64) {
        let ns = members[self.lanes[0]].disc.n_state;
        for (p, &m) in self.lanes.iter().enumerate() {
            self.y[p * ns..(p + 1) * ns].copy_from_slice(&members[m].y);
        }
        self.stepper.load(&self.y);
        for &m in &self.lanes {
            let member = &mut members[m];
            let volume_start = volume(&member.disc, &member.y);
            let q_in = member.inflow.flow(t);
            member
                .record
                .restart(self.stepper.state(), q_in, volume_start);
        }
        self.stepper.vol_in.fill(0.0);
        self.stepper.vol_out.fill(0.0);
    }

    /// Phase 2 for every member of the pack: integrates from `t` to the end of cycle `cycle`
    /// of `period` [s] as `Run::integrate_cycle` does (CFL-limited macro steps, here of the
    /// whole pack, stretched to end on the cycle end), recording every member's samples at
    /// every macro step. At the end the members hold their states, step counts and volume
    /// balances. Returns the fine steps of the cycle.
    fn integrate_cycle(
        &mut self,
        members: &mut [Member<'_>],
        (cycle, period): (usize, f64),
        t: &mut f64,
        cfg: &SolverConfig,
        cancelled: &dyn Fn() -> bool,
    ) -> Result<usize, SolverError> {
        let macro_len = self.stepper.schedule.macro_len;
        let t_end = cycle as f64 * period;
        let (t_start, rhs_start) = (*t, self.stepper.rhs_evaluations);
        let mut steps_cycle = 0;
        while *t < t_end - 1e-9 * period {
            let dt_cfl = self.stepper.fine_dt(&self.disc, &self.ws, cfg.cfl) * macro_len as f64;
            if !(dt_cfl.is_finite() && dt_cfl > 0.0) {
                return Err(SolverError::Setup(format!(
                    "time step {dt_cfl} s is not positive"
                )));
            }
            let remaining = t_end - *t;
            let n_rem = (remaining / dt_cfl).ceil().max(1.0);
            let big = remaining / n_rem;
            let delta = big / macro_len as f64;
            self.stepper
                .macro_step(&self.disc, &self.inflows, *t, delta, &mut self.ws)?;
            *t += big;
            for (p, &m) in self.lanes.iter().enumerate() {
                let q_in = self.inflows[p].flow(*t);
                members[m]
                    .record
                    .push(self.stepper.state(), *t - t_start, q_in);
            }
            steps_cycle += macro_len;
            self.steps += macro_len;
            if self.steps % 512 < macro_len && cancelled() {
                return Err(SolverError::Cancelled);
            }
        }
        *t = t_end;
        self.stepper.store(&mut self.y);
        let ns = members[self.lanes[0]].disc.n_state;
        let rhs = (self.stepper.rhs_evaluations - rhs_start) / self.lanes.len();
        for (p, &m) in self.lanes.iter().enumerate() {
            let member = &mut members[m];
            member.y.copy_from_slice(&self.y[p * ns..(p + 1) * ns]);
            member.steps_total += steps_cycle;
            member.rhs_evaluations += rhs;
            member.volume_in = self.stepper.vol_in[p];
            member.volume_out = self.stepper.vol_out[p];
        }
        Ok(steps_cycle)
    }
}
