//! Reading the record files: regular files only, in bounded reads, line by line; every record
//! checked ([`super::check`]) before it is used; the first good record of a key counts.
//!
//! A file is read [`CHUNK`] bytes at a time; a line longer than [`MAX_LINE`] is not a record
//! (no record of a case the program accepts comes near it) and is skipped unread. A torn last
//! line (no newline: a kill during the write) is discarded, and so is a last complete line
//! that is not a record; [`ReadReport::discard`] says where, so that a writer cuts exactly
//! that ([`super::Store::open`]). A line elsewhere that is not a record, or a record that
//! fails a check, is rejected: named in [`ReadReport::rejected`] (file, line, key, why) and
//! not used, so its point is missing and a resume runs it again.

use super::check::{verify, Outcome, RecordCheck, Sum, Verdict, View};
use super::{io_err, is_record_file_name, StoreError};
use crate::study::record::{QoiValues, SampleOutcome, SampleRecord, StoredState};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::fs::File;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};

/// The most bytes one read takes from a record file.
pub const CHUNK: usize = 8 << 20;
/// The longest line read as a record (a record of 1000 phases per cycle at 55 arteries is
/// about 0.9 MB; the state of the largest mesh the solver is given adds at most ~25 MB).
pub const MAX_LINE: usize = 64 << 20;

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
    /// The donor's key of a warm-started run, and why a donor was not used.
    #[serde(default)]
    pub warm_from: Option<String>,
    #[serde(default)]
    pub warm_refused: Option<String>,
    /// The case hash the record was written for (absent before records carried it).
    #[serde(default)]
    pub case: Option<String>,
}

impl From<&SampleRecord> for StoredSample {
    /// The sample as reading its record back gives it (but the case hash, which the writer
    /// adds to the line).
    fn from(r: &SampleRecord) -> Self {
        let (status, reason, out) = match &r.outcome {
            SampleOutcome::Ok(o) => ("ok", None, Some(o)),
            SampleOutcome::Failed { reason } => ("failed", Some(reason.clone()), None),
        };
        StoredSample {
            index: r.index,
            key: r.key.clone(),
            level: r.level,
            xi: r.xi.clone(),
            inputs: r.inputs.clone(),
            status: status.into(),
            reason,
            converged: out.map(|o| o.converged),
            cycles: out.map(|o| o.cycles),
            quantities: out.map(|o| o.quantities.clone()),
            warm_from: out.and_then(|o| o.warm_from.clone()),
            warm_refused: out.and_then(|o| o.warm_refused.clone()),
            case: None,
        }
    }
}

impl StoredSample {
    /// Whether the sample ran to the end.
    pub fn is_ok(&self) -> bool {
        self.status == "ok"
    }
}

/// A line of a record file.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct LineRef {
    pub file: PathBuf,
    /// 1-based.
    pub line: usize,
}

impl std::fmt::Display for LineRef {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}", self.file.display(), self.line)
    }
}

/// A line that is not used, and why.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Rejected {
    pub at: LineRef,
    /// Its key, if it has one.
    pub key: Option<String>,
    pub reason: String,
    /// Whether a good record of its key is used instead (the point was run again since).
    pub superseded: bool,
}

/// Two good records of one key that disagree (see [`super::check`]'s fingerprint): the first
/// is used, and the report says so.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Conflict {
    pub key: String,
    pub used: LineRef,
    pub other: LineRef,
}

/// A file named like a record file that is not a regular file (not opened).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Skipped {
    pub file: PathBuf,
    pub what: String,
}

/// What reading the records found.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ReadReport {
    /// Record files read.
    pub files: Vec<PathBuf>,
    /// Torn last lines discarded (a torn tail and an unparsable last line: two at most a file).
    pub torn: usize,
    /// Bytes on disk of the record files.
    pub bytes: u64,
    /// Records of a key already read with the same content, skipped: the first counts.
    pub duplicates: usize,
    /// Records of a key already read with other content: the first counts.
    pub conflicts: Vec<Conflict>,
    /// Lines not used.
    pub rejected: Vec<Rejected>,
    /// Good records of points the study's grid does not have (not used).
    pub outside_grid: usize,
    /// Records used without a checksum (written before records had one).
    pub unchecked: usize,
    /// Files not read.
    pub skipped: Vec<Skipped>,
    /// Files whose end is discarded, and the length kept (what a writer of the file cuts).
    pub discard: Vec<(PathBuf, u64)>,
}

