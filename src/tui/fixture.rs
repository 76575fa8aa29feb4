//! Synthetic, deterministic data for the workbench's tests, benchmark and screenshots: the
//! 55-artery network's names and groups with made-up (but plausibly shaped) waveforms and
//! statistics, so pictures and snapshots do not change when the solver does.

use super::app::App;
use super::data::{
    ArteryStats, LevelStats, MidpointWaveforms, PerQoi, RunId, SampleResult, Sobol, StudyMsg,
};
use super::event::Event;
use super::theme::Theme;
use crate::analysis::qoi::{ArteryQuantities, Quantities, Unit};
use crate::study::scan::{ScanParams, ScanResult};
use crate::units::mmhg_to_pa;
use std::time::Duration;

/// Phases per cycle of the synthetic waveforms.
pub const PHASES: usize = 64;

/// A pressure-like pulse on phase s in [0, 1): fast systolic rise, dicrotic notch, decay.
fn pulse(s: f64) -> f64 {
    let sys = (-((s - 0.18) / 0.09).powi(2)).exp();
    let notch = 0.35 * (-((s - 0.42) / 0.07).powi(2)).exp();
    let decay = 0.15 * (1.0 - s);
    sys + notch + decay
}

/// A small deterministic hash in [0, 1).
pub fn unit(i: u64) -> f64 {
    let mut x = i.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ 0xD1B5_4A32_D192_ED03;
    x ^= x >> 31;
    x = x.wrapping_mul(0xBF58_476D_1CE4_E5B9);
    x ^= x >> 29;
    (x >> 11) as f64 / (1u64 << 53) as f64
}

/// MidpointWaveforms of artery `v` scaled by `amp` (1 = nominal).
pub fn waves(v: usize, amp: f64) -> MidpointWaveforms {
    let pp = mmhg_to_pa(30.0 + 0.5 * v as f64) * amp;
    let p0 = mmhg_to_pa(75.0);
    let q0 = 1e-5 / (1.0 + 0.1 * v as f64);
    let a0 = 3e-4 / (1.0 + 0.2 * v as f64);
    let mut w = MidpointWaveforms::default();
    for k in 0..PHASES {
        let s = k as f64 / PHASES as f64;
        let f = pulse(s);
        w.p.push(p0 + pp * f);
        w.q.push(q0 * amp * (6.0 * pulse(s - 0.04) - 1.0));
        w.a.push(a0 * (1.0 + 0.1 * amp * f));
    }
    w
}

/// The nominal run of `n` arteries.
pub fn nominal(n: usize, params: ScanParams) -> ScanResult {
    scan_result(n, params, 1.0)
}

/// A scan result with every amplitude scaled by `amp`.
pub fn scan_result(n: usize, params: ScanParams, amp: f64) -> ScanResult {
    let waveforms: Vec<MidpointWaveforms> = (0..n).map(|v| waves(v, amp)).collect();
    let quantities = waveforms
        .iter()
        .enumerate()
        .map(|(v, w)| artery_quantities(v, w))
        .collect();
    ScanResult {
        params,
        inputs: Vec::new(),
        quantities,
        waveforms,
        cycles: 7,
        converged: true,
        elapsed: Duration::from_millis(480),
        physiology: None,
    }
}

/// The quantities of artery `v` with waveforms `w` (a made-up AF rising along the network
/// order, so that every quantity is finite).
fn artery_quantities(v: usize, w: &MidpointWaveforms) -> ArteryQuantities {
    let (pmax, pmin) = max_min(&w.p);
    let (amax, amin) = max_min(&w.a);
    ArteryQuantities {
        vessel: v,
        id: v as u32 + 1,
        name: format!("artery {}", v + 1),
        group: String::new(),
        midpoint: Quantities {
            p_mean: 0.5 * (pmax + pmin),
            p_sys: pmax,
            p_dia: pmin,
            pp: pmax - pmin,
            a_sys: amax,
            a_dia: amin,
            ad: (amax - amin) / amin,
            q_mean: 0.0,
            p_forward: 1.0,
            p_backward: 0.4 + 0.005 * v as f64,
            rm: 0.4 + 0.005 * v as f64,
        },
        af_pp: Some(0.8 + 0.01 * v as f64),
    }
}

fn max_min(x: &[f64]) -> (f64, f64) {
    x.iter()
        .fold((f64::NEG_INFINITY, f64::INFINITY), |(a, b), &v| {
            (a.max(v), b.min(v))
        })
}

/// Sample `index` of a study over `n` arteries (amplitude varies with the sample).
pub fn sample(n: usize, index: usize, with_waves: bool) -> SampleResult {
    let amp = 0.9 + 0.3 * unit(index as u64);
    let r = scan_result(n, ScanParams::default_for_tests(), amp);
    SampleResult {
        values: (0..n)
            .map(|v| PerQoi::from_fn(|q| r.value(v, q).unwrap_or(0.0)))
            .collect(),
        waveforms: with_waves.then_some(r.waveforms),
    }
}

