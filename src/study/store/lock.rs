//! The writer's locks: one study, one mode, one writer per record file.
//!
//! ```text
//! the directory itself    flock: exclusive for an unsharded writer, shared for a shard, so
//!                         an unsharded writer and a shard never run at once (deleting a
//!                         file cannot undo a lock held on the directory)
//! <record file>.lock      flock, exclusive: one writer per record file; the file holds the
//!                         holder's `pid P on host H`; its inode is checked again before
//!                         every append (a deleted or replaced lock file stops the writer)
//! the other lock files    probed (a shared try-lock, released at once) when a writer starts:
//!                         a shard of another count N, or a shard beside an unsharded writer
//!                         where the directory cannot be locked, is refused, naming it
//! ```
//!
//! Every lock is released by the kernel when its process ends, however it ends (`kill -9`
//! too), so a lock file left by a dead process is simply taken over. Where the file system
//! does not lock directories (some network file systems) the probes alone keep the modes
//! apart.

use super::{io_err, StoreError, LOCK_SUFFIX};
use std::fs::{File, OpenOptions, TryLockError};
use std::io::{Read, Seek, SeekFrom, Write};
use std::os::unix::fs::MetadataExt;
use std::path::{Path, PathBuf};

/// How a writer writes a study: alone, or as shard `index` of `count`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Mode {
    Unsharded,
    Shard { index: usize, count: usize },
}

impl Mode {
    /// The mode of a record file's shard tag (`K-of-N`, see `Shard::file_tag`), if any.
    fn of_tag(tag: Option<&str>) -> Option<Mode> {
        let Some(t) = tag else {
            return Some(Mode::Unsharded);
        };
        let (k, n) = t.split_once("-of-")?;
        Some(Mode::Shard {
            index: k.parse().ok()?,
            count: n.parse().ok()?,
        })
    }

    /// The mode of a lock file's name (`samples.jsonl.lock`, `samples-K-of-N.jsonl.lock`).
    fn of_lock_name(name: &str) -> Option<Mode> {
        let stem = name.strip_suffix(LOCK_SUFFIX)?.strip_suffix(".jsonl")?;
        match stem.strip_prefix("samples") {
            Some("") => Some(Mode::Unsharded),
            Some(rest) => Mode::of_tag(Some(rest.strip_prefix('-')?)),
            None => None,
        }
    }

    /// Whether writers of modes `self` and `other` may run at once (two shards of one count).
    fn beside(self, other: Mode) -> bool {
        match (self, other) {
            (Mode::Shard { index, count }, Mode::Shard { index: i, count: n }) => {
                count == n && index != i
            }
            (Mode::Unsharded, _) | (_, Mode::Unsharded) => false,
        }
    }

    fn describe(self) -> String {
        match self {
            Mode::Unsharded => "an unsharded study".into(),
            Mode::Shard { index, count } => format!("shard {index}/{count}"),
        }
    }
}

/// The locks of one writer, held while the [`super::Store`] is open.
#[derive(Debug)]
pub struct RecordLock {
    path: PathBuf,
    file: File,
    /// The lock file's device and inode when it was taken.
    id: (u64, u64),
    /// The directory, locked (`None` where the file system does not lock directories).
    _dir: Option<File>,
}

/// The text of a lock file, or what stands for it.
fn holder_of(file: &mut File) -> String {
    let mut text = String::new();
    let _ = file.take(4096).read_to_string(&mut text);
    match text.trim() {
        "" => "pid unknown (it is starting)".to_string(),
        t => t.to_string(),
    }
}

/// The writers running in `dir` (but for the holder of lock file `mine`, if given): each lock
/// file that is held, its mode and holder.
fn running(dir: &Path, mine: Option<&Path>) -> Vec<(Mode, String)> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    for e in entries.flatten() {
        let path = e.path();
        let mode = e.file_name().to_str().and_then(Mode::of_lock_name);
        let (Some(mode), false) = (mode, Some(path.as_path()) == mine) else {
            continue;
        };
        let Ok(mut f) = OpenOptions::new().read(true).write(true).open(&path) else {
            continue;
        };
        match f.try_lock_shared() {
            Ok(()) => {
                let _ = f.unlock();
            }
            Err(TryLockError::WouldBlock) => out.push((mode, holder_of(&mut f))),
            Err(TryLockError::Error(_)) => {}
        }
    }
    out.sort_by_key(|(m, _)| m.describe());
    out
}

