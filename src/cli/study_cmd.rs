//! `pulsescope study`.
//!
//! ```text
//! pulsescope study --case inflow [--level 5] [--out studies/inflow] [--threads 2]
//! ```
//!
//! `study` runs (or resumes) a case into its study directory with a progress bar on stderr
//! and prints a summary.

use super::output::{default_threads, fmt_secs};
use super::progress::progress_loop;
use super::status::{read_notes, write_status};
use super::CliError;
use crate::study::case;
use crate::study::event::{Outcome, Summary};
use crate::study::invocation::{ShardArg, StudyInvocation, ThreadsArg};
use crate::study::stats::StudyStatistics;
use crate::study::store::{self, ReadReport, RunLogEntry, Store};
use crate::study::{Qoi, Shard, Study, StudyEvent};
use crate::uq::sobol::first_label;
use clap::Args;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;

/// Runs a study (sparse-grid UQ of a case) into a study directory, resuming it if present.
///
/// The case is a built-in (`inflow`, `proximal`, `proximal-distal`) or a case preset file (see
/// presets/cases/*.toml). Levels run one after the other through the nested Gauss-Patterson
/// grid; every finished sample is appended to the directory's record file at once, so a killed
/// study loses nothing and the same command resumes it. SIGTERM, SIGINT or SIGHUP stop it as a
/// cancel does: it says what is kept and how to resume, and exits with 128 + the signal's
/// number (a second signal ends it at once).
#[derive(Args, Debug)]
pub struct StudyArgs {
    #[command(flatten)]
    pub target: StudyTarget,
    /// Worker threads (default: available cores; at most a few per core).
    #[arg(long, value_parser = super::threads_arg)]
    pub threads: Option<usize>,
    /// No progress line.
    #[arg(long)]
    pub quiet: bool,
    /// Run only shard K of N (0 <= K < N): the grid points with index % N == K, at every
    /// level, appended to its own record file in DIR. Shards may run at once (e.g. a Slurm
    /// array, see `pulsescope slurm`); statistics need all of them: `pulsescope report DIR`.
    #[arg(long, value_name = "K/N", allow_hyphen_values = true)]
    pub shard: Option<String>,
    /// Start every run from the windkessel estimate instead of the periodic state of the
    /// nearest finished point of a lower level (for comparisons: a warm start needs fewer
    /// cycles and reaches the same periodic tolerance).
    #[arg(long)]
    pub cold: bool,
    /// Run up to K points of equal period in lockstep on one mesh (1..=64; default 1, one
    /// by one): the samples then differ from a point-by-point study's within the periodic
    /// tolerance, not bit for bit (README, Performance).
    #[arg(long, value_name = "K", value_parser = batch_arg)]
    pub batch: Option<usize>,
}

/// `--batch K`: a whole number in 1..=[`crate::study::batch::MAX_BATCH`].
fn batch_arg(s: &str) -> Result<usize, String> {
    let max = crate::study::batch::MAX_BATCH;
    let k = super::count_arg(s).map_err(|e| format!("{e} (1..={max} runs in a batch)"))?;
    match k {
        k if k > max => Err(format!(
            "`{s}` is not allowed: at most {max} runs in a batch (1..={max})"
        )),
        k => Ok(k),
    }
}

