//! Time integration with local time stepping (multirate Adams-Bashforth 2).
//!
//! The CFL limit of the whole network is set by a few very short vessels (1 cm segments of
//! the abdominal aorta and the coeliac trunk), while most elements could take steps several
//! times larger. Each vessel therefore gets a *stride* `s_v = 2^l_v` (`l_v <= lts_levels`): it
//! advances with steps `s_v delta`, where `delta` is the fine step, and a *macro step* is
//! `M = max s_v` fine steps, after which every vessel is synchronised.
//!
//! ```text
//! vessel v, step n of size dt_v = s_v delta (AB2, variable step, w = dt_v,n / dt_v,n-1):
//!   y_v,n+1 = y_v,n + dt_v [(1 + w/2) L_v(y_n) - (w/2) L_v(y_n-1)] + J_v
//! junction j, solved every s_j = min_{v at j} s_v fine steps with the traces of its vessels
//! at that time (a slower vessel's trace is predicted linearly from its current step):
//!   J_v += dt_j [(1 + w/2) B(F*_j,n) - (w/2) B(F*_j,n-1)]       for every vessel v at j
//! ```
//! `L_v` is the vessel-local operator (volume terms, interior interfaces, inlet and outlet),
//! `B(F)` the lifting of a boundary flux onto the element modes. All vessels at a junction
//! receive the *same* time combination of the junction fluxes, which balance exactly at every
//! solve, so mass is conserved to round-off whatever the strides; with all strides 1 this is
//! exactly the global AB2 scheme. The first step of each vessel and junction is forward Euler
//! (the run goes on to a periodic state, which forgets the start).
//! Reference for the multirate idea: Gear & Wells, BIT 24:484 (1984); for DG multirate
//! Adams-Bashforth, Klöckner, Warburton & Hesthaven (2009).

use super::block::Block;
use super::coupling::{ab2_weights, At, Coupling, Traces};
use super::dg::{Discretization, Workspace};
use super::error::SolverError;
use crate::inflow::Inflow;
use std::ops::Range;

/// The precomputed multirate schedule: strides, the macro step, the groups of vessels that
/// step together, and for each fine step of a macro step which junctions are solved and which
/// groups start and end a step; plus the flat per-group and per-junction-end plans the step
/// loop reads (every index resolved once, so the loop does no nested look-ups). Fixed for the
/// run (computed from the initial state).
///
/// The stepper keeps the state in its own order ([`Schedule::perm`]): group after group (by
/// stride), the coefficients of the group's vessels' elements in network order and then the
/// 0D states of its outlets, so that a group's step is one contiguous range and one block of
/// the operator (`solver::block`). Every value is computed as it is in the network's order,
/// vessel by vessel, so the order changes nothing in the results.
pub(crate) struct Schedule {
    /// Stride of each vessel, in fine steps (a power of two).
    pub stride: Vec<usize>,
    /// Fine steps per macro step: the largest stride.
    pub macro_len: usize,
    /// The network-order index of each entry of the stepper's state, and the offset of each
    /// element's coefficients in it.
    perm: Vec<usize>,
    el_off: Vec<usize>,
    groups: Vec<Group>,
    /// For each fine step m of a macro step: the groups starting a step at m, the groups
    /// whose step ends at m + 1, the vessels starting a step at m in network order (the order
    /// in which their errors are reported), and the inlet and outlet flows of the volume
    /// balance at m, in that order.
    start_g: Vec<Vec<usize>>,
    end_g: Vec<Vec<usize>>,
    start_v: Vec<Vec<usize>>,
    balance: Vec<Vec<Boundary>>,
    /// Per element: the AB2 stability limit of its order and its vessel's stride.
    el_limit: Vec<f64>,
    el_stride: Vec<f64>,
}

