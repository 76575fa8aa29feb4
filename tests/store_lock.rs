//! One writer per record file, one mode per study: a second writer of a study directory is
//! refused at once with the holder's pid and host and what to do; so is a shard beside an
//! unsharded writer, an unsharded writer beside shards and a shard of another count; the lock
//! of a dead process is taken over; shards of one count keep separate locks; deleting a lock
//! file lets no second writer in unnoticed; readers take none.

use pulsescope::study::case;
use pulsescope::study::store::{self, Store, StoreError};
use pulsescope::study::Study;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

mod common;

fn case_text(name: &str) -> String {
    common::small_inflow_case(name, 3, 3, 3, r#""pp""#, 16)
}

fn tmp(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("store_lock");
    std::fs::create_dir_all(&dir).expect("temp dir");
    let p = dir.join(name);
    let _ = std::fs::remove_dir_all(&p);
    p
}

fn study(name: &str) -> Study {
    let c = case::parse(&case_text(name), name, None).expect("case");
    Study::new(c, None).expect("study")
}

fn open(dir: &Path, s: &Study, shard: Option<&str>) -> Result<Store, StoreError> {
    Store::open(dir, &s.case, s.level, s.grid.len(), shard).map(|(st, _, _)| st)
}

/// [`open`] once the locks of stores just dropped are free: another test of this binary may
/// spawn a process at the moment a lock is held, and the child holds a copy of the lock's file
/// description until it execs (milliseconds, longer on a loaded machine).
fn open_when_free(dir: &Path, s: &Study, shard: Option<&str>) -> Store {
    let t0 = Instant::now();
    loop {
        match open(dir, s, shard) {
            Ok(st) => return st,
            Err(StoreError::Locked { .. } | StoreError::Mode { .. })
                if t0.elapsed() < Duration::from_secs(30) =>
            {
                std::thread::sleep(Duration::from_millis(20))
            }
            Err(e) => panic!("{shard:?}: {e}"),
        }
    }
}

fn host() -> String {
    store::host_name()
}

#[test]
fn a_second_writer_in_the_same_process_is_refused_and_so_is_a_shard_beside_it() {
    let dir = tmp("same-process");
    let s = study("lock-a");
    let first = open(&dir, &s, None).expect("first writer");
    let me = format!("pid {} on host {}", std::process::id(), host());
    let e = open(&dir, &s, None).err().expect("second writer refused");
    let msg = e.to_string();
    assert!(matches!(e, StoreError::Locked { .. }), "{msg}");
    assert!(msg.contains(&dir.display().to_string()), "{msg}");
    assert!(msg.contains(&me), "{msg}");
    assert!(msg.contains("--watch") && !msg.contains("--shard"), "{msg}");
    // A shard beside an unsharded writer: refused, naming what runs.
    let e = open(&dir, &s, Some("0-of-2"))
        .err()
        .expect("a shard beside it is refused");
    let msg = e.to_string();
    assert!(matches!(e, StoreError::Mode { .. }), "{msg}");
    assert!(
        msg.contains("shard 0/2 cannot run beside an unsharded study") && msg.contains(&me),
        "{msg}"
    );
    // Readers take no lock.
    store::read_samples(&dir).expect("read while locked");
    drop(first);
    // Shards of one count run together; another count, or an unsharded writer, is refused.
    let a = open_when_free(&dir, &s, Some("0-of-2"));
    let b = open(&dir, &s, Some("1-of-2")).expect("shard 1/2 beside it");
    assert_ne!(a.lock_path(), b.lock_path());
    let e = open(&dir, &s, Some("0-of-3"))
        .err()
        .expect("another count is refused");
    let msg = e.to_string();
    assert!(
        matches!(e, StoreError::Mode { .. })
            && msg.contains("shard 0/3 cannot run beside shard 0/2")
            && msg.contains("shard 1/2"),
        "{msg}"
    );
    let e = open(&dir, &s, None)
        .err()
        .expect("unsharded beside shards is refused");
    assert!(
        e.to_string()
            .contains("an unsharded study cannot run beside shard 0/2"),
        "{e}"
    );
    drop((a, b));
    open_when_free(&dir, &s, None);
}

/// Deleting the lock file of a running writer: a second unsharded writer is still refused
/// (the directory itself is locked); a second writer of the same shard gets a new lock file,
/// and the first then stops at its next append instead of writing beside it.
#[test]
fn deleting_a_lock_file_lets_no_second_writer_write_unnoticed() {
    use pulsescope::study::SampleSink;
    let dir = tmp("deleted-lock");
    let s = study("lock-d");
    let first = open(&dir, &s, None).expect("first writer");
    std::fs::remove_file(first.lock_path()).expect("delete the lock file");
    let e = open(&dir, &s, None).err().expect("still refused");
    assert!(
        matches!(e, StoreError::Mode { .. }) && e.to_string().contains("lock file was removed"),
        "{e}"
    );
    drop(first);

    let mut first = open_when_free(&dir, &s, Some("0-of-2"));
    std::fs::remove_file(first.lock_path()).expect("delete the lock file");
    let second = open(&dir, &s, Some("0-of-2")).expect("a second writer of the same shard");
    let rec = pulsescope::study::SampleRecord {
        index: 0,
        key: s.key_text(0),
        level: 1,
        xi: s.grid.point(0).to_vec(),
        inputs: s.case.physical(s.grid.point(0)),
        outcome: pulsescope::study::SampleOutcome::Failed {
            reason: "test".into(),
        },
    };
    let e = first.record(&rec).expect_err("the first writer stops");
    let msg = e.to_string();
    assert!(
        matches!(e, StoreError::LockLost { .. }) && msg.contains("another writer"),
        "{msg}"
    );
    drop(second);
    let (kept, _) = store::read_samples(&dir).expect("store");
    assert!(
        kept.is_empty(),
        "the first writer wrote after losing its lock"
    );
}

#[test]
fn a_lock_left_by_a_dead_process_is_taken_over() {
    let dir = tmp("dead-holder");
    let s = study("lock-b");
    std::fs::create_dir_all(&dir).expect("dir");
    // A process that has ended: its pid is free, and it holds no lock.
    let mut child = Command::new("true").spawn().expect("true");
    let dead = child.id();
    child.wait().expect("wait");
    let lock = dir.join("samples.jsonl.lock");
    std::fs::write(&lock, format!("pid {dead} on host {}\n", host())).expect("stale lock");
    let st = open(&dir, &s, None).expect("a stale lock is taken over");
    assert_eq!(st.lock_path(), lock.as_path());
    let text = std::fs::read_to_string(&lock).expect("lock file");
    assert_eq!(
        text.trim(),
        format!("pid {} on host {}", std::process::id(), host())
    );
}

/// A live `pulsescope study` holds the lock: a second one is refused at once (naming it), and
/// after a `kill -9` of the first the lock is free.
#[test]
fn a_live_holder_in_another_process_refuses_a_second_study() {
    let root = tmp("two-processes");
    std::fs::create_dir_all(&root).expect("dir");
    let case = root.join("lock-c.toml");
    // Level 3 with one thread: many seconds of work, long enough to hold the lock.
    std::fs::write(&case, case_text("lock-c")).expect("case");
    let dir = root.join("study");
    let args = [
        "study",
        "--case",
        &case.display().to_string(),
        "--out",
        &dir.display().to_string(),
        "--threads",
        "1",
        "--quiet",
    ];
    let mut first = Command::new(env!("CARGO_BIN_EXE_pulsescope"))
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("first study");
    struct Kill(std::process::Child);
    impl Drop for Kill {
        fn drop(&mut self) {
            let _ = self.0.kill();
            let _ = self.0.wait();
        }
    }
    let pid = first.id();
    let lock = dir.join("samples.jsonl.lock");
    let t0 = Instant::now();
    while !std::fs::read_to_string(&lock).is_ok_and(|t| t.contains(&format!("pid {pid} "))) {
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "the first study took no lock"
        );
        if let Ok(Some(st)) = first.try_wait() {
            panic!("the first study ended early: {st}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let mut guard = Kill(first);
    let o = Command::new(env!("CARGO_BIN_EXE_pulsescope"))
        .args(args)
        .output()
        .expect("second study");
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(!o.status.success(), "the second writer ran: {err}");
    // A writer that waited for the lock instead of refusing would have resumed the first
    // study once it ended and succeeded: the failure above is the refusal (no clock needed).
    assert!(err.contains(&dir.display().to_string()), "{err}");
    assert!(
        err.contains(&format!("pid {pid} on host {}", host())),
        "{err}"
    );
    assert!(err.contains("--watch"), "{err}");
    assert!(
        guard.0.try_wait().expect("try_wait").is_none(),
        "the holder was disturbed"
    );
    // kill -9: the kernel drops the lock; the stale pid in the file does not matter.
    let _ = guard.0.kill();
    let _ = guard.0.wait();
    let c = case::parse(
        &std::fs::read_to_string(&case).expect("case"),
        &case.display().to_string(),
        None,
    )
    .expect("case");
    let s = Study::new(c, None).expect("study");
    open(&dir, &s, None).expect("the lock of a killed study is free");
}
