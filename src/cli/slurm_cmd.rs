//! `pulsescope slurm`: a study as a Slurm job array, one shard per task.
//!
//! ```text
//! pulsescope slurm --case inflow --level 5 --out /scratch/inflow --shards 16 \
//!     [--partition P] [--time 02:00:00] [--cpus-per-task 4] [--sbatch-opt=--mem=2G]... [--dry-run]
//! ```
//!
//! Creates the study directory (manifest), writes the array script into it and submits it with
//! `sbatch --parsable`, printing the job id. The same command again submits only the shards
//! whose points are not all recorded yet; with none left it says so and submits nothing.

use super::study_cmd::StudyTarget;
use super::CliError;
use crate::study::slurm::{self, ArrayJob};
use crate::study::store;
use clap::Args;
use std::path::{Path, PathBuf};

/// Runs a study as a Slurm job array: task K runs `pulsescope study --shard K/N` into the
/// shared study directory. Submitting again runs only the shards that did not finish.
#[derive(Args, Debug)]
pub struct SlurmArgs {
    /// The study; its directory is shared by the tasks.
    #[command(flatten)]
    pub target: StudyTarget,
    /// Number of shards N = array tasks (task ids 0..N).
    #[arg(long)]
    pub shards: usize,
    /// sbatch --partition.
    #[arg(long)]
    pub partition: Option<String>,
    /// sbatch --time (e.g. 02:00:00).
    #[arg(long, allow_hyphen_values = true, value_parser = super::slurm_time_arg)]
    pub time: Option<String>,
    /// sbatch --cpus-per-task; each task uses that many threads.
    #[arg(long, value_parser = super::count_arg)]
    pub cpus_per_task: Option<usize>,
    /// sbatch --job-name (default: pulsescope-<case name>).
    #[arg(long)]
    pub job_name: Option<String>,
    /// A further sbatch option, one #SBATCH line each (repeatable: --sbatch-opt=--mem=2G).
    #[arg(long = "sbatch-opt", value_name = "OPT", allow_hyphen_values = true)]
    pub sbatch_opt: Vec<String>,
    /// Print the script; write and submit nothing.
    #[arg(long)]
    pub dry_run: bool,
}

fn absolute(p: &Path) -> Result<PathBuf, CliError> {
    std::path::absolute(p).map_err(|e| CliError::failed(format!("{}: {e}", p.display())))
}

pub fn slurm(a: &SlurmArgs) -> Result<(), CliError> {
    if a.shards == 0 {
        return Err(CliError::input(
            "--shards 0: the number of shards (array tasks) must be at least 1",
        ));
    }
    let (study, dir) = a.target.resolve()?;
    if study.case.adaptive.is_some() {
        return Err(CliError::input(format!(
            "case `{}` has grid.rule = \"adaptive\": an adaptive study cannot be sharded into \
             an array (each generation's points depend on every value before it, so the tasks \
             would wait for each other at every generation); run it with `pulsescope study \
             --case {}` (its runs spread over --threads)",
            study.case.name, a.target.case
        )));
    }
    let dir = absolute(&dir)?;
    // The tasks get an absolute case path (a file) or the built-in name.
    let case = &a.target.case;
    let case_arg = if Path::new(case).is_file() {
        absolute(Path::new(case))?.display().to_string()
    } else {
        case.clone()
    };
    let exe = std::env::current_exe()
        .map_err(|e| CliError::failed(format!("the path of this executable: {e}")))?;
    // What is finished already (nothing, for a new directory).
    let stored = if store::is_study_dir(&dir) {
        if !a.dry_run {
            // Refuses another case's directory before anything is submitted.
            store::init(&dir, &study.case, study.level, study.grid.len())?;
        }
        store::read_samples(&dir)?.0
    } else {
        Vec::new()
    };
    let points = study
        .points_from_store(&stored)
        .map_err(|e| CliError::failed(e.to_string()))?;
    let tasks = slurm::unfinished_shards(&study, &points, a.shards);
    if tasks.is_empty() {
        println!(
            "all {} shards of study `{}` level {} in {} are finished: nothing to submit \
             (statistics: pulsescope report {})",
            a.shards,
            study.case.name,
            study.level,
            dir.display(),
            dir.display()
        );
        return Ok(());
    }
    let job = ArrayJob {
        exe,
        case: case_arg,
        network: a.target.network.clone(),
        level: study.level,
        dir: dir.clone(),
        shards: a.shards,
        tasks: tasks.clone(),
        job_name: a
            .job_name
            .clone()
            .unwrap_or_else(|| format!("pulsescope-{}", study.case.name)),
        partition: a.partition.clone(),
        time: a.time.clone(),
        cpus_per_task: a.cpus_per_task,
        extra: a.sbatch_opt.clone(),
    };
    let text = slurm::script(&job).map_err(|e| CliError::input(e.to_string()))?;
    if a.dry_run {
        print!("{text}");
        return Ok(());
    }
    store::init(&dir, &study.case, study.level, study.grid.len())?;
    let script = store::write_slurm_script(&dir, &text)?;
    let id = sbatch(&script)?;
    eprintln!(
        "submitted {} of {} shards (--array={}) of study `{}` level {} into {}",
        tasks.len(),
        a.shards,
        slurm::array_spec(&tasks),
        study.case.name,
        study.level,
        dir.display()
    );
    eprintln!(
        "follow it: squeue -j {id}; pulsescope report {d}; pulsescope tui --watch {d}",
        d = dir.display()
    );
    println!("{id}");
    Ok(())
}

/// Submits the script with `sbatch --parsable`; returns the job id.
fn sbatch(script: &Path) -> Result<u64, CliError> {
    let out = std::process::Command::new("sbatch")
        .arg("--parsable")
        .arg(script)
        .output()
        .map_err(|e| {
            CliError::failed(format!(
                "cannot run sbatch ({e}): is this a Slurm login node? The script is {}",
                script.display()
            ))
        })?;
    let stdout = String::from_utf8_lossy(&out.stdout);
    if !out.status.success() {
        return Err(CliError::failed(format!(
            "sbatch {} failed ({}): {}{}",
            script.display(),
            out.status,
            String::from_utf8_lossy(&out.stderr).trim(),
            stdout.trim()
        )));
    }
    let id = slurm::parse_job_id(&stdout).ok_or_else(|| {
        CliError::failed(format!(
            "sbatch gave no job id: {}",
            (stdout.to_string() + &String::from_utf8_lossy(&out.stderr)).trim()
        ))
    })?;
    Ok(id)
}