/// The vessels of one stride.
struct Group {
    stride: usize,
    block: Block,
    /// Its range of the stepper's state.
    range: Range<usize>,
    /// The junction ends of its vessels (indices into `Coupling::ends`), vessel after vessel.
    ends: Vec<usize>,
    n_vessels: usize,
}

/// A boundary flow of the volume balance: the inlet of copy `copy` (`Discretization::roots`),
/// or outlet `k`, and the group of its vessel.
#[derive(Clone, Copy)]
enum Boundary {
    Inlet { group: usize, copy: usize },
    Outlet { k: usize, group: usize },
}

/// Where the stepper keeps each element and outlet state.
struct Layout {
    perm: Vec<usize>,
    /// Offset of each element's coefficients, and of each outlet's 0D states.
    el: Vec<usize>,
    states: Vec<usize>,
}

impl Schedule {
    /// Strides from the element time scales of the current state (`ws.lambda` filled):
    /// `s_v = 2^min(floor(log2(dt_v / min dt)), levels)`; and the junctions' plans.
    fn new(disc: &Discretization, ws: &Workspace, levels: usize) -> (Self, Coupling) {
        let nv = disc.first_el.len();
        let dtv: Vec<f64> = (0..nv).map(|v| vessel_dt(disc, ws, v)).collect();
        let dmin = dtv.iter().cloned().fold(f64::INFINITY, f64::min);
        let stride: Vec<usize> = dtv
            .iter()
            .map(|d| {
                let l = (d / dmin * (1.0 + 1e-9)).log2().floor().max(0.0) as usize;
                1usize << l.min(levels)
            })
            .collect();
        let mut strides = stride.clone();
        strides.sort_unstable();
        strides.dedup();
        let members: Vec<Vec<usize>> = strides
            .iter()
            .map(|&s| (0..nv).filter(|&v| stride[v] == s).collect())
            .collect();
        let (layout, ranges) = layout(disc, &members);
        let group_of: Vec<usize> = (0..nv)
            .map(|v| strides.iter().position(|&s| s == stride[v]).unwrap_or(0))
            .collect();
        let macro_len = strides.last().copied().unwrap_or(1);
        let coupling = Coupling::new(disc, &stride, &group_of, &layout.el, macro_len);
        let end_list = &coupling.ends;
        let ends_of = |v: usize| (0..end_list.len()).filter(move |&e| end_list[e].vessel == v);
        let groups = members
            .iter()
            .zip(ranges)
            .zip(&strides)
            .map(|((vs, range), &s)| Group {
                stride: s,
                block: Block::new(disc, vs, &|el| layout.el[el], &|k| layout.states[k]),
                range,
                ends: vs.iter().flat_map(|&v| ends_of(v)).collect(),
                n_vessels: vs.len(),
            })
            .collect();
        let at = |m: usize, s: usize| m.is_multiple_of(s);
        let per_step = |f: &dyn Fn(usize) -> Vec<usize>| -> Vec<Vec<usize>> {
            (0..macro_len).map(f).collect()
        };
        let start_v: Vec<Vec<usize>> =
            per_step(&|m| (0..nv).filter(|&v| at(m, stride[v])).collect());
        let balance = start_v
            .iter()
            .map(|vs| boundaries(disc, vs, &group_of))
            .collect();
        let (el_limit, el_stride) = (0..disc.n_el)
            .map(|el| {
                let v = disc.vessel_of[el];
                (stability_limit(disc.nm_v[v] - 1), stride[v] as f64)
            })
            .unzip();
        let schedule = Schedule {
            macro_len,
            el_off: layout.el.clone(),
            perm: layout.perm,
            start_g: per_step(&|m| (0..strides.len()).filter(|&g| at(m, strides[g])).collect()),
            end_g: per_step(&|m| {
                (0..strides.len())
                    .filter(|&g| at(m + 1, strides[g]))
                    .collect()
            }),
            start_v,
            balance,
            groups,
            el_limit,
            el_stride,
            stride,
        };
        (schedule, coupling)
    }
}

