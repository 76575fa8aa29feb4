//! The junctions in the multirate stepper (`solver::stepper`): when each is solved, the
//! traces it is solved for, and the time combination of its fluxes that its vessels receive
//! (the stepper's module docs give the scheme).
//!
//! A junction is solved every `s_j = min_{v at j} s_v` fine steps with the traces of its
//! vessels at that time: a vessel that starts a step then has its traces from the operator
//! (`Workspace::trace`), a slower one is predicted linearly from its current step,
//! `y + tau r`. The fluxes of a solve are accumulated for each end as
//! `dt_j [(1 + w/2) F_n - (w/2) F_n-1]` and lifted onto the end's element when its vessel's step
//! ends.
//!
//! Junctions with the same stride and the same number of ends (at most
//! [`LANE_ENDS`]) are solved together, one per lane ([`junction::fluxes_lanes`], the same bits
//! as one at a time); larger junctions one at a time ([`junction::fluxes`]). A failure is
//! reported as the junctions one at a time, in network order, report it.

use super::dg::{Discretization, Workspace};
use super::error::SolverError;
use super::junction::{self, SlotLaws, SlotStates, LANE_ENDS, MAX_JUNCTION_VESSELS};
#[cfg(target_arch = "x86_64")]
use super::lanes::F4;
use super::lanes::{Lane, F2};
use super::Side;

/// One junction: its ends are `ends[e0..e1]`.
pub(super) struct JunctionPlan {
    pub stride: usize,
    pub e0: usize,
    pub e1: usize,
}

/// One vessel end at a junction.
pub(super) struct EndPlan {
    pub vessel: usize,
    /// The stepper's group of the vessel.
    pub group: usize,
    /// Offset of the element's coefficients in the stepper's state, and its modes.
    pub off: usize,
    pub nm: usize,
    /// Element and side as `Workspace::trace` wants them.
    pub el: usize,
    pub side: Side,
    /// Offset of its lifting coefficients in `Coupling::lift_coef`.
    lift: usize,
    /// Its slot (see [`Batch`]).
    slot: usize,
}

/// Junctions solved together: `count` junctions of one stride with `n` ends each, at most
/// [`LANE_ENDS`], in `lanes` lanes (`lanes > 1`), or one junction with more ends
/// (`lanes == 1`). End `i` of the batch's `l`-th junction is kept in slot `p + i lanes + l`;
/// the lanes beyond `count` repeat the last junction (their values are never used).
struct Batch {
    stride: usize,
    n: usize,
    p: usize,
    lanes: usize,
    junctions: Vec<usize>,
}

/// The lanes the junction batches are solved with: four of AVX2 where the processor has them
/// (`pulp::x86::V3`), else two.
#[derive(Clone, Copy)]
enum Lanes {
    Base,
    #[cfg(target_arch = "x86_64")]
    Avx(pulp::x86::V3),
}

impl Lanes {
    fn detect() -> Lanes {
        #[cfg(target_arch = "x86_64")]
        if let Some(v3) = pulp::x86::V3::try_new() {
            return Lanes::Avx(v3);
        }
        Lanes::Base
    }

    fn count(self) -> usize {
        match self {
            Lanes::Base => F2::N,
            #[cfg(target_arch = "x86_64")]
            Lanes::Avx(_) => F4::N,
        }
    }
}

/// The values of every slot: traces, areas, fluxes of the latest solve and of the one before,
/// and the fluxes accumulated over the current step of the end's vessel.
#[derive(Default)]
struct Slots {
    a: Vec<f64>,
    u: Vec<f64>,
    guess: Vec<f64>,
    fa: Vec<f64>,
    fu: Vec<f64>,
    prev_a: Vec<f64>,
    prev_u: Vec<f64>,
    acc_a: Vec<f64>,
    acc_u: Vec<f64>,
}

/// The junctions' plans, history and values (allocated once).
pub(super) struct Coupling {
    pub plans: Vec<JunctionPlan>,
    /// Every junction end, junction after junction (a junction's ends are contiguous).
    pub ends: Vec<EndPlan>,
    /// Lifting coefficients of every end, `ends[e].nm` of them from `ends[e].lift`.
    lift_coef: Vec<f64>,
    batches: Vec<Batch>,
    batch_of: Vec<usize>,
    /// For each fine step of a macro step: the batches due, and the junctions due in network
    /// order.
    due: Vec<Vec<usize>>,
    due_j: Vec<Vec<usize>>,
    lanes: Lanes,
    laws: SlotLaws,
    slots: Slots,
    /// Each batch's history: whether it was solved before, and its step then.
    have_prev: Vec<bool>,
    dt_prev: Vec<f64>,
}

