//! n-way junctions: conservation of mass and continuity of total pressure.
//!
//! Each vessel i meets the junction with orientation `s_i = +1` if it *ends* there (its forward
//! invariant `W1 = u + 4c` arrives from the interior) or `s_i = -1` if it *starts* there (its
//! backward invariant `W2 = u - 4c` arrives). The unknowns are the fourth roots
//! `b_i = A_i^{1/4}` of the upwind areas: with `c = k A^{1/4}` (see [`super::tube_law`]) every
//! quantity is then a polynomial in `b_i`, so an iteration needs no square root:
//!
//! ```text
//! A_i = b_i^4,  c_i = k_i b_i,  u_i = W_i - 4 s_i k_i b_i,  p_i / rho = p0_i + (beta_i / rho) b_i^2
//! R_0 = sum_i s_i A_i u_i                                  = 0   (mass)
//! R_i = (p_i + rho u_i^2 / 2) - (p_1 + rho u_1^2 / 2)      = 0   (total pressure, i = 2..n)
//! ```
//! (`p0_i = (p_ext - beta_i sqrt(A0_i)) / rho`). With `D_i = 4 k_i (c_i - s_i u_i)`
//! (`> 0` in subcritical flow) the derivatives are `d(P_i/rho)/db_i = D_i` and
//! `dR_0/db_i = -(b_i^3 / k_i) D_i`. The Jacobian is an arrow matrix (first row full, then
//! diagonal plus the first column), and the Newton step has a closed form: every end moves
//! to the total pressure `P_1/rho + e`,
//!
//! ```text
//! e    = (R_0 + sum_{i>=2} q_i R_i) / sum_i q_i,   q_i = b_i^3 / k_i
//! db_i = (e - R_i) / D_i                           (R_1 = 0)
//! ```
//! so a step costs n + 1 divisions. Reference: Formaggia, Lamponi & Quarteroni, J. Eng.
//! Math. 47:251 (2003) (total pressure continuity); Sherwin et al., J. Eng. Math. 47:217
//! (2003), §3.4.

use super::lanes::Lane;
use super::tube_law::Wall;
use super::Side;

/// Largest number of vessels one junction may join.
pub const MAX_JUNCTION_VESSELS: usize = 16;

/// Newton iterations before a junction solve is declared failed.
const NEWTON_MAX: usize = 50;

/// The tube law of one vessel end at a junction in the form the Newton iteration uses;
/// computed once per discretisation (see [`EndLaw::new`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EndLaw {
    /// +1: the vessel ends at the junction; -1: it starts there.
    pub sign: f64,
    /// `c = k A^{1/4}` [m^{1/2}/s] (the wall's k, bit for bit).
    pub k: f64,
    /// `1 / k`.
    pub inv_k: f64,
    /// `4 s k`: `u = W - 4 s k b`.
    pub s4k: f64,
    /// `beta / rho`: `p / rho = p0 + bp sqrt(A)`.
    pub bp: f64,
    /// `(p_ext - beta sqrt(A0)) / rho` [m^2/s^2].
    pub p0: f64,
    /// `beta sqrt(A0) / rho`, the round-off scale of `p / rho` (used for the first end).
    pub p_scale: f64,
}

impl EndLaw {
    pub fn new(wall: &Wall, side: Side, rho: f64) -> Self {
        let sign = side.sign();
        EndLaw {
            sign,
            k: wall.k,
            inv_k: 1.0 / wall.k,
            s4k: 4.0 * sign * wall.k,
            bp: wall.beta / rho,
            p0: (wall.p_ext - wall.beta * wall.sqrt_a0) / rho,
            p_scale: wall.beta * wall.sqrt_a0 / rho,
        }
    }
}

/// One vessel end at a junction (for [`solve`]).
#[cfg(test)]
#[derive(Clone, Copy, Debug)]
pub struct End {
    pub wall: Wall,
    pub side: Side,
    /// Interior trace.
    pub a: f64,
    pub u: f64,
}

