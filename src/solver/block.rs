//! The DG right-hand side of a set of vessels evaluated together (a *block*): the elements of
//! all its vessels that share an order are processed [`Lane::N`] at a time, one element per
//! lane of a [`Lane`] vector, so that the per-vessel overhead of short vessels (one to four
//! elements) disappears and the square roots, divisions, interpolations and projections of
//! several elements share one instruction.
//!
//! The formulas are those of `solver::dg` (the module docs there), element by element and in
//! the same order of operations, so a block's result is bit-identical to evaluating its
//! vessels one by one: the traces `sum_i a_i` and `sum_i (-1)^i a_i` in mode order, the wave
//! speeds `k sqrt(sqrt(A))`, the interpolation `A(xi_k) = sum_i a_i P_i(xi_k)` in mode order,
//! and every projection `sum_k F(xi_k) dm[i][k]` as the sum over the even points plus the sum
//! over the odd points (see `solver::operators`).
//!
//! Layout: a block reads the coefficients of element `el` at `off[el]..off[el] + 2 nm` of the
//! state it is given (the areas, then the velocities) and an outlet's 0D states at the offset
//! it was built with, so it serves both the network's own layout ([`Discretization::offset`],
//! for [`Discretization::vessel_rhs`]) and the stepper's, where the elements of the vessels
//! stepping together are contiguous. A chunk whose elements do not fill every lane repeats its
//! last element in the remaining lanes (the same values, written to the same places).

use super::boundary;
use super::dg::{Discretization, Trace, Workspace};
use super::error::SolverError;
#[cfg(target_arch = "x86_64")]
use super::lanes::F4;
use super::lanes::{Lane, F2, MAX_LANES};
use super::operators::{fixed_rows, supported_pairs};
use super::riemann::{flux, flux_at_wave_speed};
use crate::inflow::Inflow;
use std::ops::Range;

/// Chunks of elements with the same number of modes and quadrature points, with their
/// operator tables as lane vectors (every lane the same entry).
struct Segment<V> {
    nm: usize,
    nq: usize,
    chunks: Range<usize>,
    /// `P_i(xi_k)` as `[i * nq + k]`.
    bt: Vec<V>,
    /// The paired projection weights of `solver::operators` as `[(i * np + j) * 2 + lane]`.
    dm: Vec<V>,
    sm: Vec<V>,
}

/// Up to [`MAX_LANES`] elements evaluated together.
struct Chunk<V> {
    /// The element of each lane and the offset of its coefficients in the state.
    el: [usize; MAX_LANES],
    off: [usize; MAX_LANES],
    /// Wave-speed factors `k` of the walls at the element ends, and `1 / h`.
    kl: V,
    kr: V,
    inv_h: V,
    /// Offset of the chunk's quadrature-point tube laws in `Block::p0` and `Block::bp`.
    q: usize,
}

/// The vessels of a block and what their evaluation needs, precomputed.
pub(crate) struct BlockOf<V: Lane> {
    token: V::Token,
    segments: Vec<Segment<V>>,
    chunks: Vec<Chunk<V>>,
    /// The tube law at the quadrature points, `p/rho = p0 + bp sqrt(A)`, chunk after chunk.
    p0: Vec<V>,
    bp: Vec<V>,
    /// Elements whose right end is an interior interface (with the next element).
    interfaces: Vec<usize>,
    /// First elements of vessels that start at a junction, last elements of vessels that end
    /// at one (their flux there is lifted by the stepper, not by the operator).
    zero_l: Vec<usize>,
    zero_r: Vec<usize>,
    /// The root vessels in the block and the copy (the inflow) of each: the network's root
    /// if it is in the block (a batch of copies, `solver::batch`, has one root per copy).
    inlets: Vec<(usize, usize)>,
    /// The outlets of the block's vessels and the offsets of their 0D states in the state.
    outlets: Vec<(usize, usize)>,
}

