//! The blocked DG operator (`solver::block`): evaluating the vessels together, several
//! elements to a lane vector, gives the same bits as evaluating them one by one.
//!
//! Reference: `Discretization::vessel_rhs` of each vessel on its own (the operator of
//! `solver::dg`), at a state of the running network (the end of its first cycle), compared bit
//! for bit: the block module claims no operation is fused or reordered, so any difference
//! fails.

use pulsescope::preset;
use pulsescope::solver::dg::Discretization;
use pulsescope::solver::simulate;
use pulsescope::solver::BlockedRhs;
use std::num::NonZeroUsize;

fn check(name: &str) {
    let mut sc = preset::load_builtin(name).expect("built-in preset");
    sc.solver.max_cycles = 1;
    let sim = simulate(&sc.network, &sc.inflow, &sc.solver).expect("run");
    let y = &sim.end_state.y;
    let disc = Discretization::new(&sc.network, &sc.solver).expect("mesh");
    let t = 0.1;
    let mut ws = disc.workspace();
    let mut reference = vec![0.0; disc.n_state];
    for v in 0..disc.n_vessels() {
        disc.vessel_rhs(v, t, &sc.inflow, y, &mut reference, &mut ws)
            .expect("rhs");
    }
    let nv = disc.n_vessels();
    for per_block in [1, 3, 7, nv] {
        let blocked = BlockedRhs::new(&disc, NonZeroUsize::new(per_block).expect("> 0"));
        let mut dy = vec![f64::NAN; disc.n_state];
        blocked
            .eval(&disc, t, &sc.inflow, y, &mut dy, &mut ws)
            .expect("rhs");
        for (i, (a, b)) in dy.iter().zip(&reference).enumerate() {
            assert_eq!(
                a.to_bits(),
                b.to_bits(),
                "{name}, {per_block} vessels a block: entry {i}: {a} vs {b}"
            );
        }
    }
}

#[test]
fn blocks_equal_vessel_by_vessel_on_network55() {
    check("network55");
}

#[test]
fn blocks_equal_vessel_by_vessel_on_adan56() {
    check("adan56");
}