/// The stepper's order of the state for the groups `members` (vessels by group): each
/// group's elements (vessel after vessel, in network order), then its outlets' 0D states;
/// and each group's range.
fn layout(disc: &Discretization, members: &[Vec<usize>]) -> (Layout, Vec<Range<usize>>) {
    let mut l = Layout {
        perm: Vec::with_capacity(disc.n_state),
        el: vec![0; disc.n_el],
        states: vec![0; disc.outlets.len()],
    };
    let mut ranges = Vec::new();
    for vs in members {
        let start = l.perm.len();
        for &v in vs {
            let e0 = disc.first_el[v];
            for el in e0..e0 + disc.n_el_v[v] {
                l.el[el] = l.perm.len();
                let o = disc.offset(el);
                l.perm.extend(o..o + 2 * disc.nm_v[v]);
            }
        }
        for &v in vs {
            if let Some(k) = disc.outlet_of[v] {
                l.states[k] = l.perm.len();
                l.perm.extend(disc.outlets[k].states.clone());
            }
        }
        ranges.push(start..l.perm.len());
    }
    debug_assert_eq!(l.perm.len(), disc.n_state);
    (l, ranges)
}

/// The inlet and outlet flows of the vessels `vs` (in that order; the inlet before the outlet
/// of a vessel that has both).
fn boundaries(disc: &Discretization, vs: &[usize], group_of: &[usize]) -> Vec<Boundary> {
    let mut b = Vec::new();
    for &v in vs {
        let group = group_of[v];
        if let Some(copy) = disc.roots.iter().position(|&r| r == v) {
            b.push(Boundary::Inlet { group, copy });
        }
        if let Some(k) = disc.outlet_of[v] {
            b.push(Boundary::Outlet { k, group });
        }
    }
    b
}

/// The AB2 history of the groups: the previous right-hand sides and step sizes, and the
/// previous boundary flows of the volume balance (the junctions keep theirs,
/// `solver::coupling`).
struct History {
    /// Right-hand side of each group's previous step (whole state, the stepper's order).
    f_prev: Vec<f64>,
    have_prev: Vec<bool>,
    dt_prev: Vec<f64>,
    /// Inlet (of each copy) and outlet flows at the previous steps of their vessels [m^3/s].
    qin_prev: Vec<f64>,
    qout_prev: Vec<f64>,
}

impl History {
    /// No history: every first step is forward Euler.
    fn new(disc: &Discretization, n_groups: usize) -> Self {
        History {
            f_prev: vec![0.0; disc.n_state],
            have_prev: vec![false; n_groups],
            dt_prev: vec![0.0; n_groups],
            qin_prev: vec![0.0; disc.roots.len()],
            qout_prev: vec![0.0; disc.outlets.len()],
        }
    }
}

/// The integrator's working state, allocated once: the state in the stepper's order, current
/// right-hand sides, prediction rates and step start times.
struct Scratch {
    /// The state, in the stepper's order.
    y: Vec<f64>,
    /// Right-hand side of each group's current step.
    f_cur: Vec<f64>,
    /// Prediction rate of each group's current step (only on the elements at junctions):
    /// while a vessel is inside a step, its state in `y` is still the step's start state and
    /// its junction traces are predicted as `y + tau * rate`.
    rate: Vec<f64>,
    /// Start time of each group's current step [s].
    t_start: Vec<f64>,
}

impl Scratch {
    fn new(disc: &Discretization, n_groups: usize) -> Self {
        let n = disc.n_state;
        Scratch {
            y: vec![0.0; n],
            f_cur: vec![0.0; n],
            rate: vec![0.0; n],
            t_start: vec![f64::NAN; n_groups],
        }
    }
}

