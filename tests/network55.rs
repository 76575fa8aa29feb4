//! The nominal 55-artery runs (presets `network55`, the default, and `network55-paper-beta`):
//! converged and physiological.
//!
//! References: Brault, Dumas & Lucor (2017) §3.2 and SPEC §7 — mean pulse pressure grows from
//! the aortic root to the periphery (brachial and ankle arteries); the left and right arms
//! differ (4 vs 3 bifurcations from the heart); the issue asks for a physiological mean
//! pressure of about 90-100 mmHg at Qmean = 100 ml/s (the preset's resistances are scaled to a
//! nominal 95 mmHg; the nonlinear run settles slightly below it).

use pulsescope::analysis::qoi::network_quantities;
use pulsescope::preset;
use pulsescope::solver::simulate;
use pulsescope::units::pa_to_mmhg;

fn pp_of(q: &[pulsescope::analysis::qoi::ArteryQuantities], id: u32) -> f64 {
    pa_to_mmhg(q.iter().find(|a| a.id == id).expect("artery").midpoint.pp)
}

/// The paper-beta network (the paper's beta formula) gives an adult aortic-root pulse pressure:
/// 35-55 mmHg (the adult range the physiology issue, #9, asks for), with the brachial PP above
/// it (pulse pressure amplification, Brault et al. 2017 §4.1).
#[test]
fn paper_beta_network_has_an_adult_pulse_pressure() {
    let sc = preset::load_builtin("network55-paper-beta").expect("preset");
    let sim = simulate(&sc.network, &sc.inflow, &sc.solver).expect("nominal run");
    let q = network_quantities(&sim, &sc.network);
    let root = pp_of(&q, 1);
    assert!((35.0..=55.0).contains(&root), "root PP {root:.2} mmHg");
    for id in [7, 21] {
        let b = pp_of(&q, id);
        assert!(b > root, "brachial PP({id}) {b:.2} vs root {root:.2} mmHg");
    }
    check_nominal_run("network55-paper-beta", 1.1);
}

#[test]
fn nominal_run_is_periodic_and_physiological() {
    check_nominal_run("network55", 1.2);
}

/// `amplification`: the least ratio of the brachial and ankle PP to the root's (network55:
/// 1.2; the stiffer network55-paper-beta, whose root PP is already adult, 1.1 — measured
/// 1.13 at the anterior tibial arteries and 1.41-1.51 at the brachial segments).
fn check_nominal_run(name: &str, amplification: f64) {
    let sc = preset::load_builtin(name).expect("preset");
    let sim = simulate(&sc.network, &sc.inflow, &sc.solver).expect("nominal run");
    assert!(sim.converged, "periodic error {}", sim.periodic_error);
    assert!(sim.periodic_error < sc.solver.periodic_tolerance);
    let q = network_quantities(&sim, &sc.network);
    assert_eq!(q.len(), 55);
    // Mean pressure at the aortic root: 88-100 mmHg.
    let p_root = pa_to_mmhg(q[0].midpoint.p_mean);
    assert!(
        (88.0..=100.0).contains(&p_root),
        "root mean pressure {p_root} mmHg"
    );
    // PP rises from the root (1) to the brachial segments (7 right, 21 left subclavian II,
    // which carry the axillary and brachial arteries in this network) and to the ankle
    // (48, 49 left and 54, 55 right tibial arteries), by at least `amplification`.
    let root = pp_of(&q, 1);
    for id in [7, 21, 48, 49, 54, 55] {
        let pp = pp_of(&q, id);
        assert!(
            pp > amplification * root,
            "{name}: PP({id}) = {pp:.2} vs root {root:.2} mmHg"
        );
    }
    // Along the aorta PP grows monotonically from the arch (2) to the abdominal aorta (41).
    let aorta = [1, 2, 14, 18, 27, 28, 35, 37, 39, 41];
    let pps: Vec<f64> = aorta.iter().map(|&id| pp_of(&q, id)).collect();
    assert!(
        pps.windows(2).all(|w| w[1] > w[0] - 0.5),
        "aortic PP {pps:?}"
    );
    assert!(pps[9] > 1.5 * pps[0]);
    // Left/right arm asymmetry: the left brachial PP differs from the right by more than 5 %.
    let (r, l) = (pp_of(&q, 7), pp_of(&q, 21));
    assert!(
        (l - r).abs() > 0.05 * r,
        "brachial PP right {r:.2} vs left {l:.2}"
    );
    // The legs are symmetric (same tables on both sides up to 1 mm lengths): within 1 %.
    for (a, b) in [(46, 52), (48, 54), (49, 55)] {
        let (x, y) = (pp_of(&q, a), pp_of(&q, b));
        assert!((x - y).abs() < 0.01 * x, "PP({a}) {x} vs PP({b}) {y}");
    }
    // AF of the reference artery is 1 by definition.
    assert_eq!(q[4].af_pp, Some(1.0));
    // Volume balance of the last cycle to round-off.
    let imbalance = sim.volume_end - sim.volume_start - sim.volume_in + sim.volume_out;
    assert!(
        imbalance.abs() < 1e-10 * sim.volume_in,
        "imbalance {imbalance:e} m^3"
    );
    // The inflow volume is Qmean * T (Stevens normalisation): 100 ml/s * 0.86 s.
    assert!(
        (sim.volume_in / 86e-6 - 1.0).abs() < 1e-3,
        "inflow volume {}",
        sim.volume_in
    );
}

