//! The study directory: a manifest and append-only sample records.
//!
//! ```text
//! DIR/manifest.json        format, program version, case name/origin/text/hash, dim, rule,
//!                          level (the highest requested), points at that level, input names
//! DIR/samples.jsonl        one JSON line per finished sample (ok or failed, see record.rs),
//! DIR/samples-<shard>.jsonl  written with one write and flushed as each sample ends;
//!                          a reader takes every samples*.jsonl file (sorted by name)
//! DIR/runs.jsonl           one JSON line per invocation of a study (the wall-time history)
//! DIR/slurm-array.sh       the Slurm array script of `pulsescope slurm`, if any
//! ```
//!
//! These names are known here only: the front ends ask this module ([`is_study_dir`],
//! [`Follower`], [`append_run_log`], [`write_slurm_script`]).
//!
//! Durability: a line is written with a single `write` call right after its run, so killing
//! the process loses no finished sample (the OS keeps what was written). A torn last line
//! (a kill during the write: no trailing newline) is discarded on reading, and cut off when the
//! file is opened for appending; an unparsable complete line is reported as corruption
//! (file and line). No lock is taken: do not run two unsharded studies (or two copies of one
//! shard) on one directory at once; distinct shards (`study --shard K/N`, each its own file) may.
//! Merging is idempotent: the first record of a key counts, later ones are skipped.
//!
//! A directory made from a different case text (hash) is refused with both names and hashes.

use super::case::Case;
use super::event::Outcome;
use super::record::{QoiValues, SampleRecord};
use serde::{Deserialize, Serialize};
use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Store format version.
pub const FORMAT: u32 = 1;

/// The manifest's file name (for messages; ask [`is_study_dir`] whether a directory has one).
pub const MANIFEST: &str = "manifest.json";
const RUN_LOG: &str = "runs.jsonl";
const SLURM_SCRIPT: &str = "slurm-array.sh";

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
        "{path}:{line}: corrupt sample record (not the last line, so not a torn write): {message}"
    )]
    Corrupt {
        path: String,
        line: usize,
        message: String,
    },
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

/// `DIR/manifest.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    pub format: u32,
    pub program: String,
    pub program_version: String,
    pub case_name: String,
    pub case_origin: String,
    /// FNV-1a 64 of the case text, 16 hex digits.
    pub case_hash: String,
    pub case_text: String,
    pub dim: usize,
    pub rule: String,
    /// Highest level requested so far (the report's target).
    pub level: usize,
    /// Points of the grid at `level`.
    pub points: usize,
    pub inputs: Vec<String>,
    /// Directory a relative `network` path of the case is resolved against (the case file's
    /// directory when it was created), if any.
    #[serde(default)]
    pub case_dir: Option<String>,
}

impl Manifest {
    /// The manifest of a case at a level.
    pub fn new(case: &Case, level: usize, points: usize) -> Self {
        Manifest {
            format: FORMAT,
            program: "pulsescope".into(),
            program_version: env!("CARGO_PKG_VERSION").into(),
            case_name: case.name.clone(),
            case_origin: case.origin.clone(),
            case_hash: format!("{:016x}", case.hash),
            case_text: case.text.clone(),
            dim: case.dim(),
            rule: "gauss-patterson".into(),
            level,
            points,
            inputs: case.input_names(),
            case_dir: case.base_dir.clone(),
        }
    }
}

/// A record as read back for statistics: everything but the waveforms (which are skipped
/// without decoding, so reading a large store is fast).
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct StoredSample {
    pub index: usize,
    pub key: String,
    pub level: usize,
    pub xi: Vec<f64>,
    pub inputs: Vec<f64>,
    pub status: String,
    #[serde(default)]
    pub reason: Option<String>,
    #[serde(default)]
    pub converged: Option<bool>,
    #[serde(default)]
    pub cycles: Option<usize>,
    #[serde(default)]
    pub quantities: Option<Vec<QoiValues>>,
}

impl StoredSample {
    /// Whether the sample ran to the end.
    pub fn is_ok(&self) -> bool {
        self.status == "ok"
    }
}

/// What reading the records found.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ReadReport {
    /// Record files read.
    pub files: Vec<PathBuf>,
    /// Torn last lines discarded (one per file at most).
    pub torn: usize,
    /// Bytes on disk of the record files.
    pub bytes: u64,
    /// Records of a key already read (from an earlier file or line) and skipped: the first
    /// record of a key counts.
    pub duplicates: usize,
}

/// Lines of a record file: complete lines, and the byte length up to the last newline.
fn split_complete(bytes: &[u8]) -> (Vec<&[u8]>, usize, bool) {
    let end = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
    let lines = bytes[..end]
        .split(|&b| b == b'\n')
        .filter(|l| !l.is_empty())
        .collect();
    (lines, end, end < bytes.len())
}

/// The record files of a directory, sorted by name.
pub fn record_files(dir: &Path) -> Result<Vec<PathBuf>, StoreError> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| io_err(dir, e))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(is_record_file_name)
        })
        .collect();
    files.sort();
    Ok(files)
}