/// Why [`fluxes`] found no upwind state.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Failure {
    /// Some trace is not physical (area not positive and finite, velocity not finite) or
    /// not subcritical (`|u| >= c`); the caller finds which one and reports it.
    Trace,
    /// Newton did not converge.
    Newton,
}

/// Solves the junction for the interior traces of `ends`; `a_out` holds the initial areas
/// (a non-positive entry starts from that end's trace) and receives the upwind areas,
/// `u_out` the upwind velocities. Returns the final mass residual relative to the largest
/// flow scale, or `None` if Newton fails. The traces must be physical and subcritical.
/// (The solver calls [`fluxes`] with precomputed tube laws; this is the reference entry of
/// the unit tests.)
#[cfg(test)]
pub fn solve(ends: &[End], rho: f64, a_out: &mut [f64], u_out: &mut [f64]) -> Option<f64> {
    let n = ends.len();
    assert!((2..=MAX_JUNCTION_VESSELS).contains(&n), "2..=16 ends");
    let mut laws = [EndLaw::new(&ends[0].wall, Side::End, rho); MAX_JUNCTION_VESSELS];
    let mut w = [0.0; MAX_JUNCTION_VESSELS];
    let mut b = [0.0; MAX_JUNCTION_VESSELS];
    for (i, e) in ends.iter().enumerate() {
        laws[i] = EndLaw::new(&e.wall, e.side, rho);
        w[i] = e.u + 4.0 * e.side.sign() * e.wall.wave_speed(e.a);
        let a0 = if a_out[i] > 0.0 { a_out[i] } else { e.a };
        b[i] = a0.sqrt().sqrt();
    }
    let res = newton::<MAX_JUNCTION_VESSELS, false>(&laws[..n], &w[..n], &mut b[..n], u_out);
    for i in 0..n {
        let b2 = b[i] * b[i];
        a_out[i] = b2 * b2;
    }
    res
}

/// The upwind fluxes `(A u, u^2/2 + p/rho)` of a junction from the interior traces
/// `states` (`(A, u)` per end, in the order of `laws`). `guess` holds the initial areas
/// (a non-positive entry starts from that end's trace) and receives the upwind areas.
///
/// The traces are checked first (one branch for all of them; see [`Failure::Trace`]).
pub fn fluxes(
    laws: &[EndLaw],
    states: &[(f64, f64)],
    guess: &mut [f64],
    out: &mut [(f64, f64)],
) -> Result<(), Failure> {
    // Specialised for the common junction sizes (bifurcations, trifurcations, ...) so that
    // the loops over the ends unroll and the scratch arrays are no longer than needed.
    match laws.len() {
        2 => fluxes_n::<2, true>(laws, states, guess, out),
        3 => fluxes_n::<3, true>(laws, states, guess, out),
        4 => fluxes_n::<4, true>(laws, states, guess, out),
        _ => fluxes_n::<MAX_JUNCTION_VESSELS, false>(laws, states, guess, out),
    }
}

/// [`fluxes`] for `N` ends (`EXACT`) or at most `N`.
#[inline(always)]
fn fluxes_n<const N: usize, const EXACT: bool>(
    laws: &[EndLaw],
    states: &[(f64, f64)],
    guess: &mut [f64],
    out: &mut [(f64, f64)],
) -> Result<(), Failure> {
    let n = if EXACT { N } else { laws.len() };
    debug_assert!((2..=N).contains(&n));
    let (laws, states) = (&laws[..n], &states[..n]);
    let (guess, out) = (&mut guess[..n], &mut out[..n]);
    let mut w = [0.0; N];
    let mut b = [0.0; N];
    let mut u = [0.0; N];
    // Area positive and finite (so is then c = k A^{1/4}), velocity below the wave speed
    // (so finite); NaN fails every comparison. The wave speed is the wall's
    // `k sqrt(sqrt(A))`, bit for bit.
    let mut ok = true;
    for i in 0..n {
        let (a, ut) = states[i];
        let bt = a.sqrt().sqrt();
        let c = laws[i].k * bt;
        ok &= (a > 0.0) & (c < f64::INFINITY) & (ut.abs() < c);
        w[i] = ut + 4.0 * laws[i].sign * c;
        let g = guess[i];
        b[i] = if g > 0.0 { g.sqrt().sqrt() } else { bt };
    }
    if !ok {
        return Err(Failure::Trace);
    }
    newton::<N, EXACT>(laws, &w[..n], &mut b[..n], &mut u[..n]).ok_or(Failure::Newton)?;
    for i in 0..n {
        let l = &laws[i];
        let b2 = b[i] * b[i];
        let a = b2 * b2;
        guess[i] = a;
        out[i] = (a * u[i], 0.5 * u[i] * u[i] + l.p0 + l.bp * b2);
    }
    Ok(())
}

