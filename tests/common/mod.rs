//! Small test networks built in code (no files), and helpers shared by the integration tests.
//!
//! Units are SI. Blood: rho = 1050 kg/m^3, zeta = 9 (Brault et al. 2017), mu chosen per test.
#![allow(dead_code)]

use pulsescope::inflow::{Fourier, Inflow};
use pulsescope::network::{Blood, End, Group, Junction, Network, Outlet, Start, Stiffness, Vessel};
use pulsescope::solver::SolverConfig;
use std::process::{Command, Output};

pub mod close;
#[allow(unused_imports)]
pub use close::assert_close;

pub const RHO: f64 = 1050.0;

/// The program under test, as a command to add arguments to.
pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_pulsescope"))
}

/// Runs the program with `args` and waits for it.
pub fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("the binary runs")
}

/// A process's output as text (lossy UTF-8).
pub fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// Blood with density [`RHO`], viscosity `mu` [Pa s] and zeta = 9.
pub fn blood(mu: f64) -> Blood {
    Blood {
        rho: RHO,
        mu,
        zeta: 9.0,
    }
}

/// The beta [Pa/m] that gives the wave speed at rest `c0` [m/s] for reference area `a0`:
/// `c0^2 = beta sqrt(A0) / (2 rho)`.
pub fn beta_for_c0(c0: f64, a0: f64) -> f64 {
    2.0 * RHO * c0 * c0 / a0.sqrt()
}

/// Characteristic impedance `Z0 = rho c0 / A0` [Pa s/m^3].
pub fn z0(c0: f64, a0: f64) -> f64 {
    RHO * c0 / a0
}

/// Characteristic admittance `Y0 = A0 / (rho c0)` [m^3/(Pa s)].
pub fn y0(c0: f64, a0: f64) -> f64 {
    a0 / (RHO * c0)
}

/// An untapered vessel.
pub fn vessel(
    id: u32,
    length_m: f64,
    a0: f64,
    stiffness: Stiffness,
    start: Start,
    end: End,
) -> Vessel {
    Vessel {
        id,
        name: format!("vessel {id}"),
        group: 0,
        length_m,
        a0_in_m2: a0,
        a0_out_m2: a0,
        stiffness,
        p_ext_pa: 0.0,
        start,
        end,
    }
}

/// A three-element windkessel whose R1 matches the vessel's characteristic impedance (SPEC
/// §1), with total resistance `r_total` and compliance `c`.
pub fn rcr(c0: f64, a0: f64, r_total: f64, c: f64) -> Outlet {
    let r1 = z0(c0, a0);
    Outlet::Windkessel {
        r1,
        c,
        r2: r_total - r1,
        p_venous: 0.0,
    }
}

/// One vessel from the inlet to `outlet`.
pub fn single_vessel(
    length_m: f64,
    a0: f64,
    stiffness: Stiffness,
    mu: f64,
    outlet: Outlet,
) -> Network {
    Network {
        name: "single vessel".into(),
        blood: blood(mu),
        vessels: vec![vessel(
            1,
            length_m,
            a0,
            stiffness,
            Start::Inlet,
            End::Outlet(0),
        )],
        junctions: vec![],
        outlets: vec![(0, outlet)],
        groups: vec![Group { name: "all".into() }],
        root: 0,
    }
}

/// Geometry of one segment of a test tree: length [m], A0 [m^2], c0 [m/s].
#[derive(Clone, Copy, Debug)]
pub struct Seg {
    pub length_m: f64,
    pub a0: f64,
    pub c0: f64,
}

impl Seg {
    pub fn stiffness(&self) -> Stiffness {
        Stiffness::Uniform(beta_for_c0(self.c0, self.a0))
    }
    pub fn admittance(&self) -> f64 {
        y0(self.c0, self.a0)
    }
}

/// A parent splitting into two daughters; every terminal gets `outlet(seg)`.
pub fn bifurcation(
    mu: f64,
    parent: Seg,
    d1: Seg,
    d2: Seg,
    outlet: impl Fn(&Seg) -> Outlet,
) -> Network {
    Network {
        name: "bifurcation".into(),
        blood: blood(mu),
        vessels: vec![
            vessel(
                1,
                parent.length_m,
                parent.a0,
                parent.stiffness(),
                Start::Inlet,
                End::Junction(0),
            ),
            vessel(
                2,
                d1.length_m,
                d1.a0,
                d1.stiffness(),
                Start::Junction(0),
                End::Outlet(0),
            ),
            vessel(
                3,
                d2.length_m,
                d2.a0,
                d2.stiffness(),
                Start::Junction(0),
                End::Outlet(1),
            ),
        ],
        junctions: vec![Junction {
            incoming: vec![0],
            outgoing: vec![1, 2],
        }],
        outlets: vec![(1, outlet(&d1)), (2, outlet(&d2))],
        groups: vec![Group { name: "all".into() }],
        root: 0,
    }
}