/// Reads the manifest of a study directory.
pub fn read_manifest(dir: &Path) -> Result<Manifest, StoreError> {
    let path = dir.join(MANIFEST);
    if !path.exists() {
        return Err(StoreError::NotAStudy {
            dir: dir.display().to_string(),
        });
    }
    let text = std::fs::read_to_string(&path).map_err(|e| io_err(&path, e))?;
    let m: Manifest = serde_json::from_str(&text).map_err(|e| io_err(&path, e))?;
    if m.format != FORMAT {
        return Err(StoreError::Format {
            path: path.display().to_string(),
            found: m.format,
            expected: FORMAT,
        });
    }
    Ok(m)
}

fn write_manifest(dir: &Path, m: &Manifest) -> Result<(), StoreError> {
    let path = dir.join(MANIFEST);
    // A name of our own: shards starting at once may each write the (same) manifest.
    let tmp = dir.join(format!("{MANIFEST}.tmp.{}", std::process::id()));
    let text = serde_json::to_string_pretty(m).map_err(|e| io_err(&path, e))?;
    std::fs::write(&tmp, text + "\n").map_err(|e| io_err(&tmp, e))?;
    std::fs::rename(&tmp, &path).map_err(|e| io_err(&path, e))
}

/// Reads every record of a directory with a line parser `parse`; a torn last line of a file
/// is skipped. The merge is idempotent: a key seen again (in the same or another shard's
/// file, files in name order) is skipped, so the first record of a key counts.
fn read_with<T>(
    dir: &Path,
    parse: impl Fn(&[u8]) -> Result<T, String>,
    key: impl Fn(&T) -> &str,
) -> Result<(Vec<T>, ReadReport), StoreError> {
    let mut out = Vec::new();
    let mut rep = ReadReport::default();
    let mut seen = std::collections::HashSet::new();
    for f in record_files(dir)? {
        let bytes = std::fs::read(&f).map_err(|e| io_err(&f, e))?;
        rep.bytes += bytes.len() as u64;
        let (lines, _, torn) = split_complete(&bytes);
        let n = lines.len();
        for (i, line) in lines.into_iter().enumerate() {
            match parse(line) {
                Ok(r) => {
                    if seen.insert(key(&r).to_string()) {
                        out.push(r);
                    } else {
                        rep.duplicates += 1;
                    }
                }
                // A complete but unparsable last line can only be a torn write followed by
                // nothing else; treat it as torn.
                Err(_) if i + 1 == n => rep.torn += 1,
                Err(message) => {
                    return Err(StoreError::Corrupt {
                        path: f.display().to_string(),
                        line: i + 1,
                        message,
                    })
                }
            }
        }
        if torn {
            rep.torn += 1;
        }
        rep.files.push(f);
    }
    Ok((out, rep))
}

/// Reads the records of a study directory without waveforms (for statistics).
pub fn read_samples(dir: &Path) -> Result<(Vec<StoredSample>, ReadReport), StoreError> {
    read_with(
        dir,
        |l| serde_json::from_slice::<StoredSample>(l).map_err(|e| e.to_string()),
        |r| &r.key,
    )
}

/// Reads the full records (with waveforms) of a study directory.
pub fn read_records(dir: &Path) -> Result<(Vec<SampleRecord>, ReadReport), StoreError> {
    read_with(
        dir,
        |l| serde_json::from_slice::<SampleRecord>(l).map_err(|e| e.to_string()),
        |r| &r.key,
    )
}

/// Creates the study directory and its manifest for `case` at `level` if needed (what
/// [`Store::open`] does before opening a record file; a cluster submission does it once before
/// its shards start). Refuses a directory made from another case text; raises the manifest's
/// level if `level` is higher. Returns the manifest.
pub fn init(dir: &Path, case: &Case, level: usize, points: usize) -> Result<Manifest, StoreError> {
    std::fs::create_dir_all(dir).map_err(|e| io_err(dir, e))?;
    let mut manifest = match read_manifest(dir) {
        Ok(m) => {
            let hash = format!("{:016x}", case.hash);
            if m.case_hash != hash || m.case_text != case.text {
                return Err(StoreError::DifferentCase(Box::new(CaseMismatch {
                    dir: dir.display().to_string(),
                    stored_name: m.case_name,
                    stored_hash: m.case_hash,
                    name: case.name.clone(),
                    hash,
                    origin: case.origin.clone(),
                })));
            }
            m
        }
        Err(StoreError::NotAStudy { .. }) => {
            let m = Manifest::new(case, level, points);
            write_manifest(dir, &m)?;
            m
        }
        Err(e) => return Err(e),
    };
    if level > manifest.level {
        manifest.level = level;
        manifest.points = points;
        write_manifest(dir, &manifest)?;
    }
    Ok(manifest)
}

