//! Synthetic study stores: the records of a case's grid with values given by a function of the
//! reference point (no solver run), written through the store's own writer, so that `report`,
//! `figures` and the paper scorer read them as they read a real study. Tests of statistics
//! whose exact values are known (a polynomial the grid resolves, a kinked function) use them.
#![allow(dead_code)]

use pulsescope::study::case;
use pulsescope::study::record::{QoiValues, SampleOutcome, SampleOutput, SampleRecord, Waveforms};
use pulsescope::study::{Qoi, Store, Study};
use std::path::Path;

/// The value of quantity `q` at vessel index `a` of a run at reference point `xi` (SI units).
pub type Model<'a> = &'a dyn Fn(Qoi, usize, &[f64]) -> f64;

/// Writes the points of levels `1..=levels` of `case_text`'s grid (at the case's level) into a
/// new store at `dir`, each with the values `model` gives; returns the study.
pub fn write_store(dir: &Path, case_text: &str, levels: usize, model: Model<'_>) -> Study {
    write_store_with_waves(dir, case_text, levels, model, &|_| {
        (Vec::new(), Vec::new(), Vec::new())
    })
}

/// The last-cycle waveforms (p, Q, A) of a run at reference point `xi`, artery by artery,
/// each artery's phases together (`Waveforms`' layout).
pub type Waves<'a> = &'a dyn Fn(&[f64]) -> (Vec<f32>, Vec<f32>, Vec<f32>);

/// [`write_store`] with the waveforms `waves` gives each run.
pub fn write_store_with_waves(
    dir: &Path,
    case_text: &str,
    levels: usize,
    model: Model<'_>,
    waves: Waves<'_>,
) -> Study {
    let _ = std::fs::remove_dir_all(dir);
    let c = case::parse(case_text, "synthetic.toml", None).expect("synthetic case parses");
    let study = Study::new(c, None).expect("synthetic study");
    let n = study.ctx.points_at(levels.min(study.level));
    let (mut store, _, _) = Store::open(
        dir,
        &study.case,
        study.level,
        study.grid.points().len() / study.case.dim(),
        None,
    )
    .expect("open the synthetic store");
    let arteries = study.case.scenario.network.vessels.len();
    for k in 0..n {
        let xi = study.grid.point(k).to_vec();
        let quantities = study
            .case
            .quantities
            .iter()
            .map(|&qoi| QoiValues {
                qoi,
                values: (0..arteries).map(|a| model(qoi, a, &xi)).collect(),
            })
            .collect();
        let (p, q, a) = waves(&xi);
        let rec = SampleRecord {
            index: k,
            key: study.key_text(k),
            level: study.first_level(k),
            inputs: study.case.physical(&xi),
            xi,
            outcome: SampleOutcome::Ok(SampleOutput {
                cycles: 3,
                converged: true,
                periodic_error: 1e-4,
                elapsed_s: 0.0,
                quantities,
                waveforms: Waveforms {
                    samples_per_cycle: study.case.waveform_samples,
                    period_s: 0.86,
                    p,
                    q,
                    a,
                },
                state: None,
                warm_from: None,
                warm_refused: None,
                warm_weights: Vec::new(),
            }),
        };
        store.append(&rec).expect("append a synthetic record");
    }
    study
}

/// A two-input case (T, Qmean) on network55 at `level`, PCE order `order`, keeping
/// `quantities` (TOML list items, e.g. `"p_mean", "pp"`).
pub fn two_input_case(name: &str, level: usize, order: usize, quantities: &str) -> String {
    format!(
        r#"name = "{name}"
network = "network55"
[grid]
level = {level}
[pce]
order = {order}
[output]
quantities = [{quantities}]
waveform_samples = 16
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
[solver]
elements_per_m = 5.0
periodic_tolerance = 1e-2
max_cycles = 8
"#
    )
}