impl<V: Lane> BlockOf<V> {
    /// The block of `vessels` (in that order), with the coefficients of element `el` at
    /// `off(el)` and the 0D states of outlet `k` at `states(k)`.
    fn new(
        token: V::Token,
        disc: &Discretization,
        vessels: &[usize],
        off: &dyn Fn(usize) -> usize,
        states: &dyn Fn(usize) -> usize,
    ) -> Self {
        let mut b = BlockOf {
            token,
            segments: Vec::new(),
            chunks: Vec::new(),
            p0: Vec::new(),
            bp: Vec::new(),
            interfaces: Vec::new(),
            zero_l: Vec::new(),
            zero_r: Vec::new(),
            inlets: Vec::new(),
            outlets: Vec::new(),
        };
        let mut ops: Vec<usize> = vessels.iter().map(|&v| disc.op_v[v]).collect();
        ops.sort_unstable();
        ops.dedup();
        for op in ops {
            let els: Vec<usize> = vessels
                .iter()
                .filter(|&&v| disc.op_v[v] == op)
                .flat_map(|&v| disc.first_el[v]..disc.first_el[v] + disc.n_el_v[v])
                .collect();
            b.push_segment(disc, op, &els, off);
        }
        for &v in vessels {
            let (e0, n) = (disc.first_el[v], disc.n_el_v[v]);
            b.interfaces.extend(e0..e0 + n - 1);
            if let Some(c) = disc.roots.iter().position(|&r| r == v) {
                b.inlets.push((v, c));
            } else {
                b.zero_l.push(e0);
            }
            match disc.outlet_of[v] {
                Some(k) => b.outlets.push((k, states(k))),
                None => b.zero_r.push(e0 + n - 1),
            }
        }
        b
    }

    /// The segment of the elements `els` (all of operator `op`), `V::N` to a chunk.
    fn push_segment(
        &mut self,
        disc: &Discretization,
        op: usize,
        els: &[usize],
        off: &dyn Fn(usize) -> usize,
    ) {
        let ro = &disc.ops[op];
        let (nm, nq) = (ro.nm, ro.nq);
        let first = self.chunks.len();
        for group in els.chunks(V::N) {
            let mut el = [0; MAX_LANES];
            for (l, e) in el.iter_mut().enumerate() {
                *e = group[l.min(group.len() - 1)];
            }
            let t = self.token;
            let lanes = |f: &dyn Fn(usize) -> f64| {
                let x: Vec<f64> = el[..V::N].iter().map(|&e| f(e)).collect();
                V::load(t, &x)
            };
            let q = self.p0.len();
            for k in 0..nq {
                self.p0.push(lanes(&|e| disc.p0_q[disc.q_off[e] + k]));
                self.bp.push(lanes(&|e| disc.bp_q[disc.q_off[e] + k]));
            }
            self.chunks.push(Chunk {
                el,
                off: el.map(off),
                kl: lanes(&|e| disc.wall_l[e].k),
                kr: lanes(&|e| disc.wall_r[e].k),
                inv_h: lanes(&|e| disc.inv_h[e]),
                q,
            });
        }
        let t = self.token;
        let splat = |x: &[f64]| x.iter().map(|&x| V::splat(t, x)).collect();
        let flat = |x: &[[f64; 2]]| x.iter().flatten().map(|&x| V::splat(t, x)).collect();
        self.segments.push(Segment {
            nm,
            nq,
            chunks: first..self.chunks.len(),
            bt: splat(&ro.bt),
            dm: flat(&ro.dm2),
            sm: flat(&ro.sm2),
        });
    }

    /// The vessel-local right-hand side of every vessel of the block at time `t` (what
    /// [`Discretization::vessel_rhs`] computes for one vessel): traces and their checks,
    /// interior interfaces, inlet and outlets, volume terms. The first error found is
    /// returned; for a block of one vessel it is the error `vessel_rhs` documents. The inflow
    /// of copy `c` is `inflows[c]` (one for a network).
    #[inline(always)]
    fn eval(
        &self,
        disc: &Discretization,
        t: f64,
        inflows: &[Inflow],
        y: &[f64],
        dy: &mut [f64],
        ws: &mut Workspace,
    ) -> Result<(), SolverError> {
        macro_rules! traces {
            ($(($m:literal, $q:literal, $p:literal)),*) => {
                for seg in &self.segments {
                    match (seg.nm, seg.nq) {
                        $(($m, $q) => self.traces::<$m>(disc, seg, t, y, ws)?,)*
                        (nm, nq) => return Err(unsupported(nm, nq)),
                    }
                }
            };
        }
        supported_pairs!(traces);
        for &el in &self.interfaces {
            let wall = &disc.wall_r[el];
            let (left, right) = (&ws.tr[el], &ws.tr[el + 1]);
            let w1 = left.ur + 4.0 * left.cr;
            let w2 = right.ul - 4.0 * right.cl;
            let us = 0.5 * (w1 + w2);
            let cs = 0.125 * (w1 - w2);
            let f = flux_at_wave_speed(wall, disc.inv_rho, cs, us);
            ws.fr[el] = f;
            ws.fl[el + 1] = f;
        }
        for &(v, c) in &self.inlets {
            inlet(disc, (v, c), t, &inflows[c], ws)?;
        }
        for &el in &self.zero_l {
            ws.fl[el] = (0.0, 0.0);
        }
        for &el in &self.zero_r {
            ws.fr[el] = (0.0, 0.0);
        }
        for &(k, s) in &self.outlets {
            outlet(disc, k, s, t, y, dy, ws)?;
        }
        macro_rules! volume {
            ($(($m:literal, $q:literal, $p:literal)),*) => {
                for seg in &self.segments {
                    match (seg.nm, seg.nq) {
                        $(($m, $q) => self.volume::<$m, $q, $p>(disc, seg, t, y, dy, ws)?,)*
                        (nm, nq) => return Err(unsupported(nm, nq)),
                    }
                }
            };
        }
        supported_pairs!(volume);
        Ok(())
    }

