//! Appending records: the open store of a writer.
//!
//! Each line is the record with the case hash it was computed for (`case`, the manifest's
//! `case_hash`) and, last, its checksum (see [`super::check`]): `{"case":"…",…,"checksum":"…"}`.
//! Both fields are new in this program; a reader of the same store format that predates them
//! ignores them, and records without them are still read.

use super::check::{seal, RecordCheck};
use super::lock::RecordLock;
use super::read::{regular_file, samples, states, ReadReport, StoredSample};
use super::{init, io_err, record_file_name, Manifest, SampleSink, StoreError};
use crate::study::case::Case;
use crate::study::record::{SampleRecord, StoredState};
use crate::uq::{Rule, SparseGrid};
use serde::Serialize;
use std::fs::{File, OpenOptions};
use std::io::{Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

/// A record as written: the case hash first, then the record's own fields.
#[derive(Serialize)]
struct Line<'a> {
    case: &'a str,
    #[serde(flatten)]
    record: &'a SampleRecord,
}

/// Appends records to one writer, one `write_all` per record; after a failed append the
/// writer is spent (every later append is refused without writing), so a failure leaves at
/// most one torn line, the last.
#[derive(Debug)]
pub struct RecordWriter<W: Write> {
    path: PathBuf,
    out: W,
    failed: bool,
    case_hash: String,
}

impl<W: Write> RecordWriter<W> {
    /// A writer of the record file `path` (named in errors) of the case with hash `case_hash`.
    pub fn new(path: PathBuf, out: W, case_hash: &str) -> Self {
        RecordWriter {
            path,
            out,
            failed: false,
            case_hash: case_hash.to_string(),
        }
    }

    /// Appends one record as a JSON line (one write, then flush).
    pub fn append(&mut self, rec: &SampleRecord) -> Result<(), StoreError> {
        let fail = |path: &Path, message: String| StoreError::Append {
            path: path.display().to_string(),
            message,
        };
        if self.failed {
            return Err(fail(
                &self.path,
                "an earlier append to this file failed".into(),
            ));
        }
        let mut line = serde_json::to_vec(&Line {
            case: &self.case_hash,
            record: rec,
        })
        .map_err(|e| fail(&self.path, e.to_string()))?;
        seal(&mut line);
        line.push(b'\n');
        let r = self.out.write_all(&line).and_then(|_| self.out.flush());
        r.map_err(|e| {
            self.failed = true;
            fail(&self.path, e.to_string())
        })
    }

    /// Replaces the output (a test wraps the file in a writer that fails).
    pub fn map<V: Write>(self, f: impl FnOnce(W) -> V) -> RecordWriter<V> {
        RecordWriter {
            path: self.path,
            out: f(self.out),
            failed: self.failed,
            case_hash: self.case_hash,
        }
    }
}

/// An open study directory, appending to its record file (a [`File`]; a test may wrap it,
/// see [`Store::map_writer`]) under its lock.
pub struct Store<W: Write = File> {
    dir: PathBuf,
    manifest: Manifest,
    check: RecordCheck,
    writer: RecordWriter<W>,
    lock: RecordLock,
}

/// The side file of `record` that keeps what was cut off its end.
fn quarantine_path(record: &Path) -> PathBuf {
    let mut name = record.file_name().unwrap_or_default().to_os_string();
    name.push(".torn");
    record.with_file_name(name)
}

/// Cuts `path` to `keep` bytes, first appending what is cut to its side file
/// (`<record file>.torn`), so that nothing on disk is lost.
fn cut(path: &Path, keep: u64) -> Result<(), StoreError> {
    let mut f = OpenOptions::new()
        .read(true)
        .write(true)
        .open(path)
        .map_err(|e| io_err(path, e))?;
    f.seek(SeekFrom::Start(keep)).map_err(|e| io_err(path, e))?;
    let side = quarantine_path(path);
    // Copied through a bounded buffer: a torn tail may be of any length.
    OpenOptions::new()
        .create(true)
        .append(true)
        .open(&side)
        .and_then(|mut s| {
            std::io::copy(&mut f, &mut s)?;
            s.write_all(b"\n")?;
            s.sync_all()
        })
        .map_err(|e| io_err(&side, e))?;
    f.set_len(keep).map_err(|e| io_err(path, e))
}

