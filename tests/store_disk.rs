//! A full or failing disk: an append that fails stops the study with an error naming the
//! record file; the directory stays a valid store (at most one torn last record); once the
//! disk is writable again the same study resumes to the same final statistics.
//!
//! In process with an injected failure (a writer that fails with ENOSPC after N bytes), and
//! through the binary on a small tmpfs when the test may mount one (root); otherwise that
//! part prints `SKIPPED:` with the reason.

use pulsescope::study::case;
use pulsescope::study::store::{self, Store, StoreError};
use pulsescope::study::{run, Study, StudyError};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::AtomicBool;
use std::sync::mpsc;

mod common;

fn case_text() -> String {
    common::small_inflow_case("disk-full", 2, 2, 1, r#""pp", "rm""#, 16)
}

fn study() -> Study {
    let c = case::parse(&case_text(), "disk-full.toml", None).expect("case");
    Study::new(c, None).expect("study")
}

fn tmp(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("store_disk");
    std::fs::create_dir_all(&dir).expect("temp dir");
    let p = dir.join(name);
    let _ = std::fs::remove_dir_all(&p);
    p
}

/// Passes `budget` bytes through, then fails every write with ENOSPC (the first failing write
/// may pass part of its bytes, as a real full disk does).
struct FailAfter<W> {
    inner: W,
    budget: usize,
}

impl<W: Write> Write for FailAfter<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        if self.budget == 0 {
            return Err(std::io::Error::from_raw_os_error(28));
        }
        let n = buf.len().min(self.budget);
        let n = self.inner.write(&buf[..n])?;
        self.budget -= n;
        Ok(n)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.inner.flush()
    }
}

fn run_to_end(dir: &Path, s: &Study) -> pulsescope::study::StudyStatistics {
    let (mut st, stored, _) = Store::open(dir, &s.case, s.level, s.grid.len(), None).expect("open");
    let prior = s.points_from_store(&stored).expect("prior");
    let (tx, _rx) = mpsc::channel();
    let (_, points) = run(s, prior, &mut st, 2, &tx, &AtomicBool::new(false)).expect("run");
    s.statistics(&points).expect("statistics")
}

#[test]
fn a_failing_append_stops_the_study_keeps_a_valid_store_and_resumes() {
    let s = study();
    let reference_dir = tmp("reference");
    let reference = run_to_end(&reference_dir, &s);
    assert!(reference.finished);
    let bytes = std::fs::read(reference_dir.join("samples.jsonl")).expect("records");
    let first_line = bytes.iter().position(|&b| b == b'\n').expect("a line") + 1;

    // Two records and a half fit on the "disk".
    let dir = tmp("injected");
    let (st, stored, _) = Store::open(&dir, &s.case, s.level, s.grid.len(), None).expect("open");
    assert!(stored.is_empty());
    let record = st.record_path().to_path_buf();
    let mut st = st.map_writer(|f| FailAfter {
        inner: f,
        budget: 2 * first_line + first_line / 2,
    });
    let (tx, _rx) = mpsc::channel();
    let e = match run(&s, Vec::new(), &mut st, 1, &tx, &AtomicBool::new(false)) {
        Err(e) => e,
        Ok(_) => panic!("the study did not stop on a full disk"),
    };
    drop(st);
    let msg = e.to_string();
    assert!(
        matches!(&e, StudyError::Sink(StoreError::Append { path, .. }) if Path::new(path) == record),
        "{e:?}"
    );
    assert!(msg.contains(&record.display().to_string()), "{msg}");
    assert!(msg.contains("No space left on device"), "{msg}");
    assert!(msg.contains("run the same command again"), "{msg}");

    // Still a valid store: complete records, and one torn last line at most.
    let (kept, rep) = store::read_samples(&dir).expect("a valid store");
    assert_eq!(kept.len(), 2, "{rep:?}");
    assert_eq!(rep.torn, 1, "{rep:?}");

    // Space is back: the same study resumes to the same statistics.
    let resumed = run_to_end(&dir, &s);
    assert_eq!(resumed, reference);
    let (all, rep) = store::read_samples(&dir).expect("store");
    assert_eq!(all.len(), s.grid.len());
    assert_eq!(rep.torn, 0);
}

fn sh(args: &[&str]) -> Result<(), String> {
    let o = Command::new(args[0])
        .args(&args[1..])
        .output()
        .map_err(|e| format!("{}: {e}", args[0]))?;
    if o.status.success() {
        Ok(())
    } else {
        Err(format!(
            "{}: {}",
            args.join(" "),
            String::from_utf8_lossy(&o.stderr).trim()
        ))
    }
}

struct Mount(PathBuf);

impl Drop for Mount {
    fn drop(&mut self) {
        let _ = sh(&["umount", &self.0.display().to_string()]);
    }
}

fn report_statistics(dir: &Path) -> String {
    let o = Command::new(env!("CARGO_BIN_EXE_pulsescope"))
        .args(["report", &dir.display().to_string(), "--format", "json"])
        .output()
        .expect("report");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
    serde_json::to_string(&v["statistics"]).expect("json")
}

#[test]
fn a_full_tmpfs_stops_the_study_and_the_same_command_resumes_after_space_is_freed() {
    let root = tmp("tmpfs");
    std::fs::create_dir_all(&root).expect("dir");
    let case = root.join("disk-full.toml");
    std::fs::write(&case, case_text()).expect("case");
    let reference = root.join("reference");
    let study = |out: &Path| {
        Command::new(env!("CARGO_BIN_EXE_pulsescope"))
            .args([
                "study",
                "--case",
                &case.display().to_string(),
                "--out",
                &out.display().to_string(),
                "--threads",
                "2",
                "--quiet",
            ])
            .output()
            .expect("study")
    };
    let o = study(&reference);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let size = std::fs::metadata(reference.join("samples.jsonl"))
        .expect("records")
        .len();

    let mnt = root.join("mnt");
    std::fs::create_dir_all(&mnt).expect("mount point");
    // Room for the small files (a page each) and half of the records.
    let pages = 4 + size / 2 / 4096;
    let m = mnt.display().to_string();
    if let Err(e) = sh(&[
        "mount",
        "-t",
        "tmpfs",
        "-o",
        &format!("size={}", pages * 4096),
        "tmpfs",
        &m,
    ]) {
        println!("SKIPPED: cannot mount a small tmpfs here ({e})");
        return;
    }
    let _mount = Mount(mnt.clone());
    let dir = mnt.join("study");
    let o = study(&dir);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(
        !o.status.success(),
        "the study fit on the small disk: {err}"
    );
    let record = dir.join("samples.jsonl").display().to_string();
    assert!(
        err.contains(&record) && err.contains("No space left on device"),
        "{err}"
    );
    let (kept, rep) = store::read_samples(&dir).expect("a valid store");
    assert!(rep.torn <= 1, "{rep:?}");
    assert!(kept.len() < 7, "{} records", kept.len());

    sh(&["mount", "-o", "remount,size=64m", &m]).expect("remount larger");
    let o = study(&dir);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(report_statistics(&dir), report_statistics(&reference));
}
