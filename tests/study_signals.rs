//! `pulsescope study` stopped by SIGTERM, SIGINT or SIGHUP: it says what is kept and how to
//! resume, exits with 128 + the signal's number, and the command it prints resumes the study
//! to its end (issue 24).

mod common;

use common::text;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The longest a stopped study may take to exit (its runs stop at their next poll).
const DEADLINE: Duration = Duration::from_secs(60);

fn tmp(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("study_signals");
    std::fs::create_dir_all(&dir).expect("temp dir");
    let p = dir.join(name);
    let _ = std::fs::remove_dir_all(&p);
    p
}

/// The number of records in the directory's record file.
fn records(dir: &Path) -> usize {
    std::fs::read_to_string(dir.join("samples.jsonl")).map_or(0, |t| t.lines().count())
}

/// Starts a level-3 study (31 runs, one thread: many seconds), signals it with `signal` once
/// its first record is on disk, and checks its exit and message; then resumes it with the
/// printed command.
fn stopped_by(signal: &str, number: i32) {
    let root = tmp(signal);
    std::fs::create_dir_all(&root).expect("dir");
    let case = root.join("signals.toml");
    std::fs::write(
        &case,
        common::small_inflow_case("signals", 3, 3, 1, r#""pp""#, 8),
    )
    .expect("case");
    let dir = root.join("study");
    let mut child = common::bin()
        .args([
            "study",
            "--case",
            &case.display().to_string(),
            "--out",
            &dir.display().to_string(),
            "--threads",
            "1",
            "--quiet",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("study");
    let t0 = Instant::now();
    while records(&dir) == 0 {
        assert!(t0.elapsed() < DEADLINE, "no record was written");
        assert!(
            child.try_wait().expect("wait").is_none(),
            "the study ended early"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    let ok = Command::new("kill")
        .args([&format!("-{signal}"), &child.id().to_string()])
        .status()
        .expect("kill");
    assert!(ok.success());
    let t1 = Instant::now();
    while child.try_wait().expect("wait").is_none() {
        if t1.elapsed() > DEADLINE {
            let _ = child.kill();
            panic!("the study did not stop on {signal}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let o = child.wait_with_output().expect("output");
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(128 + number), "{signal}: {err}");
    let kept = records(&dir);
    assert!(
        err.contains(&format!("stopped by SIG{signal}"))
            && err.contains(&format!(
                "{kept} of 31 points are kept in {}",
                dir.display()
            )),
        "{err}"
    );
    // The command it names resumes the study to its end.
    let resume = err
        .split("Resume with `pulsescope ")
        .nth(1)
        .and_then(|r| r.split('`').next())
        .expect("a resume command");
    let o = Command::new("sh")
        .arg("-c")
        .arg(format!(
            "exec '{}' {resume}",
            env!("CARGO_BIN_EXE_pulsescope")
        ))
        .output()
        .expect("resume");
    let out = text(&o.stdout);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(
        out.contains("Complete") && out.contains(&format!("({kept} resumed)")),
        "{out}"
    );
    assert_eq!(records(&dir), 31);
}

#[test]
fn sigterm_stops_a_study_with_a_resume_command() {
    stopped_by("TERM", 15);
}

#[test]
fn sigint_stops_a_study_with_a_resume_command() {
    stopped_by("INT", 2);
}

#[test]
fn sighup_stops_a_study_with_a_resume_command() {
    stopped_by("HUP", 1);
}
