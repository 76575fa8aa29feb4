//! Solver benchmarks (targets from the solver issue, one core: at most 50 ms per 55-artery
//! cardiac cycle at p = 3 and 13 elements/m; at most 0.5 s per ADAN56 cycle).
//!
//! Run: `cargo bench --bench solver`.
//!
//! Each benchmark integrates exactly one cardiac cycle from the windkessel-informed start
//! (`max_cycles = 1`, no acceleration), so it measures the step loop: mesh set-up and the
//! mean-flow solve are included but take well under 1 % of the time.

use divan::{black_box, Bencher};
use pulsescope::preset;
use pulsescope::solver::dg::Discretization;
use pulsescope::solver::simulate;
use pulsescope::solver::{simulate_batch, BatchRun, BlockedRhs};
use std::num::NonZeroUsize;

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

/// One right-hand side of every vessel of `name` at the state after its first cycle, with
/// `per_block` vessels a block (`solver::BlockedRhs`; 64, more than either network has:
/// the whole network in one block).
fn operator(bencher: Bencher, name: &str, per_block: usize) {
    let mut sc = preset::load_builtin(name).expect("built-in preset");
    sc.solver.max_cycles = 1;
    let sim = simulate(&sc.network, &sc.inflow, &sc.solver).expect("run");
    let disc = Discretization::new(&sc.network, &sc.solver).expect("mesh");
    let per_block = NonZeroUsize::new(per_block.min(disc.n_vessels())).expect("> 0");
    let blocked = BlockedRhs::new(&disc, per_block);
    let (y, mut dy, mut ws) = (sim.end_state.y, vec![0.0; disc.n_state], disc.workspace());
    bencher.bench_local(|| {
        blocked
            .eval(&disc, 0.1, &sc.inflow, black_box(&y), &mut dy, &mut ws)
            .expect("rhs");
        black_box(dy[0])
    });
}

/// The blocked DG operator of network55: vessel by vessel (1) against the whole network as
/// one block (64), elements four (AVX2) or two to a lane vector.
#[divan::bench(args = [1, 64], sample_count = 50)]
fn network55_operator_vessels_per_block(bencher: Bencher, per_block: usize) {
    operator(bencher, "network55", per_block);
}

/// The same on ADAN56.
#[divan::bench(args = [1, 64], sample_count = 50)]
fn adan56_operator_vessels_per_block(bencher: Bencher, per_block: usize) {
    operator(bencher, "adan56", per_block);
}

/// `k` samples of the 55-artery network at one period (a study's points of equal T): mean
/// inflow 90..110 ml/s and every beta scaled by 0.9..1.1, evenly over the samples.
fn samples(k: usize) -> Vec<preset::Scenario> {
    (0..k)
        .map(|i| {
            let s = if k > 1 {
                i as f64 / (k - 1) as f64
            } else {
                0.5
            };
            let mut sc = preset::load_builtin("network55").expect("built-in preset");
            let edit = preset::StevensEdit {
                q_mean_m3_s: Some((90.0 + 20.0 * s) * 1e-6),
                ..preset::StevensEdit::default()
            };
            sc.set_stevens(edit).expect("Stevens inflow");
            let all: Vec<usize> = (0..sc.network.vessels.len()).collect();
            sc.network
                .scale_beta(&all, 0.9 + 0.2 * s)
                .expect("beta factor");
            sc
        })
        .collect()
}

/// Samples per second of `k` samples of network55 (`samples`) run to their periodic states
/// in lockstep (`solver::simulate_batch`, `study --batch k`): compare with
/// `network55_samples_one_at_a_time` (batch = samples run together).
#[divan::bench(args = [2, 4, 8], sample_count = 3)]
fn network55_samples_batched(bencher: Bencher, batch: usize) {
    let scs = samples(batch);
    let runs: Vec<BatchRun> = scs
        .iter()
        .map(|sc| BatchRun {
            net: &sc.network,
            inflow: &sc.inflow,
            start: None,
        })
        .collect();
    bencher
        .counter(divan::counter::ItemsCount::new(batch))
        .bench_local(|| {
            let sims = simulate_batch(&runs, &scs[0].solver, &|| false).expect("batch");
            black_box(sims.len())
        });
}

/// The same samples run one after the other (`simulate`).
#[divan::bench(args = [2, 4, 8], sample_count = 3)]
fn network55_samples_one_at_a_time(bencher: Bencher, batch: usize) {
    let scs = samples(batch);
    bencher
        .counter(divan::counter::ItemsCount::new(batch))
        .bench_local(|| {
            for sc in &scs {
                let sim = simulate(&sc.network, &sc.inflow, &sc.solver).expect("run");
                black_box(sim.cycles);
            }
        });
}