/// A symmetric-ish two-generation tree: a parent (index 0), two daughters (1, 2), four
/// granddaughters (3..7) ending in RCR windkessels (R1 = Z0, total resistances in the ratio
/// of the granddaughters' areas, total peripheral compliance `c_total` shared in proportion to
/// flow). Vessels are in topological order; junction j sits at the end of vessel j.
pub fn two_generation_tree(mu: f64, r_total: f64, c_total: f64) -> Network {
    let segs = [
        Seg {
            length_m: 0.20,
            a0: 4.0e-4,
            c0: 5.0,
        },
        Seg {
            length_m: 0.15,
            a0: 2.2e-4,
            c0: 5.5,
        },
        Seg {
            length_m: 0.12,
            a0: 1.7e-4,
            c0: 5.8,
        },
        Seg {
            length_m: 0.10,
            a0: 1.2e-4,
            c0: 6.0,
        },
        Seg {
            length_m: 0.14,
            a0: 1.0e-4,
            c0: 6.2,
        },
        Seg {
            length_m: 0.11,
            a0: 0.9e-4,
            c0: 6.1,
        },
        Seg {
            length_m: 0.09,
            a0: 0.8e-4,
            c0: 6.4,
        },
    ];
    // Terminal k carries a share of the flow proportional to its area; parallel sum = r_total.
    let terminals = [3usize, 4, 5, 6];
    let area_sum: f64 = terminals.iter().map(|&i| segs[i].a0).sum();
    let start = [
        Start::Inlet,
        Start::Junction(0),
        Start::Junction(0),
        Start::Junction(1),
        Start::Junction(1),
        Start::Junction(2),
        Start::Junction(2),
    ];
    let end = [
        End::Junction(0),
        End::Junction(1),
        End::Junction(2),
        End::Outlet(0),
        End::Outlet(1),
        End::Outlet(2),
        End::Outlet(3),
    ];
    let vessels = (0..7)
        .map(|i| {
            vessel(
                i as u32 + 1,
                segs[i].length_m,
                segs[i].a0,
                segs[i].stiffness(),
                start[i],
                end[i],
            )
        })
        .collect();
    let outlets = terminals
        .iter()
        .map(|&i| {
            let share = segs[i].a0 / area_sum;
            (
                i,
                rcr(segs[i].c0, segs[i].a0, r_total / share, c_total * share),
            )
        })
        .collect();
    Network {
        name: "two-generation tree".into(),
        blood: blood(mu),
        vessels,
        junctions: vec![
            Junction {
                incoming: vec![0],
                outgoing: vec![1, 2],
            },
            Junction {
                incoming: vec![1],
                outgoing: vec![3, 4],
            },
            Junction {
                incoming: vec![2],
                outgoing: vec![5, 6],
            },
        ],
        outlets,
        groups: vec![Group { name: "all".into() }],
        root: 0,
    }
}

/// A constant inflow `q` [m^3/s] of period `period_s` (a Fourier series with no harmonics).
pub fn steady_inflow(q: f64, period_s: f64) -> Inflow {
    Inflow::Fourier(Fourier {
        period_s,
        mean: q,
        harmonics: vec![],
    })
}

/// A smooth pulsatile inflow: mean `q_mean` plus two harmonics (peak-to-mean about 2).
pub fn pulsatile_inflow(q_mean: f64, period_s: f64) -> Inflow {
    Inflow::Fourier(Fourier {
        period_s,
        mean: q_mean,
        harmonics: vec![(0.9 * q_mean, 0.0), (0.4 * q_mean, -1.2)],
    })
}

