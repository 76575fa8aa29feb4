//! Following a study directory that another process fills (`pulsescope tui --watch`, the
//! workbench's view of a detached or Slurm study): complete lines only, a bounded batch per
//! poll.

use super::check::{verify, RecordCheck, Sum, Verdict};
use super::read::{record_files, FullRecord, StoreLine, MAX_LINE};
use super::StoreError;
use crate::study::record::SampleRecord;
use std::collections::HashMap;
use std::fs::File;
use std::io::{Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};

/// Follows a directory that another process fills: each [`Follower::poll`] returns the
/// records completed since the last one, from every record file (new shard files included).
///
/// Only complete lines are read: a line being written is read at the next poll, from where the
/// last read ended. A line that is not a good record (torn by a kill, foreign, or failing a
/// check of [`super::check`], as [`super::StudyDir::read`] would) is skipped and counted
/// ([`Follower::rejected`]); so is a line longer than [`MAX_LINE`]. Only regular files are
/// read. A file cut back (a writer cutting a torn tail when it starts: shorter now, or no longer
/// holding the last bytes read, when the writer appended past them before this poll) is read
/// on from its last good line.
///
/// A poll reads at most [`Follower::POLL_BYTES`] of each file (more only when one line is
/// longer), so following a large store that is already on disk (a 2561-run store is ~160 MB)
/// holds one bounded batch of records in memory at a time, not the whole store;
/// [`Follower::caught_up`] says whether the last poll reached the end of every file.
#[derive(Debug)]
pub struct Follower {
    dir: PathBuf,
    check: RecordCheck,
    files: HashMap<PathBuf, Position>,
    caught_up: bool,
    rejected: usize,
}

/// How far a file has been read.
#[derive(Clone, Copy, Debug, Default)]
struct Position {
    offset: u64,
    /// The end of the last good record (where a cut file is read on from).
    good_end: u64,
    /// Inside a line longer than [`MAX_LINE`]: skip to its end.
    skipping: bool,
    /// A record with a checksum was read: every later one must have one.
    sealed: bool,
    /// The last bytes read, ending at `offset` (`tail_len` of them): a file that no longer
    /// has them there was cut and written again since (a writer that resumes cuts a torn or
    /// bad tail, then appends, possibly past `offset` before the next poll).
    tail: [u8; TAIL],
    tail_len: usize,
}

/// Bytes of a file's last read kept to recognise a cut file.
const TAIL: usize = 16;

impl Position {
    /// Whether the file still holds the bytes last read before `offset`.
    fn still_there(&self, path: &Path) -> bool {
        if self.tail_len == 0 {
            return true;
        }
        let start = self.offset - self.tail_len as u64;
        matches!(
            read_from(path, start, self.tail_len as u64),
            Ok((b, _)) if b[..] == self.tail[..self.tail_len]
        )
    }

    /// Remembers the end of `bytes`, which ends at `offset`.
    fn keep_tail(&mut self, bytes: &[u8]) {
        let n = bytes.len().min(TAIL);
        self.tail[..n].copy_from_slice(&bytes[bytes.len() - n..]);
        self.tail_len = n;
    }
}

impl Follower {
    /// The most bytes of one file a poll reads (unless a single line is longer).
    pub const POLL_BYTES: u64 = 8 << 20;

    /// A follower of `dir` that has read nothing yet, checking records with `check` (see
    /// [`super::StudyDir::follower`]).
    pub fn new(dir: &Path, check: RecordCheck) -> Follower {
        Follower {
            dir: dir.to_path_buf(),
            check,
            files: HashMap::new(),
            caught_up: false,
            rejected: 0,
        }
    }

    /// Whether the last poll read every file to its end (poll again at once if not).
    pub fn caught_up(&self) -> bool {
        self.caught_up
    }

    /// Lines skipped so far because they are not good records.
    pub fn rejected(&self) -> usize {
        self.rejected
    }

    /// The records completed since the last poll, file by file in name order, at most
    /// [`Follower::POLL_BYTES`] of each file; a file that cannot be read now is read next time.
    pub fn poll(&mut self) -> Result<Vec<SampleRecord>, StoreError> {
        let (files, _) = record_files(&self.dir)?;
        let mut out = Vec::new();
        self.caught_up = true;
        for path in files {
            let mut pos = self.files.get(&path).copied().unwrap_or_default();
            let cut = std::fs::metadata(&path).is_ok_and(|m| m.len() < pos.offset);
            if cut || !pos.still_there(&path) {
                pos.offset = pos.good_end;
                pos.skipping = false;
                pos.tail_len = 0;
            }
            let mut cap = Self::POLL_BYTES;
            let (bytes, at_eof) = loop {
                let Ok((bytes, at_eof)) = read_from(&path, pos.offset, cap) else {
                    break (Vec::new(), true);
                };
                let newline = bytes.contains(&b'\n');
                match () {
                    // One line longer than the cap: read more of it, up to a record's bound.
                    () if !newline && !at_eof && cap < MAX_LINE as u64 => {
                        cap = cap.saturating_mul(2)
                    }
                    () => break (bytes, at_eof),
                }
            };
            self.caught_up &= at_eof;
            let Some(end) = bytes.iter().rposition(|&b| b == b'\n') else {
                if bytes.len() as u64 >= MAX_LINE as u64 {
                    // Not a record: skip what was read, and the rest of the line next time.
                    pos.offset += bytes.len() as u64;
                    pos.tail_len = 0;
                    self.rejected += usize::from(!pos.skipping);
                    pos.skipping = true;
                }
                self.files.insert(path, pos);
                continue;
            };
            let mut start = 0;
            for line in bytes[..end].split(|&b| b == b'\n') {
                let line_end = pos.offset + (start + line.len() + 1) as u64;
                start += line.len() + 1;
                if std::mem::take(&mut pos.skipping) || line.is_empty() {
                    continue;
                }
                match self.good(line, &mut pos.sealed) {
                    Some(r) => {
                        pos.good_end = line_end;
                        out.push(r);
                    }
                    None => self.rejected += 1,
                }
            }
            pos.offset += end as u64 + 1;
            pos.keep_tail(&bytes[..=end]);
            self.files.insert(path, pos);
        }
        Ok(out)
    }

