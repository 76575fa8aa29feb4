//! The directory's other files: the run log, the Slurm script, the detached study's log.

use super::{io_err, StoreError, DETACHED_LOG, RUN_LOG, SLURM_SCRIPT};
use crate::study::event::Outcome;
use serde::Serialize;
use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};

/// One line of the run log: what one invocation of a study did.
///
/// The fields are in alphabetical order, the order the log has always had.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RunLogEntry {
    pub failed: usize,
    pub level: usize,
    pub outcome: Outcome,
    pub program_version: String,
    pub ran: usize,
    pub resumed: usize,
    /// `K/N` of a shard.
    pub shard: Option<String>,
    pub threads: usize,
    /// Wall time of the invocation [s].
    pub wall_s: f64,
}

/// Appends one line to the directory's run log (its wall-time history).
pub fn append_run_log(dir: &Path, entry: &RunLogEntry) -> Result<(), StoreError> {
    let path = dir.join(RUN_LOG);
    let line = serde_json::to_string(entry).map_err(|e| io_err(&path, e))?;
    OpenOptions::new()
        .create(true)
        .append(true)
        .open(&path)
        .and_then(|mut f| writeln!(f, "{line}"))
        .map_err(|e| io_err(&path, e))
}

/// The largest `runs.jsonl` read (a line is ~200 bytes: over 80 000 invocations).
const RUN_LOG_MAX: u64 = 16 << 20;

/// The summed wall time [s] of every invocation in the directory's run log (0 without one).
pub fn run_log_wall_s(dir: &Path) -> Result<f64, StoreError> {
    let path = dir.join(RUN_LOG);
    if !path.exists() {
        return Ok(0.0);
    }
    super::read::regular_file(&path).map_err(|e| io_err(&path, e))?;
    // One short line per invocation: a log larger than this bound is not one.
    let len = std::fs::metadata(&path)
        .map_err(|e| io_err(&path, e))?
        .len();
    if len > RUN_LOG_MAX {
        return Err(io_err(
            &path,
            format!("{len} bytes, more than a run log can be ({RUN_LOG_MAX} bytes at most)"),
        ));
    }
    let text = std::fs::read_to_string(&path).map_err(|e| io_err(&path, e))?;
    let mut sum = 0.0;
    for line in text.lines().filter(|l| !l.trim().is_empty()) {
        let v: serde_json::Value = serde_json::from_str(line).map_err(|e| io_err(&path, e))?;
        sum += v["wall_s"]
            .as_f64()
            .ok_or_else(|| io_err(&path, format!("a line without a number `wall_s`: {line}")))?;
    }
    Ok(sum)
}

/// Writes the Slurm array script into the directory; returns its path.
pub fn write_slurm_script(dir: &Path, text: &str) -> Result<PathBuf, StoreError> {
    let path = dir.join(SLURM_SCRIPT);
    std::fs::write(&path, text).map_err(|e| io_err(&path, e))?;
    Ok(path)
}

/// Opens (creating `dir` if needed) the log of a detached study in `dir` for appending: the
/// output of a `pulsescope study` started by the workbench to outlive its session. Returns
/// the path and the file.
pub fn detached_log(dir: &Path) -> Result<(PathBuf, File), StoreError> {
    std::fs::create_dir_all(dir).map_err(|e| io_err(dir, e))?;
    let path = dir.join(DETACHED_LOG);
    let file = OpenOptions::new()
        .create(true)
        .append(true)
        .open(&path)
        .map_err(|e| io_err(&path, e))?;
    Ok((path, file))
}

/// The last non-empty line of the log of a detached study in `dir` (its error, if it
/// stopped), read from at most its last 64 kB.
pub fn detached_log_tail(dir: &Path) -> Option<String> {
    use std::io::{Read, Seek, SeekFrom};
    // A regular file only (a FIFO here would block the detach thread), its last 64 KiB.
    let path = dir.join(DETACHED_LOG);
    super::read::regular_file(&path).ok()?;
    let mut f = File::open(&path).ok()?;
    let len = f.metadata().ok()?.len();
    f.seek(SeekFrom::Start(len.saturating_sub(64 << 10))).ok()?;
    let mut buf = Vec::new();
    f.take(64 << 10).read_to_end(&mut buf).ok()?;
    String::from_utf8_lossy(&buf)
        .lines()
        .rev()
        .find(|l| !l.trim().is_empty())
        .map(|l| l.trim().to_string())
}