/// Newton on `b_i = A_i^{1/4}` from the initial `b`, for the arriving invariants `w`;
/// `b` receives the solution and `u_out` the upwind velocities. Returns the last mass
/// residual relative to `sum A c`, or `None` if Newton fails.
///
/// One residual evaluation per iteration (no square root, n + 1 divisions for the step).
/// It stops when the residuals are at round-off (checked first, so a start at the solution
/// costs one evaluation) or after a full step smaller than 1e-7 relative in the areas
/// (`|db| < 2.5e-8 b`): with quadratic convergence the remaining error is then ~1e-14
/// relative, so no further evaluation is needed.
///
/// From the previous solution (the caller's usual guess) this takes two evaluations; a
/// linear-in-time extrapolation of the last two solutions was tried and did not reduce that
/// (the junction states wobble by ~1e-5 relative from step to step under local time
/// stepping, so the first step is still ~1e-5 and a second evaluation is needed for
/// round-off), while its bookkeeping cost more than it saved.
#[inline(always)]
fn newton<const N: usize, const EXACT: bool>(
    laws: &[EndLaw],
    w: &[f64],
    b: &mut [f64],
    u_out: &mut [f64],
) -> Option<f64> {
    let n = if EXACT { N } else { laws.len() };
    let (laws, w, b, u_out) = (&laws[..n], &w[..n], &mut b[..n], &mut u_out[..n]);
    let mut d = [0.0; N]; // D_i = d(P_i/rho)/db_i
    let mut q = [0.0; N]; // q_i = b_i^3 / k_i
    let mut ptot = [0.0; N]; // P_i / rho
    let mut step = [0.0; N];
    // Residual check: mass relative to sum A c (the round-off scale of u = W -+ 4c times A),
    // pressures relative to beta sqrt(A0) of the first end.
    let ptol = 1e-11 * laws[0].p_scale;
    for _iter in 0..NEWTON_MAX {
        let mut r0 = 0.0;
        let mut qscale = 0.0;
        let mut qsum = 0.0;
        for i in 0..n {
            let l = &laws[i];
            let bi = b[i];
            let b2 = bi * bi;
            let a = b2 * b2;
            let c = l.k * bi;
            let u = w[i] - l.s4k * bi;
            u_out[i] = u;
            r0 += l.sign * a * u;
            qscale += a * c;
            ptot[i] = l.p0 + l.bp * b2 + 0.5 * u * u;
            d[i] = 4.0 * l.k * (c - l.sign * u);
            q[i] = b2 * bi * l.inv_k;
            qsum += q[i];
        }
        let mut converged = r0.abs() <= 1e-12 * qscale;
        for i in 1..n {
            converged &= (ptot[i] - ptot[0]).abs() <= ptol;
        }
        if converged {
            return Some(r0.abs() / qscale);
        }
        let mut num = r0;
        for i in 1..n {
            num += q[i] * (ptot[i] - ptot[0]);
        }
        let e = num / qsum;
        // Also catches a zero D_i (critical flow): the sum is then not finite.
        let mut check = e;
        step[0] = e / d[0];
        check += step[0];
        for i in 1..n {
            step[i] = (e - (ptot[i] - ptot[0])) / d[i];
            check += step[i];
        }
        if !check.is_finite() {
            return None;
        }
        // Damping: keep every b (so every area) positive.
        let mut lambda: f64 = 1.0;
        for i in 0..n {
            if b[i] + lambda * step[i] <= 0.0 {
                lambda = lambda.min(0.5 * b[i] / step[i].abs());
            }
        }
        let mut small = lambda == 1.0;
        for i in 0..n {
            b[i] += lambda * step[i];
            small &= (lambda * step[i]).abs() < 2.5e-8 * b[i];
        }
        // Quadratic convergence: after a full step this small the remaining error is below
        // round-off, so finish without another residual evaluation.
        if small {
            for i in 0..n {
                u_out[i] = w[i] - laws[i].s4k * b[i];
            }
            return Some(r0.abs() / qscale);
        }
    }
    None
}

