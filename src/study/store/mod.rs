//! The study directory: a manifest and append-only sample records.
//!
//! ```text
//! DIR/manifest.json        format, program version, case name/origin/text/hash, dim, rule,
//!                          level (the highest requested), points at that level, input names
//! DIR/samples.jsonl        one JSON line per finished sample (ok or failed, see record.rs;
//! DIR/samples-<shard>.jsonl  with the case hash and a checksum, see write.rs), written with
//!                          one write and flushed as each sample ends; a reader takes every
//!                          samples*.jsonl regular file (sorted by name)
//! DIR/<record file>.lock   the writer's advisory lock, with its pid and host
//! DIR/<record file>.torn   what a writer cut off the end of its record file (kept)
//! DIR/study.log            output of a detached `pulsescope study` (see [`detached_log`])
//! DIR/runs.jsonl           one JSON line per invocation of a study (the wall-time history)
//! DIR/slurm-array.sh       the Slurm array script of `pulsescope slurm`, if any
//! ```
//!
//! These names are known here only: the front ends ask this module ([`is_study_dir`],
//! [`Follower`], [`append_run_log`], [`write_slurm_script`]).
//!
//! Readers come in through [`open`] (the manifest and the study it defines, a [`StudyDir`]),
//! then [`StudyDir::read`] (the records and the point results); writers through
//! [`Store::open`]. Both trust the manifest only when its case text matches its hash
//! ([`manifest`]), and use a record only when it passes the checks of [`check`] against the
//! study (its case, arteries, quantities, inputs, grid, plausible values, checksum); a record
//! that fails is named (file, line, key, why) in the [`ReadReport`], not used, and its point
//! runs again on a resume.
//!
//! Durability: a line is written with a single `write` call right after its run, so killing
//! the process loses no finished sample (the OS keeps what was written). A torn last line
//! (a kill during the write: no trailing newline), or a last line that is not a record, is
//! discarded on reading, and exactly that is cut off (into `<record file>.torn`) when the file
//! is opened for appending. Merging is idempotent: the first good record of a key counts; a
//! later one with the same content is a duplicate, one with other content a conflict that the
//! report names.
//!
//! Writers ([`lock`]): one writer per record file, and one mode per study — an unsharded
//! writer alone, or shards `K/N` of one count N (`study --shard K/N`, each its own file and
//! lock). A second writer of a file is refused at once ([`StoreError::Locked`], naming the
//! holder), a writer of another mode too ([`StoreError::Mode`], naming what runs). The kernel
//! drops the locks of a process that dies (even by `kill -9`), so a lock file left by a dead
//! process is simply taken over. Readers (`report`, `--watch`, [`Follower`]) take no lock.
//!
//! Disk errors: an append that fails (ENOSPC, EIO, ...) returns [`StoreError::Append`] naming
//! the file, and the store refuses every later append, so at most the one torn last line is
//! on disk (discarded on reading, cut off at the next open); the same command resumes once
//! the disk is writable again.
//!
//! A directory made from a different case text (hash) is refused with both names and hashes.

pub mod check;
mod files;
mod follow;
pub mod lock;
pub mod manifest;
mod open;
mod read;
mod write;

pub use check::{plausible, RecordCheck};
pub use files::{
    append_run_log, detached_log, detached_log_tail, run_log_wall_s, write_slurm_script,
    RunLogEntry,
};
pub use follow::Follower;
pub use lock::{host_name, lock_text, writer_of, RecordLock};
pub use manifest::{init, read_manifest, Manifest, NetworkCheck, MAX_MANIFEST};
pub use open::{open, Contents, StudyDir};
pub use read::{
    read_records, read_samples, record_files, Conflict, LineRef, ReadReport, Rejected, Skipped,
    StoredSample, CHUNK, MAX_LINE,
};
pub use write::{RecordWriter, Store};

use super::record::{SampleRecord, StoredState, COLD_BY_REQUEST};
use std::path::Path;

/// Store format version.
pub const FORMAT: u32 = 1;

/// The manifest's file name (for messages; ask [`is_study_dir`] whether a directory has one).
pub const MANIFEST: &str = "manifest.json";
const RUN_LOG: &str = "runs.jsonl";
const SLURM_SCRIPT: &str = "slurm-array.sh";
const DETACHED_LOG: &str = "study.log";
const LOCK_SUFFIX: &str = ".lock";

/// The record file of an unsharded study, or of shard `shard`.
fn record_file_name(shard: Option<&str>) -> String {
    match shard {
        Some(s) => format!("samples-{s}.jsonl"),
        None => "samples.jsonl".into(),
    }
}

/// Whether a file name is one of a study's record files.
fn is_record_file_name(name: &str) -> bool {
    name.starts_with("samples") && name.ends_with(".jsonl")
}