/// The multirate AB2 integrator: its schedule, history and scratch, and the volume balance.
pub(crate) struct Stepper {
    pub schedule: Schedule,
    coupling: Coupling,
    history: History,
    scratch: Scratch,
    /// Volume through the inlet and the outlets since the last reset [m^3], of each copy
    /// (`Discretization::roots`; one for a network).
    pub vol_in: Vec<f64>,
    pub vol_out: Vec<f64>,
    pub rhs_evaluations: usize,
}

impl Stepper {
    /// Strides from the element time scales of the current state (`ws.lambda` must be
    /// filled for every element, e.g. by one `vessel_rhs` of each vessel).
    pub fn new(disc: &Discretization, ws: &Workspace, levels: usize) -> Self {
        let (schedule, coupling) = Schedule::new(disc, ws, levels);
        let n_groups = schedule.groups.len();
        Stepper {
            schedule,
            coupling,
            history: History::new(disc, n_groups),
            scratch: Scratch::new(disc, n_groups),
            vol_in: vec![0.0; disc.roots.len()],
            vol_out: vec![0.0; disc.roots.len()],
            rhs_evaluations: 0,
        }
    }

    /// Refuses an outlet whose 0D states relax too fast for its vessel's explicit step at
    /// the current state: `rate dt_v <= 0.5` with `rate` the fastest decay rate of the states
    /// (`solver::outlet`, with the vessel end seen as its characteristic impedance Z0) and
    /// `dt_v` the vessel's step at Courant number `cfl`. AB2 is stable for `rate dt < 1` on
    /// the negative real axis; the factor 2 leaves room for the step to grow during the run.
    pub fn check_outlets(
        &self,
        disc: &Discretization,
        ws: &Workspace,
        cfl: f64,
    ) -> Result<(), SolverError> {
        let fine = self.fine_dt(disc, ws, cfl);
        for (k, o) in disc.outlets.iter().enumerate() {
            let rate = o.kind.stiffness(disc.outlet_impedance(k));
            let dt = fine * self.schedule.stride[o.vessel] as f64;
            if rate * dt > 0.5 {
                return Err(SolverError::Setup(format!(
                    "the {} outlet of vessel {} ({}) relaxes at {rate:.3e} 1/s, too fast for \
                     the vessel's time step of {dt:.3e} s (rate x step = {:.3}, allowed at most \
                     0.5): give it a larger compliance or inertance, or refine the mesh",
                    o.kind.name(),
                    disc.vessel_ids[o.vessel],
                    disc.vessel_names[o.vessel],
                    rate * dt
                )));
            }
        }
        Ok(())
    }

    /// The largest fine step the current state allows at Courant number `cfl` (relative to
    /// each vessel's stability limit): `cfl min_v limit(p_v) min_{el in v} (h / lambda) / s_v`,
    /// taken element by element (rounding is monotone, so the minima commute with the
    /// products to the bit).
    pub fn fine_dt(&self, disc: &Discretization, ws: &Workspace, cfl: f64) -> f64 {
        let s = &self.schedule;
        (0..disc.n_el)
            .map(|el| s.el_limit[el] * (disc.h[el] / ws.lambda[el]) / s.el_stride[el])
            .fold(f64::INFINITY, f64::min)
            * cfl
    }

    /// Takes the state `y` (in the network's order) as the stepper's.
    pub fn load(&mut self, y: &[f64]) {
        for (yi, &c) in self.scratch.y.iter_mut().zip(&self.schedule.perm) {
            *yi = y[c];
        }
    }

    /// Writes the stepper's state into `y` (in the network's order).
    pub fn store(&self, y: &mut [f64]) {
        for (&yi, &c) in self.scratch.y.iter().zip(&self.schedule.perm) {
            y[c] = yi;
        }
    }

    /// The stepper's state, in its own order (element `el` at [`Self::offset`]).
    pub fn state(&self) -> &[f64] {
        &self.scratch.y
    }

    /// Offset of element `el`'s coefficients in [`Self::state`].
    pub fn offset(&self, el: usize) -> usize {
        self.schedule.el_off[el]
    }