    /// Traces of every element of `seg` at both ends, their wave speeds (`c = k A^(1/4)`,
    /// the same values as `Wall::wave_speed`), the largest `|u| + c` of each element, and the
    /// checks: positive finite areas and subcritical finite velocities (NaN fails every
    /// comparison; a finite c needs a finite area, and |u| < c a finite u). The error, if any,
    /// is worked out off the hot path (`Discretization::trace_failure`).
    #[inline(always)]
    fn traces<const NM: usize>(
        &self,
        disc: &Discretization,
        seg: &Segment<V>,
        t: f64,
        y: &[f64],
        ws: &mut Workspace,
    ) -> Result<(), SolverError> {
        let t0 = self.token;
        let (zero, inf) = (V::splat(t0, 0.0), V::splat(t0, f64::INFINITY));
        for ch in &self.chunks[seg.chunks.clone()] {
            let (a, u) = V::coefficients::<NM>(t0, y, &ch.off);
            let (mut asum, mut usum) = (a[0], u[0]);
            let (mut aalt, mut ualt) = (asum, usum);
            for i in 1..NM {
                asum = asum + a[i];
                usum = usum + u[i];
                if i % 2 == 0 {
                    aalt = aalt + a[i];
                    ualt = ualt + u[i];
                } else {
                    aalt = aalt - a[i];
                    ualt = ualt - u[i];
                }
            }
            let cl = ch.kl * aalt.sqrt().sqrt();
            let cr = ch.kr * asum.sqrt().sqrt();
            let ok = aalt.gt(zero)
                & asum.gt(zero)
                & cl.lt(inf)
                & cr.lt(inf)
                & ualt.abs().lt(cl)
                & usum.abs().lt(cr);
            let lambda = (ualt.abs() + cl).max(usum.abs() + cr);
            let (al, ul, cl) = (aalt.lanes(), ualt.lanes(), cl.lanes());
            let (ar, ur, cr) = (asum.lanes(), usum.lanes(), cr.lanes());
            if ok != V::ALL {
                let l = (!ok & V::ALL).trailing_zeros() as usize;
                let (left, right) = ((al[l], ul[l], cl[l]), (ar[l], ur[l], cr[l]));
                return Err(disc.trace_failure(ch.el[l], t, left, right));
            }
            let lambda = lambda.lanes();
            for l in 0..V::N {
                let el = ch.el[l];
                ws.tr[el] = Trace {
                    al: al[l],
                    ul: ul[l],
                    cl: cl[l],
                    ar: ar[l],
                    ur: ur[l],
                    cr: cr[l],
                };
                ws.lambda[el] = lambda[l];
            }
        }
        Ok(())
    }