/// Level statistics for `n` arteries and `d` inputs: the heart period dominates proximally,
/// Qmax distally (as in the paper), with small interactions; `level` shifts them slightly.
pub fn level(n: usize, d: usize, level: usize, runs: usize) -> LevelStats {
    let arteries = (0..n)
        .map(|v| {
            let x = v as f64 / n.max(1) as f64;
            let shift = 0.1 / level as f64;
            let mut first = vec![0.0; d];
            if d >= 3 {
                first[0] = 0.65 - 0.4 * x + shift;
                first[1] = 0.05 + 0.1 * x;
                first[2] = 0.22 + 0.25 * x - shift;
                for (i, f) in first.iter_mut().enumerate().skip(3) {
                    *f = 0.02 / i as f64;
                }
            }
            let mut second = Vec::new();
            for i in 0..d {
                for j in i + 1..d {
                    second.push(((i, j), 0.01 / (1 + i + j) as f64));
                }
            }
            let total: Vec<f64> = first.iter().map(|f| f + 0.012).collect();
            let sobol = Sobol {
                first,
                second,
                total,
            };
            let nom = nominal_values(v);
            // Signed correlations: the square roots of the first-order indices, the second
            // input's negative (a larger mean flow, a lower reflection, say).
            let corr: Vec<f64> = sobol
                .first
                .iter()
                .enumerate()
                .map(|(i, f)| if i == 1 { -f.sqrt() } else { f.sqrt() })
                .collect();
            ArteryStats {
                corr: PerQoi::from_fn(|_| corr.clone()),
                mean: nom,
                std: PerQoi::from_fn(|q| std_fraction(q.unit()) * nom[q]),
                sobol: PerQoi::from_fn(|_| sobol.clone()),
            }
        })
        .collect();
    LevelStats {
        level,
        runs,
        arteries,
    }
}

/// The synthetic std as a fraction of the mean, by the kind of quantity.
fn std_fraction(u: Unit) -> f64 {
    match u {
        Unit::Mmhg => 0.12,
        Unit::Percent => 0.1,
        Unit::One => 0.05,
    }
}

/// The nominal value of every quantity at artery `v`.
///
/// A quantity the synthetic run has no value for (RM by RMS) is 0, as in [`sample`]: a NaN
/// would make an App unequal to its own copy (the tests compare Apps).
fn nominal_values(v: usize) -> PerQoi<f64> {
    let a = artery_quantities(v, &waves(v, 1.0));
    // The one quantity a run's midpoint quantities do not hold (rm_rms, from the separated
    // waves) is 0, as in the samples: a NaN here would make every App unequal to itself.
    PerQoi::from_fn(|q| q.value(&a).unwrap_or(0.0))
}

/// The workbench over the built-in 55-artery network, with the synthetic nominal run.
pub fn app(theme: Theme) -> App {
    let sc = crate::preset::resolve("network55").expect("the built-in network55 preset loads");
    let params = ScanParams::nominal(&sc);
    let mut app = App::for_network(&sc.network, crate::tui::engine::CASES, params, theme);
    let n = app.arteries().len();
    app.set_nominal(Box::new(nominal(n, params)));
    app
}

/// Feeds case `case` a plan and `done` samples (with `fail` of them failed), and the level
/// statistics of every level they complete; returns the study id used.
pub fn load_study(
    app: &mut App,
    case: usize,
    inputs: &[&str],
    level_runs: &[usize],
    done: usize,
    fail: &[usize],
) -> RunId {
    let id = app.new_id();
    app.set_study_id(case, id);
    let n = app.arteries().len();
    app.update(Event::Study(
        id,
        StudyMsg::Planned {
            case: app.cases()[case].name.clone(),
            inputs: inputs.iter().map(|s| s.to_string()).collect(),
            level_runs: level_runs.to_vec(),
            resumed: 0,
            adding: String::new(),
        },
    ));
    for i in 0..done {
        let msg = if fail.contains(&i) {
            StudyMsg::SampleFailed {
                index: i,
                reason: "area below collapse in artery 43 (R. Femoral) at t = 5.91 s".into(),
            }
        } else {
            StudyMsg::SampleDone {
                index: i,
                result: sample(n, i, true),
            }
        };
        app.update(Event::Study(id, msg));
        if let Some(l) = level_runs.iter().position(|&r| r == i + 1) {
            app.update(Event::Study(
                id,
                StudyMsg::LevelDone(level(n, inputs.len(), l + 1, i + 1)),
            ));
        }
    }
    id
}

/// The surrogate of a synthetic study of the built-in case `case` at `level`: every output
/// a smooth function of the reference inputs around the fixture's nominal values
/// (`base * (1 + 0.12 xi_1 - 0.04 xi_2 + 0.05 xi_3^2 + 0.02 xi_1 xi_3)`, the remaining inputs
/// weaker), so the surrogate, its conditional means and its fit are real, without any model
/// run.
pub fn surrogate(case: &str, level: usize) -> super::data::SurrogateFit {
    use crate::study::stats::PointResult;
    let study = crate::study::Study::new(
        crate::study::case::resolve(case).expect("a built-in case"),
        Some(level),
    )
    .expect("the fixture's study plans");
    let n = study.ctx.arteries.len();
    let nq = study.ctx.quantities.len();
    let m = study.ctx.n_outputs();
    let points = (0..study.grid.len())
        .map(|k| {
            let xi = study.grid.point(k);
            let x = |i: usize| xi.get(i).copied().unwrap_or(0.0);
            let rest: f64 = xi.iter().skip(3).map(|v| 0.01 * v).sum();
            let f = 1.0 + 0.12 * x(0) - 0.04 * x(1) + 0.05 * x(2) * x(2) + 0.02 * x(0) * x(2);
            let row = (0..m)
                .map(|j| {
                    let base = if j < nq * n {
                        nominal_values(j % n)[study.ctx.quantities[j / n]]
                    } else {
                        1.0
                    };
                    base * (f + rest)
                })
                .collect();
            PointResult::Ok(row)
        })
        .collect::<Vec<_>>();
    let s = crate::study::surrogate::Surrogate::from_points(&study, &points)
        .expect("the synthetic study's surrogate fits");
    super::data::SurrogateFit(std::sync::Arc::new(s))
}