/// One piece of a record file.
enum Piece {
    /// A complete line (without its newline) starting at byte `start`; `None`: longer than
    /// [`MAX_LINE`].
    Line {
        start: u64,
        bytes: Option<Vec<u8>>,
    },
    /// Bytes after the last newline, from `start`.
    Tail {
        start: u64,
    },
    End,
}

/// Lines of a file read [`CHUNK`] bytes at a time, none held longer than [`MAX_LINE`].
struct Lines {
    r: BufReader<File>,
    offset: u64,
}

impl Lines {
    fn next(&mut self) -> std::io::Result<Piece> {
        let start = self.offset;
        let mut buf = Some(Vec::new());
        loop {
            let avail = self.r.fill_buf()?;
            if avail.is_empty() {
                return Ok(if self.offset == start {
                    Piece::End
                } else {
                    Piece::Tail { start }
                });
            }
            let (take, done) = match avail.iter().position(|&b| b == b'\n') {
                Some(i) => (i, true),
                None => (avail.len(), false),
            };
            if let Some(b) = buf.as_mut() {
                if b.len() + take > MAX_LINE {
                    buf = None;
                } else {
                    b.extend_from_slice(&avail[..take]);
                }
            }
            let used = take + usize::from(done);
            self.r.consume(used);
            self.offset += used as u64;
            if done {
                return Ok(Piece::Line { start, bytes: buf });
            }
        }
    }
}

/// What kind of file `meta` describes, in words.
fn kind(meta: &std::fs::Metadata) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    let t = meta.file_type();
    if t.is_dir() {
        "a directory"
    } else if t.is_fifo() {
        "a FIFO (named pipe)"
    } else if t.is_char_device() {
        "a character device"
    } else if t.is_block_device() {
        "a block device"
    } else if t.is_socket() {
        "a socket"
    } else {
        "not a regular file"
    }
}

/// Whether `path` (followed if a link) is a regular file; else what it is.
pub(super) fn regular_file(path: &Path) -> Result<(), String> {
    match std::fs::metadata(path) {
        Ok(m) if m.is_file() => Ok(()),
        Ok(m) => Err(kind(&m).to_string()),
        Err(e) => match std::fs::symlink_metadata(path) {
            Ok(l) if l.file_type().is_symlink() => Err(format!(
                "a symbolic link{} that cannot be followed ({e})",
                std::fs::read_link(path)
                    .map(|t| format!(" to {}", t.display()))
                    .unwrap_or_default()
            )),
            _ => Err(e.to_string()),
        },
    }
}

/// The record files of a directory, sorted by name, and those that are not regular files.
pub fn record_files(dir: &Path) -> Result<(Vec<PathBuf>, Vec<Skipped>), StoreError> {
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
    let mut skipped = Vec::new();
    files.retain(|f| match regular_file(f) {
        Ok(()) => true,
        Err(what) => {
            skipped.push(Skipped {
                file: f.clone(),
                what,
            });
            false
        }
    });
    Ok((files, skipped))
}

/// A line type read from a record file.
pub(super) trait StoreLine: Sized {
    fn parse(line: &[u8]) -> Result<Self, String>;
    fn view(&self) -> View<'_>;
}

impl StoreLine for StoredSample {
    fn parse(line: &[u8]) -> Result<Self, String> {
        serde_json::from_slice(line).map_err(|e| e.to_string())
    }

    fn view(&self) -> View<'_> {
        let outcome = match self.status.as_str() {
            "ok" => Outcome::Ok {
                cycles: self.cycles,
                converged: self.converged,
                quantities: self.quantities.as_deref(),
                waveforms: None,
            },
            "failed" => Outcome::Failed {
                reason: self.reason.as_deref(),
            },
            s => Outcome::Other(s),
        };
        View {
            key: &self.key,
            level: self.level,
            xi: &self.xi,
            inputs: &self.inputs,
            case: self.case.as_deref(),
            outcome,
        }
    }
}

