//! Warm-start diagnosis (issue 10): what limits the cycles of a warm-started run.
//!
//! ```text
//! cargo run --release --example warm_diag -- --case proximal-distal --level 3 [--points N]
//! ```
//! Runs the case to level L - 1 (in memory, warm as a study does), then, for up to N points
//! new at level L (spread over the level), runs the point from
//!
//! - `interp`: the sparse-grid interpolant of the level-(L - 1) states blended in area,
//! - `press`:  the same interpolant blended in pressure ([`predict_state`]: the study's start),
//! - `linear`: the linear prediction from the d + 1 nearest lower-level points,
//! - `truth`:  the point's own periodic state (the end of the `interp` run): the floor,
//! - `dg-err`: the predicted DG unknowns with the true capacitor pressures,
//! - `wk-err`: the true DG unknowns with the predicted capacitor pressures,
//!
//! and prints each run's cycles and periodic history (the cycle-to-cycle change relative to
//! pulse pressure, after cycles 2, 3, ...; the tolerance is 1e-3).

use pulsescope::solver::dg::Discretization;
use pulsescope::solver::init::{predict_state, WeightedState};
use pulsescope::solver::{simulate_from, PeriodicState, Simulation};
use pulsescope::study::interpolant::smolyak_weights;
use pulsescope::study::sample::{blend_states, prediction_weights, scenario_at};
use pulsescope::study::store::NullSink;
use pulsescope::study::{case, run, Study, StudyEvent};
use std::collections::HashMap;
use std::error::Error;
use std::sync::atomic::AtomicBool;
use std::sync::mpsc;

fn main() -> Result<(), Box<dyn Error>> {
    let (mut name, mut level, mut n_points) = ("proximal-distal".to_string(), 3usize, 12usize);
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let v = args.next().ok_or(format!("{a} needs a value"))?;
        match a.as_str() {
            "--case" => name = v,
            "--level" => level = v.parse()?,
            "--points" => n_points = v.parse()?,
            other => return Err(format!("unknown argument `{other}`").into()),
        }
    }
    if level < 2 {
        return Err(
            format!("--level {level}: a warm start needs a lower level (2 or more)").into(),
        );
    }
    let low = Study::new(case::resolve(&name)?, Some(level - 1))?;
    let (tx, rx) = mpsc::channel();
    run(
        &low,
        Vec::new(),
        &mut NullSink,
        2,
        &tx,
        &AtomicBool::new(false),
    )?;
    drop(tx);
    let mut states: HashMap<String, PeriodicState> = HashMap::new();
    for e in rx {
        if let StudyEvent::SampleFinished { sample, .. } = e {
            if let Some(st) = sample.output().and_then(|o| o.state.as_ref()) {
                states.insert(sample.key.clone(), st.decode()?);
            }
        }
    }
    let study = Study::new(case::resolve(&name)?, Some(level))?;
    let grid = &study.grid;
    let n_low = low.grid.len();
    let new: Vec<usize> = grid.new_at_level(level).collect();
    let step = (new.len() / n_points.max(1)).max(1);
    let low_states: Vec<PeriodicState> = (0..n_low)
        .map(|j| {
            let key = study.key_text(j);
            states
                .get(&key)
                .cloned()
                .ok_or_else(|| format!("lower-level point {key} failed: no state to predict from"))
        })
        .collect::<Result<_, _>>()?;
    let phys_of = |x: &[f64]| -> Vec<f64> {
        study
            .case
            .inputs
            .iter()
            .zip(x)
            .map(|(i, &z)| i.distribution.to_physical(z))
            .collect()
    };
    let low_nets = (0..n_low)
        .map(|j| Ok(scenario_at(&study.case, &phys_of(grid.point(j)))?.network))
        .collect::<Result<Vec<_>, Box<dyn Error>>>()?;
    let mut totals: HashMap<&str, (usize, usize)> = HashMap::new();
    for &k in new.iter().step_by(step).take(n_points) {
        let x = grid.point(k);
        let phys: Vec<f64> = study
            .case
            .inputs
            .iter()
            .zip(x)
            .map(|(i, &z)| i.distribution.to_physical(z))
            .collect();
        let sc = scenario_at(&study.case, &phys)?;
        let go = |s: &PeriodicState| -> Result<Simulation, Box<dyn Error>> {
            Ok(simulate_from(
                &sc.network,
                &sc.inflow,
                &sc.solver,
                Some(s),
                &|| false,
            )?)
        };
        let w = smolyak_weights(x, level - 1, &grid.keys()[..n_low])?;
        let lebesgue: f64 = w.iter().map(|v| v.abs()).sum();
        let interp = blend_states(&low_states, &w)?;
        let mut near: Vec<(f64, usize)> = (0..n_low)
            .map(|j| {
                let d: f64 = grid
                    .point(j)
                    .iter()
                    .zip(x)
                    .map(|(a, b)| (a - b).powi(2))
                    .sum();
                (d, j)
            })
            .collect();
        near.sort_by(|a, b| a.0.total_cmp(&b.0));
        near.truncate(x.len() + 1);
        let xs: Vec<&[f64]> = near.iter().map(|(_, j)| grid.point(*j)).collect();
        let lw = prediction_weights(x, &xs)?;
        let ls: Vec<PeriodicState> = near.iter().map(|(_, j)| low_states[*j].clone()).collect();
        let linear = blend_states(&ls, &lw)?;
        let disc = Discretization::new(&sc.network, &sc.solver)?;
        let wd: Vec<WeightedState> = (0..n_low)
            .filter(|&j| w[j] != 0.0)
            .map(|j| WeightedState {
                state: &low_states[j],
                network: &low_nets[j],
                weight: w[j],
            })
            .collect();
        let press = predict_state(&disc, &sc.network, &wd)?;
        let a = go(&interp)?;
        let truth = a.end_state.clone();
        let last = disc.n_el - 1;
        let caps = disc.offset(last) + 2 * disc.nm_of(last);
        let mix = |dg: &PeriodicState, wk: &PeriodicState| PeriodicState {
            y: dg.y[..caps].iter().chain(&wk.y[caps..]).copied().collect(),
            ..truth.clone()
        };
        let runs = [
            ("interp", a),
            ("press", go(&press)?),
            ("linear", go(&linear)?),
            ("truth", go(&truth)?),
            ("dg-err", go(&mix(&interp, &truth))?),
            ("wk-err", go(&mix(&truth, &interp))?),
        ];
        println!(
            "point {} ({}) xi {:?} lebesgue {lebesgue:.2} dT {:+.3} s",
            study.key_text(k),
            k,
            x.iter()
                .map(|v| (v * 100.0).round() / 100.0)
                .collect::<Vec<_>>(),
            interp.period_s - sc.inflow.period()
        );
        for (what, s) in &runs {
            let t = totals.entry(what).or_default();
            *t = (t.0 + s.cycles, t.1 + 1);
            let h: Vec<String> = s
                .periodic_history
                .iter()
                .map(|v| format!("{v:.1e}"))
                .collect();
            println!("  {what:<7} {} cycles  {}", s.cycles, h.join(" "));
        }
    }
    let mut t: Vec<_> = totals.into_iter().collect();
    t.sort();
    for (what, (c, n)) in t {
        println!(
            "mean cycles {what:<7} {:.2} ({n} points)",
            c as f64 / n as f64
        );
    }
    Ok(())
}