/// A fine step: its index `m` in the macro step, its time `t` [s] and size `delta` [s].
#[derive(Clone, Copy)]
pub(super) struct At {
    pub m: usize,
    pub t: f64,
    pub delta: f64,
}

/// What the junction solves read of the stepper: its state, the prediction rates and the
/// start time of each group's current step.
pub(super) struct Traces<'a> {
    pub y: &'a [f64],
    pub rate: &'a [f64],
    pub t_start: &'a [f64],
}

impl Coupling {
    /// The plans of every junction of `disc` for the vessel strides `stride` (`group_of`:
    /// each vessel's group; `el_off`: where the stepper keeps each element's coefficients),
    /// over a macro step of `macro_len` fine steps.
    pub fn new(
        disc: &Discretization,
        stride: &[usize],
        group_of: &[usize],
        el_off: &[usize],
        macro_len: usize,
    ) -> Self {
        let (plans, mut ends, lift_coef) = junction_plans(disc, stride, group_of, el_off);
        let lanes = Lanes::detect();
        let batches = batches(&plans, lanes.count());
        let mut batch_of = vec![0; plans.len()];
        let mut laws = SlotLaws::default();
        for (b, batch) in batches.iter().enumerate() {
            for l in 0..batch.lanes {
                batch_of[batch.junctions[l.min(batch.junctions.len() - 1)]] = b;
            }
            for i in 0..batch.n {
                for l in 0..batch.lanes {
                    let j = batch.junctions[l.min(batch.junctions.len() - 1)];
                    let jl = disc.junction_laws_of(j);
                    laws.push(&jl[i], 1e-11 * jl[0].p_scale);
                    if l < batch.junctions.len() {
                        ends[plans[j].e0 + i].slot = batch.p + i * batch.lanes + l;
                    }
                }
            }
        }
        let n_slots = laws.k.len();
        let zeros = || vec![0.0; n_slots];
        let nj = plans.len();
        Coupling {
            due: (0..macro_len)
                .map(|m| {
                    (0..batches.len())
                        .filter(|&b| m.is_multiple_of(batches[b].stride))
                        .collect()
                })
                .collect(),
            due_j: (0..macro_len)
                .map(|m| {
                    (0..nj)
                        .filter(|&j| m.is_multiple_of(plans[j].stride))
                        .collect()
                })
                .collect(),
            have_prev: vec![false; batches.len()],
            dt_prev: vec![0.0; batches.len()],
            plans,
            ends,
            lift_coef,
            batches,
            batch_of,
            lanes,
            laws,
            slots: Slots {
                a: zeros(),
                u: zeros(),
                guess: zeros(),
                fa: zeros(),
                fu: zeros(),
                prev_a: zeros(),
                prev_u: zeros(),
                acc_a: zeros(),
                acc_u: zeros(),
            },
        }
    }

    /// Adds the lifted boundary flux `f` to the coefficients of end `e`'s element in `dst`.
    #[inline]
    fn lift_into(&self, e: usize, f: (f64, f64), dst: &mut [f64]) {
        let end = &self.ends[e];
        let coef = &self.lift_coef[end.lift..end.lift + end.nm];
        let (da, du) = dst[end.off..end.off + 2 * end.nm].split_at_mut(end.nm);
        for ((a, u), &c) in da.iter_mut().zip(du.iter_mut()).zip(coef) {
            *a += c * f.0;
            *u += c * f.1;
        }
    }

    /// Lifts the fluxes of end `e`'s latest solve onto `dst` (the prediction rates).
    #[inline]
    pub fn lift_latest(&self, e: usize, dst: &mut [f64]) {
        let p = self.ends[e].slot;
        self.lift_into(e, (self.slots.fa[p], self.slots.fu[p]), dst);
    }