/// A full record line: the record and the case hash it carries.
#[derive(Deserialize)]
pub(super) struct FullRecord {
    #[serde(default)]
    case: Option<String>,
    #[serde(flatten)]
    record: SampleRecord,
}

impl FullRecord {
    /// The record.
    pub(super) fn into_record(self) -> SampleRecord {
        self.record
    }
}

impl StoreLine for FullRecord {
    fn parse(line: &[u8]) -> Result<Self, String> {
        serde_json::from_slice(line).map_err(|e| e.to_string())
    }

    fn view(&self) -> View<'_> {
        let r = &self.record;
        let outcome = match &r.outcome {
            SampleOutcome::Ok(o) => Outcome::Ok {
                cycles: Some(o.cycles),
                converged: Some(o.converged),
                quantities: Some(&o.quantities),
                waveforms: Some(&o.waveforms),
            },
            SampleOutcome::Failed { reason } => Outcome::Failed {
                reason: Some(reason),
            },
        };
        View {
            key: &r.key,
            level: r.level,
            xi: &r.xi,
            inputs: &r.inputs,
            case: self.case.as_deref(),
            outcome,
        }
    }
}

/// A record line for its stored state (the rest as for statistics).
#[derive(Deserialize)]
pub(super) struct StateLine {
    #[serde(flatten)]
    sample: StoredSample,
    #[serde(default)]
    state: Option<StoredState>,
}

impl StoreLine for StateLine {
    fn parse(line: &[u8]) -> Result<Self, String> {
        serde_json::from_slice(line).map_err(|e| e.to_string())
    }

    fn view(&self) -> View<'_> {
        self.sample.view()
    }
}

/// The state of one reading: the records used so far, by key.
struct Merge<T> {
    out: Vec<T>,
    /// Key -> (where the used record is, its fingerprint).
    seen: HashMap<String, (LineRef, u64)>,
    rep: ReadReport,
}

impl<T: StoreLine> Merge<T> {
    /// One complete line of `file` (1-based `line`).
    fn line(&mut self, check: &RecordCheck, at: LineRef, bytes: &[u8], sealed: &mut bool) {
        let reject = |m: &mut Self, key: Option<String>, reason: String| {
            m.rep.rejected.push(Rejected {
                at: at.clone(),
                key,
                reason,
                superseded: false,
            })
        };
        let rec = match T::parse(bytes) {
            Ok(r) => r,
            Err(e) => return reject(self, None, format!("not a sample record: {e}")),
        };
        let v = rec.view();
        let key = Some(v.key.to_string());
        match verify(bytes) {
            Sum::Valid => *sealed = true,
            Sum::Absent if *sealed => {
                return reject(
                    self,
                    key,
                    "no checksum, after records with one in this file".into(),
                )
            }
            Sum::Absent => {}
            Sum::Mismatch { stored, computed } => {
                return reject(
                    self,
                    key,
                    format!(
                        "checksum {stored} does not match the record's content (which sums \
                         to {computed}): the line was changed after it was written"
                    ),
                )
            }
        }
        match check.check(&v) {
            Verdict::Bad(why) => return reject(self, key, why),
            Verdict::OutsideGrid => {
                self.rep.outside_grid += 1;
                return;
            }
            Verdict::Use(_) => {}
        }
        let print = v.fingerprint();
        let unchecked = !*sealed;
        let key = v.key.to_string();
        match self.seen.get(&key) {
            Some((_, p)) if *p == print => self.rep.duplicates += 1,
            Some((used, _)) => self.rep.conflicts.push(Conflict {
                key,
                used: used.clone(),
                other: at,
            }),
            None => {
                self.rep.unchecked += usize::from(unchecked);
                self.seen.insert(key, (at, print));
                self.out.push(rec);
            }
        }
    }

    /// A complete line, or one too long to be a record.
    fn piece(&mut self, check: &RecordCheck, at: LineRef, bytes: Option<&[u8]>, sealed: &mut bool) {
        match bytes {
            Some(b) => self.line(check, at, b, sealed),
            None => self.rep.rejected.push(Rejected {
                at,
                key: None,
                reason: format!("a line of more than {MAX_LINE} bytes is not a record"),
                superseded: false,
            }),
        }
    }