impl Store {
    /// Opens `dir` for `case` at `level` (creating it if needed) and appends to
    /// `samples.jsonl`, or `samples-<shard>.jsonl` with a shard tag (`K-of-N`), holding the
    /// locks until the store is dropped (see [`super::lock`]). Refuses a directory made from
    /// another case text, a record file another live process writes ([`StoreError::Locked`]),
    /// a writer of another mode beside a running one ([`StoreError::Mode`]) and a record file
    /// that is not a regular file. Raises the manifest's level if `level` is higher. Cuts off
    /// the end of its own record file that readers discard (a torn or unparsable last line),
    /// keeping it in `<record file>.torn`. Returns the store and the good records already
    /// there, and what reading them found.
    pub fn open(
        dir: &Path,
        case: &Case,
        level: usize,
        points: usize,
        shard: Option<&str>,
    ) -> Result<(Store, Vec<StoredSample>, ReadReport), StoreError> {
        std::fs::create_dir_all(dir).map_err(|e| io_err(dir, e))?;
        let path = dir.join(record_file_name(shard));
        if path.symlink_metadata().is_ok() {
            regular_file(&path).map_err(|what| StoreError::NotRegular {
                path: path.display().to_string(),
                what,
            })?;
        }
        // The lock first: a refused writer changes nothing (not even the manifest's level).
        let lock = RecordLock::acquire(dir, &path, shard)?;
        let manifest = init(dir, case, level, points)?;
        let check =
            if case.adaptive.is_some() {
                RecordCheck::any_point(case, &manifest.case_hash)
            } else {
                let grid = SparseGrid::new(case.dim(), manifest.level, Rule::GaussPatterson)
                    .map_err(|e| StoreError::StoredCase {
                        dir: dir.display().to_string(),
                        message: e.to_string(),
                    })?;
                RecordCheck::new(case, &grid, &manifest.case_hash)
            };
        let (samples, rep) = samples(dir, &check)?;
        for (file, keep) in &rep.discard {
            if *file == path {
                cut(&path, *keep)?;
            }
        }
        let file = OpenOptions::new()
            .create(true)
            .append(true)
            .open(&path)
            .map_err(|e| io_err(&path, e))?;
        let writer = RecordWriter::new(path, file, &manifest.case_hash);
        Ok((
            Store {
                dir: dir.to_path_buf(),
                manifest,
                check,
                writer,
                lock,
            },
            samples,
            rep,
        ))
    }
}

impl<W: Write> Store<W> {
    /// The same store with its record file's writer wrapped by `f` (for tests that inject a
    /// failing disk); the lock stays held.
    pub fn map_writer<V: Write>(self, f: impl FnOnce(W) -> V) -> Store<V> {
        Store {
            dir: self.dir,
            manifest: self.manifest,
            check: self.check,
            writer: self.writer.map(f),
            lock: self.lock,
        }
    }

    /// The record file this store appends to.
    pub fn record_path(&self) -> &Path {
        &self.writer.path
    }

    /// The lock file held.
    pub fn lock_path(&self) -> &Path {
        self.lock.path()
    }

    /// The directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The manifest.
    pub fn manifest(&self) -> &Manifest {
        &self.manifest
    }

    /// Appends one record as a JSON line (one write, then flush; see [`RecordWriter`]), after
    /// checking that the lock file is still the one locked.
    pub fn append(&mut self, rec: &SampleRecord) -> Result<(), StoreError> {
        self.lock.still_held()?;
        self.writer.append(rec)
    }
}

impl<W: Write> SampleSink for Store<W> {
    fn record(&mut self, rec: &SampleRecord) -> Result<(), StoreError> {
        self.append(rec)
    }

    fn stored_states(&self) -> Result<Vec<(String, StoredState)>, StoreError> {
        states(&self.dir, &self.check)
    }

    fn stored_samples(&self) -> Result<Vec<StoredSample>, StoreError> {
        Ok(samples(&self.dir, &self.check)?.0)
    }
}