    /// The record of a line, if it is a good one.
    fn good(&self, line: &[u8], sealed: &mut bool) -> Option<SampleRecord> {
        let rec = FullRecord::parse(line).ok()?;
        match verify(line) {
            Sum::Valid => *sealed = true,
            Sum::Absent if !*sealed => {}
            Sum::Absent | Sum::Mismatch { .. } => return None,
        }
        match self.check.check(&rec.view()) {
            Verdict::Use(_) => Some(rec.into_record()),
            Verdict::OutsideGrid | Verdict::Bad(_) => None,
        }
    }
}

/// At most `cap` bytes of `path` (a regular file) from `offset`, and whether they reach the
/// end of the file.
fn read_from(path: &Path, offset: u64, cap: u64) -> std::io::Result<(Vec<u8>, bool)> {
    let mut f = File::open(path)?;
    f.seek(SeekFrom::Start(offset))?;
    let mut buf = Vec::new();
    Read::by_ref(&mut f).take(cap).read_to_end(&mut buf)?;
    let at_eof = (buf.len() as u64) < cap || f.read(&mut [0u8; 1])? == 0;
    Ok((buf, at_eof))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::record::SampleOutcome;
    use crate::study::{case, Study};
    use std::io::Write;

    fn study() -> Study {
        Study::new(case::resolve("inflow").expect("case"), Some(2)).expect("study")
    }

    /// Point `k` of the study as a (failed) record.
    fn record(s: &Study, k: usize) -> SampleRecord {
        let xi = s.grid.point(k).to_vec();
        SampleRecord {
            index: k,
            key: s.key_text(k),
            level: s.first_level(k),
            inputs: s.case.physical(&xi),
            xi,
            outcome: SampleOutcome::Failed {
                reason: format!("test record {k}"),
            },
        }
    }

    fn line(s: &Study, k: usize) -> Vec<u8> {
        let mut l = serde_json::to_vec(&record(s, k)).expect("json");
        l.push(b'\n');
        l
    }

    /// A line being written (no newline yet) is not read; once the rest of it arrives it is
    /// read whole, exactly once, and a complete line that is not a record is skipped.
    #[test]
    fn a_torn_line_is_read_once_it_is_complete() {
        let s = study();
        let check = RecordCheck::new(&s.case, &s.grid, &format!("{:016x}", s.case.hash));
        let dir = std::env::temp_dir().join(format!("pulsescope-follow-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("dir");
        let path = dir.join("samples.jsonl");
        let mut f = std::fs::File::create(&path).expect("record file");
        let second = line(&s, 1);
        let cut = second.len() / 2;
        f.write_all(&line(&s, 0)).expect("write");
        f.write_all(&second[..cut]).expect("write");
        let mut follower = Follower::new(&dir, check);
        let got = follower.poll().expect("poll");
        assert_eq!(got, vec![record(&s, 0)]);
        assert!(follower.caught_up());
        // Nothing new: the torn half is not read again, nor the first line.
        assert_eq!(follower.poll().expect("poll"), Vec::new());
        f.write_all(&second[cut..]).expect("write");
        f.write_all(b"{not a record}\n").expect("write");
        f.write_all(&line(&s, 2)).expect("write");
        assert_eq!(
            follower.poll().expect("poll"),
            vec![record(&s, 1), record(&s, 2)]
        );
        assert_eq!(follower.rejected(), 1);
        assert_eq!(follower.poll().expect("poll"), Vec::new());
        let _ = std::fs::remove_dir_all(&dir);
    }

    /// A writer that starts cuts a torn tail and a last line that is not a record off the
    /// file (`store::files`): the follower, which had read past the bad line, reads on from
    /// its last good record, so the record written after the cut is read whole and nothing
    /// is read twice.
    #[test]
    fn a_file_cut_back_to_its_last_good_record_is_read_on_from_there() {
        let s = study();
        let check = RecordCheck::new(&s.case, &s.grid, &format!("{:016x}", s.case.hash));
        let dir =
            std::env::temp_dir().join(format!("pulsescope-follow-cut-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("dir");
        let path = dir.join("samples.jsonl");
        let first = line(&s, 0);
        let torn = line(&s, 1);
        let mut f = std::fs::File::create(&path).expect("record file");
        f.write_all(&first).expect("write");
        f.write_all(b"{not a record}\n").expect("write");
        f.write_all(&torn[..torn.len() / 3]).expect("write");
        drop(f);
        let mut follower = Follower::new(&dir, check);
        assert_eq!(follower.poll().expect("poll"), vec![record(&s, 0)]);
        assert_eq!(
            follower.rejected(),
            1,
            "the bad line is skipped and counted"
        );
        // The resuming writer cuts everything after the last good record, then appends.
        let f = std::fs::OpenOptions::new()
            .write(true)
            .open(&path)
            .expect("reopen");
        f.set_len(first.len() as u64).expect("cut");
        drop(f);
        let mut f = std::fs::OpenOptions::new()
            .append(true)
            .open(&path)
            .expect("append");
        f.write_all(&line(&s, 2)).expect("write");
        assert_eq!(follower.poll().expect("poll"), vec![record(&s, 2)]);
        assert_eq!(follower.rejected(), 1, "nothing new rejected");
        assert_eq!(follower.poll().expect("poll"), Vec::new());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