/// Reference: Brault et al. (2017), Appendix: the windkessel-informed start reaches the
/// periodic state in fewer cycles than the plain start A = A0 (paper: about 3 versus 10-20
/// cycles; here, at 1e-3 of PP and without the slow-mode acceleration, measured 21 versus 30).
#[test]
fn windkessel_start_needs_fewer_cycles_than_plain_start() {
    let mut cycles = Vec::new();
    for init in [
        pulsescope::solver::InitialState::Windkessel,
        pulsescope::solver::InitialState::Plain,
    ] {
        let mut sc = preset::load_builtin("network55").expect("preset");
        sc.solver.init = init;
        sc.solver.accelerate = false;
        sc.solver.max_cycles = 40;
        let sim = simulate(&sc.network, &sc.inflow, &sc.solver).expect("run");
        assert!(sim.converged, "{init:?}: {}", sim.periodic_error);
        cycles.push(sim.cycles);
    }
    eprintln!("cycles windkessel / plain: {cycles:?}");
    assert!(cycles[0] + 5 <= cycles[1], "{cycles:?}");
}

/// The order reduction for short vessels (`adapt_order`, default) keeps the answers of the
/// uniform-order discretisation: every artery's PP and mean pressure within 0.5 %, RM within
/// 0.02 (measured: PP within 0.1 %), for a fine step three times larger.
#[test]
fn order_reduction_keeps_the_uniform_order_answers() {
    let mut runs = Vec::new();
    for adapt in [true, false] {
        let mut sc = preset::load_builtin("network55").expect("preset");
        sc.solver.adapt_order = adapt;
        let sim = simulate(&sc.network, &sc.inflow, &sc.solver).expect("run");
        runs.push((sim.steps_last_cycle, network_quantities(&sim, &sc.network)));
    }
    let (steps_a, qa) = &runs[0];
    let (steps_u, qu) = &runs[1];
    assert!(
        3 * steps_a < steps_u + steps_u / 2,
        "steps {steps_a} vs {steps_u}"
    );
    for (a, u) in qa.iter().zip(qu) {
        let (ma, mu) = (&a.midpoint, &u.midpoint);
        assert!(
            (ma.pp / mu.pp - 1.0).abs() < 5e-3,
            "{}: PP {} vs {}",
            a.id,
            ma.pp,
            mu.pp
        );
        assert!((ma.p_mean / mu.p_mean - 1.0).abs() < 5e-3, "{}", a.id);
        assert!(
            (ma.rm - mu.rm).abs() < 0.02,
            "{}: RM {} vs {}",
            a.id,
            ma.rm,
            mu.rm
        );
    }
}