    /// Lifts the fluxes accumulated at end `e` over its vessel's step onto `y`, and starts the
    /// next accumulation.
    #[inline]
    pub fn lift_accumulated(&mut self, e: usize, y: &mut [f64]) {
        let p = self.ends[e].slot;
        let acc_a = std::mem::take(&mut self.slots.acc_a[p]);
        let acc_u = std::mem::take(&mut self.slots.acc_u[p]);
        self.lift_into(e, (acc_a, acc_u), y);
    }

    /// Solves the junctions due at fine step `at` and accumulates their fluxes.
    #[inline]
    pub fn solve(
        &mut self,
        disc: &Discretization,
        at: At,
        tr: &Traces<'_>,
        ws: &Workspace,
    ) -> Result<(), SolverError> {
        for pos in 0..self.due[at.m].len() {
            let b = self.due[at.m][pos];
            self.load_traces(b, at.t, tr, ws);
            if self.solve_batch(disc, b, at.t).is_err() {
                let solved = &self.due[at.m][..pos];
                return Err(self.first_error(disc, at, tr, ws, solved));
            }
            self.accumulate(b, at.delta);
        }
        Ok(())
    }

    /// The traces of batch `b`'s ends at time `t` (and the initial areas of a first solve),
    /// the lanes beyond its junctions copying its last one.
    #[inline]
    fn load_traces(&mut self, b: usize, t: f64, tr: &Traces<'_>, ws: &Workspace) {
        let batch = &self.batches[b];
        let first = !self.have_prev[b];
        let sl = &mut self.slots;
        for &j in &batch.junctions {
            let plan = &self.plans[j];
            for end in &self.ends[plan.e0..plan.e1] {
                let p = end.slot;
                (sl.a[p], sl.u[p]) = end_state(end, t, tr, ws);
                if first {
                    sl.guess[p] = sl.a[p];
                }
            }
        }
        let real = batch.junctions.len();
        for i in 0..batch.n {
            let row = batch.p + i * batch.lanes;
            for l in real..batch.lanes {
                let (from, to) = (row + real - 1, row + l);
                sl.a[to] = sl.a[from];
                sl.u[to] = sl.u[from];
                sl.guess[to] = sl.guess[from];
            }
        }
    }

    /// Solves batch `b` (its traces and initial areas loaded) into its slots' areas and
    /// fluxes.
    fn solve_batch(&mut self, disc: &Discretization, b: usize, t: f64) -> Result<(), ()> {
        let batch = &self.batches[b];
        let sl = &mut self.slots;
        if batch.lanes == 1 {
            let n = batch.n;
            let r = batch.p..batch.p + n;
            let mut states = [(0.0, 0.0); MAX_JUNCTION_VESSELS];
            let mut fluxes = [(0.0, 0.0); MAX_JUNCTION_VESSELS];
            for (s, p) in states.iter_mut().zip(r.clone()) {
                *s = (sl.a[p], sl.u[p]);
            }
            let j = batch.junctions[0];
            let guess = &mut sl.guess[r.clone()];
            disc.junction_fluxes(j, &states[..n], guess, &mut fluxes[..n], t)
                .map_err(|_| ())?;
            for (f, p) in fluxes.iter().zip(r) {
                (sl.fa[p], sl.fu[p]) = *f;
            }
            return Ok(());
        }
        let mut x = SlotStates {
            a: &sl.a,
            u: &sl.u,
            guess: &mut sl.guess,
            fa: &mut sl.fa,
            fu: &mut sl.fu,
        };
        let solve = LaneSolve {
            laws: &self.laws,
            n: batch.n,
            p: batch.p,
        };
        match self.lanes {
            Lanes::Base => solve_base(&solve, &mut x),
            #[cfg(target_arch = "x86_64")]
            Lanes::Avx(v3) => v3.vectorize(SolveAvx {
                v3,
                s: &solve,
                x: &mut x,
            }),
        }
        .map_err(|_| ())
    }

