//! A study as a Slurm job array: the sbatch script, the array of unfinished shards, and the
//! job id of a submission. Pure functions; `pulsescope slurm` (src/cli/slurm_cmd.rs) writes
//! and submits the script.
//!
//! Task `K` of an `N`-task array runs `pulsescope study ... --shard K/N` into the shared study
//! directory; shard K owns the grid points with `k % N == K` and appends to its own record
//! file (named by `study::store` from the shard's tag). A shard is finished when every point
//! it owns has a record (in any file), so a resubmission's `--array` lists only the unfinished task ids.

use super::invocation::{shell_quote, ShardArg, StudyInvocation, ThreadsArg, ARRAY_TASK_ID};
use super::runner::{Shard, Study};
use super::stats::PointResult;
use std::path::PathBuf;

/// What goes into the sbatch script.
#[derive(Clone, Debug, PartialEq)]
pub struct ArrayJob {
    /// Absolute path of the pulsescope executable the tasks run.
    pub exe: PathBuf,
    /// The case as the tasks pass it to `--case`: a built-in name or an absolute file path.
    pub case: String,
    /// The network as the tasks pass it to `--network` (`None`: the case's own).
    pub network: Option<String>,
    pub level: usize,
    /// Absolute study directory.
    pub dir: PathBuf,
    /// Shard count N (the array's task ids are 0..N).
    pub shards: usize,
    /// Task ids to run (a subset of 0..N; all on a first submission).
    pub tasks: Vec<usize>,
    pub job_name: String,
    pub partition: Option<String>,
    pub time: Option<String>,
    pub cpus_per_task: Option<usize>,
    /// Further sbatch options, one `#SBATCH` line each (e.g. `--mem=2G`, `--account=x`).
    pub extra: Vec<String>,
}

/// `--array` value of task ids: runs of consecutive ids as ranges (`0-3`, `1,3`, `0-2,5`).
pub fn array_spec(tasks: &[usize]) -> String {
    let mut t = tasks.to_vec();
    t.sort_unstable();
    t.dedup();
    let mut parts = Vec::new();
    let mut i = 0;
    while i < t.len() {
        let mut j = i;
        while j + 1 < t.len() && t[j + 1] == t[j] + 1 {
            j += 1;
        }
        parts.push(if j == i {
            t[i].to_string()
        } else {
            format!("{}-{}", t[i], t[j])
        });
        i = j + 1;
    }
    parts.join(",")
}

/// A value that cannot go into a script line.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error(
    "{field} = {value:?} is not allowed: text without control characters (a newline would start \
     another line of the sbatch script)"
)]
pub struct ScriptError {
    pub field: String,
    pub value: String,
}

/// Refuses a control character in any value the script writes into a line.
fn check_lines(job: &ArrayJob) -> Result<(), ScriptError> {
    let mut fields = vec![
        ("--job-name".to_string(), job.job_name.clone()),
        ("--case".to_string(), job.case.clone()),
        ("--out".to_string(), job.dir.display().to_string()),
        ("the executable".to_string(), job.exe.display().to_string()),
    ];
    fields.extend(
        job.network
            .iter()
            .map(|n| ("--network".to_string(), n.clone())),
    );
    fields.extend(
        job.partition
            .iter()
            .map(|p| ("--partition".to_string(), p.clone())),
    );
    fields.extend(job.time.iter().map(|t| ("--time".to_string(), t.clone())));
    fields.extend(
        job.extra
            .iter()
            .map(|o| ("--sbatch-opt".to_string(), o.clone())),
    );
    match fields
        .into_iter()
        .find(|(_, v)| crate::preset::printable(v).is_err())
    {
        Some((field, value)) => Err(ScriptError { field, value }),
        None => Ok(()),
    }
}

/// The sbatch script of an array job; refused if a value has a control character.
pub fn script(job: &ArrayJob) -> Result<String, ScriptError> {
    check_lines(job)?;
    let dir = job.dir.display().to_string();
    let mut s = String::from("#!/bin/bash\n");
    s.push_str(&format!("#SBATCH --job-name={}\n", job.job_name));
    s.push_str(&format!("#SBATCH --array={}\n", array_spec(&job.tasks)));
    s.push_str(&format!("#SBATCH --output={dir}/slurm-%A_%a.out\n"));
    if let Some(p) = &job.partition {
        s.push_str(&format!("#SBATCH --partition={p}\n"));
    }
    if let Some(t) = &job.time {
        s.push_str(&format!("#SBATCH --time={t}\n"));
    }
    if let Some(c) = job.cpus_per_task {
        s.push_str(&format!("#SBATCH --cpus-per-task={c}\n"));
    }
    for o in &job.extra {
        s.push_str(&format!("#SBATCH {o}\n"));
    }
    s.push_str(&format!(
        "# pulsescope study `{}` level {}: shard {ARRAY_TASK_ID} of {} per task.\n\
         # Resubmit with the same `pulsescope slurm` command: only unfinished shards run.\n",
        job.case, job.level, job.shards
    ));
    s.push_str("set -eu\n");
    s.push_str(&format!(
        "exec {} {}\n",
        shell_quote(&job.exe.display().to_string()),
        task(job).to_shell()
    ));
    Ok(s)
}

