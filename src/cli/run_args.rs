//! The arguments of `pulsescope run` (a leaf: `run_cmd` runs them, `run_inputs` records them).

use super::Format;
use clap::Args;
use std::path::PathBuf;

/// Runs one deterministic simulation to its periodic state and prints every artery's
/// quantities: cycle-mean pressure, pulse pressure PP, area distensibility AD, reflection
/// magnitude RM (Parker-Jones wave separation, P_b/P_f) and the PP amplification AF relative to
/// artery 5 (right common carotid), all at the artery's midpoint over the last cycle.
#[derive(Args, Debug)]
pub struct RunArgs {
    /// Preset: a built-in name (network55, boileau-aortic-bifurcation, ...) or a TOML file.
    #[arg(long, visible_alias = "network", default_value = crate::preset::DEFAULT_NETWORK)]
    pub preset: String,
    /// Cardiac period T [s] (Stevens inflow presets only).
    #[arg(long, allow_hyphen_values = true, value_parser = super::number_arg)]
    pub period_s: Option<f64>,
    /// Mean cardiac output [ml/s] (Stevens inflow presets only).
    #[arg(long, allow_hyphen_values = true, value_parser = super::number_arg)]
    pub q_mean_ml_s: Option<f64>,
    /// Peak inflow [ml/s] (Stevens inflow presets only).
    #[arg(long, allow_hyphen_values = true, value_parser = super::number_arg)]
    pub q_max_ml_s: Option<f64>,
    /// Polynomial order p of the DG basis (1..=8).
    #[arg(long, value_parser = super::whole_arg)]
    pub order: Option<usize>,
    /// Mesh resolution in elements per metre (at least one element per vessel).
    #[arg(long, allow_hyphen_values = true, value_parser = super::number_arg)]
    pub elements_per_m: Option<f64>,
    /// Initial state.
    #[arg(long, value_enum)]
    pub init: Option<InitArg>,
    /// The same polynomial order in every vessel (by default vessels shorter than one target
    /// element run at the lowest order that keeps the target resolution h/p).
    #[arg(long)]
    pub uniform_order: bool,
    /// Output format.
    #[arg(long, value_enum, default_value = "table")]
    pub format: Format,
    /// Write the last-cycle midpoint waveforms of every artery to this CSV file.
    #[arg(long)]
    pub waveforms: Option<PathBuf>,
    /// Run inflow values outside the physiological ranges (T 0.3-2 s, Qmean 20-300 ml/s, Qmax
    /// 100-2000 ml/s), which are otherwise refused before the run.
    #[arg(long)]
    pub force: bool,

    /// Print every nominal value a case input can refer to (with its name in case files)
    /// instead of running.
    #[arg(long)]
    pub show_parameters: bool,
}

/// Initial state of a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum InitArg {
    /// Every vessel at the windkessel pressure R_T mean(Q) + p_v (Brault et al.).
    Windkessel,
    /// Every vessel at the two-element windkessel's end-diastolic pressure.
    Diastolic,
    /// A = A0, u = 0.
    Plain,
}