    /// The AB2 combination of batch `b`'s fluxes, accumulated in its slots (fine steps of
    /// `delta` [s]).
    #[inline]
    fn accumulate(&mut self, b: usize, delta: f64) {
        let batch = &self.batches[b];
        let dtj = batch.stride as f64 * delta;
        let (c1, c0) = ab2_weights(self.have_prev[b], dtj, self.dt_prev[b]);
        let r = batch.p..batch.p + batch.n * batch.lanes;
        let sl = &mut self.slots;
        for (((acc, pr), &f), (acc_u, (pr_u, &f_u))) in sl.acc_a[r.clone()]
            .iter_mut()
            .zip(&mut sl.prev_a[r.clone()])
            .zip(&sl.fa[r.clone()])
            .zip(
                sl.acc_u[r.clone()]
                    .iter_mut()
                    .zip(sl.prev_u[r.clone()].iter_mut().zip(&sl.fu[r])),
            )
        {
            *acc += dtj * (c1 * f + c0 * *pr);
            *acc_u += dtj * (c1 * f_u + c0 * *pr_u);
            *pr = f;
            *pr_u = f_u;
        }
        self.have_prev[b] = true;
        self.dt_prev[b] = dtj;
    }

    /// The error of the junctions due at `at` as they report it one at a time in network
    /// order: the first that fails of those not in the batches `solved` (which succeeded, and
    /// the same solve alone succeeds too).
    #[cold]
    #[inline(never)]
    fn first_error(
        &self,
        disc: &Discretization,
        at: At,
        tr: &Traces<'_>,
        ws: &Workspace,
        solved: &[usize],
    ) -> SolverError {
        for &j in &self.due_j[at.m] {
            let b = self.batch_of[j];
            if solved.contains(&b) {
                continue;
            }
            let ends = &self.ends[self.plans[j].e0..self.plans[j].e1];
            let states: Vec<(f64, f64)> = ends.iter().map(|e| end_state(e, at.t, tr, ws)).collect();
            let mut guess: Vec<f64> = ends.iter().map(|e| self.slots.guess[e.slot]).collect();
            if !self.have_prev[b] {
                for (g, s) in guess.iter_mut().zip(&states) {
                    *g = s.0;
                }
            }
            let mut fluxes = vec![(0.0, 0.0); states.len()];
            if let Err(e) = disc.junction_fluxes(j, &states, &mut guess, &mut fluxes, at.t) {
                return e;
            }
        }
        SolverError::Setup(format!(
            "a junction solve failed in lanes at t = {} s but not alone",
            at.t
        ))
    }
}

/// The trace `(A, u)` of end `end` at time `t`: from the operator if its vessel started a step
/// now, else predicted linearly from its current step.
#[inline]
fn end_state(end: &EndPlan, t: f64, tr: &Traces<'_>, ws: &Workspace) -> (f64, f64) {
    let t_start = tr.t_start[end.group];
    if t_start == t {
        ws.trace(end.el, end.side)
    } else {
        predicted_trace(end, tr.y, tr.rate, t - t_start)
    }
}

/// The trace `(A, u)` of junction end `e` predicted linearly, `y + tau r`.
#[inline]
fn predicted_trace(end: &EndPlan, y: &[f64], r: &[f64], tau: f64) -> (f64, f64) {
    let (o, nm) = (end.off, end.nm);
    let (ya, yu) = y[o..o + 2 * nm].split_at(nm);
    let (ra, ru) = r[o..o + 2 * nm].split_at(nm);
    let (mut a, mut u) = (0.0, 0.0);
    // P_i(xi) at the end: 1 at xi = +1, (-1)^i at xi = -1.
    let (mut s, flip) = (1.0, end.side.xi());
    for (((&ya, &yu), &ra), &ru) in ya.iter().zip(yu).zip(ra).zip(ru) {
        a += s * (ya + tau * ra);
        u += s * (yu + tau * ru);
        s *= flip;
    }
    (a, u)
}

/// One lane batch's solve: the laws, its number of ends and first slot.
struct LaneSolve<'a> {
    laws: &'a SlotLaws,
    n: usize,
    p: usize,
}

impl LaneSolve<'_> {
    #[inline(always)]
    fn run<V: Lane>(&self, t: V::Token, x: &mut SlotStates<'_>) -> Result<(), junction::Failure> {
        match self.n {
            2 => junction::fluxes_lanes::<V, 2>(t, self.laws, self.p, x),
            3 => junction::fluxes_lanes::<V, 3>(t, self.laws, self.p, x),
            _ => junction::fluxes_lanes::<V, 4>(t, self.laws, self.p, x),
        }
    }
}