    /// Reads one file.
    fn file(&mut self, check: &RecordCheck, path: &Path) -> Result<(), StoreError> {
        let f = File::open(path).map_err(|e| io_err(path, e))?;
        self.rep.bytes += f.metadata().map(|m| m.len()).unwrap_or(0);
        let mut lines = Lines {
            r: BufReader::with_capacity(CHUNK, f),
            offset: 0,
        };
        let at = |line| LineRef {
            file: path.to_path_buf(),
            line,
        };
        let mut sealed = false;
        let mut n = 0;
        // A complete line waits until the next piece says whether it is the last one.
        let mut pending: Option<(usize, u64, Option<Vec<u8>>)> = None;
        let tail = loop {
            match lines.next().map_err(|e| io_err(path, e))? {
                Piece::Line { start, bytes } => {
                    n += 1;
                    if bytes.as_ref().is_some_and(|b| b.is_empty()) {
                        continue;
                    }
                    if let Some((line, _, b)) = pending.replace((n, start, bytes)) {
                        self.piece(check, at(line), b.as_deref(), &mut sealed);
                    }
                }
                Piece::Tail { start } => break Some(start),
                Piece::End => break None,
            }
        };
        // The last complete line: discarded as torn if it is not a record.
        let mut keep = tail;
        if let Some((line, start, bytes)) = pending {
            match bytes.as_deref().filter(|b| T::parse(b).is_ok()) {
                Some(b) => self.line(check, at(line), b, &mut sealed),
                None => {
                    self.rep.torn += 1;
                    keep = Some(start);
                }
            }
        }
        self.rep.torn += usize::from(tail.is_some());
        if let Some(k) = keep {
            self.rep.discard.push((path.to_path_buf(), k));
        }
        self.rep.files.push(path.to_path_buf());
        Ok(())
    }
}

/// Reads every record of a directory as `T`, checked by `check`; see the module docs.
pub(super) fn read_checked<T: StoreLine>(
    dir: &Path,
    check: &RecordCheck,
) -> Result<(Vec<T>, ReadReport), StoreError> {
    let (files, skipped) = record_files(dir)?;
    let mut m = Merge {
        out: Vec::new(),
        seen: HashMap::new(),
        rep: ReadReport {
            skipped,
            ..ReadReport::default()
        },
    };
    for f in files {
        m.file(check, &f)?;
    }
    for r in &mut m.rep.rejected {
        r.superseded = r.key.as_ref().is_some_and(|k| m.seen.contains_key(k));
    }
    Ok((m.out, m.rep))
}

/// The records of a study directory without waveforms (for statistics), checked by `check`.
pub(super) fn samples(
    dir: &Path,
    check: &RecordCheck,
) -> Result<(Vec<StoredSample>, ReadReport), StoreError> {
    read_checked(dir, check)
}

/// The full records (with waveforms) of a study directory, checked by `check`.
pub(super) fn records(
    dir: &Path,
    check: &RecordCheck,
) -> Result<(Vec<SampleRecord>, ReadReport), StoreError> {
    let (rows, rep) = read_checked::<FullRecord>(dir, check)?;
    Ok((rows.into_iter().map(|r| r.record).collect(), rep))
}

/// The states of the records used (those that have one), by key. Records written before warm
/// starts have none.
pub(super) fn states(
    dir: &Path,
    check: &RecordCheck,
) -> Result<Vec<(String, StoredState)>, StoreError> {
    let (rows, _) = read_checked::<StateLine>(dir, check)?;
    Ok(rows
        .into_iter()
        .filter_map(|r| r.state.map(|s| (r.sample.key, s)))
        .collect())
}

/// Reads the records of a study directory without waveforms (for statistics): [`super::open`],
/// then [`super::StudyDir::read`].
pub fn read_samples(dir: &Path) -> Result<(Vec<StoredSample>, ReadReport), StoreError> {
    let d = super::open(dir)?;
    samples(dir, &d.check)
}

/// Reads the full records (with waveforms) of a study directory, checked as
/// [`read_samples`] does.
pub fn read_records(dir: &Path) -> Result<(Vec<SampleRecord>, ReadReport), StoreError> {
    let d = super::open(dir)?;
    records(dir, &d.check)
}