    /// Volume integrals and assembly of the elements of `seg` for `NM` modes and `NQ` points
    /// (`NP = ceil(NQ / 2)` pairs of points for the projections), with the inverse mass matrix
    /// folded into the tables (see `solver::operators`) and the tube law at the points as
    /// `p/rho = p0_q + bp_q sqrt(A)`:
    ///
    /// ```text
    /// da_i = (1/h) [ sum_k (A u)(xi_k) dm[i][k] - (2i+1) F*_R,A + (2i+1) (-1)^i F*_L,A ]
    /// du_i = (1/h) [ sum_k (u^2/2 + p/rho)(xi_k) dm[i][k] - ... ] + sum_k (-K_r u / (rho A))(xi_k) sm[i][k]
    /// ```
    /// (`dm[0][k] = 0`: the mode-0 projections of the fluxes are not computed).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn volume<const NM: usize, const NQ: usize, const NP: usize>(
        &self,
        disc: &Discretization,
        seg: &Segment<V>,
        t: f64,
        y: &[f64],
        dy: &mut [f64],
        ws: &Workspace,
    ) -> Result<(), SolverError> {
        debug_assert_eq!(NQ.div_ceil(2), NP);
        let bt: &[[V; NQ]; NM] = fixed_rows(&seg.bt);
        let dm: &[[[V; 2]; NP]; NM] = fixed_rows(pairs_of(&seg.dm));
        let sm: &[[[V; 2]; NP]; NM] = fixed_rows(pairs_of(&seg.sm));
        let t0 = self.token;
        let (half, zero) = (V::splat(t0, 0.5), V::splat(t0, 0.0));
        let mfric = V::splat(t0, -(disc.friction * disc.inv_rho));
        let mut mi = [zero; NM];
        let mut ms = [zero; NM];
        for i in 0..NM {
            let m = 2.0 * i as f64 + 1.0;
            mi[i] = V::splat(t0, m);
            ms[i] = V::splat(t0, if i % 2 == 0 { m } else { -m });
        }
        for ch in &self.chunks[seg.chunks.clone()] {
            let (a, u) = V::coefficients::<NM>(t0, y, &ch.off);
            // P_0 = 1: the sums start at the mode-0 coefficient.
            let mut aq = [a[0]; NQ];
            let mut uq = [u[0]; NQ];
            for i in 1..NM {
                for k in 0..NQ {
                    aq[k] = aq[k] + a[i] * bt[i][k];
                    uq[k] = uq[k] + u[i] * bt[i][k];
                }
            }
            // NaN fails the comparison.
            let mut positive = V::ALL;
            for q in &aq {
                positive &= q.gt(zero);
            }
            if positive != V::ALL {
                let l = (!positive & V::ALL).trailing_zeros() as usize;
                return Err(disc.volume_error(ch.el[l], ch.off[l], t, y));
            }
            let p0: &[V; NQ] = self.p0[ch.q..ch.q + NQ].try_into().expect("NQ points");
            let bp: &[V; NQ] = self.bp[ch.q..ch.q + NQ].try_into().expect("NQ points");
            let mut fa = [zero; NQ];
            let mut fu = [zero; NQ];
            let mut su = [zero; NQ];
            for k in 0..NQ {
                fa[k] = aq[k] * uq[k];
                fu[k] = half * uq[k] * uq[k] + p0[k] + bp[k] * aq[k].sqrt();
                su[k] = (mfric * uq[k]).div(aq[k]);
            }
            let (fl0, fl1) = V::pairs(t0, &ws.fl, &ch.el);
            let (fr0, fr1) = V::pairs(t0, &ws.fr, &ch.el);
            let mut da = [zero; NM];
            let mut du = [zero; NM];
            for i in 0..NM {
                let (ra, ru) = if i == 0 {
                    (zero, zero)
                } else {
                    (pair_sum(&fa, &dm[i]), pair_sum(&fu, &dm[i]))
                };
                let rs = pair_sum(&su, &sm[i]);
                da[i] = ch.inv_h * (ra - mi[i] * fr0 + ms[i] * fl0);
                du[i] = ch.inv_h * (ru - mi[i] * fr1 + ms[i] * fl1) + rs;
            }
            V::store::<NM>(dy, &ch.off, &da, &du);
        }
        Ok(())
    }
}

/// A block of the operator compiled for the processor: four lanes of AVX2 where it has them
/// (`pulp::x86::V3::try_new`), else two lanes of the baseline instructions. Both give the
/// same bits (`solver::lanes`).
pub(crate) enum Block {
    Base(BlockOf<F2>),
    #[cfg(target_arch = "x86_64")]
    Avx(BlockOf<F4>),
}

impl Block {
    /// The block of `vessels` (in that order), with the coefficients of element `el` at
    /// `off(el)` and the 0D states of outlet `k` at `states(k)`.
    pub fn new(
        disc: &Discretization,
        vessels: &[usize],
        off: &dyn Fn(usize) -> usize,
        states: &dyn Fn(usize) -> usize,
    ) -> Block {
        #[cfg(target_arch = "x86_64")]
        if let Some(v3) = pulp::x86::V3::try_new() {
            return Block::Avx(BlockOf::new(v3, disc, vessels, off, states));
        }
        Self::base(disc, vessels, off, states)
    }