/// [`LaneSolve::run`] in two lanes of the baseline instructions.
#[inline(never)]
fn solve_base(s: &LaneSolve<'_>, x: &mut SlotStates<'_>) -> Result<(), junction::Failure> {
    s.run::<F2>((), x)
}

/// [`LaneSolve::run`] in four lanes of AVX2, for `V3::vectorize`.
#[cfg(target_arch = "x86_64")]
struct SolveAvx<'a, 'b, 'c> {
    v3: pulp::x86::V3,
    s: &'a LaneSolve<'b>,
    x: &'a mut SlotStates<'c>,
}

#[cfg(target_arch = "x86_64")]
impl pulp::NullaryFnOnce for SolveAvx<'_, '_, '_> {
    type Output = Result<(), junction::Failure>;

    #[inline(always)]
    fn call(self) -> Self::Output {
        self.s.run::<F4>(self.v3, self.x)
    }
}

/// The junctions in batches of up to `lanes`: by stride, then number of ends, then network
/// order; a junction of more than [`LANE_ENDS`] ends alone (one lane). Slots are assigned
/// batch after batch.
fn batches(plans: &[JunctionPlan], lanes: usize) -> Vec<Batch> {
    let n_of = |j: usize| plans[j].e1 - plans[j].e0;
    let mut order: Vec<usize> = (0..plans.len()).collect();
    order.sort_by_key(|&j| (plans[j].stride, n_of(j), j));
    let mut out: Vec<Batch> = Vec::new();
    for j in order {
        let (stride, n) = (plans[j].stride, n_of(j));
        let lane = n <= LANE_ENDS;
        if let Some(b) = out.last_mut().filter(|b| {
            lane && b.lanes > 1 && b.stride == stride && b.n == n && b.junctions.len() < lanes
        }) {
            b.junctions.push(j);
            continue;
        }
        let p = out.last().map_or(0, |b| b.p + b.n * b.lanes);
        out.push(Batch {
            stride,
            n,
            p,
            lanes: if lane { lanes } else { 1 },
            junctions: vec![j],
        });
    }
    out
}

/// The junction plans, their ends, and the ends' lifting coefficients `-(2i+1)/h` at
/// xi = +1 and `+(2i+1)/h (-1)^i` at xi = -1 (accumulated as the earlier per-call lifting
/// did, so the sums are the same to the bit). `el_off` is where the stepper keeps each
/// element's coefficients.
fn junction_plans(
    disc: &Discretization,
    stride: &[usize],
    group_of: &[usize],
    el_off: &[usize],
) -> (Vec<JunctionPlan>, Vec<EndPlan>, Vec<f64>) {
    let (mut plans, mut ends, mut coef) = (Vec::new(), Vec::new(), Vec::new());
    for spec in &disc.junctions {
        let e0 = ends.len();
        for end in &spec.ends {
            let el = end.element;
            let nm = disc.nm_of(el);
            ends.push(EndPlan {
                vessel: end.vessel,
                group: group_of[end.vessel],
                off: el_off[el],
                nm,
                el,
                side: end.side,
                lift: coef.len(),
                slot: 0,
            });
            let base = disc.inv_h[el];
            let (mut m, step, flip) = match end.side {
                Side::End => (-base, -2.0 * base, 1.0),
                Side::Start => (base, 2.0 * base, -1.0),
            };
            let mut s = 1.0;
            for _ in 0..nm {
                coef.push(m * s);
                m += step;
                s *= flip;
            }
        }
        let stride_j = spec.ends.iter().map(|end| stride[end.vessel]).min();
        plans.push(JunctionPlan {
            stride: stride_j.unwrap_or(1),
            e0,
            e1: ends.len(),
        });
    }
    (plans, ends, coef)
}

/// AB2 weights (here, beside the junctions' AB2, which the stepper's vessels share)
/// `(1 + w/2, -w/2)` with `w = dt / dt_prev`; forward Euler without history.
#[inline]
pub(super) fn ab2_weights(have_prev: bool, dt: f64, dt_prev: f64) -> (f64, f64) {
    if have_prev && dt == dt_prev {
        // w = 1 exactly (the common case within a macro step): no division.
        (1.5, -0.5)
    } else if have_prev {
        let w = dt / dt_prev;
        (1.0 + 0.5 * w, -0.5 * w)
    } else {
        (1.0, 0.0)
    }
}