/// Most ends of a junction solved in lanes ([`fluxes_lanes`]); larger ones are solved one at a
/// time ([`fluxes`]).
pub(crate) const LANE_ENDS: usize = 4;

/// The tube laws of junction ends kept in *slots* for [`fluxes_lanes`]: the [`EndLaw`] of each
/// slot's end, with `4 s` and `4 k` precomputed (exact), and each junction's pressure
/// tolerance `1e-11 p_scale` of its first end, by the slot of that end.
#[derive(Clone, Debug, Default)]
pub(crate) struct SlotLaws {
    pub sign: Vec<f64>,
    pub sign4: Vec<f64>,
    pub k: Vec<f64>,
    pub k4: Vec<f64>,
    pub inv_k: Vec<f64>,
    pub s4k: Vec<f64>,
    pub bp: Vec<f64>,
    pub p0: Vec<f64>,
    pub ptol: Vec<f64>,
}

impl SlotLaws {
    /// Appends the slot of an end with law `e`, `first` if it is its junction's first end.
    pub fn push(&mut self, e: &EndLaw, ptol: f64) {
        self.sign.push(e.sign);
        self.sign4.push(4.0 * e.sign);
        self.k.push(e.k);
        self.k4.push(4.0 * e.k);
        self.inv_k.push(e.inv_k);
        self.s4k.push(e.s4k);
        self.bp.push(e.bp);
        self.p0.push(e.p0);
        self.ptol.push(ptol);
    }
}

/// The values of junction ends by slot: traces `(a, u)`, initial areas `guess` (a
/// non-positive entry starts from that end's trace; receives the upwind areas) and the upwind
/// fluxes `(fa, fu)`.
pub(crate) struct SlotStates<'a> {
    pub a: &'a [f64],
    pub u: &'a [f64],
    pub guess: &'a mut [f64],
    pub fa: &'a mut [f64],
    pub fu: &'a mut [f64],
}

/// [`fluxes`] for `V::N` junctions of `N` ends at once, one junction per lane, end `i` of the
/// `l`-th junction in slot `p + i V::N + l` of `laws` and `x`. Every lane takes exactly the
/// steps [`fluxes`] takes for its junction (a lane that has converged keeps the values of its
/// last step while the others go on), so its results are the same bits. A failure of any
/// lane is reported without saying which (the caller solves them one by one to find it).
#[inline(always)]
pub(crate) fn fluxes_lanes<V: Lane, const N: usize>(
    t: V::Token,
    laws: &SlotLaws,
    p: usize,
    x: &mut SlotStates<'_>,
) -> Result<(), Failure> {
    let (zero, inf) = (V::splat(t, 0.0), V::splat(t, f64::INFINITY));
    let mut ok = zero.eq_mask(zero);
    let mut w = [zero; N];
    let mut b = [zero; N];
    for i in 0..N {
        let q = p + i * V::N;
        let (ai, ui) = (V::load(t, &x.a[q..]), V::load(t, &x.u[q..]));
        let bt = ai.sqrt().sqrt();
        let c = V::load(t, &laws.k[q..]) * bt;
        ok = ok
            .and(ai.gt_mask(zero))
            .and(c.lt_mask(inf))
            .and(ui.abs().lt_mask(c));
        w[i] = ui + V::load(t, &laws.sign4[q..]) * c;
        let g = V::load(t, &x.guess[q..]);
        b[i] = g.gt_mask(zero).select(g.sqrt().sqrt(), bt);
    }
    if ok.bits() != V::ALL {
        return Err(Failure::Trace);
    }
    let (bf, uf) = newton_lanes::<V, N>(t, laws, p, &w, b)?;
    let half = V::splat(t, 0.5);
    for i in 0..N {
        let q = p + i * V::N;
        let b2 = bf[i] * bf[i];
        let ai = b2 * b2;
        let fu = half * uf[i] * uf[i] + V::load(t, &laws.p0[q..]) + V::load(t, &laws.bp[q..]) * b2;
        let r = q..q + V::N;
        x.guess[r.clone()].copy_from_slice(&ai.lanes()[..V::N]);
        x.fa[r.clone()].copy_from_slice(&(ai * uf[i]).lanes()[..V::N]);
        x.fu[r].copy_from_slice(&fu.lanes()[..V::N]);
    }
    Ok(())
}