    /// One macro step of `macro_len` fine steps of size `delta` from time `t0` on the
    /// stepper's state ([`Self::load`]); at its end every vessel is at
    /// `t0 + macro_len * delta`. Each fine step: (b) the groups starting a step evaluate
    /// their local operator, (a) the junctions due are solved, (c) the groups whose step ends
    /// are advanced.
    pub fn macro_step(
        &mut self,
        disc: &Discretization,
        inflow: &[Inflow],
        t0: f64,
        delta: f64,
        ws: &mut Workspace,
    ) -> Result<(), SolverError> {
        for m in 0..self.schedule.macro_len {
            let at = At {
                m,
                t: t0 + m as f64 * delta,
                delta,
            };
            self.start_steps(disc, inflow, at, ws)?;
            self.solve_junctions(disc, at, ws)?;
            self.end_steps(at);
        }
        Ok(())
    }

    /// (b) Groups starting a step now: their local operator (it needs no junction data), the
    /// prediction rates at their junction ends, and the volume balance at inlet and outlets.
    #[inline]
    fn start_steps(
        &mut self,
        disc: &Discretization,
        inflow: &[Inflow],
        at: At,
        ws: &mut Workspace,
    ) -> Result<(), SolverError> {
        let (sched, hist, scr) = (&self.schedule, &mut self.history, &mut self.scratch);
        for &g in &sched.start_g[at.m] {
            let grp = &sched.groups[g];
            let eval = grp
                .block
                .eval(disc, at.t, inflow, &scr.y, &mut scr.f_cur, ws);
            if let Err(e) = eval {
                return Err(first_error(disc, sched, inflow, &scr.y, at, ws, e));
            }
            self.rhs_evaluations += grp.n_vessels;
            let dtv = grp.stride as f64 * at.delta;
            let (c1, c0) = ab2_weights(hist.have_prev[g], dtv, hist.dt_prev[g]);
            if grp.stride > 1 {
                // Vessels that do not step every fine step are predicted at junctions.
                for &e in &grp.ends {
                    let end = &self.coupling.ends[e];
                    let r = end.off..end.off + 2 * end.nm;
                    let (fc, fp) = (&scr.f_cur[r.clone()], &hist.f_prev[r.clone()]);
                    for ((rate, &fc), &fp) in scr.rate[r].iter_mut().zip(fc).zip(fp) {
                        *rate = c1 * fc + c0 * fp;
                    }
                }
            }
            scr.t_start[g] = at.t;
        }
        for &b in &sched.balance[at.m] {
            let g = match b {
                Boundary::Inlet { group, .. } | Boundary::Outlet { group, .. } => group,
            };
            let dtv = sched.groups[g].stride as f64 * at.delta;
            let (c1, c0) = ab2_weights(hist.have_prev[g], dtv, hist.dt_prev[g]);
            match b {
                Boundary::Inlet { copy, .. } => {
                    let q = ws.inlet_q[copy];
                    self.vol_in[copy] += dtv * (c1 * q + c0 * hist.qin_prev[copy]);
                    hist.qin_prev[copy] = q;
                }
                Boundary::Outlet { k, .. } => {
                    let q = ws.outlet_q[k];
                    self.vol_out[disc.outlet_copy[k]] += dtv * (c1 * q + c0 * hist.qout_prev[k]);
                    hist.qout_prev[k] = q;
                }
            }
        }
        Ok(())
    }

    /// (a) Junctions due now, with every vessel's trace at this time (`solver::coupling`);
    /// their fluxes at the step start are also lifted into the prediction rates of the groups
    /// that started a step now.
    #[inline]
    fn solve_junctions(
        &mut self,
        disc: &Discretization,
        at: At,
        ws: &mut Workspace,
    ) -> Result<(), SolverError> {
        let (sched, scr, cp) = (&self.schedule, &mut self.scratch, &mut self.coupling);
        let tr = Traces {
            y: &scr.y,
            rate: &scr.rate,
            t_start: &scr.t_start,
        };
        cp.solve(disc, at, &tr, ws)?;
        for &g in &sched.start_g[at.m] {
            let grp = &sched.groups[g];
            if grp.stride == 1 {
                continue;
            }
            for &e in &grp.ends {
                cp.lift_latest(e, &mut scr.rate);
            }
        }
        Ok(())
    }