/// Why a store cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StoreError {
    #[error("{path}: {message}")]
    Io { path: String, message: String },
    #[error(
        "{} holds a study of case `{}` (preset hash {}), not of the case `{}` given now (hash {}, \
         from {}): the case preset text differs. Use another --out directory, or delete {} to \
         start over",
        .0.dir, .0.stored_name, .0.stored_hash, .0.name, .0.hash, .0.origin, .0.dir
    )]
    DifferentCase(Box<CaseMismatch>),
    #[error(
        "{dir} holds records computed on network `{network}` as its preset text was then (hash \
         {stored}); that network's text now hashes to {now} (a new program version's built-in or \
         an edited file), so they are not resumed on it. Use another --out directory, or restore \
         the network preset as it was"
    )]
    DifferentNetwork {
        dir: String,
        network: String,
        stored: String,
        now: String,
    },
    #[error("{path}: {what}; it is not replaced: remove or fix it, or use another directory")]
    Manifest { path: String, what: String },
    #[error(
        "{path}: the case text does not match its hash (the manifest says case_hash {stored}, \
         its case_text hashes to {computed}): the manifest was edited or damaged. Restore it, or \
         start the study over in another directory"
    )]
    ManifestHash {
        path: String,
        stored: String,
        computed: String,
    },
    #[error("{path} is {what}, not a regular file: a study's records are not written to it")]
    NotRegular { path: String, what: String },
    #[error("the case stored in {dir}: {message}")]
    StoredCase { dir: String, message: String },
    #[error("{dir} is not a study directory (no manifest.json): run `pulsescope study --out {dir}` first")]
    NotAStudy { dir: String },
    #[error(
        "{path}: store format {found} is not supported (this program reads format {expected})"
    )]
    Format {
        path: String,
        found: u32,
        expected: u32,
    },
    #[error(
        "{dir} is being written by another process ({holder}; lock {lock}): one writer per \
         record file. Follow that study with `pulsescope tui --watch {dir}` (or `pulsescope \
         report {dir}`), or stop it first"
    )]
    Locked {
        dir: String,
        lock: String,
        /// `pid P on host H`, as the holder wrote it (or `pid unknown`).
        holder: String,
    },
    #[error(
        "{dir}: {asked} cannot run beside {running}: one study, one mode (one unsharded \
         writer, or the shards K/N of one count N). Follow it with `pulsescope tui --watch \
         {dir}`, wait for it or stop it, or run a shard of the same N"
    )]
    Mode {
        dir: String,
        /// The mode refused (`an unsharded study`, `shard K/N`).
        asked: String,
        /// What runs, with each writer's `pid P on host H`.
        running: String,
    },
    #[error(
        "the lock file {lock} was {what} while this study wrote: another writer may have \
         started on this directory, so this one stopped. What is on disk is kept; run the \
         same command again once no other writer runs"
    )]
    LockLost { lock: String, what: String },
    #[error(
        "{path}: appending a sample record failed ({message}); the study stopped. What is on \
         disk is kept (at most a torn last record, discarded on reading): free space or fix the \
         disk, then run the same command again to resume"
    )]
    Append { path: String, message: String },
    #[error(
        "{dir}: its runs were started {stored}, this resume would start them {asked}: a study \
         mixing both matches neither. Resume it as it was started (`pulsescope study` with or \
         without `--cold`, as before), or use another `--out` directory"
    )]
    StartMode {
        dir: String,
        stored: &'static str,
        asked: &'static str,
    },
}

/// The two cases of a refused directory.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseMismatch {
    pub dir: String,
    pub stored_name: String,
    pub stored_hash: String,
    pub name: String,
    pub hash: String,
    pub origin: String,
}

fn io_err(path: &Path, e: impl std::fmt::Display) -> StoreError {
    StoreError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

/// How the stored runs of levels above 1 started: `Some(true)` warm (a run with a donor, or
/// whose donor was refused), `Some(false)` cold (`study --cold`, marked in each run's
/// `warm_refused` by [`COLD_BY_REQUEST`]), `None` unknown (no such run yet, only runs that
/// had no donor to start from — e.g. a shard's level-2 points —, or records written before
/// warm starts).
pub fn start_mode(stored: &[StoredSample]) -> Option<bool> {
    let above = || stored.iter().filter(|s| s.is_ok() && s.level > 1);
    let by_request = |s: &StoredSample| s.warm_refused.as_deref() == Some(COLD_BY_REQUEST);
    if above().any(|s| s.warm_from.is_some() || (s.warm_refused.is_some() && !by_request(s))) {
        Some(true)
    } else if above().any(by_request) {
        Some(false)
    } else {
        None
    }
}

/// Refuses to resume a study with another start mode than its stored runs had: a study mixing
/// cold and warm starts would match neither an uninterrupted cold nor a warm one.
pub fn check_start_mode(dir: &Path, stored: &[StoredSample], warm: bool) -> Result<(), StoreError> {
    match start_mode(stored) {
        Some(was) if was != warm => Err(StoreError::StartMode {
            dir: dir.display().to_string(),
            stored: if was { "warm" } else { "cold (`--cold`)" },
            asked: if warm { "warm" } else { "cold" },
        }),
        _ => Ok(()),
    }
}

/// Somewhere finished samples go (the store, or memory for an in-process study).
pub trait SampleSink {
    /// Records one finished sample; an error stops the study.
    fn record(&mut self, rec: &SampleRecord) -> Result<(), StoreError>;

    /// The end-of-cycle states of the samples the sink already holds, by key (the warm
    /// starts of a resumed study); none by default.
    fn stored_states(&self) -> Result<Vec<(String, StoredState)>, StoreError> {
        Ok(Vec::new())
    }

    /// The samples the sink already holds (an adaptive study replays them,
    /// [`crate::study::adaptive_run`]); none by default.
    fn stored_samples(&self) -> Result<Vec<StoredSample>, StoreError> {
        Ok(Vec::new())
    }
}

/// A sink that keeps nothing.
pub struct NullSink;

impl SampleSink for NullSink {
    fn record(&mut self, _rec: &SampleRecord) -> Result<(), StoreError> {
        Ok(())
    }
}

/// Whether `dir` is a study directory (it has a manifest).
pub fn is_study_dir(dir: &Path) -> bool {
    dir.join(MANIFEST).is_file()
}
