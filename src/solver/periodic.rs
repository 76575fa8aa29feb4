//! The first-cycle periodicity test of a warm-started run (on by default; off with
//! `[solver] first_cycle_test = false`: [`SolverConfig::first_cycle_test`]).
//!
//! The cycle-to-cycle test (`simulate`) stops a run when its midpoint pressure waveforms of
//! cycles k and k - 1 agree within the tolerance, relative to each vessel's pulse pressure, so
//! a warm run takes at least two cycles even when its start was already periodic. This test
//! accepts the first cycle when the state at its end repeats the state at its start:
//!
//! ```text
//! max_v max_{el in v, xi_k} max(|p(A_T) - p(A_0)|, rho c(A_0) |u_T - u_0|) / PP_v < tol
//! ```
//! over the quadrature points of every element, with `PP_v` the first cycle's midpoint pulse
//! pressure of vessel v (the same floor as the cycle-to-cycle test) and `tol` the periodic
//! tolerance. Why it is the same criterion: the run is deterministic and its forcing
//! T-periodic, so cycle 2 would be cycle 1 again from the start `y(T)` instead of `y(0)`; the
//! waveform change the cycle-to-cycle test would measure after cycle 2 is the response to the
//! start difference `y(T) - y(0)`. That difference, in pressure (`dp`) and in the pressure
//! of a velocity change (`rho c du`, the water-hammer pressure), bounds both characteristic
//! waves `dp +- rho c du` it launches, and a warm run's start perturbations decay by 0.1-0.3
//! a cycle (`study::runner`'s docs), so the response stays below the start difference. The
//! test is the cycle-to-cycle test's measure at phase 0 applied to the whole state rather than
//! to the midpoints' whole waveforms; it can accept a run a cycle earlier, never a less
//! periodic one by more than the one-cycle gain of a start perturbation. The outlets' 0D
//! states are not compared directly: at the cycle start (end-diastole) the vessels' pressures
//! sit on the capacitors' pressures, so a change of those shows in the vessels.

use super::dg::Discretization;
use super::simulate::{Outcome, Waveform};
use super::tube_law::Wall;
use super::SolverConfig;
use crate::network::Network;

/// After the first cycle of a run (`cur`: its midpoint pressure waveforms), when the run was
/// warm-started and `cfg.first_cycle_test` is set: the change from the start state `y0` to
/// the end state `y1` (module docs) is the run's periodic error, in its history, and the run
/// has converged if it is below the tolerance. Otherwise nothing.
pub(super) fn first_cycle(
    (cfg, warm): (&SolverConfig, bool),
    (disc, net): (&Discretization, &Network),
    (y0, y1): (&[f64], &[f64]),
    cur: &[Waveform],
    out: &mut Outcome,
) {
    if !(warm && cfg.first_cycle_test) {
        return;
    }
    let err = state_change(disc, net, (y0, y1), cur);
    out.periodic_error = err;
    out.history.push(err);
    out.converged = err < cfg.periodic_tolerance;
}

/// The largest change from `y0` to `y1` relative to each vessel's pulse pressure (module
/// docs).
fn state_change(
    disc: &Discretization,
    net: &Network,
    (y0, y1): (&[f64], &[f64]),
    cur: &[Waveform],
) -> f64 {
    let rho = net.blood.rho;
    let mut err: f64 = 0.0;
    for (el, &v) in disc.vessel_of.iter().enumerate() {
        let (mx, mn) =
            (cur[v].iter()).fold((f64::MIN, f64::MAX), |(a, b), &p| (a.max(p), b.min(p)));
        let pp = (mx - mn).max(1e-9 * mx.abs()).max(1e-12);
        let op = &disc.ops[disc.op_v[v]];
        let (nm, o) = (op.nm, disc.offset(el));
        let at = |y: &[f64], k: usize, u: usize| -> f64 {
            (0..nm).map(|i| y[o + u + i] * op.bq[k * nm + i]).sum()
        };
        for (k, &xi) in op.xi.iter().enumerate() {
            let x = disc.x_left[el] + 0.5 * (1.0 + xi) * disc.h[el];
            let wall = Wall::at(&net.vessels[v], x, rho);
            let (a0, a1) = (at(y0, k, 0), at(y1, k, 0));
            let du = (at(y1, k, nm) - at(y0, k, nm)).abs();
            let dp = (wall.pressure(a1) - wall.pressure(a0)).abs();
            let e = dp.max(rho * wall.wave_speed(a0) * du) / pp;
            if e.is_nan() {
                return f64::INFINITY;
            }
            err = err.max(e);
        }
    }
    err
}
