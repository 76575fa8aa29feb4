//! The analysis module on solver output: quantities of interest, amplification factor and
//! wave separation, against linear theory and the tube law.

mod common;

use common::*;
use pulsescope::analysis::{network_quantities, point_quantities, AF_REFERENCE_ID};
use pulsescope::network::Outlet;
use pulsescope::solver::{simulate, InitialState, Probe};

const C0: f64 = 5.0;
const A0: f64 = 3.0e-4;
const SIGMA: f64 = 0.01;
const T0: f64 = 0.06;

/// Reference: the definitions (SPEC §5) and the tube law. On the two-generation RCR tree:
/// PP = P_sys - P_dia; A_sys, A_dia are the tube-law areas at P_sys, P_dia (the tube law is
/// monotone, 1e-12 relative); AF of the artery with id 5 is exactly 1 and AF_i = PP_i / PP_5;
/// the cycle-mean flows at the periodic state split like the resistive mean-flow problem
/// (outlet flows of `sim.mean_flow`, 2 % since the run stops at 1e-3 periodicity and the
/// mean of a pulsatile flow through a compliant vessel shifts with its mean volume change);
/// the quantities serialise.
#[test]
fn network_quantities_follow_their_definitions() {
    let net = two_generation_tree(4.0e-3, 2.4e8, 4.0e-9);
    let q_mean = 5.0e-5;
    let mut cfg = config(2, 10.0, 30);
    cfg.periodic_tolerance = 1e-4;
    let sim = simulate(&net, &pulsatile_inflow(q_mean, 0.8), &cfg).expect("tree run");
    let qs = network_quantities(&sim, &net);
    assert_eq!(qs.len(), net.vessels.len());
    let i5 = net
        .index_of(AF_REFERENCE_ID)
        .expect("tree has an artery of id 5");
    let pp5 = qs[i5].midpoint.pp;
    for (k, aq) in qs.iter().enumerate() {
        let m = &aq.midpoint;
        assert_eq!(aq.id, net.vessels[k].id);
        assert_eq!(aq.group, "all");
        assert!((m.pp - (m.p_sys - m.p_dia)).abs() <= 1e-12 * m.p_sys);
        assert!(m.p_dia <= m.p_mean && m.p_mean <= m.p_sys);
        let wall = sim.midpoints[k].wall;
        assert!((m.a_sys / wall.area(m.p_sys) - 1.0).abs() < 1e-12);
        assert!((m.a_dia / wall.area(m.p_dia) - 1.0).abs() < 1e-12);
        assert!((m.ad - (m.a_sys - m.a_dia) / m.a_dia).abs() < 1e-15);
        assert!(m.rm.is_finite() && m.rm >= 0.0);
        let af = aq.af_pp.expect("reference present");
        assert!((af - m.pp / pp5).abs() < 1e-12);
        eprintln!(
            "id {}: mean {:.0} Pa, PP {:.0} Pa, AD {:.4}, RM {:.3}, AF {:.3}, Q {:.3} ml/s",
            aq.id,
            m.p_mean,
            m.pp,
            m.ad,
            m.rm,
            af,
            m.q_mean * 1e6
        );
    }
    assert_eq!(qs[i5].af_pp, Some(1.0));
    assert!((qs[0].midpoint.q_mean / q_mean - 1.0).abs() < 2e-2);
    for (k, (v, _)) in net.outlets.iter().enumerate() {
        let expect = sim.mean_flow.outlet_flow[k];
        assert!(
            (qs[*v].midpoint.q_mean / expect - 1.0).abs() < 2e-2,
            "outlet {k}"
        );
    }
    let json = serde_json::to_string(&qs).expect("serialises");
    assert!(json.contains("\"af_pp\""));
}

/// Reference: AF_PP is defined relative to the artery of id 5; without one it is None.
#[test]
fn amplification_is_none_without_the_reference_artery() {
    let parent = Seg {
        length_m: 0.2,
        a0: A0,
        c0: C0,
    };
    let d = Seg {
        length_m: 0.15,
        a0: 1.6e-4,
        c0: 6.0,
    };
    let net = bifurcation(4.0e-3, parent, d, d, |s| rcr(s.c0, s.a0, 2.0e8, 2e-9));
    assert!(net.index_of(AF_REFERENCE_ID).is_none());
    let sim = simulate(&net, &pulsatile_inflow(5.0e-5, 0.8), &config(2, 10.0, 2)).expect("run");
    assert!(network_quantities(&sim, &net)
        .iter()
        .all(|q| q.af_pp.is_none()));
}

/// Reference: linear wave theory (Parker & Jones 1990). A small pulse travelling into a
/// uniform inviscid vessel with a non-reflecting outlet is a pure forward wave: RM < 1 %
/// (nonlinear and numerical backward waves are ~1e-3). Then, in a vessel ending at a
/// bifurcation, the separated backward wave at a probe before the junction is the reflected
/// pulse, so RM = |R| = |Y0 - Y1 - Y2| / (Y0 + Y1 + Y2) within 3 % (the pulse test of
/// `solver_physics` measures R to 0.1 %; the separation adds the c(A) and trapezoid errors).
#[test]
fn wave_separation_of_simulated_pulses() {
    let mut cfg = config(3, 20.0, 1);
    cfg.init = InitialState::Plain;
    cfg.cfl = 0.5;
    let inflow = gaussian_pulse(1e-3 * A0 * C0, T0, SIGMA, 0.5);

    let single = bifurcation(
        0.0,
        Seg {
            length_m: 1.0,
            a0: A0,
            c0: C0,
        },
        Seg {
            length_m: 1.0,
            a0: A0 / 2.0,
            c0: C0,
        },
        Seg {
            length_m: 1.0,
            a0: A0 / 2.0,
            c0: C0,
        },
        |_| Outlet::Reflection { rt: 0.0 },
    );
    // Matched bifurcation (Y1 + Y2 = Y0): no reflection at all, a pure forward wave.
    cfg.probes = vec![Probe {
        vessel: 0,
        fraction: 0.5,
    }];
    let sim = simulate(&single, &inflow, &cfg).expect("matched run");
    let q = point_quantities(&sim.t, &sim.probes[0], RHO);
    eprintln!(
        "matched: P_f {:.4} Pa, P_b {:.2e} Pa, RM {:.2e}, PP {:.4}",
        q.p_forward, q.p_backward, q.rm, q.pp
    );
    assert!(q.rm < 1e-2);
    assert!((q.p_forward / q.pp - 1.0).abs() < 1e-2);

    let parent = Seg {
        length_m: 1.0,
        a0: A0,
        c0: C0,
    };
    let d1 = Seg {
        length_m: 1.0,
        a0: 0.8e-4,
        c0: 6.0,
    };
    let d2 = Seg {
        length_m: 1.0,
        a0: 0.5e-4,
        c0: 7.0,
    };
    let (y0, y1, y2) = (parent.admittance(), d1.admittance(), d2.admittance());
    let r = (y0 - y1 - y2) / (y0 + y1 + y2);
    let net = bifurcation(0.0, parent, d1, d2, |_| Outlet::Reflection { rt: 0.0 });
    let sim = simulate(&net, &inflow, &cfg).expect("bifurcation run");
    let q = point_quantities(&sim.t, &sim.probes[0], RHO);
    eprintln!("bifurcation: RM {:.4} vs |R| {:.4}", q.rm, r.abs());
    assert!((q.rm / r.abs() - 1.0).abs() < 3e-2);
}
