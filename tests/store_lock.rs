//! One writer per record file: a second writer of a study directory is refused at once with
//! the holder's pid and host and what to do; the lock of a dead process is taken over; shards
//! keep separate locks; readers take none.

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

fn host() -> String {
    store::host_name()
}

#[test]
fn a_second_writer_in_the_same_process_is_refused_and_shards_are_not() {
    let dir = tmp("same-process");
    let s = study("lock-a");
    let first = open(&dir, &s, None).expect("first writer");
    let e = open(&dir, &s, None).err().expect("second writer refused");
    let msg = e.to_string();
    assert!(matches!(e, StoreError::Locked { .. }), "{msg}");
    assert!(msg.contains(&dir.display().to_string()), "{msg}");
    assert!(
        msg.contains(&format!("pid {} on host {}", std::process::id(), host())),
        "{msg}"
    );
    assert!(msg.contains("--watch") && msg.contains("--shard"), "{msg}");
    // A shard has its own file and lock.
    let shard = open(&dir, &s, Some("0-of-2")).expect("a shard beside it");
    assert_ne!(shard.lock_path(), first.lock_path());
    // Readers take no lock.
    store::read_samples(&dir).expect("read while locked");
    drop(first);
    open(&dir, &s, None).expect("free again once the first store is closed");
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
    let t1 = Instant::now();
    let o = Command::new(env!("CARGO_BIN_EXE_pulsescope"))
        .args(args)
        .output()
        .expect("second study");
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(!o.status.success(), "the second writer ran: {err}");
    assert!(
        t1.elapsed() < Duration::from_secs(10),
        "refused only after {:?}",
        t1.elapsed()
    );
    assert!(err.contains(&dir.display().to_string()), "{err}");
    assert!(
        err.contains(&format!("pid {pid} on host {}", host())),
        "{err}"
    );
    assert!(err.contains("--watch") && err.contains("--shard"), "{err}");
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
