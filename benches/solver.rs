//! Solver benchmarks (targets from the solver issue, one core: at most 50 ms per 55-artery
//! cardiac cycle at p = 3 and 13 elements/m; at most 0.5 s per ADAN56 cycle).
//!
//! Run: `cargo bench --bench solver`.
//!
//! Each benchmark integrates exactly one cardiac cycle from the windkessel-informed start
//! (`max_cycles = 1`, no acceleration), so it measures the step loop: mesh set-up and the
//! mean-flow solve are included but take well under 1 % of the time.

use divan::black_box;
use pulsescope::preset;
use pulsescope::solver::simulate;

fn main() {
    divan::main();
}

fn one_cycle(name: &str) -> usize {
    let mut sc = preset::load_builtin(name).expect("built-in preset");
    sc.solver.max_cycles = 1;
    sc.solver.accelerate = false;
    let sim = simulate(&sc.network, &sc.inflow, &sc.solver).expect("run");
    black_box(sim.steps_total)
}

/// The 55-artery network (Sherwin et al. 2003), p = 3, 13 elements/m, local time stepping.
#[divan::bench(sample_count = 20)]
fn network55_one_cycle() -> usize {
    one_cycle("network55")
}

/// The same with one global time step (no local time stepping), for comparison.
#[divan::bench(sample_count = 10)]
fn network55_one_cycle_global_step() -> usize {
    let mut sc = preset::load_builtin("network55").expect("built-in preset");
    sc.solver.max_cycles = 1;
    sc.solver.accelerate = false;
    sc.solver.lts_levels = 0;
    let sim = simulate(&sc.network, &sc.inflow, &sc.solver).expect("run");
    black_box(sim.steps_total)
}

/// ADAN56 (Blanco et al.; openBF's parameter table), p = 3, 13 elements/m.
#[divan::bench(sample_count = 10)]
fn adan56_one_cycle() -> usize {
    one_cycle("adan56")
}

/// A whole 55-artery run to its periodic state (the unit of work of a study).
#[divan::bench(sample_count = 10)]
fn network55_to_periodic_state() -> usize {
    let sc = preset::load_builtin("network55").expect("built-in preset");
    let sim = simulate(&sc.network, &sc.inflow, &sc.solver).expect("run");
    black_box(sim.cycles)
}

/// The physiological network (beta from the paper's formula): faster waves, smaller steps.
#[divan::bench(sample_count = 20)]
fn network55_paper_beta_one_cycle() -> usize {
    one_cycle("network55-paper-beta")
}

/// A whole run of the physiological network to its periodic state.
#[divan::bench(sample_count = 10)]
fn network55_paper_beta_to_periodic_state() -> usize {
    let sc = preset::load_builtin("network55-paper-beta").expect("built-in preset");
    let sim = simulate(&sc.network, &sc.inflow, &sc.solver).expect("run");
    black_box(sim.cycles)
}
