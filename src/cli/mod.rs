//! Headless commands. Progress goes to stderr; results to stdout as a table, JSON or CSV.

use crate::study::{case, Qoi, StoreError, StudyError};
use clap::{Parser, Subcommand};

pub mod compare_cmd;
pub mod export_cmd;
pub mod figures_cmd;
pub mod output;
mod parameters;
mod plausible;
pub mod predict_cmd;
mod progress;
pub mod report_cmd;
mod report_convergence;
mod run_args;
pub mod run_cmd;
mod run_inputs;
pub mod scan_cmd;
pub mod slurm_cmd;
mod status;
pub mod study_cmd;
pub mod tui_cmd;
pub mod uq_cmd;

/// A command-line failure: the message to print and the process exit code.
#[derive(Debug)]
pub struct CliError {
    pub message: String,
    pub code: i32,
}

impl CliError {
    /// A usage or input error (exit code 2).
    pub fn input(message: impl Into<String>) -> Self {
        CliError {
            message: message.into(),
            code: 2,
        }
    }

    /// A failure while computing (exit code 1).
    pub fn failed(message: impl Into<String>) -> Self {
        CliError {
            message: message.into(),
            code: 1,
        }
    }
}

impl From<StoreError> for CliError {
    /// A directory that is not (or not this) study, or a resume in another start mode, is the
    /// user's input (exit code 2); anything else failed while reading or writing (1).
    fn from(e: StoreError) -> Self {
        match e {
            StoreError::NotAStudy { dir } => CliError::input(not_a_study(&dir)),
            StoreError::DifferentCase(_)
            | StoreError::DifferentNetwork { .. }
            | StoreError::StartMode { .. } => CliError::input(e.to_string()),
            _ => CliError::failed(e.to_string()),
        }
    }
}

/// Why `dir` cannot be read as a study (it is missing, or has no manifest), and the `study`
/// command that would make it one: with the built-in case its name is (`studies/proximal`),
/// else the first built-in case, naming the others.
fn not_a_study(dir: &str) -> String {
    let path = std::path::Path::new(dir);
    let named = path
        .file_name()
        .and_then(|n| n.to_str())
        .and_then(|n| case::BUILTIN.iter().find(|c| **c == n));
    let case = named.copied().unwrap_or(case::BUILTIN[0]);
    let command = crate::study::invocation::StudyInvocation {
        case: case.to_string(),
        network: None,
        level: None,
        out: path.to_path_buf(),
        shard: None,
        threads: None,
        quiet: false,
        cold: false,
        batch: None,
    }
    .to_shell();
    let what = if path.is_dir() {
        "it has no manifest.json"
    } else if path.exists() {
        "it is not a directory"
    } else {
        "there is no such directory"
    };
    let cases = if named.is_some() {
        String::new()
    } else {
        format!(" (--case: {} or a case file)", case::BUILTIN.join(", "))
    };
    format!(
        "{dir} is not a study directory: {what}; run a study into it first: `pulsescope \
         {command}`{cases}"
    )
}

impl From<StudyError> for CliError {
    /// A case or store that cannot be used is the user's input (exit code 2); a failure while
    /// computing is 1.
    fn from(e: StudyError) -> Self {
        match e {
            StudyError::Case(_) | StudyError::Store(_) => CliError::input(e.to_string()),
            _ => CliError::failed(e.to_string()),
        }
    }
}

impl std::fmt::Display for CliError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

/// The value parser of `--qoi`: the names of [`Qoi::ALL`] (each with its description in
/// `--help`), so the choices are the quantities themselves and never a copy of them.
pub fn qoi_parser() -> impl clap::builder::TypedValueParser<Value = Qoi> {
    use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
    PossibleValuesParser::new(Qoi::ALL.map(|q| PossibleValue::new(q.name()).help(q.description())))
        .try_map(|s: String| {
            Qoi::from_name(&s).ok_or_else(|| format!("`{s}` is not a quantity: {}", Qoi::names()))
        })
}

/// `--threads`, `--cpus-per-task`: a whole number >= 1. Zero is refused rather than
/// silently taken as 1 (a researcher who typed 0 meant something else).
pub fn count_arg(s: &str) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(0) => Err("0 is not allowed: expected a whole number >= 1".into()),
        Ok(n) => Ok(n),
        Err(_) => Err(format!(
            "`{s}` is not allowed: expected a whole number >= 1"
        )),
    }
}

/// The most worker threads per available core (`--threads`): more only adds switching
/// between threads (the runs are CPU-bound), and 10 000 threads took a one-point study over a
/// minute.
pub const THREADS_PER_CORE: usize = 8;

/// `--threads`: a whole number from 1 to [`THREADS_PER_CORE`] times the available cores.
pub fn threads_arg(s: &str) -> Result<usize, String> {
    let n = count_arg(s)?;
    let cores = output::default_threads();
    let max = THREADS_PER_CORE * cores;
    if n > max {
        return Err(format!(
            "`{s}` is not allowed: at most {max} threads ({THREADS_PER_CORE} per core, {cores} \
             cores available here)"
        ));
    }
    Ok(n)
}

/// `--order` and other whole numbers that may be 0 (their command checks the range).
pub fn whole_arg(s: &str) -> Result<usize, String> {
    s.trim()
        .parse::<usize>()
        .map_err(|_| format!("`{s}` is not allowed: expected a whole number (0, 1, 2, ...)"))
}