/// Somewhere finished samples go (the store, or memory for an in-process study).
pub trait SampleSink {
    /// Records one finished sample; an error stops the study.
    fn record(&mut self, rec: &SampleRecord) -> Result<(), String>;
}

/// A sink that keeps nothing.
pub struct NullSink;

impl SampleSink for NullSink {
    fn record(&mut self, _rec: &SampleRecord) -> Result<(), String> {
        Ok(())
    }
}

/// An open study directory, appending to its record file.
pub struct Store {
    dir: PathBuf,
    manifest: Manifest,
    path: PathBuf,
    file: File,
}

impl Store {
    /// Opens `dir` for `case` at `level` (creating it if needed) and appends to
    /// `samples.jsonl`, or `samples-<shard>.jsonl` with a shard name. Refuses a directory made
    /// from another case text. Raises the manifest's level if `level` is higher. Returns the
    /// store and the records already there.
    pub fn open(
        dir: &Path,
        case: &Case,
        level: usize,
        points: usize,
        shard: Option<&str>,
    ) -> Result<(Store, Vec<StoredSample>, ReadReport), StoreError> {
        let manifest = init(dir, case, level, points)?;
        let path = dir.join(record_file_name(shard));
        let (samples, rep) = read_samples(dir)?;
        // Cut off a torn last line of our own file before appending to it.
        if let Ok(bytes) = std::fs::read(&path) {
            let (_, end, torn) = split_complete(&bytes);
            if torn {
                let f = OpenOptions::new()
                    .write(true)
                    .open(&path)
                    .map_err(|e| io_err(&path, e))?;
                f.set_len(end as u64).map_err(|e| io_err(&path, e))?;
            }
        }
        let file = OpenOptions::new()
            .create(true)
            .append(true)
            .open(&path)
            .map_err(|e| io_err(&path, e))?;
        Ok((
            Store {
                dir: dir.to_path_buf(),
                manifest,
                path,
                file,
            },
            samples,
            rep,
        ))
    }

    /// The directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The manifest.
    pub fn manifest(&self) -> &Manifest {
        &self.manifest
    }

    /// Appends one record as a JSON line (one write, then flush).
    pub fn append(&mut self, rec: &SampleRecord) -> Result<(), StoreError> {
        let mut line = serde_json::to_string(rec).map_err(|e| io_err(&self.path, e))?;
        line.push('\n');
        self.file
            .write_all(line.as_bytes())
            .and_then(|_| self.file.flush())
            .map_err(|e| io_err(&self.path, e))
    }
}

impl SampleSink for Store {
    fn record(&mut self, rec: &SampleRecord) -> Result<(), String> {
        self.append(rec).map_err(|e| e.to_string())
    }
}

/// Whether `dir` is a study directory (it has a manifest).
pub fn is_study_dir(dir: &Path) -> bool {
    dir.join(MANIFEST).is_file()
}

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

/// Writes the Slurm array script into the directory; returns its path.
pub fn write_slurm_script(dir: &Path, text: &str) -> Result<PathBuf, StoreError> {
    let path = dir.join(SLURM_SCRIPT);
    std::fs::write(&path, text).map_err(|e| io_err(&path, e))?;
    Ok(path)
}

/// Follows a directory that another process fills: each [`Follower::poll`] returns the
/// records completed since the last one, from every record file (new shard files included).
///
/// Only complete lines are read: a line being written is read at the next poll, from where the
/// last read ended. A line that is not a record (torn by a kill, or foreign) is skipped.
#[derive(Debug)]
pub struct Follower {
    dir: PathBuf,
    offsets: std::collections::HashMap<PathBuf, u64>,
}

impl Follower {
    /// A follower of `dir` that has read nothing yet.
    pub fn new(dir: &Path) -> Follower {
        Follower {
            dir: dir.to_path_buf(),
            offsets: std::collections::HashMap::new(),
        }
    }

    /// The records completed since the last poll, file by file in name order; a file that
    /// cannot be read now is read next time.
    pub fn poll(&mut self) -> Result<Vec<SampleRecord>, StoreError> {
        let files = record_files(&self.dir)?;
        let mut out = Vec::new();
        for path in files {
            let from = self.offsets.get(&path).copied().unwrap_or(0);
            let Ok(bytes) = read_from(&path, from) else {
                continue;
            };
            let Some(end) = bytes.iter().rposition(|&b| b == b'\n') else {
                continue;
            };
            self.offsets.insert(path, from + end as u64 + 1);
            out.extend(
                bytes[..end]
                    .split(|&b| b == b'\n')
                    .filter_map(|line| serde_json::from_slice::<SampleRecord>(line).ok()),
            );
        }
        Ok(out)
    }
}

fn read_from(path: &Path, offset: u64) -> std::io::Result<Vec<u8>> {
    use std::io::{Read, Seek, SeekFrom};
    let mut f = File::open(path)?;
    f.seek(SeekFrom::Start(offset))?;
    let mut buf = Vec::new();
    f.read_to_end(&mut buf)?;
    Ok(buf)
}