    /// (c) Groups whose step ends at the next fine time: the AB2 update of their
    /// coefficients and outlet states, plus the lifted junction fluxes accumulated over the
    /// step.
    #[inline]
    fn end_steps(&mut self, at: At) {
        let (sched, hist, scr) = (&self.schedule, &mut self.history, &mut self.scratch);
        let cp = &mut self.coupling;
        for &g in &sched.end_g[at.m] {
            let grp = &sched.groups[g];
            let dtv = grp.stride as f64 * at.delta;
            let (c1, c0) = ab2_weights(hist.have_prev[g], dtv, hist.dt_prev[g]);
            let r = grp.range.clone();
            let (fc, fp) = (&scr.f_cur[r.clone()], &mut hist.f_prev[r.clone()]);
            for ((y, &fc), fp) in scr.y[r].iter_mut().zip(fc).zip(fp) {
                *y += dtv * (c1 * fc + c0 * *fp);
                *fp = fc;
            }
            for &e in &grp.ends {
                cp.lift_accumulated(e, &mut scr.y);
            }
            hist.have_prev[g] = true;
            hist.dt_prev[g] = dtv;
        }
    }
}

/// The error of (b) at fine step `at` as the vessels one by one report it: the first vessel
/// starting a step then, in network order, whose right-hand side fails (`vessel_rhs` on the
/// state in the network's order); `found` (the failing block's error) if none does.
#[cold]
#[inline(never)]
fn first_error(
    disc: &Discretization,
    sched: &Schedule,
    inflow: &[Inflow],
    y: &[f64],
    at: At,
    ws: &mut Workspace,
    found: SolverError,
) -> SolverError {
    let mut canonical = vec![0.0; y.len()];
    for (&yi, &c) in y.iter().zip(&sched.perm) {
        canonical[c] = yi;
    }
    let mut dy = vec![0.0; y.len()];
    for &v in &sched.start_v[at.m] {
        if let Err(e) = disc.vessel_rhs_of(v, at.t, inflow, &canonical, &mut dy, ws) {
            return e;
        }
    }
    found
}

/// Stability limit of AB2 for upwind DG of order p, as the largest `lambda dt / h`
/// (lambda = |u| + c): 0.4 times the SSP-RK3 limit of Cockburn & Shu (J. Sci. Comput.
/// 16:173, 2001, Table 2.2). The factor was measured with small pulses in an inviscid vessel
/// (`tests/solver_physics.rs`: AB2 noise starts to grow at about 0.42 of the RK3 limit for
/// p = 3..6); the default `cfl = 0.9` keeps a margin below it.
pub fn stability_limit(order: usize) -> f64 {
    const RK3: [f64; 9] = [
        1.256, 0.409, 0.209, 0.130, 0.089, 0.066, 0.051, 0.040, 0.033,
    ];
    let rk3 = RK3
        .get(order)
        .copied()
        .unwrap_or(2.1 / ((order + 1) as f64).powi(2));
    0.4 * rk3
}

/// The largest stable AB2 step of vessel `v` at Courant number 1:
/// `limit(p_v) min h / (|u| + c)` over its elements.
fn vessel_dt(disc: &Discretization, ws: &Workspace, v: usize) -> f64 {
    let e0 = disc.first_el[v];
    let t = (e0..e0 + disc.n_el_v[v])
        .map(|el| disc.element_length(el) / ws.lambda[el])
        .fold(f64::INFINITY, f64::min);
    stability_limit(disc.nm_v[v] - 1) * t
}