/// The refusal of a writer of mode `me` in `dir` while `others` run.
fn mode_error(dir: &Path, me: Mode, others: &[(Mode, String)]) -> StoreError {
    let list: Vec<String> = others
        .iter()
        .map(|(m, h)| format!("{} ({h})", m.describe()))
        .collect();
    StoreError::Mode {
        dir: dir.display().to_string(),
        asked: me.describe(),
        running: if list.is_empty() {
            "another writer (starting, or one whose lock file was removed)".into()
        } else {
            list.join(", ")
        },
    }
}

/// Locks the directory for mode `me`: `Ok(None)` where directories cannot be locked.
fn lock_dir(dir: &Path, me: Mode, lock: &Path) -> Result<Option<File>, StoreError> {
    // (`lock` is not ours yet: its holder, if any, is one of those that run.)
    let Ok(d) = File::open(dir) else {
        return Ok(None);
    };
    let r = match me {
        Mode::Unsharded => d.try_lock(),
        Mode::Shard { .. } => d.try_lock_shared(),
    };
    match r {
        Ok(()) => Ok(Some(d)),
        Err(TryLockError::WouldBlock) => {
            let others = running(dir, None);
            // The same mode (two unsharded writers) is a plain lock refusal, below.
            match others.iter().find(|(m, _)| *m == me) {
                Some((_, holder)) => Err(StoreError::Locked {
                    dir: dir.display().to_string(),
                    lock: lock.display().to_string(),
                    holder: holder.clone(),
                }),
                None => Err(mode_error(dir, me, &others)),
            }
        }
        Err(TryLockError::Error(_)) => Ok(None),
    }
}

/// The device and inode of `path`.
fn file_id(path: &Path) -> std::io::Result<(u64, u64)> {
    std::fs::metadata(path).map(|m| (m.dev(), m.ino()))
}

impl RecordLock {
    /// Takes the locks of `record` (a record file path of shard `tag`, or unsharded) in
    /// `dir`, or says who holds them.
    pub(super) fn acquire(
        dir: &Path,
        record: &Path,
        tag: Option<&str>,
    ) -> Result<RecordLock, StoreError> {
        let mut name = record.file_name().unwrap_or_default().to_os_string();
        name.push(LOCK_SUFFIX);
        let path = record.with_file_name(name);
        let me = Mode::of_tag(tag).unwrap_or(Mode::Unsharded);
        let dir_lock = lock_dir(dir, me, &path)?;
        let mut file = OpenOptions::new()
            .create(true)
            .truncate(false)
            .read(true)
            .write(true)
            .open(&path)
            .map_err(|e| io_err(&path, e))?;
        match file.try_lock() {
            Ok(()) => {}
            Err(TryLockError::WouldBlock) => {
                return Err(StoreError::Locked {
                    dir: dir.display().to_string(),
                    lock: path.display().to_string(),
                    holder: holder_of(&mut file),
                });
            }
            Err(TryLockError::Error(e)) => return Err(io_err(&path, e)),
        }
        // Held now: a writer of another mode that runs is refused (ours is released on return).
        let others: Vec<(Mode, String)> = running(dir, Some(&path))
            .into_iter()
            .filter(|(m, _)| !me.beside(*m))
            .collect();
        if !others.is_empty() {
            return Err(mode_error(dir, me, &others));
        }
        // Ours now (a dead holder's text, if any, is replaced).
        let text = format!("pid {} on host {}\n", std::process::id(), host_name());
        file.set_len(0)
            .and_then(|_| file.seek(SeekFrom::Start(0)))
            .and_then(|_| file.write_all(text.as_bytes()))
            .map_err(|e| io_err(&path, e))?;
        let id = file.metadata().map_err(|e| io_err(&path, e))?;
        Ok(RecordLock {
            path,
            id: (id.dev(), id.ino()),
            file,
            _dir: dir_lock,
        })
    }

