//! What produced a `run`'s result: the `inputs` of `run --format json` (and the table's
//! `inputs:` line), so that a result file says which preset (by its text's hash), which heart
//! beat and which mesh it is of.

use super::run_args::{InitArg, RunArgs};
use super::CliError;
use crate::inflow::Inflow;
use crate::preset::{self, Scenario};
use crate::solver::SolverConfig;
use crate::study::case::fnv1a64;
use crate::units::m3s_to_mls;
use serde::Serialize;

/// The inputs of one run.
#[derive(Serialize)]
pub struct RunInputs<'a> {
    /// `--preset` as given: a built-in name or a file.
    pub preset: &'a str,
    /// `builtin:NAME`, or the file as given.
    pub preset_origin: String,
    /// FNV-1a 64 of the preset's TOML text, 16 hex digits (the hash a study's manifest keeps
    /// of its case); of the text before the command-line options below.
    pub preset_hash: String,
    /// The inflow model: `stevens`, `table` or `fourier`.
    pub inflow: &'static str,
    /// Cardiac period T [s].
    pub period_s: f64,
    /// Mean inflow Qmean over the cycle [ml/s].
    pub q_mean_ml_s: f64,
    /// Peak inflow Qmax of a Stevens inflow [ml/s] (null for the other models).
    pub q_max_ml_s: Option<f64>,
    /// The options that changed the preset, as given (`--period-s 0.7`, `--order 4`, ...).
    pub options: Vec<String>,
    /// Whether `--force` let values outside the physiological ranges run.
    pub forced: bool,
    /// The solver settings the run used, the preset's with the options applied: the mesh
    /// (`order`, `elements_per_m`, `adapt_order`), time stepping (`cfl`, `lts_levels`), the
    /// initial state, the periodic tolerance and the cycle cap.
    pub solver: &'a SolverConfig,
    /// The program that ran it.
    pub program_version: &'static str,
}

/// The text of a preset as `resolve` reads it, and where it is from.
fn preset_text(name_or_path: &str) -> Result<(String, Vec<u8>), CliError> {
    match preset::builtin(name_or_path) {
        Some(text) => Ok((format!("builtin:{name_or_path}"), text.as_bytes().to_vec())),
        None => std::fs::read(name_or_path)
            .map(|b| (name_or_path.to_string(), b))
            .map_err(|e| CliError::failed(format!("--preset {name_or_path}: {e}"))),
    }
}

/// The options of `a` that change the preset, as a command line gives them.
fn options(a: &RunArgs) -> Vec<String> {
    let init = a.init.map(|i| match i {
        InitArg::Windkessel => "windkessel",
        InitArg::Diastolic => "diastolic",
        InitArg::Plain => "plain",
    });
    let mut out: Vec<String> = [
        ("--period-s", a.period_s),
        ("--q-mean-ml-s", a.q_mean_ml_s),
        ("--q-max-ml-s", a.q_max_ml_s),
        ("--elements-per-m", a.elements_per_m),
    ]
    .iter()
    .filter_map(|(k, v)| v.map(|v| format!("{k} {v}")))
    .collect();
    out.extend(a.order.map(|o| format!("--order {o}")));
    out.extend(init.map(|i| format!("--init {i}")));
    if a.uniform_order {
        out.push("--uniform-order".into());
    }
    out
}

impl<'a> RunInputs<'a> {
    /// The inputs of a run of `sc` (the preset with `a`'s options applied).
    pub fn new(a: &'a RunArgs, sc: &'a Scenario) -> Result<Self, CliError> {
        let (origin, text) = preset_text(&a.preset)?;
        let (inflow, q_max) = match &sc.inflow {
            Inflow::Stevens(st) => ("stevens", Some(m3s_to_mls(st.q_max))),
            Inflow::Table(_) => ("table", None),
            Inflow::Fourier(_) => ("fourier", None),
        };
        Ok(RunInputs {
            preset: &a.preset,
            preset_origin: origin,
            preset_hash: format!("{:016x}", fnv1a64(&text)),
            inflow,
            period_s: sc.inflow.period(),
            q_mean_ml_s: m3s_to_mls(sc.inflow.mean()),
            q_max_ml_s: q_max,
            options: options(a),
            forced: a.force,
            solver: &sc.solver,
            program_version: env!("CARGO_PKG_VERSION"),
        })
    }

    /// The table's line.
    pub fn line(&self) -> String {
        format!(
            "inputs: {} inflow T = {} s, Qmean = {} ml/s{}; order {}, {} elements/m{}; preset {} \
             (fnv1a64 {}){}",
            self.inflow,
            self.period_s,
            self.q_mean_ml_s,
            self.q_max_ml_s
                .map_or(String::new(), |q| format!(", Qmax = {q} ml/s")),
            self.solver.order,
            self.solver.elements_per_m,
            if self.solver.adapt_order {
                ""
            } else {
                " (uniform order)"
            },
            self.preset_origin,
            self.preset_hash,
            if self.forced { "; --force" } else { "" }
        )
    }
}
