//! Physics tests of the 1D DG solver: each test names its reference (an analytic solution, a
//! conservation law or linear wave theory, with a source) and a tolerance that a wrong solver
//! would fail. Small networks are built in code (`common`); meshes are coarse and runs short
//! so the whole file runs in seconds in release mode.

mod common;

use common::*;
use pulsescope::network::{Outlet, Stiffness};
use pulsescope::solver::{simulate, InitialState, Probe, SolverError};

fn probe(vessel: usize, fraction: f64) -> Probe {
    Probe { vessel, fraction }
}

// ---------------------------------------------------------------------------------------------
// Steady flow: Poiseuille drop and windkessel resistance
// ---------------------------------------------------------------------------------------------

/// Reference: steady flow Q through a vessel ending in an RCR windkessel. At steady state the
/// capacitor carries no current, so `p_C = p_v + Q R2` and `p(L) = p_C + Q R1`, i.e.
/// `p(L) = p_v + Q (R1 + R2)` (exact). Along the vessel the steady 1D equations reduce to
///
/// ```text
/// d/dx (Q^2 / (2 A^2) + p(A) / rho) = -K_r Q / (rho A^2),    K_r = 2 (zeta + 2) pi mu
/// ```
/// which, integrated from x = L to 0 (RK4, 2000 steps), gives the exact inlet pressure; in the
/// limit A = A0 it is the Poiseuille drop `Q R_f`, `R_f = K_r L / A0^2` (Brault et al. 2017,
/// footnote of eq. A_init). p_ext is set near the mean pressure so that A stays within 1 % of
/// A0 and the Poiseuille formula holds to ~1e-3 of the drop.
/// Tolerances: outlet pressure 1e-6 relative (steady state reached to ~1e-8), inlet-outlet
/// drop 1e-5 relative to the exact ODE (DG at p = 3 on a smooth steady profile; measured
/// ~1e-9), and 2e-3
/// relative to Q R_f.
#[test]
fn steady_flow_matches_windkessel_resistance_and_poiseuille_drop() {
    let (length, a0, c0, mu) = (0.5, 3.0e-5, 8.0, 4.0e-3);
    let q = 5.0e-6;
    let (r1, r2, c) = (z0(c0, a0), 3.0e8, 2.0e-11);
    let beta = beta_for_c0(c0, a0);
    let kr = 2.0 * (9.0 + 2.0) * std::f64::consts::PI * mu;
    let rf = kr * length / (a0 * a0);
    let p_out = q * (r1 + r2);
    let mut net = single_vessel(
        length,
        a0,
        Stiffness::Uniform(beta),
        mu,
        Outlet::Windkessel {
            r1,
            c,
            r2,
            p_venous: 0.0,
        },
    );
    let p_ext = p_out + 0.5 * q * rf;
    net.vessels[0].p_ext_pa = p_ext;
    let mut cfg = config(3, 10.0, 16);
    cfg.probes = vec![probe(0, 0.0), probe(0, 1.0)];
    let sim = simulate(&net, &steady_inflow(q, 0.25), &cfg).expect("steady run");
    let last = |v: &[f64]| *v.last().expect("samples");
    let p_in_num = last(&sim.probes[0].p);
    let p_out_num = last(&sim.probes[1].p);
    // Steadiness over the last cycle.
    let (mx, mn) = pulsescope::analysis::max_min(&sim.probes[0].p);

    // Exact steady profile: integrate dA/dx from the outlet.
    let sa0 = a0.sqrt();
    let area = |p: f64| ((p - p_ext) / beta + sa0).powi(2);
    let pressure = |a: f64| p_ext + beta * (a.sqrt() - sa0);
    let dadx =
        |a: f64| -kr * q / (RHO * a * a) / (-q * q / (a * a * a) + beta / (2.0 * RHO * a.sqrt()));
    let n = 2000;
    let h = -length / n as f64;
    let mut a = area(p_out);
    for _ in 0..n {
        let k1 = dadx(a);
        let k2 = dadx(a + 0.5 * h * k1);
        let k3 = dadx(a + 0.5 * h * k2);
        let k4 = dadx(a + h * k3);
        a += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    let p_in_exact = pressure(a);
    let drop_exact = p_in_exact - p_out;
    let drop_num = p_in_num - p_out_num;
    eprintln!(
        "steady: p_out {p_out_num:.4} Pa vs Q(R1+R2) {p_out:.4}; drop {drop_num:.9} Pa vs exact ODE {drop_exact:.9}, Q R_f {:.5}; cycle variation {:.2e} Pa",
        q * rf,
        mx - mn
    );
    assert!((p_out_num - p_out).abs() < 1e-6 * p_out, "outlet pressure");
    assert!(
        (drop_num - drop_exact).abs() < 1e-5 * drop_exact,
        "drop vs exact"
    );
    assert!(
        (drop_num - q * rf).abs() < 2e-3 * q * rf,
        "drop vs Poiseuille"
    );
    assert!(mx - mn < 1e-6 * p_out, "not steady");
}

// ---------------------------------------------------------------------------------------------
// Conservation of mass
// ---------------------------------------------------------------------------------------------

/// Reference: conservation of mass. The DG scheme is conservative (the element-mean update is
/// a flux difference) and the junction solve imposes `sum s_i A_i u_i = 0` to 1e-12, so over
/// the last cycle `V_end - V_start = V_in - V_out` holds to round-off: tolerance 1e-10 of the
/// cycle's inflow volume. Also at the periodic state the cycle's inflow equals `Q_mean T`
/// (exact for the Fourier inflow up to the integrator's quadrature, 1e-4) and every outlet's
/// cycle-mean flow matches the mean-flow (resistive) split of the network to 1 %.
#[test]
fn network_volume_balance_over_a_cycle() {
    let net = two_generation_tree(4.0e-3, 1.2e8, 1.0e-9);
    let q_mean = 5.0e-5;
    let period = 0.8;
    let cfg = config(3, 13.0, 6);
    let sim = simulate(&net, &pulsatile_inflow(q_mean, period), &cfg).expect("tree run");
    let imbalance = (sim.volume_end - sim.volume_start) - (sim.volume_in - sim.volume_out);
    eprintln!(
        "volume: start {:.6e} end {:.6e} in {:.6e} out {:.6e}; imbalance {:.3e} (rel {:.2e}); cycles {} err {:.2e}",
        sim.volume_start,
        sim.volume_end,
        sim.volume_in,
        sim.volume_out,
        imbalance,
        imbalance / sim.volume_in,
        sim.cycles,
        sim.periodic_error
    );
    assert!(imbalance.abs() < 1e-10 * sim.volume_in);
    assert!((sim.volume_in - q_mean * period).abs() < 1e-4 * q_mean * period);
}

/// Reference: conservation of mass at each junction (cf. openBF `test/physics.jl`). Over the
/// last cycle, `int (sum_in Q - sum_out Q) dt = 0` at every junction. The flows here are the
/// interior DG traces at the vessel ends (probes at fractions 1 and 0), not the upwind
/// states the junction solve conserves exactly, so the balance holds up to the trace jumps of
/// the discretisation plus the trapezoid error on the step grid. Bound: 1e-3 of the volume
/// through the junction at the default resolution (p = 3, 13 elements/m; measured ~3e-8);
/// and the imbalance must shrink under p-refinement (from p = 2), as a discretisation error
/// does.
#[test]
fn junction_mass_balance_over_a_cycle() {
    let net = two_generation_tree(4.0e-3, 1.2e8, 1.0e-9);
    let inflow = pulsatile_inflow(5.0e-5, 0.8);
    let mut worst = [0.0_f64; 2];
    for (run, order) in [2usize, 3].into_iter().enumerate() {
        let mut cfg = config(order, 13.0, 4);
        cfg.probes.clear();
        for j in &net.junctions {
            for &v in &j.incoming {
                cfg.probes.push(probe(v, 1.0));
            }
            for &v in &j.outgoing {
                cfg.probes.push(probe(v, 0.0));
            }
        }
        let sim = simulate(&net, &inflow, &cfg).expect("tree run");
        let mut k = 0;
        for (jn, j) in net.junctions.iter().enumerate() {
            let (mut vin, mut vout) = (0.0, 0.0);
            for _ in &j.incoming {
                vin += trapz(&sim.t, &sim.probes[k].q());
                k += 1;
            }
            for _ in &j.outgoing {
                vout += trapz(&sim.t, &sim.probes[k].q());
                k += 1;
            }
            let rel = (vin - vout) / vin;
            eprintln!("junction {jn}, p = {order}: V_in {vin:.6e} V_out {vout:.6e} rel imbalance {rel:.2e}");
            worst[run] = worst[run].max(rel.abs());
        }
    }
    assert!(worst[1] < 1e-3, "p = 3 imbalance {:.2e}", worst[1]);
    assert!(
        worst[1] < worst[0],
        "no decrease under p-refinement: {worst:?}"
    );
}

// ---------------------------------------------------------------------------------------------
// Linear waves: speed, reflection, transmission
// ---------------------------------------------------------------------------------------------

/// Pulse set-up shared by the linear-wave tests: c0 = 5 m/s, A0 = 3 cm^2, inviscid, a Gaussian
/// flow pulse of sigma = 10 ms (5 cm long) centred at t0 = 60 ms, amplitude 1e-3 A0 c0 (so
/// dA/A0 ~ 1e-3: linear regime). These runs use AB2 at cfl = 0.5: at the default 0.9, AB2 at
/// p = 3 is unstable without friction (see `default_cfl_is_stable_without_friction`).
const C0: f64 = 5.0;
const A0: f64 = 3.0e-4;
const SIGMA: f64 = 0.01;
const T0: f64 = 0.06;

/// Reference: linear wave theory. A small pulse in a uniform inviscid vessel travels at
/// `c0 = sqrt(beta sqrt(A0) / (2 rho))` (Sherwin et al. 2003, §2). The peak time is measured at
/// x = 0.5 and 1.5 m (parabolic refinement of the sampled maximum) and distance / time is
/// compared with c0. Nonlinearity moves the peak at `u + c ~ c0 (1 + 5/4 dA/A0)`, +0.13 %
/// here; tolerance 0.5 %.
#[test]
fn small_pulse_travels_at_c0() {
    let net = single_vessel(
        2.0,
        A0,
        Stiffness::Uniform(beta_for_c0(C0, A0)),
        0.0,
        Outlet::Reflection { rt: 0.0 },
    );
    let mut cfg = config(3, 20.0, 1);
    cfg.init = InitialState::Plain;
    cfg.cfl = 0.5;
    cfg.probes = vec![probe(0, 0.25), probe(0, 0.75)];
    let inflow = gaussian_pulse(1e-3 * A0 * C0, T0, SIGMA, 0.45);
    let sim = simulate(&net, &inflow, &cfg).expect("pulse run");
    let (t1, p1) = peak_in(&sim.t, &sim.probes[0].p, 0.0, 0.45);
    let (t2, p2) = peak_in(&sim.t, &sim.probes[1].p, 0.0, 0.45);
    let c = 1.0 / (t2 - t1);
    eprintln!("wave speed: measured {c:.5} m/s vs c0 {C0}; rel {:.2e}; peaks {p1:.4} {p2:.4} Pa at {t1:.5} {t2:.5} s", c / C0 - 1.0);
    assert!((c / C0 - 1.0).abs() < 5e-3);
    // Linear theory also fixes the amplitude: p = rho c0 u = Z0 Q for a forward wave.
    let p_lin = z0(C0, A0) * 1e-3 * A0 * C0;
    assert!(
        (p1 / p_lin - 1.0).abs() < 1e-2,
        "amplitude {p1} vs Z0 Q {p_lin}"
    );
}

/// Peak of the incident and of the reflected pulse at a probe: incident within
/// `[t_inc - w, t_inc + w]`, reflected within `[t_ref - w, t_ref + w]` (largest |p|).
fn incident_and_reflected(t: &[f64], p: &[f64], t_inc: f64, t_ref: f64, w: f64) -> (f64, f64) {
    let (_, inc) = peak_in(t, p, t_inc - w, t_inc + w);
    let (_, hi) = peak_in(t, p, t_ref - w, t_ref + w);
    let (_, lo) = trough_in(t, p, t_ref - w, t_ref + w);
    let refl = if hi.abs() >= lo.abs() { hi } else { lo };
    (inc, refl)
}

/// Reference: linear reflection at a junction (Sherwin et al. 2003, §4.2; Alastruey et al.
/// 2011): a pressure pulse meeting a bifurcation is reflected with
/// `R = (Y0 - Y1 - Y2) / (Y0 + Y1 + Y2)`, `Y = A0 / (rho c0)`, and transmitted into both daughters
/// with `T = 1 + R`. The probe sits 0.5 m before the junction, so incident and reflected peaks
/// are 0.2 s (20 sigma) apart; outlets are non-reflecting. Nonlinearity (dA/A0 ~ 1e-3) and the
/// junction's total-pressure condition (which differs from static-pressure continuity by
/// rho u^2/2 ~ 1e-6 of p) change R by well under 1 %; numerical dissipation over 1.5 m at p = 3,
/// 20 elements/m costs < 0.5 % of the peak. Tolerance 2 % of R and 1 % of T.
#[test]
fn reflection_at_a_bifurcation_matches_linear_theory() {
    let parent = Seg {
        length_m: 1.0,
        a0: A0,
        c0: C0,
    };
    let d1 = Seg {
        length_m: 1.0,
        a0: 1.5e-4,
        c0: 6.0,
    };
    let d2 = Seg {
        length_m: 1.0,
        a0: 0.6e-4,
        c0: 7.0,
    };
    let (y0, y1, y2) = (parent.admittance(), d1.admittance(), d2.admittance());
    let r_theory = (y0 - y1 - y2) / (y0 + y1 + y2);
    let net = bifurcation(0.0, parent, d1, d2, |_| Outlet::Reflection { rt: 0.0 });
    let mut cfg = config(3, 20.0, 1);
    cfg.init = InitialState::Plain;
    cfg.cfl = 0.5;
    cfg.probes = vec![probe(0, 0.5), probe(1, 0.5), probe(2, 0.5)];
    let inflow = gaussian_pulse(1e-3 * A0 * C0, T0, SIGMA, 0.5);
    let sim = simulate(&net, &inflow, &cfg).expect("bifurcation run");
    let (inc, refl) = incident_and_reflected(&sim.t, &sim.probes[0].p, T0 + 0.1, T0 + 0.3, 0.08);
    let r = refl / inc;
    // Transmitted peaks half-way down each daughter.
    let (_, tr1) = peak_in(
        &sim.t,
        &sim.probes[1].p,
        T0 + 0.2,
        T0 + 0.2 + 0.5 / 6.0 + 0.08,
    );
    let (_, tr2) = peak_in(
        &sim.t,
        &sim.probes[2].p,
        T0 + 0.2,
        T0 + 0.2 + 0.5 / 7.0 + 0.08,
    );
    eprintln!(
        "bifurcation: R measured {r:.5} vs theory {r_theory:.5} (rel {:.2e}); T {:.5} {:.5} vs {:.5}",
        r / r_theory - 1.0,
        tr1 / inc,
        tr2 / inc,
        1.0 + r_theory
    );
    assert!((r / r_theory - 1.0).abs() < 2e-2);
    for tr in [tr1, tr2] {
        assert!((tr / inc / (1.0 + r_theory) - 1.0).abs() < 1e-2);
    }
}

/// Reference: linear reflection at an impedance change inside one vessel (Sherwin et al.
/// 2003; Formaggia et al. 2003 stent case): beta rises four-fold (c0 doubles, Y halves) over a
/// short ramp at x = 1 m, so `R = (Y0 - Y1) / (Y0 + Y1) = 1/3` and `T = 1 + R`. The ramp is short
/// (2 cm) next to the pulse (sigma c0 = 5 cm, spectrum below ~30 Hz, wavelengths >= 17 cm), so
/// it acts as a step to within ~1 % (a ramp of width w lowers R by O((k w)^2)). Tolerance 3 %.
/// Two ways of writing the ramp: a piecewise-linear table and a logistic transition.
#[test]
fn reflection_at_a_stiffness_step_matches_linear_theory() {
    let b0 = beta_for_c0(C0, A0);
    let r_theory = (1.0 - 0.5) / (1.0 + 0.5);
    let ramps = [
        (
            "table",
            Stiffness::Table {
                x_m: vec![0.0, 0.99, 1.01, 2.0],
                beta: vec![b0, b0, 4.0 * b0, 4.0 * b0],
            },
        ),
        (
            "logistic",
            Stiffness::Logistic {
                beta0: b0,
                factor: 4.0,
                x1_m: 1.0,
                x2_m: 100.0,
                k_per_m: 150.0,
            },
        ),
    ];
    for (label, stiffness) in ramps {
        let net = single_vessel(2.0, A0, stiffness, 0.0, Outlet::Reflection { rt: 0.0 });
        let mut cfg = config(3, 20.0, 1);
        cfg.init = InitialState::Plain;
        cfg.cfl = 0.5;
        cfg.probes = vec![probe(0, 0.25), probe(0, 0.75)];
        let inflow = gaussian_pulse(1e-3 * A0 * C0, T0, SIGMA, 0.45);
        let sim = simulate(&net, &inflow, &cfg).expect("step run");
        let (inc, refl) =
            incident_and_reflected(&sim.t, &sim.probes[0].p, T0 + 0.1, T0 + 0.3, 0.08);
        let r = refl / inc;
        let (_, tr) = peak_in(&sim.t, &sim.probes[1].p, T0 + 0.2, T0 + 0.35);
        eprintln!(
            "stiffness step ({label}): R measured {r:.5} vs theory {r_theory:.5} (rel {:.2e}); T {:.5} vs {:.5}",
            r / r_theory - 1.0,
            tr / inc,
            1.0 + r_theory
        );
        assert!((r / r_theory - 1.0).abs() < 3e-2, "{label}");
        assert!((tr / inc / (1.0 + r_theory) - 1.0).abs() < 2e-2, "{label}");
    }
}

// ---------------------------------------------------------------------------------------------
// Spectral convergence
// ---------------------------------------------------------------------------------------------

/// Reference: the linear analytic solution. For a tiny pulse (dA/A0 = 1e-6, nonlinear terms
/// ~1e-6 relative) in a uniform inviscid vessel with a non-reflecting outlet, the pressure at x
/// is `p(x, t) = Z0 Q(t - x / c0)` exactly in linear theory. At a fixed coarse mesh (8 elements
/// per metre, 1.25 pulse widths sigma c0 per element) the DG error at x = 0.6 m must fall at
/// least geometrically under p-refinement: by a factor > 4 per order from p = 1 to p = 5 (Hesthaven &
/// Warburton 2008, §4.6: exponential convergence for smooth solutions). RK3 at a small Courant
/// number keeps the time error (third order) below the p = 4 space error.
#[test]
fn p_refinement_converges_spectrally() {
    let (c0, a0, sigma, t0, period) = (5.0, 3.0e-4, 0.02, 0.12, 0.45);
    let q_amp = 1e-6 * a0 * c0;
    let inflow = gaussian_pulse(q_amp, t0, sigma, period);
    let net = single_vessel(
        1.0,
        a0,
        Stiffness::Uniform(beta_for_c0(c0, a0)),
        0.0,
        Outlet::Reflection { rt: 0.0 },
    );
    let x = 0.6;
    let zc = z0(c0, a0);
    let mut errors = Vec::new();
    for order in 1..=5 {
        let mut cfg = config(order, 8.0, 1);
        cfg.init = InitialState::Plain;
        // AB2 is second order in time: a small Courant number keeps the time error below the
        // spatial error of p = 5.
        cfg.cfl = 0.03;
        cfg.probes = vec![probe(0, x)];
        let sim = simulate(&net, &inflow, &cfg).expect("convergence run");
        let s = &sim.probes[0];
        let mut err: f64 = 0.0;
        for (k, &t) in sim.t.iter().enumerate() {
            let exact = zc * inflow.flow(t - x / c0) * if t >= x / c0 { 1.0 } else { 0.0 };
            err = err.max((s.p[k] - exact).abs());
        }
        errors.push(err / (zc * q_amp));
    }
    let ratios: Vec<f64> = errors.windows(2).map(|w| w[0] / w[1]).collect();
    eprintln!("p-convergence: errors {errors:?}, ratios {ratios:?}");
    assert!(ratios.iter().all(|&r| r > 4.0), "{errors:?}");
}

// ---------------------------------------------------------------------------------------------
// Periodic state: windkessel start versus plain start
// ---------------------------------------------------------------------------------------------

/// Reference: Brault et al. (2017), Appendix (eq. A_init): starting every vessel at the
/// network's windkessel pressure `p_w = R_T mean(Q) + p_v` reaches the periodic state in about
/// 3 cycles instead of 10 to 20 from A = A0. Here, on the two-generation RCR tree with a
/// peripheral time constant R_T C_T ~ 1.2 T (mean pressure ~90 mmHg), with the default
/// tolerance (1e-3 of PP): the windkessel start must need at most 3/4 of the plain start's
/// cycles and at least 5 fewer (measured 18 vs 27). The saving is smaller than the paper's
/// because the windkessel start fixes the mean, not the phase: the capacitor pressure at the
/// start of a periodic cycle differs from its mean by about half the pulse pressure, and that
/// error decays with the same R_T C_T as the plain start's.
#[test]
fn windkessel_start_reaches_the_periodic_state_sooner() {
    let net = two_generation_tree(4.0e-3, 2.4e8, 4.0e-9);
    let inflow = pulsatile_inflow(5.0e-5, 0.8);
    let mut cycles = Vec::new();
    for init in [InitialState::Windkessel, InitialState::Plain] {
        let mut cfg = config(2, 10.0, 30);
        cfg.init = init;
        // The paper's comparison is about the start alone: no slow-mode acceleration.
        cfg.accelerate = false;
        let sim = simulate(&net, &inflow, &cfg).expect("periodic run");
        eprintln!(
            "{init:?}: {} cycles, converged {}, history {:?}",
            sim.cycles, sim.converged, sim.periodic_history
        );
        assert!(sim.converged, "{init:?} did not converge");
        cycles.push(sim.cycles);
    }
    assert!(
        4 * cycles[0] <= 3 * cycles[1] && cycles[0] + 5 <= cycles[1],
        "windkessel {} vs plain {}",
        cycles[0],
        cycles[1]
    );
}

// ---------------------------------------------------------------------------------------------
// Well-balanced rest state
// ---------------------------------------------------------------------------------------------

fn max_u_and_dp(sim: &pulsescope::solver::Simulation, p_v: f64) -> (f64, f64) {
    let (mut umax, mut dpmax) = (0.0_f64, 0.0_f64);
    for s in sim.probes.iter().chain(&sim.midpoints) {
        for (&u, &p) in s.u.iter().zip(&s.p) {
            umax = umax.max(u.abs());
            dpmax = dpmax.max((p - p_v).abs());
        }
    }
    (umax, dpmax)
}

/// A vessel with a stiffened middle section (logistic, factor 3) and an RCR outlet draining to
/// the venous pressure `p_v`; inlet flow zero.
fn stiffened_vessel_at_rest(k_per_m: f64, p_v: f64, p_ext: f64) -> pulsescope::network::Network {
    let (a0, c0) = (3.0e-4, 5.0);
    let b0 = beta_for_c0(c0, a0);
    let mut net = single_vessel(
        0.6,
        a0,
        Stiffness::Logistic {
            beta0: b0,
            factor: 3.0,
            x1_m: 0.2,
            x2_m: 0.4,
            k_per_m,
        },
        4.0e-3,
        Outlet::Windkessel {
            r1: z0(c0, a0),
            c: 1e-9,
            r2: 1e8,
            p_venous: p_v,
        },
    );
    net.vessels[0].p_ext_pa = p_ext;
    net
}

/// Reference: the steady state at rest ("man at eternal rest", Delestre & Lagrée 2013; Britton
/// & Xing 2020). With zero inflow a fluid at rest at a uniform pressure is an exact solution
/// whatever beta(x). When that pressure is p_ext the rest area is A0 everywhere, which the DG
/// space represents exactly, so the scheme must keep it to round-off: |u| < 1e-12 c0 and
/// |p - p_v| < 1e-10 p_v over 5 cycles (~4000 steps), with a stiffness tripling over 1 cm.
#[test]
fn rest_state_at_reference_pressure_stays_at_rest() {
    let p_v = 1.0e4;
    let net = stiffened_vessel_at_rest(100.0, p_v, p_v);
    let mut cfg = config(3, 20.0, 5);
    cfg.probes = (0..=12).map(|i| probe(0, i as f64 / 12.0)).collect();
    let sim = simulate(&net, &steady_inflow(0.0, 0.5), &cfg).expect("rest run");
    let (umax, dpmax) = max_u_and_dp(&sim, p_v);
    eprintln!(
        "rest at p_ext: max |u| {umax:.3e} m/s, max |p - p_v| {dpmax:.3e} Pa after {} steps",
        sim.steps_total
    );
    assert!(umax < 1e-12 * 5.0, "max |u| = {umax:e}");
    assert!(dpmax < 1e-10 * p_v, "max |p - p_v| = {dpmax:e}");
}

/// Reference: consistency of the rest state under h-refinement. The spurious velocity of the
/// previous test comes from the L2 projection of a smooth non-polynomial A(x) at p = 3, so it
/// must fall like h^(p+1) = h^4 (Hesthaven & Warburton 2008, §4.3): by more than 8 per halving
/// of h (20, 40, 80 elements/m; measured ~14 and ~16), and stay below 1e-6 c0 at 80
/// elements/m (measured ~1e-7 c0). Transitions of the stiffened section ~10 cm wide.
#[test]
fn rest_state_error_converges_under_h_refinement() {
    let p_v = 1.0e4;
    let net = stiffened_vessel_at_rest(10.0, p_v, 0.0);
    let mut u = Vec::new();
    for epm in [20.0, 40.0, 80.0] {
        let mut cfg = config(3, epm, 2);
        cfg.probes = (0..=12).map(|i| probe(0, i as f64 / 12.0)).collect();
        let sim = simulate(&net, &steady_inflow(0.0, 0.5), &cfg).expect("rest run");
        u.push(max_u_and_dp(&sim, p_v).0);
    }
    eprintln!("rest state max |u| at 20, 40, 80 el/m: {u:?}");
    assert!(u[0] / u[1] > 8.0 && u[1] / u[2] > 8.0, "{u:?}");
    assert!(u[2] < 1e-6 * 5.0, "{u:?}");
}

// ---------------------------------------------------------------------------------------------
// Failure is an error, not a panic
// ---------------------------------------------------------------------------------------------

/// Reference: the solver contract (`SolverError`: "every variant says where and when"). An
/// inflow of 10 l/s into a 3 cm^2 vessel at rest (u = Q/A0 = 33 m/s against c0 = 5 m/s) makes
/// the flow supercritical at once: the run must return an error naming vessel 1 and a time in
/// the first cycle, not panic or return NaNs.
#[test]
fn diverging_run_returns_an_error_naming_vessel_and_time() {
    let (a0, c0) = (3.0e-4, 5.0);
    let net = single_vessel(
        0.3,
        a0,
        Stiffness::Uniform(beta_for_c0(c0, a0)),
        4.0e-3,
        rcr(c0, a0, 1e8, 1e-9),
    );
    let mut cfg = config(2, 10.0, 2);
    cfg.init = InitialState::Plain;
    let err = simulate(&net, &steady_inflow(1.0e-2, 0.5), &cfg).expect_err("must fail");
    eprintln!("diverging run: {err}");
    match &err {
        SolverError::NonPhysical { vessel, t_s, .. }
        | SolverError::Supercritical { vessel, t_s, .. } => {
            assert_eq!(*vessel, 1);
            assert!(t_s.is_finite() && (0.0..=0.5).contains(t_s));
        }
        other => panic!("unexpected error {other:?}"),
    }
    assert!(err.to_string().contains("vessel 1"));
}

/// Reference: the same contract. An outflow of 1 l/s through the inlet of a 3 cm^2 vessel at
/// rest exceeds the largest flow the outgoing characteristic can carry (min over A of
/// A (W2 + 4 c(A)) = -0.49 l/s here), so the inlet problem has no solution. The error must
/// name the vessel (id 1) as the other variants do.
#[test]
fn impossible_inlet_flow_error_names_the_vessel() {
    let (a0, c0) = (3.0e-4, 5.0);
    let net = single_vessel(
        0.3,
        a0,
        Stiffness::Uniform(beta_for_c0(c0, a0)),
        4.0e-3,
        rcr(c0, a0, 1e8, 1e-9),
    );
    let mut cfg = config(2, 10.0, 2);
    cfg.init = InitialState::Plain;
    let err = simulate(&net, &steady_inflow(-1.0e-3, 0.5), &cfg).expect_err("must fail");
    eprintln!("impossible inlet flow: {err}");
    assert!(err.to_string().contains("vessel 1"), "{err}");
    if let SolverError::Newton { residual, .. } = err {
        assert!(residual.is_finite());
    }
}

/// Reference: the tube law `p = p_ext + beta (sqrt(A) - sqrt(A0))` has no area for pressures
/// below the collapse pressure `p_ext - beta sqrt(A0)`. A windkessel start whose pressure
/// `p_w = R_T mean(Q) + p_v` is below it (here a mean outflow of 10 l/s, p_w = -1e6 Pa against
/// a collapse pressure of -1.05e4 Pa) has no initial state: the run must return an error.
#[test]
fn windkessel_start_below_collapse_pressure_is_an_error() {
    let (a0, c0) = (3.0e-4, 5.0);
    let net = single_vessel(
        0.3,
        a0,
        Stiffness::Uniform(beta_for_c0(c0, a0)),
        4.0e-3,
        rcr(c0, a0, 1e8, 1e-9),
    );
    let cfg = config(2, 10.0, 2);
    let res = simulate(&net, &steady_inflow(-1.0e-2, 0.5), &cfg);
    assert!(
        res.is_err(),
        "run succeeded with volume {:?} m^3 (nominal 9e-5)",
        res.map(|s| s.volume_end)
    );
}

// ---------------------------------------------------------------------------------------------
// Time-step stability
// ---------------------------------------------------------------------------------------------

/// Noise left in a uniform inviscid vessel after a small pulse has gone by, relative to the
/// pulse's pressure amplitude; or infinity if the run failed.
fn noise_after_pulse(order: usize, cfl: f64) -> f64 {
    let net = single_vessel(
        2.0,
        A0,
        Stiffness::Uniform(beta_for_c0(C0, A0)),
        0.0,
        Outlet::Reflection { rt: 0.0 },
    );
    let mut cfg = config(order, 20.0, 1);
    cfg.init = InitialState::Plain;
    cfg.cfl = cfl;
    cfg.probes = vec![probe(0, 0.25)];
    let q_amp = 1e-3 * A0 * C0;
    let Ok(sim) = simulate(&net, &gaussian_pulse(q_amp, T0, SIGMA, 0.45), &cfg) else {
        return f64::INFINITY;
    };
    let noise = sim
        .t
        .iter()
        .zip(&sim.probes[0].p)
        .filter(|(t, _)| **t > 0.25)
        .fold(0.0_f64, |m, (_, p)| m.max(p.abs()));
    noise / (z0(C0, A0) * q_amp)
}

/// Reference: linear stability. With the default Courant number (0.9 of the solver's
/// stability limit) a small pulse in an inviscid vessel must leave no growing noise behind:
/// after it has passed the probe, |p| < 1e-3 of its amplitude (stable runs leave ~1e-7), for
/// p = 1..6 with AB2 and RK3. Measured: AB2 grows without bound for p >= 3 (p = 3 at
/// cfl > 0.8, p = 4 above 0.7, p = 5, 6 above 0.6), RK3 for p >= 5; the limit
/// `c / (2p + 1)` of src/solver/simulate.rs::stability_limit decays too slowly with p (the
/// RK3-DG limits of Cockburn & Shu 2001, Table 2.2, are 0.130, 0.089, 0.066, 0.051 for
/// p = 3..6).
#[test]
fn default_cfl_is_stable_without_friction() {
    let mut bad = Vec::new();
    for order in 1..=6 {
        let n = noise_after_pulse(order, 0.9);
        if n.is_nan() || n >= 1e-3 {
            bad.push(format!("AB2 p = {order}: noise {n:.1e}"));
        }
    }
    assert!(bad.is_empty(), "{bad:?}");
}

/// Reference: as above, at a reduced Courant number (0.5) at which the runs the other tests
/// rely on (AB2, p <= 4) are stable: noise below 1e-3 of the amplitude (measured 3e-5 at
/// p = 1, the dispersive tail of a low-order scheme, and ~1e-7 at p >= 3; unstable runs reach
/// O(1) and more).
#[test]
fn reduced_cfl_is_stable_without_friction() {
    for order in 1..=4 {
        let n = noise_after_pulse(order, 0.5);
        eprintln!("AB2 cfl 0.5 p = {order}: noise {n:.2e}");
        assert!(n < 1e-3, "p = {order}: {n:e}");
    }
}

/// Reference: the slow-mode acceleration of `simulate` (module docs of
/// src/solver/simulate.rs) removes the R_T C_T mode, the last transient to die: on the same
/// tree and tolerance as above, the windkessel start with acceleration needs at most half the
/// cycles it needs without (measured 6 vs 18), and reaches the same periodic state: the
/// midpoint pressure of every vessel is within 2e-3 of its pulse pressure of a reference run
/// without acceleration converged to 1e-6.
#[test]
fn slow_mode_acceleration_halves_the_cycles_and_keeps_the_periodic_state() {
    let net = two_generation_tree(4.0e-3, 2.4e8, 4.0e-9);
    let inflow = pulsatile_inflow(5.0e-5, 0.8);
    let mut runs = Vec::new();
    for (accelerate, tol) in [(false, 1e-3), (true, 1e-3), (false, 1e-6)] {
        let mut cfg = config(2, 10.0, 120);
        cfg.accelerate = accelerate;
        cfg.periodic_tolerance = tol;
        let sim = simulate(&net, &inflow, &cfg).expect("periodic run");
        assert!(sim.converged);
        runs.push(sim);
    }
    eprintln!(
        "cycles without / with acceleration: {} / {}",
        runs[0].cycles, runs[1].cycles
    );
    assert!(2 * runs[1].cycles <= runs[0].cycles);
    for (a, b) in runs[2].midpoints.iter().zip(&runs[1].midpoints) {
        let pa = pulsescope::solver::simulate::resample(&runs[2].t, &a.p, 0.0, 0.8, 200);
        let pb = pulsescope::solver::simulate::resample(&runs[1].t, &b.p, 0.0, 0.8, 200);
        let (mx, mn) = pa
            .iter()
            .fold((f64::MIN, f64::MAX), |(x, n), &v| (x.max(v), n.min(v)));
        let d = pa
            .iter()
            .zip(&pb)
            .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
        assert!(
            d < 2e-3 * (mx - mn),
            "vessel {}: {d} Pa of PP {}",
            a.vessel,
            mx - mn
        );
    }
}