/// Which study: its case, target level and directory (shared by `study` and `slurm`).
#[derive(Args, Debug)]
pub struct StudyTarget {
    /// Case: inflow | proximal | proximal-distal | FILE.
    #[arg(long)]
    pub case: String,
    /// Target level (default: the case's grid.level; at most its grid.max_level; none for a
    /// case with grid.rule = "adaptive", which grows to its tolerance or budget).
    #[arg(long, value_parser = super::level_arg)]
    pub level: Option<usize>,
    /// Network to run the case on: a built-in network preset (network55-paper-beta,
    /// network55) or a preset file; default: the case's `network` key.
    #[arg(long)]
    pub network: Option<String>,
    /// Study directory (default: studies/<case name>, or studies/<case name>-<network> on
    /// another network than the case's own).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

impl StudyTarget {
    /// Loads the case, plans the study and names its directory.
    pub fn resolve(&self) -> Result<(Study, PathBuf), CliError> {
        let case = case::resolve_on(&self.case, self.network.as_deref())
            .map_err(|e| CliError::input(e.to_string()))?;
        let study = Study::new(case, self.level)?;
        let dir = match &self.out {
            Some(d) => d.clone(),
            None => PathBuf::from("studies").join(
                study
                    .case
                    .dir_name()
                    .map_err(|e| CliError::input(e.to_string()))?,
            ),
        };
        Ok((study, dir))
    }
}

pub fn study(a: &StudyArgs) -> Result<(), CliError> {
    let (stop, signal) = stop_on_signals()?;
    let shard = a
        .shard
        .as_deref()
        .map(|s| Shard::parse(s).map_err(|e| CliError::input(format!("--shard: {e}"))))
        .transpose()?;
    let (mut study, dir) = a.target.resolve()?;
    study.warm_start = !a.cold;
    study.batch = a.batch.unwrap_or(1);
    adaptive_checks(&study, shard)?;
    if let (Some(s), true) = (shard, study.batch > 1) {
        // A shard's batches would be cut from its own points, so its samples would depend on
        // the shard count (a study's samples depend on the grid alone).
        return Err(CliError::input(format!(
            "--batch {} with --shard {s}: not allowed together (a shard's batches would depend \
             on the shard count); leave one out",
            study.batch
        )));
    }
    let threads = a.threads.unwrap_or_else(default_threads);
    let (mut store, stored, rep) = Store::open(
        &dir,
        &study.case,
        study.level,
        study.grid.len(),
        shard.map(|s| s.file_tag()).as_deref(),
    )?;
    store::check_start_mode(&dir, &stored, study.warm_start)
        .map_err(|e| CliError::input(e.to_string()))?;
    let prior = study.points_from_store(&stored)?;
    let already = if study.case.adaptive.is_some() {
        stored.len()
    } else {
        prior
            .iter()
            .enumerate()
            .filter(|(k, p)| {
                shard.is_none_or(|s| s.owns(*k))
                    && !matches!(p, crate::study::stats::PointResult::Missing)
            })
            .count()
    };
    announce(&study, &dir, shard, threads, already, &rep);
    // A store from before network hashes: what it was computed on cannot be checked (a changed
    // network would be refused; see store::NetworkCheck).
    if already > 0 {
        if let Some(n) = store::NetworkCheck::of(store.manifest(), &study.case).note() {
            eprintln!("{n}");
        }
    }
    let (tx, rx) = std::sync::mpsc::channel::<StudyEvent>();
    let quiet = a.quiet;
    let progress = std::thread::spawn(move || progress_loop(rx, quiet));
    let result = crate::study::run_shard(&study, prior, &mut store, threads, &tx, &stop, shard);
    drop(tx);
    let _ = progress.join();
    let (summary, points) = result?;
    // One line per invocation: the wall-time history of the directory.
    let _ = store::append_run_log(
        &dir,
        &RunLogEntry {
            program_version: env!("CARGO_PKG_VERSION").into(),
            level: study.level,
            shard: shard.map(|s| s.to_string()),
            threads,
            outcome: summary.outcome,
            ran: summary.ran,
            resumed: summary.resumed,
            failed: summary.failed,
            wall_s: summary.wall_s,
        },
    );
    let (study, points) = adaptive_final(study, points, &dir)?;
    let st = study.statistics(&points)?;
    print_summary(&study, &dir, shard, &summary, &st);
    let resume = invocation(a, shard, &dir).to_shell();
    match (summary.outcome, signal.load(Ordering::SeqCst)) {
        (Outcome::Cancelled, 0) => Err(CliError::failed(format!(
            "the study was cancelled; resume it with `pulsescope {resume}`"
        ))),
        (Outcome::Cancelled, sig) => Err(CliError {
            code: 128 + sig as i32,
            message: format!(
                "stopped by {}: {} of {} points are kept in {} (every finished sample; the runs \
                 in progress were dropped). Resume with `pulsescope {resume}`",
                signal_hook::low_level::signal_name(sig as i32).unwrap_or("a signal"),
                summary.ran + summary.resumed,
                summary.total,
                dir.display()
            ),
        }),
        _ => Ok(()),
    }
}

/// What an adaptive study refuses, before the store is touched (the runner refuses it too):
/// a shard of more than one, and batches.
fn adaptive_checks(study: &Study, shard: Option<Shard>) -> Result<(), CliError> {
    if study.case.adaptive.is_none() {
        return Ok(());
    }
    crate::study::adaptive_run::check_shard(shard)?;
    if study.batch > 1 {
        return Err(CliError::input(format!(
            "--batch {}: not for a case with grid.rule = \"adaptive\" (its generations run \
             point by point; leave --batch out)",
            study.batch
        )));
    }
    Ok(())
}

/// The study and points the summary is of: an adaptive study's grid grew while it ran, so
/// they are those of its store (and its grid's line goes to stderr).
fn adaptive_final(
    study: Study,
    points: Vec<crate::study::stats::PointResult>,
    dir: &Path,
) -> Result<(Study, Vec<crate::study::stats::PointResult>), CliError> {
    if study.case.adaptive.is_none() {
        return Ok((study, points));
    }
    let d = store::open(dir)?;
    let c = d.read()?;
    let r = crate::study::adaptive_run::replay(&d.study.case, &c.samples)?;
    let inputs = d.study.case.input_names();
    eprintln!("{}", crate::study::adaptive_run::describe(&r.grid, &inputs));
    Ok((d.study, c.points))
}

/// The signals that stop a study: the first one stops it as a cancel does (the runs in
/// progress are dropped, every finished sample is on disk), a second one ends the process at
/// once (the signal's default action).
const STOP_SIGNALS: [i32; 3] = [
    signal_hook::consts::SIGTERM,
    signal_hook::consts::SIGINT,
    signal_hook::consts::SIGHUP,
];

/// Handles [`STOP_SIGNALS`]: the flag a signal sets, and the number of the signal.
fn stop_on_signals() -> Result<(Arc<AtomicBool>, Arc<AtomicUsize>), CliError> {
    use signal_hook::flag;
    let stop = Arc::new(AtomicBool::new(false));
    let which = Arc::new(AtomicUsize::new(0));
    for sig in STOP_SIGNALS {
        // In this order: the default action only if an earlier signal set the flag already.
        flag::register_conditional_default(sig, Arc::clone(&stop))
            .and_then(|_| flag::register_usize(sig, Arc::clone(&which), sig as usize))
            .and_then(|_| flag::register(sig, Arc::clone(&stop)))
            .map_err(|e| CliError::failed(format!("cannot handle signal {sig}: {e}")))?;
    }
    Ok((stop, which))
}

/// The invocation `a` is, with its shard parsed and its directory resolved to `dir`: what
/// resumes this study.
pub(super) fn invocation(a: &StudyArgs, shard: Option<Shard>, dir: &Path) -> StudyInvocation {
    StudyInvocation {
        case: a.target.case.clone(),
        network: a.target.network.clone(),
        level: a.target.level,
        out: dir.to_path_buf(),
        shard: shard.map(ShardArg::Fixed),
        threads: a.threads.map(ThreadsArg::Count),
        quiet: a.quiet,
        cold: a.cold,
        batch: a.batch.filter(|&k| k > 1),
    }
}

/// What is about to run, on stderr.
fn announce(
    study: &Study,
    dir: &Path,
    shard: Option<Shard>,
    threads: usize,
    already: usize,
    rep: &ReadReport,
) {
    let grid = match study.case.adaptive {
        Some(s) => format!(
            "adaptive grid (tolerance {:e}, budget {} runs)",
            s.tolerance, s.budget
        ),
        None => format!("level {}: {} points", study.level, study.grid.len()),
    };
    eprintln!(
        "study `{}` (id {}) {grid} in {} dimensions{}, {} threads; writing to {}",
        study.case.name,
        study.id,
        study.case.dim(),
        shard.map_or(String::new(), |s| format!(
            ", shard {s} ({} points)",
            crate::study::slurm::shard_points(study.grid.len(), s)
        )),
        threads,
        dir.display()
    );
    if already > 0 {
        eprintln!(
            "resuming: {already} finished samples found{}",
            if rep.torn > 0 {
                format!(", {} torn last record discarded", rep.torn)
            } else {
                String::new()
            }
        );
    }
    for n in read_notes(rep, 10) {
        eprintln!("{n}");
    }
    if let Some(f) = study.case.field.as_ref() {
        eprintln!(
            "c0 field over arteries {:?}: l = {:.3} m, Cl = {:.3} m, {} modes keep {:.1} % of the variance{}",
            f.arteries,
            f.length_m,
            f.corr_length_m,
            f.modes,
            100.0 * f.variance_fraction(),
            if f.applied { "" } else { " (used only to match the c0 input)" }
        );
    }
}

/// The summary of a finished (or stopped) study, on stdout.
fn print_summary(
    study: &Study,
    dir: &Path,
    shard: Option<Shard>,
    summary: &Summary,
    st: &StudyStatistics,
) {
    let mut out = std::io::stdout().lock();
    let _ = writeln!(
        out,
        "study `{}`{} in {}: {:?}; ran {} samples in {} ({} resumed), {} failed, {} of {} points",
        study.case.name,
        shard.map_or(String::new(), |s| format!(" shard {s}")),
        dir.display(),
        summary.outcome,
        summary.ran,
        fmt_secs(summary.wall_s),
        summary.resumed,
        summary.failed,
        summary.ran + summary.resumed,
        summary.total
    );
    if summary.ran > 0 {
        let _ = writeln!(
            out,
            "wall time {:.1} s, {:.2} samples/s",
            summary.wall_s,
            summary.ran as f64 / summary.wall_s
        );
        let _ = writeln!(
            out,
            "cycles {} ({:.2} a sample), {} of {} samples warm-started",
            summary.cycles,
            summary.cycles as f64 / summary.ran.max(1) as f64,
            summary.warm_started,
            summary.ran
        );
    }
    let _ = write_status(&mut out, st);
    if let Some(s) = &st.statistics {
        let pp = Qoi::Pp;
        let _ = writeln!(
            out,
            "\n{} by group at level {} ({}):",
            pp.label(),
            s.level,
            pp.unit().symbol()
        );
        let q = s
            .groups
            .first()
            .and_then(|g| g.quantities.iter().position(|q| q.qoi == pp));
        if let Some(qi) = q {
            for g in &s.groups {
                let e = &g.quantities[qi];
                let _ = writeln!(
                    out,
                    "  {:<20} mean {:7.2}  std {:6.2}  {}",
                    g.name,
                    pp.to_display(e.stats.mean),
                    pp.to_display(e.stats.std),
                    named_indices(&s.inputs, &e.stats.first)
                );
            }
        }
    }
    let _ = writeln!(
        out,
        "\nfull statistics: pulsescope report {}",
        dir.display()
    );
}

/// First-order indices with their inputs' names: `S1_T 0.123  S1_Qmean 0.045 ...`.
pub(super) fn named_indices(inputs: &[String], first: &[f64]) -> String {
    inputs
        .iter()
        .zip(first)
        .map(|(n, v)| format!("{} {v:.3}", first_label(n)))
        .collect::<Vec<_>>()
        .join("  ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cli::{Cli, Command};
    use clap::Parser;

    /// Every [`StudyInvocation`] field survives its arguments parsed back by the command line's
    /// own parser: a flag renamed on either side fails here.
    #[test]
    fn an_invocation_parses_back_to_itself() {
        let base = StudyInvocation {
            case: "inflow".into(),
            network: None,
            level: None,
            out: PathBuf::from("studies/inflow"),
            shard: None,
            threads: None,
            quiet: false,
            cold: false,
            batch: None,
        };
        let full = StudyInvocation {
            case: "/cases/my case.toml".into(),
            network: Some("network55-paper-beta".into()),
            level: Some(4),
            out: PathBuf::from("/scratch/u/a dir"),
            shard: Some(ShardArg::Fixed(Shard::new(2, 5).expect("shard"))),
            threads: Some(ThreadsArg::Count(3)),
            quiet: true,
            cold: true,
            batch: Some(4),
        };
        for inv in [base, full] {
            let args = inv.to_args();
            let cli = Cli::try_parse_from(std::iter::once("pulsescope".to_string()).chain(args))
                .unwrap_or_else(|e| panic!("{inv:?}: {e}"));
            let Some(Command::Study(a)) = cli.command else {
                panic!("{inv:?} is not a study command");
            };
            let shard = a
                .shard
                .as_deref()
                .map(|s| Shard::parse(s).expect("a shard"));
            let dir = a.target.out.clone().expect("--out");
            assert_eq!(invocation(&a, shard, &dir), inv);
        }
    }
}
