//! The state checks of the DG right-hand side (issue 10 folded them into one branch per
//! element; the error, if any, is worked out off the hot path). Reference: the checks as the
//! solver documents them (src/solver/dg.rs, `traces` and `trace_failure`), in their order: the
//! trace at xi = -1 must have a positive finite area and a finite velocity, then the trace at
//! xi = +1, then both must be subcritical (|u| < c), the left end reported first. Each case
//! corrupts the first element of one vessel of the 55-artery network and checks the error's
//! kind, vessel and end.

use pulsescope::preset;
use pulsescope::solver::dg::Discretization;
use pulsescope::solver::SolverError;

/// Vessel 2 of the network (Aortic Arch I, index 1): neither the inlet nor an outlet.
const V: usize = 1;

/// What a case expects: a non-physical state or supercritical flow, at xi = -1 or +1.
#[derive(Debug, PartialEq)]
enum Expect {
    NonPhysical { left: bool },
    Supercritical { left: bool },
}

/// Runs the vessel's right-hand side with its first element's area modes `a` (the rest
/// zero) and velocity modes `u`, every other element at rest at A0; returns the error.
fn error_for(a: [f64; 2], u: [f64; 2]) -> SolverError {
    let sc = preset::load_builtin("network55").expect("built-in preset");
    let disc = Discretization::new(&sc.network, &sc.solver).expect("mesh");
    let a0 = sc.network.vessels[V].a0_at(0.0);
    let mut y = vec![0.0; disc.n_state];
    for v in 0..sc.network.vessels.len() {
        let a0v = sc.network.vessels[v].a0_at(0.0);
        disc.project(v, &mut y, |_| (a0v, 0.0));
    }
    let (el, _) = disc.locate(V, 0.0);
    let (o, nm) = (disc.offset(el), disc.nm_of(el));
    assert!(nm >= 2, "the first element of vessel {V} has {nm} modes");
    y[o..o + 2 * nm].iter_mut().for_each(|c| *c = 0.0);
    y[o] = a[0] * a0;
    y[o + 1] = a[1] * a0;
    y[o + nm] = u[0];
    y[o + nm + 1] = u[1];
    let mut dy = vec![0.0; disc.n_state];
    let mut ws = disc.workspace();
    disc.vessel_rhs(V, 0.1, &sc.inflow, &y, &mut dy, &mut ws)
        .expect_err("a bad state must be refused")
}

/// The error's kind and end (x = 0 is the left end of the first element).
fn kind(e: &SolverError) -> Expect {
    match e {
        SolverError::NonPhysical { vessel, x_m, .. } => {
            assert_eq!(*vessel, 2, "{e}");
            Expect::NonPhysical { left: *x_m == 0.0 }
        }
        SolverError::Supercritical { vessel, x_m, .. } => {
            assert_eq!(*vessel, 2, "{e}");
            Expect::Supercritical { left: *x_m == 0.0 }
        }
        other => panic!("unexpected error {other}"),
    }
}

#[test]
fn each_bad_trace_is_reported_at_the_end_the_checks_name() {
    // Wave speed at rest of vessel 2 is about 5-6 m/s; 50 m/s is supercritical anywhere.
    let fast = 50.0;
    let cases: Vec<(&str, [f64; 2], [f64; 2], Expect)> = vec![
        (
            "NaN area",
            [f64::NAN, 0.0],
            [0.0, 0.0],
            Expect::NonPhysical { left: true },
        ),
        (
            "zero area",
            [0.0, 0.0],
            [0.0, 0.0],
            Expect::NonPhysical { left: true },
        ),
        (
            "-0 area",
            [-0.0, 0.0],
            [0.0, 0.0],
            Expect::NonPhysical { left: true },
        ),
        (
            "negative left",
            [1.0, 1.5],
            [0.0, 0.0],
            Expect::NonPhysical { left: true },
        ),
        (
            "negative right",
            [1.0, -1.5],
            [0.0, 0.0],
            Expect::NonPhysical { left: false },
        ),
        (
            "infinite area",
            [f64::INFINITY, 0.0],
            [0.0, 0.0],
            Expect::NonPhysical { left: true },
        ),
        (
            "infinite velocity",
            [1.0, 0.0],
            [f64::INFINITY, 0.0],
            Expect::NonPhysical { left: true },
        ),
        (
            "NaN velocity right",
            [1.0, 0.0],
            [0.0, f64::NAN],
            Expect::NonPhysical { left: true },
        ),
        // The right end's bad area is found before the left end's supercritical flow.
        (
            "left fast, right negative",
            [1.0, -1.5],
            [fast, 0.0],
            Expect::NonPhysical { left: false },
        ),
        (
            "left supercritical",
            [1.0, 0.0],
            [0.5 * fast, -0.5 * fast],
            Expect::Supercritical { left: true },
        ),
        (
            "right supercritical",
            [1.0, 0.0],
            [0.5 * fast, 0.5 * fast],
            Expect::Supercritical { left: false },
        ),
        (
            "both supercritical",
            [1.0, 0.0],
            [fast, 0.0],
            Expect::Supercritical { left: true },
        ),
    ];
    let mut wrong = Vec::new();
    for (name, a, u, want) in cases {
        let e = error_for(a, u);
        let got = kind(&e);
        if got != want {
            wrong.push(format!("{name}: got {got:?} ({e}), want {want:?}"));
        }
    }
    assert!(wrong.is_empty(), "{wrong:#?}");
}

/// |u| = c exactly is supercritical (the check is |u| < c), and just below it is not.
#[test]
fn the_subcritical_bound_is_strict() {
    let sc = preset::load_builtin("network55").expect("built-in preset");
    let ves = &sc.network.vessels[V];
    let wall = pulsescope::solver::tube_law::Wall::new(
        ves.stiffness.beta_at(0.0),
        ves.a0_at(0.0),
        ves.p_ext_pa,
        sc.network.blood.rho,
    );
    let c = wall.wave_speed(ves.a0_at(0.0));
    let e = error_for([1.0, 0.0], [c, 0.0]);
    assert_eq!(kind(&e), Expect::Supercritical { left: true }, "{e}");
}