    /// The lock file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Whether the lock file is still the one locked: deleted or replaced, a second writer may
    /// hold a lock of its own on the new file, so this one must stop writing.
    pub(super) fn still_held(&self) -> Result<(), StoreError> {
        match file_id(&self.path) {
            Ok(id) if id == self.id => Ok(()),
            found => Err(StoreError::LockLost {
                lock: self.path.display().to_string(),
                what: match found {
                    Ok(_) => "replaced by another file".into(),
                    Err(e) => format!("gone ({e})"),
                },
            }),
        }
    }
}

impl Drop for RecordLock {
    fn drop(&mut self) {
        // Still locked here: nobody else reads a half-emptied file as theirs.
        let _ = self.file.set_len(0);
    }
}

/// This machine's host name (`/proc/sys/kernel/hostname`, else `$HOSTNAME`, else `unknown`).
pub fn host_name() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .ok()
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .or_else(|| std::env::var("HOSTNAME").ok().filter(|s| !s.is_empty()))
        .unwrap_or_else(|| "unknown".into())
}

/// The lock file of the record file of shard `tag` (or the unsharded one) of `dir`.
fn lock_path(dir: &Path, tag: Option<&str>) -> PathBuf {
    dir.join(format!("{}{LOCK_SUFFIX}", super::record_file_name(tag)))
}

/// What the lock file of shard `tag` (or the unsharded one) of `dir` says, without locking
/// it: `pid P on host H` of the writer that took it last and has not closed its store (or
/// that was killed), if any.
pub fn lock_text(dir: &Path, tag: Option<&str>) -> Option<String> {
    // A regular file only, its first 4 KiB (a lock file holds one `pid P on host H` line).
    let path = lock_path(dir, tag);
    super::read::regular_file(&path).ok()?;
    let mut t = String::new();
    File::open(&path)
        .ok()?
        .take(4096)
        .read_to_string(&mut t)
        .ok()?;
    Some(t.trim().to_string()).filter(|t| !t.is_empty())
}

/// Who writes the record file of shard `tag` (or the unsharded one) of `dir` now, if anyone:
/// the holder's `pid P on host H`. (A probe: it holds a shared lock for an instant, so a
/// writer starting in that instant is refused; to wait for a writer, read [`lock_text`].)
pub fn writer_of(dir: &Path, tag: Option<&str>) -> Option<String> {
    let mut f = OpenOptions::new()
        .read(true)
        .write(true)
        .open(lock_path(dir, tag))
        .ok()?;
    match f.try_lock_shared() {
        Ok(()) => {
            let _ = f.unlock();
            None
        }
        Err(TryLockError::WouldBlock) => Some(holder_of(&mut f)),
        Err(TryLockError::Error(_)) => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lock_names_give_the_modes_and_only_shards_of_one_count_go_together() {
        let shard = |index, count| Mode::Shard { index, count };
        assert_eq!(
            Mode::of_lock_name("samples.jsonl.lock"),
            Some(Mode::Unsharded)
        );
        assert_eq!(
            Mode::of_lock_name("samples-3-of-8.jsonl.lock"),
            Some(shard(3, 8))
        );
        assert_eq!(Mode::of_lock_name("samples.jsonl"), None);
        assert_eq!(Mode::of_lock_name("runs.jsonl.lock"), None);
        assert!(shard(0, 2).beside(shard(1, 2)));
        assert!(!shard(0, 2).beside(shard(1, 3)));
        assert!(!shard(0, 2).beside(shard(0, 2)));
        assert!(!shard(0, 2).beside(Mode::Unsharded));
        assert!(!Mode::Unsharded.beside(Mode::Unsharded));
    }
}