/// What each task runs: its shard of the study, on the task's CPUs.
pub fn task(job: &ArrayJob) -> StudyInvocation {
    StudyInvocation {
        case: job.case.clone(),
        network: job.network.clone(),
        level: Some(job.level),
        out: job.dir.clone(),
        shard: Some(ShardArg::ArrayTask { count: job.shards }),
        threads: Some(ThreadsArg::CpusPerTask),
        quiet: true,
        cold: false,
        batch: None,
    }
}

/// The job id in sbatch's answer: `Submitted batch job 123`, or `123` / `123;cluster` with
/// `--parsable`.
pub fn parse_job_id(stdout: &str) -> Option<u64> {
    for line in stdout.lines() {
        let line = line.trim();
        if let Some(rest) = line.strip_prefix("Submitted batch job ") {
            if let Ok(id) = rest.split_whitespace().next().unwrap_or("").parse() {
                return Some(id);
            }
        }
        if let Ok(id) = line.split(';').next().unwrap_or("").parse() {
            return Some(id);
        }
    }
    None
}

/// Shards of `count` that own a point without a result yet (finished: every point it owns
/// has a record, ok or failed).
pub fn unfinished_shards(study: &Study, points: &[PointResult], count: usize) -> Vec<usize> {
    let mut open = vec![false; count];
    for k in 0..study.grid.len() {
        if matches!(points.get(k), None | Some(PointResult::Missing)) {
            open[k % count] = true;
        }
    }
    (0..count).filter(|&i| open[i]).collect()
}

/// Points of a grid of `len` points owned by `shard`.
pub fn shard_points(len: usize, shard: Shard) -> usize {
    (0..len).filter(|&k| shard.owns(k)).count()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn job() -> ArrayJob {
        ArrayJob {
            exe: PathBuf::from("/opt/pulse scope/bin/pulsescope"),
            case: "/home/u/cases/inflow.toml".into(),
            network: None,
            level: 4,
            dir: PathBuf::from("/scratch/u/inflow"),
            shards: 8,
            tasks: (0..8).collect(),
            job_name: "pulsescope-inflow".into(),
            partition: Some("short".into()),
            time: Some("02:00:00".into()),
            cpus_per_task: Some(4),
            extra: vec!["--mem=2G".into(), "--account=uq".into()],
        }
    }

    #[test]
    fn the_script_has_the_array_options_and_the_shard_command() {
        let s = script(&job()).expect("a script");
        let expected = "#!/bin/bash
#SBATCH --job-name=pulsescope-inflow
#SBATCH --array=0-7
#SBATCH --output=/scratch/u/inflow/slurm-%A_%a.out
#SBATCH --partition=short
#SBATCH --time=02:00:00
#SBATCH --cpus-per-task=4
#SBATCH --mem=2G
#SBATCH --account=uq
# pulsescope study `/home/u/cases/inflow.toml` level 4: shard ${SLURM_ARRAY_TASK_ID} of 8 per task.
# Resubmit with the same `pulsescope slurm` command: only unfinished shards run.
set -eu
exec '/opt/pulse scope/bin/pulsescope' study --case /home/u/cases/inflow.toml --level 4 --out /scratch/u/inflow --shard \"${SLURM_ARRAY_TASK_ID}/8\" --threads \"${SLURM_CPUS_PER_TASK:-1}\" --quiet
";
        assert_eq!(s, expected);
        let mut j = job();
        j.tasks = vec![1, 3];
        j.partition = None;
        j.time = None;
        j.cpus_per_task = None;
        j.extra.clear();
        let s = script(&j).expect("a script");
        assert!(s.contains("#SBATCH --array=1,3\n"), "{s}");
        assert!(!s.contains("--partition") && !s.contains("--time="), "{s}");
    }

    /// A newline (or any control character) in a value that goes into a line is refused,
    /// naming the option.
    #[test]
    fn a_newline_in_an_option_is_refused() {
        let mut j = job();
        j.extra = vec!["--mem=2G\n#SBATCH --uid=0".into()];
        let e = script(&j).expect_err("refused");
        assert_eq!(e.field, "--sbatch-opt");
        assert!(e.to_string().contains("control characters"), "{e}");
        let mut j = job();
        j.partition = Some("short\rlong".into());
        assert_eq!(script(&j).expect_err("refused").field, "--partition");
        let mut j = job();
        j.dir = PathBuf::from("/scratch/a\nb");
        assert_eq!(script(&j).expect_err("refused").field, "--out");
    }

    #[test]
    fn array_specs_compress_runs() {
        assert_eq!(array_spec(&[0, 1, 2, 3]), "0-3");
        assert_eq!(array_spec(&[3, 1]), "1,3");
        assert_eq!(array_spec(&[0, 1, 2, 5, 7, 8]), "0-2,5,7-8");
        assert_eq!(array_spec(&[4]), "4");
    }

    #[test]
    fn job_ids_are_parsed() {
        assert_eq!(parse_job_id("Submitted batch job 4711\n"), Some(4711));
        assert_eq!(parse_job_id("12\n"), Some(12));
        assert_eq!(parse_job_id("12;cluster\n"), Some(12));
        assert_eq!(parse_job_id("sbatch: error: oops\n"), None);
    }
}