/// A number option (`--period-s`, `--elements-per-m`, ...): any number the command then
/// checks against its range; words are refused here with what is expected.
pub fn number_arg(s: &str) -> Result<f64, String> {
    s.trim()
        .parse::<f64>()
        .map_err(|_| format!("`{s}` is not allowed: expected a number (e.g. 0.86 or 1e-3)"))
}

/// `--level`: a whole number >= 1 (the case then says how large it may be).
pub fn level_arg(s: &str) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(n) if n >= 1 => Ok(n),
        _ => Err(format!(
            "`{s}` is not allowed: expected a grid level, a whole number from 1 up to the \
             case's grid.max_level"
        )),
    }
}

/// `--time` of `slurm`: one of sbatch's time-limit forms, checked here so that a typo is
/// reported before a script is written (sbatch would refuse the job only at submission).
pub fn slurm_time_arg(s: &str) -> Result<String, String> {
    let digits = |t: &str| !t.is_empty() && t.len() <= 6 && t.bytes().all(|b| b.is_ascii_digit());
    let clock = |t: &str, max: usize| {
        let parts: Vec<&str> = t.split(':').collect();
        parts.len() <= max && parts.iter().all(|p| digits(p))
    };
    let ok = match s.split_once('-') {
        Some((days, rest)) => digits(days) && clock(rest, 3),
        None => clock(s, 3),
    };
    if ok {
        Ok(s.to_string())
    } else {
        Err(format!(
            "`{s}` is not allowed: expected a Slurm time limit: MINUTES, MINUTES:SECONDS, \
             HOURS:MINUTES:SECONDS, DAYS-HOURS, DAYS-HOURS:MINUTES or DAYS-HOURS:MINUTES:SECONDS \
             (e.g. 02:00:00)"
        ))
    }
}

/// Output format of a command.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum, Default)]
pub enum Format {
    #[default]
    Table,
    Json,
    Csv,
}

/// The command line. Without a command it opens the workbench, so the workbench's options
/// (`--color`, `--no-mouse`, `--studies`, ...) are accepted before any command too, as
/// `pulsescope tui` takes them; with a command they are refused (they would do nothing).
#[derive(Parser, Debug)]
#[command(
    name = "pulsescope",
    version,
    about = "Uncertainty quantification of pulse-wave propagation in the 55-artery human arterial tree",
    args_conflicts_with_subcommands = true
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
    /// The workbench's options, for `pulsescope` with no command.
    #[command(
        flatten,
        next_help_heading = "Workbench (no command; the same as `pulsescope tui`)"
    )]
    pub workbench: tui_cmd::TuiArgs,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// One deterministic run to the periodic state: per-artery mean pressure, PP, AD, RM, AF.
    Run(run_cmd::RunArgs),
    /// Compare the benchmark presets with the reference data of Boileau et al. (2015).
    Validate(run_cmd::ValidateArgs),
    /// Run (or resume) a study: a case's sparse grid of runs, level by level, on a thread pool.
    Study(study_cmd::StudyArgs),
    /// Run a study as a Slurm job array (one shard per task); again: only unfinished shards.
    Slurm(slurm_cmd::SlurmArgs),
    /// Statistics of a study directory: per artery and group mean, std, Sobol' indices.
    Report(report_cmd::ReportArgs),
    /// The study's polynomial-chaos surrogate at given inputs: every artery's PP, AD, RM, ...
    Predict(predict_cmd::PredictArgs),
    /// The paper's figures of a study directory (SVG or PNG) with an index of captions.
    Figures(figures_cmd::FiguresArgs),
    /// A study directory's data as CSV: inputs and quantities per run, waveforms, or the
    /// waveforms' mean and std band.
    Export(export_cmd::ExportArgs),
    /// The terminal workbench (also what `pulsescope` with no command opens).
    Tui(tui_cmd::TuiArgs),
    /// Sweep one or two parameters of the deterministic model.
    Scan(scan_cmd::ScanArgs),
    /// Sparse-grid (or tensor) design: points and weights, one row per point.
    Design(uq_cmd::DesignArgs),
    /// Polynomial-chaos analysis of model outputs on a design: moments, Sobol' indices,
    /// correlations.
    Analyze(uq_cmd::AnalyzeArgs),
}

/// Runs the parsed command line.
pub fn dispatch(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Some(Command::Run(a)) => run_cmd::run(&a),
        Some(Command::Validate(a)) => run_cmd::validate(&a),
        Some(Command::Study(a)) => study_cmd::study(&a),
        Some(Command::Slurm(a)) => slurm_cmd::slurm(&a),
        Some(Command::Report(a)) => match &a.compare {
            Some(b) => compare_cmd::compare(&a, b),
            None => report_cmd::report(&a),
        },
        Some(Command::Predict(a)) => predict_cmd::predict(&a),
        Some(Command::Figures(a)) => figures_cmd::figures(&a),
        Some(Command::Export(a)) => export_cmd::export(&a),
        Some(Command::Tui(a)) => tui_cmd::tui(&a),
        Some(Command::Scan(a)) => scan_cmd::scan(&a),
        Some(Command::Design(a)) => uq_cmd::design(&a),
        Some(Command::Analyze(a)) => uq_cmd::analyze(&a),
        None => tui_cmd::tui(&cli.workbench),
    }
}