    /// [`Block::new`] with the baseline instructions whatever the processor has.
    pub fn base(
        disc: &Discretization,
        vessels: &[usize],
        off: &dyn Fn(usize) -> usize,
        states: &dyn Fn(usize) -> usize,
    ) -> Block {
        Block::Base(BlockOf::new((), disc, vessels, off, states))
    }

    /// See [`BlockOf::eval`].
    pub fn eval(
        &self,
        disc: &Discretization,
        t: f64,
        inflows: &[Inflow],
        y: &[f64],
        dy: &mut [f64],
        ws: &mut Workspace,
    ) -> Result<(), SolverError> {
        match self {
            Block::Base(b) => eval_base(b, disc, t, inflows, y, dy, ws),
            #[cfg(target_arch = "x86_64")]
            Block::Avx(b) => b.token.vectorize(Eval {
                b,
                disc,
                t,
                inflows,
                y,
                dy,
                ws,
            }),
        }
    }
}

/// [`BlockOf::eval`] with the baseline instructions.
#[inline(never)]
fn eval_base(
    b: &BlockOf<F2>,
    disc: &Discretization,
    t: f64,
    inflows: &[Inflow],
    y: &[f64],
    dy: &mut [f64],
    ws: &mut Workspace,
) -> Result<(), SolverError> {
    b.eval(disc, t, inflows, y, dy, ws)
}

/// [`BlockOf::eval`] of an AVX2 block, for `V3::vectorize` (which compiles it for AVX2).
#[cfg(target_arch = "x86_64")]
struct Eval<'a> {
    b: &'a BlockOf<F4>,
    disc: &'a Discretization,
    t: f64,
    inflows: &'a [Inflow],
    y: &'a [f64],
    dy: &'a mut [f64],
    ws: &'a mut Workspace,
}

#[cfg(target_arch = "x86_64")]
impl pulp::NullaryFnOnce for Eval<'_> {
    type Output = Result<(), SolverError>;

    #[inline(always)]
    fn call(self) -> Self::Output {
        self.b
            .eval(self.disc, self.t, self.inflows, self.y, self.dy, self.ws)
    }
}

/// A flat table of paired weights as pairs.
#[inline(always)]
fn pairs_of<V>(t: &[V]) -> &[[V; 2]] {
    t.as_chunks::<2>().0
}

/// `sum_k f_k w_k` as (sum over the even points) + (sum over the odd points), the second sum
/// taking the last point with zero weight when `NQ` is odd (see `solver::operators`).
#[inline(always)]
fn pair_sum<V: Lane, const NQ: usize, const NP: usize>(f: &[V; NQ], w: &[[V; 2]; NP]) -> V {
    let mut even = f[0] * w[0][0];
    let mut odd = f[1.min(NQ - 1)] * w[0][1];
    for j in 1..NP {
        even = even + f[2 * j] * w[j][0];
        odd = odd + f[(2 * j + 1).min(NQ - 1)] * w[j][1];
    }
    even + odd
}

/// The error for a (modes, points) pair the operator is not compiled for.
#[cold]
fn unsupported(nm: usize, nq: usize) -> SolverError {
    SolverError::Setup(format!(
        "order {} with {} quadrature points is not supported",
        nm - 1,
        nq
    ))
}

/// The inlet of the root vessel `v` of copy `c`: the upwind state from the trace at x = 0 and
/// the inflow at `t`, its flux and flow.
fn inlet(
    disc: &Discretization,
    (v, c): (usize, usize),
    t: f64,
    inflow: &Inflow,
    ws: &mut Workspace,
) -> Result<(), SolverError> {
    let e0 = disc.first_el[v];
    let q = inflow.flow(t);
    let wall = &disc.wall_l[e0];
    let (a, u) = boundary::inlet(wall, ws.tr[e0].al, ws.tr[e0].ul, q).map_err(|r| {
        disc.newton_failure(
            format!(
                "inlet of vessel {} ({}), Q = {q:.3e} m^3/s",
                disc.vessel_ids[v], disc.vessel_names[v]
            ),
            t,
            r,
        )
    })?;
    ws.inlet_q[c] = a * u;
    ws.fl[e0] = flux(wall, disc.inv_rho, a, u);
    Ok(())
}