/// A single smooth Gaussian flow pulse `q_amp exp(-(t - t0)^2 / (2 sigma^2))` per period, as
/// a truncated Fourier series of the periodised Gaussian (so the inflow is C-infinity):
///
/// ```text
/// Q(t) = c_0 + sum_k c_k cos(k w (t - t0)),   w = 2 pi / T,
/// c_0  = q_amp sigma sqrt(2 pi) / T,   c_k = 2 c_0 exp(-(k w sigma)^2 / 2)
/// ```
/// truncated where `c_k < 1e-13 q_amp`. With `t0 >= 6 sigma` and `T - t0 >= 6 sigma` the
/// run starts from a flow below `1e-7 q_amp`.
pub fn gaussian_pulse(q_amp: f64, t0: f64, sigma: f64, period_s: f64) -> Inflow {
    let w = 2.0 * std::f64::consts::PI / period_s;
    let c0 = q_amp * sigma * (2.0 * std::f64::consts::PI).sqrt() / period_s;
    let mut harmonics = Vec::new();
    for k in 1.. {
        let ck = 2.0 * c0 * (-0.5 * (k as f64 * w * sigma).powi(2)).exp();
        if ck < 1e-13 * q_amp {
            break;
        }
        // cos(x) = sin(x + pi/2)
        harmonics.push((ck, std::f64::consts::FRAC_PI_2 - k as f64 * w * t0));
    }
    Inflow::Fourier(Fourier {
        period_s,
        mean: c0,
        harmonics,
    })
}

/// A solver configuration for a short deterministic run.
pub fn config(order: usize, elements_per_m: f64, max_cycles: usize) -> SolverConfig {
    SolverConfig {
        order,
        elements_per_m,
        max_cycles,
        ..SolverConfig::default()
    }
}

/// Trapezoid rule of `v(t)`.
pub fn trapz(t: &[f64], v: &[f64]) -> f64 {
    (1..t.len())
        .map(|k| 0.5 * (v[k] + v[k - 1]) * (t[k] - t[k - 1]))
        .sum()
}

/// Time and value of the largest `v` with `t` in `[lo, hi]`, refined by the parabola through
/// the largest sample and its two neighbours.
pub fn peak_in(t: &[f64], v: &[f64], lo: f64, hi: f64) -> (f64, f64) {
    let mut best = None;
    for k in 1..t.len() - 1 {
        if t[k] < lo || t[k] > hi {
            continue;
        }
        if best.is_none_or(|b: usize| v[k] > v[b]) {
            best = Some(k);
        }
    }
    let k = best.expect("samples in the window");
    let (t0, t1, t2) = (t[k - 1], t[k], t[k + 1]);
    let (v0, v1, v2) = (v[k - 1], v[k], v[k + 1]);
    // Parabola through three (possibly non-uniform) points in Newton form,
    // v(t) = v0 + d1 (t - t0) + a (t - t0)(t - t1); its vertex.
    let d1 = (v1 - v0) / (t1 - t0);
    let d2 = (v2 - v1) / (t2 - t1);
    let a = (d2 - d1) / (t2 - t0);
    if a >= 0.0 {
        return (t1, v1);
    }
    let tp = 0.5 * (t0 + t1) - d1 / (2.0 * a);
    let vp = v0 + d1 * (tp - t0) + a * (tp - t0) * (tp - t1);
    (tp, vp)
}

/// Like [`peak_in`] for the most negative excursion (returns the value itself, negative).
pub fn trough_in(t: &[f64], v: &[f64], lo: f64, hi: f64) -> (f64, f64) {
    let neg: Vec<f64> = v.iter().map(|x| -x).collect();
    let (tp, vp) = peak_in(t, &neg, lo, hi);
    (tp, -vp)
}

/// A small inflow-only case preset (the paper's three inflow inputs, Table 1 ranges) on a
/// coarse mesh (5 elements/m, periodic tolerance 1e-2, at most 8 cycles), for study tests.
pub fn small_inflow_case(
    name: &str,
    level: usize,
    max_level: usize,
    order: usize,
    quantities: &str,
    waveform_samples: usize,
) -> String {
    format!(
        r#"name = "{name}"
network = "network55"
[grid]
level = {level}
max_level = {max_level}
[pce]
order = {order}
[output]
quantities = [{quantities}]
waveform_samples = {waveform_samples}
[[input]]
name = "T"
parameter = "period_s"
mean = 0.86
half_width_percent = 20.0
[[input]]
name = "Qmean"
parameter = "q_mean_ml_s"
mean = 100.0
half_width_percent = 10.0
[[input]]
name = "Qmax"
parameter = "q_max_ml_s"
mean = 650.0
half_width_percent = 10.0
[solver]
elements_per_m = 5.0
periodic_tolerance = 1e-2
max_cycles = 8
"#
    )
}