/// The `N` ends of the lane junctions from slot `p` on: lane `l` of entry `i` is
/// `v[p + i V::N + l]`. (A function, not a closure, so that it is inlined into the AVX2
/// context.)
#[inline(always)]
fn slot_lanes<V: Lane, const N: usize>(t: V::Token, v: &[f64], p: usize) -> [V; N] {
    let mut x = [V::splat(t, 0.0); N];
    for (i, x) in x.iter_mut().enumerate() {
        *x = V::load(t, &v[p + i * V::N..]);
    }
    x
}

/// The damping factor of a Newton step of [`newton_lanes`]: the largest of 1 and, for every
/// end whose `b + step` would not be positive, half the way to zero, that keeps every b (so
/// every area) positive.
#[inline(always)]
fn damping<V: Lane, const N: usize>(one: V, zero: V, half: V, b: &[V; N], step: &[V; N]) -> V {
    let mut lambda = one;
    for i in 0..N {
        let hit = (b[i] + lambda * step[i]).le_mask(zero);
        let x = (half * b[i]).div(step[i].abs());
        lambda = hit.and(x.lt_mask(lambda)).select(x, lambda);
    }
    lambda
}

/// [`newton`] in lanes (see [`fluxes_lanes`]): the solutions `b` and upwind velocities.
#[inline(always)]
fn newton_lanes<V: Lane, const N: usize>(
    t: V::Token,
    laws: &SlotLaws,
    p: usize,
    w: &[V; N],
    mut b: [V; N],
) -> Result<([V; N], [V; N]), Failure> {
    let (zero, one, half) = (V::splat(t, 0.0), V::splat(t, 1.0), V::splat(t, 0.5));
    let (inf, eps, tol) = (
        V::splat(t, f64::INFINITY),
        V::splat(t, 1e-12),
        V::splat(t, 2.5e-8),
    );
    let (sign, k, k4, inv_k) = (
        slot_lanes::<V, N>(t, &laws.sign, p),
        slot_lanes::<V, N>(t, &laws.k, p),
        slot_lanes::<V, N>(t, &laws.k4, p),
        slot_lanes::<V, N>(t, &laws.inv_k, p),
    );
    let (s4k, bp, p0) = (
        slot_lanes::<V, N>(t, &laws.s4k, p),
        slot_lanes::<V, N>(t, &laws.bp, p),
        slot_lanes::<V, N>(t, &laws.p0, p),
    );
    let ptol = V::load(t, &laws.ptol[p..]);
    // Lanes still iterating, and every lane's result once it has stopped.
    let mut active = zero.eq_mask(zero);
    let (mut bf, mut uf) = ([zero; N], [zero; N]);
    let (mut u, mut d, mut q) = ([zero; N], [zero; N], [zero; N]);
    let (mut ptot, mut step) = ([zero; N], [zero; N]);
    for _iter in 0..NEWTON_MAX {
        let (mut r0, mut qscale, mut qsum) = (zero, zero, zero);
        for i in 0..N {
            let bi = b[i];
            let b2 = bi * bi;
            let a = b2 * b2;
            let c = k[i] * bi;
            u[i] = w[i] - s4k[i] * bi;
            r0 = r0 + sign[i] * a * u[i];
            qscale = qscale + a * c;
            ptot[i] = p0[i] + bp[i] * b2 + half * u[i] * u[i];
            d[i] = k4[i] * (c - sign[i] * u[i]);
            q[i] = b2 * bi * inv_k[i];
            qsum = qsum + q[i];
        }
        let mut converged = r0.abs().le_mask(eps * qscale);
        for i in 1..N {
            converged = converged.and((ptot[i] - ptot[0]).abs().le_mask(ptol));
        }
        let done = converged.and(active);
        if done.bits() != 0 {
            for i in 0..N {
                uf[i] = done.select(u[i], uf[i]);
                bf[i] = done.select(b[i], bf[i]);
            }
            active = converged.andnot(active);
            if active.bits() == 0 {
                return Ok((bf, uf));
            }
        }
        let mut num = r0;
        for i in 1..N {
            num = num + q[i] * (ptot[i] - ptot[0]);
        }
        let e = num.div(qsum);
        // Also catches a zero D_i (critical flow): the sum is then not finite.
        let mut check = e;
        step[0] = e.div(d[0]);
        check = check + step[0];
        for i in 1..N {
            step[i] = (e - (ptot[i] - ptot[0])).div(d[i]);
            check = check + step[i];
        }
        if check.abs().lt_mask(inf).andnot(active).bits() != 0 {
            return Err(Failure::Newton);
        }
        let lambda = damping(one, zero, half, &b, &step);
        let mut small = lambda.eq_mask(one);
        for i in 0..N {
            let s = lambda * step[i];
            b[i] = b[i] + s;
            small = small.and(s.abs().lt_mask(tol * b[i]));
        }
        let done = small.and(active);
        if done.bits() != 0 {
            for i in 0..N {
                uf[i] = done.select(w[i] - s4k[i] * b[i], uf[i]);
                bf[i] = done.select(b[i], bf[i]);
            }
            active = small.andnot(active);
            if active.bits() == 0 {
                return Ok((bf, uf));
            }
        }
    }
    Err(Failure::Newton)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::riemann;

    const RHO: f64 = 1050.0;

    fn ends3() -> [End; 3] {
        let parent = Wall::new(4.0e5, 5e-4, 0.0, RHO);
        let d1 = Wall::new(9.0e5, 2.6e-4, 0.0, RHO);
        let d2 = Wall::new(2.0e6, 1.1e-4, 0.0, RHO);
        [
            End {
                wall: parent,
                side: Side::End,
                a: 5.6e-4,
                u: 0.4,
            },
            End {
                wall: d1,
                side: Side::Start,
                a: 2.7e-4,
                u: 0.2,
            },
            End {
                wall: d2,
                side: Side::Start,
                a: 1.15e-4,
                u: 0.1,
            },
        ]
    }

    /// Reference: the defining equations (mass conservation, total pressure continuity,
    /// invariants kept) on an asymmetric bifurcation with a forward wave arriving.
    #[test]
    fn bifurcation_conserves_mass_and_total_pressure() {
        let ends = ends3();
        let mut a = [0.0; 3];
        let mut u = [0.0; 3];
        // Zero initial areas: start from the traces.
        solve(&ends, RHO, &mut a, &mut u).expect("converges");
        let mass = a[0] * u[0] - a[1] * u[1] - a[2] * u[2];
        assert!(mass.abs() < 1e-12 * a[0] * u[0]);
        let pt = |w: &Wall, a: f64, u: f64| w.pressure(a) + 0.5 * RHO * u * u;
        let (p, d1, d2) = (&ends[0].wall, &ends[1].wall, &ends[2].wall);
        assert!((pt(p, a[0], u[0]) - pt(d1, a[1], u[1])).abs() < 1e-6);
        assert!((pt(p, a[0], u[0]) - pt(d2, a[2], u[2])).abs() < 1e-6);
        for (i, e) in ends.iter().enumerate() {
            let w_in = e.u + 4.0 * e.side.sign() * e.wall.wave_speed(e.a);
            let w_out = u[i] + 4.0 * e.side.sign() * e.wall.wave_speed(a[i]);
            assert!((w_in - w_out).abs() < 1e-12);
        }
    }

    /// Reference: the solution does not depend on the start (traces or a guess 5 % off),
    /// to round-off, and [`fluxes`] returns the physical flux of [`solve`]'s state.
    #[test]
    fn solution_is_independent_of_the_start_and_fluxes_match() {
        let ends = ends3();
        let (mut a_tr, mut u_tr) = ([0.0; 3], [0.0; 3]);
        solve(&ends, RHO, &mut a_tr, &mut u_tr).expect("converges");
        let mut guess = [a_tr[0] * 1.05, a_tr[1] * 0.95, a_tr[2] * 1.05];
        let laws: Vec<EndLaw> = ends
            .iter()
            .map(|e| EndLaw::new(&e.wall, e.side, RHO))
            .collect();
        let states: Vec<(f64, f64)> = ends.iter().map(|e| (e.a, e.u)).collect();
        let mut f = [(0.0, 0.0); 3];
        fluxes(&laws, &states, &mut guess, &mut f).expect("converges");
        for i in 0..3 {
            assert!((guess[i] - a_tr[i]).abs() < 1e-13 * a_tr[i], "end {i}");
            let (fa, fu) = riemann::flux(&ends[i].wall, 1.0 / RHO, a_tr[i], u_tr[i]);
            assert!(
                (f[i].0 - fa).abs() < 1e-12 * fa.abs(),
                "end {i}: {} {fa}",
                f[i].0
            );
            assert!(
                (f[i].1 - fu).abs() < 1e-12 * fu.abs(),
                "end {i}: {} {fu}",
                f[i].1
            );
        }
    }

    /// Reference: a junction of two equal walls (one vessel ending, one starting) is an
    /// interior interface, whose upwind state is the characteristic one of
    /// [`riemann::upwind`] (equal areas and velocities satisfy both junction conditions).
    #[test]
    fn two_equal_walls_give_the_interface_upwind_state() {
        let wall = Wall::new(1.0e6, 5e-4, 0.0, RHO);
        let (al, ul, ar, ur) = (6.1e-4, 0.2, 5.7e-4, -0.1);
        let ends = [
            End {
                wall,
                side: Side::End,
                a: al,
                u: ul,
            },
            End {
                wall,
                side: Side::Start,
                a: ar,
                u: ur,
            },
        ];
        let (mut a, mut u) = ([0.0; 2], [0.0; 2]);
        solve(&ends, RHO, &mut a, &mut u).expect("converges");
        let (a_ref, u_ref) = riemann::upwind(&wall, al, ul, ar, ur);
        for i in 0..2 {
            assert!((a[i] - a_ref).abs() < 1e-13 * a_ref, "{} {a_ref}", a[i]);
            assert!((u[i] - u_ref).abs() < 1e-12, "{} {u_ref}", u[i]);
        }
    }

    /// A junction's laws, traces and initial areas.
    type Case = (Vec<EndLaw>, Vec<(f64, f64)>, Vec<f64>);

    /// Four bifurcations of [`ends3`]'s walls with different traces and starts (from the
    /// traces, from a guess 5 % off, from the solution, and one with a strong wave), so
    /// that the lanes stop after different numbers of Newton steps.
    fn four_junctions() -> Vec<Case> {
        let ends = ends3();
        let laws: Vec<EndLaw> = ends
            .iter()
            .map(|e| EndLaw::new(&e.wall, e.side, RHO))
            .collect();
        let states: Vec<(f64, f64)> = ends.iter().map(|e| (e.a, e.u)).collect();
        let (mut a_sol, mut f) = (vec![0.0; 3], [(0.0, 0.0); 3]);
        fluxes(&laws, &states, &mut a_sol, &mut f).expect("converges");
        let strong: Vec<(f64, f64)> = states.iter().map(|&(a, u)| (a * 1.3, 3.0 * u)).collect();
        vec![
            (laws.clone(), states.clone(), vec![0.0; 3]),
            (
                laws.clone(),
                states.clone(),
                a_sol.iter().map(|a| a * 1.05).collect(),
            ),
            (laws.clone(), states, a_sol),
            (laws, strong, vec![0.0; 3]),
        ]
    }

    /// Lays the junctions `js` out in slots as [`fluxes_lanes`] wants them (end `i` of
    /// lane `l` in slot `i lanes + l`), solves them in lanes of `V` and compares every
    /// output with [`fluxes`] one junction at a time. Reference: the scalar solve, bit for
    /// bit (the lanes' claim).
    fn lanes_match_scalar<V: Lane>(t: V::Token) {
        let js = four_junctions();
        let js = &js[..V::N];
        let n = 3;
        let mut laws = SlotLaws::default();
        let slots = n * V::N;
        let (mut a, mut u, mut guess) = (vec![0.0; slots], vec![0.0; slots], vec![0.0; slots]);
        for i in 0..n {
            for (l, (jl, st, g)) in js.iter().enumerate() {
                laws.push(&jl[i], 1e-11 * jl[0].p_scale);
                let p = i * V::N + l;
                (a[p], u[p], guess[p]) = (st[i].0, st[i].1, g[i]);
            }
        }
        let (mut fa, mut fu) = (vec![0.0; slots], vec![0.0; slots]);
        let mut x = SlotStates {
            a: &a,
            u: &u,
            guess: &mut guess,
            fa: &mut fa,
            fu: &mut fu,
        };
        fluxes_lanes::<V, 3>(t, &laws, 0, &mut x).expect("converges");
        for (l, (jl, st, g)) in js.iter().enumerate() {
            let (mut g, mut f) = (g.clone(), [(0.0, 0.0); 3]);
            fluxes(jl, st, &mut g, &mut f).expect("converges");
            for i in 0..n {
                let p = i * V::N + l;
                assert_eq!(
                    x.guess[p].to_bits(),
                    g[i].to_bits(),
                    "area, lane {l} end {i}"
                );
                assert_eq!(x.fa[p].to_bits(), f[i].0.to_bits(), "A u, lane {l} end {i}");
                assert_eq!(
                    x.fu[p].to_bits(),
                    f[i].1.to_bits(),
                    "P/rho, lane {l} end {i}"
                );
            }
        }
    }

    #[test]
    fn lane_solves_are_the_scalar_solves_bit_for_bit() {
        lanes_match_scalar::<super::super::lanes::F2>(());
        #[cfg(target_arch = "x86_64")]
        if let Some(v3) = pulp::x86::V3::try_new() {
            lanes_match_scalar::<super::super::lanes::F4>(v3);
        }
    }

    /// Reference: the trace conditions of the solver (area positive and finite, |u| < c).
    #[test]
    fn bad_traces_are_reported() {
        let ends = ends3();
        let laws: Vec<EndLaw> = ends
            .iter()
            .map(|e| EndLaw::new(&e.wall, e.side, RHO))
            .collect();
        let c1 = ends[1].wall.wave_speed(ends[1].a);
        for bad in [
            (-1e-4, 0.1),
            (f64::NAN, 0.1),
            (2.7e-4, f64::INFINITY),
            (2.7e-4, c1),
        ] {
            let mut states: Vec<(f64, f64)> = ends.iter().map(|e| (e.a, e.u)).collect();
            states[1] = bad;
            let (mut guess, mut f) = ([0.0; 3], [(0.0, 0.0); 3]);
            assert_eq!(
                fluxes(&laws, &states, &mut guess, &mut f),
                Err(Failure::Trace),
                "{bad:?}"
            );
        }
    }
}