/// Outlet `k` (its 0D states at `s` of `y`): the upwind state from the trace at x = L and the
/// states, its flux and flow, and the states' right-hand side in `dy`.
fn outlet(
    disc: &Discretization,
    k: usize,
    s: usize,
    t: f64,
    y: &[f64],
    dy: &mut [f64],
    ws: &mut Workspace,
) -> Result<(), SolverError> {
    let o = &disc.outlets[k];
    let el = o.element;
    let wall = &disc.wall_r[el];
    let (a, u) = o
        .kind
        .boundary(wall, (ws.tr[el].ar, ws.tr[el].ur), y, s)
        .map_err(|r| {
            let v = o.vessel;
            disc.newton_failure(
                format!(
                    "{} outlet of vessel {} ({})",
                    o.kind.name(),
                    disc.vessel_ids[v],
                    disc.vessel_names[v]
                ),
                t,
                r,
            )
        })?;
    let q = a * u;
    o.kind.rhs(q, y, dy, s);
    ws.outlet_q[k] = q;
    ws.fr[el] = flux(wall, disc.inv_rho, a, u);
    Ok(())
}

// The entries of the operator that evaluate it vessel by vessel or in fixed blocks (here, not
// in `dg`, so that `dg` does not depend on the blocks built on it).
impl Discretization {
    /// Evaluates the vessel-local part of the right-hand side of vessel `v` at time `t`:
    /// volume terms, interior interfaces, and the inlet and outlet conditions when `v` has
    /// them. Junction ends get a zero flux here; their contribution is lifted on by the
    /// stepper (`solver::stepper`), so that a junction can be integrated at its own rate.
    /// Writes the vessel's coefficients of `dy` (and the rates of its outlet's 0D states).
    /// (The stepper evaluates all the vessels that step together as one block,
    /// `solver::block`; this is the same evaluation for a block of one vessel.)
    pub fn vessel_rhs(
        &self,
        v: usize,
        t: f64,
        inflow: &Inflow,
        y: &[f64],
        dy: &mut [f64],
        ws: &mut Workspace,
    ) -> Result<(), SolverError> {
        self.vessel_rhs_of(v, t, std::slice::from_ref(inflow), y, dy, ws)
    }

    /// [`Discretization::vessel_rhs`] with the inflow of copy `c` at `inflows[c]` (a batch of
    /// copies, `solver::batch`).
    pub(crate) fn vessel_rhs_of(
        &self,
        v: usize,
        t: f64,
        inflows: &[Inflow],
        y: &[f64],
        dy: &mut [f64],
        ws: &mut Workspace,
    ) -> Result<(), SolverError> {
        Block::in_network_layout(self, &[v]).eval(self, t, inflows, y, dy, ws)
    }
}

/// The vessel-local right-hand side of every vessel ([`Discretization::vessel_rhs`]) in the
/// network's layout, evaluated in blocks of `per_block` consecutive vessels of network order
/// (`solver::block`): 1 is one vessel at a time, the number of vessels one block for the
/// whole network. Every grouping gives the same bits; this is the entry of the operator's
/// benchmarks (`cargo bench --bench solver`) and of the test that checks that claim (the
/// stepper builds its own blocks, one per group of vessels stepping together).
pub struct BlockedRhs {
    blocks: Vec<Block>,
}

impl Block {
    /// A block of `vessels` on the state in the network's own layout (element offsets and
    /// outlet states as `Discretization` numbers them), not the stepper's.
    fn in_network_layout(disc: &Discretization, vessels: &[usize]) -> Block {
        Block::new(disc, vessels, &|el| disc.offset(el), &|k| {
            disc.outlets[k].states.start
        })
    }
}

impl BlockedRhs {
    pub fn new(disc: &Discretization, per_block: std::num::NonZeroUsize) -> Self {
        let vessels: Vec<usize> = (0..disc.n_vessels()).collect();
        let blocks = vessels
            .chunks(per_block.get())
            .map(|vs| Block::in_network_layout(disc, vs))
            .collect();
        BlockedRhs { blocks }
    }

    /// Writes every vessel's coefficients of `dy` (and the outlets' 0D rates) at time `t` [s]
    /// for the state `y`; an error is that of the first block whose checks fail.
    pub fn eval(
        &self,
        disc: &Discretization,
        t: f64,
        inflow: &Inflow,
        y: &[f64],
        dy: &mut [f64],
        ws: &mut Workspace,
    ) -> Result<(), SolverError> {
        for b in &self.blocks {
            b.eval(disc, t, std::slice::from_ref(inflow), y, dy, ws)?;
        }
        Ok(())
    }
}
