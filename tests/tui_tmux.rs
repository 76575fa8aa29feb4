//! End to end: the real binary in a detached tmux session (100×30) in a temporary working
//! directory: it starts and shows the tree, Tab switches the case, q quits, and the terminal
//! is back on the main screen with the shell's output. Skipped (with a message) without tmux;
//! CI installs it.

use std::path::PathBuf;
use std::process::Command;
use std::time::{Duration, Instant};

fn tmux(args: &[&str]) -> Option<String> {
    let out = Command::new("tmux").args(args).output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).into_owned())
}

fn wait_for(session: &str, what: &dyn Fn(&str) -> bool, secs: u64) -> Option<String> {
    let t0 = Instant::now();
    let mut last = String::new();
    while t0.elapsed() < Duration::from_secs(secs) {
        if let Some(s) = tmux(&["capture-pane", "-t", session, "-p"]) {
            if what(&s) {
                return Some(s);
            }
            last = s;
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    eprintln!("pane after {secs} s:\n{last}");
    None
}

struct Session(String);

impl Drop for Session {
    fn drop(&mut self) {
        let _ = tmux(&["kill-session", "-t", &self.0]);
    }
}

/// Starts the workbench in a new session `tag`; None (after saying so) without tmux.
fn start(tag: &str) -> Option<(Session, PathBuf)> {
    if tmux(&["-V"]).is_none() {
        eprintln!("SKIPPED: tmux is not installed (CI installs it: apt-get install tmux)");
        return None;
    }
    let bin = env!("CARGO_BIN_EXE_pulsescope");
    let dir: PathBuf =
        std::env::temp_dir().join(format!("pulsescope-tmux-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    let name = format!("pulsescope-e2e-{tag}-{}", std::process::id());
    let session = Session(name.clone());
    let script = format!(
        "cd '{}' && '{}'; echo \"workbench exited: $?\"; sleep 30",
        dir.display(),
        bin
    );
    tmux(&[
        "new-session",
        "-d",
        "-s",
        &name,
        "-x",
        "100",
        "-y",
        "30",
        "sh",
        "-c",
        &script,
    ])
    .expect("tmux starts a session");
    Some((session, dir))
}

#[test]
fn start_switch_case_quit_restores_the_terminal() {
    let Some((session, dir)) = start("keys") else {
        return;
    };
    let name = session.0.clone();
    let screen = wait_for(
        &name,
        &|s| s.contains("Arteries") && s.contains("aorta"),
        20,
    )
    .expect("the workbench shows the artery tree");
    assert!(screen.contains("1 inflow"), "{screen}");
    assert_eq!(
        tmux(&["display-message", "-p", "-t", &name, "#{alternate_on}"]).as_deref(),
        Some("1\n"),
        "the workbench runs on the alternate screen"
    );
    tmux(&["send-keys", "-t", &name, "Tab"]).expect("send Tab");
    wait_for(
        &name,
        &|s| {
            s.lines()
                .rfind(|l| !l.trim().is_empty())
                .is_some_and(|l| l.starts_with(" proximal "))
        },
        10,
    )
    .expect("the status bar names the proximal case");
    tmux(&["send-keys", "-t", &name, "q"]).expect("send q");
    let after =
        wait_for(&name, &|s| s.contains("workbench exited:"), 10).expect("the workbench quits");
    assert!(after.contains("workbench exited: 0"), "{after}");
    assert!(
        !after.contains("Arteries"),
        "the alternate screen is left:\n{after}"
    );
    assert_eq!(
        tmux(&["display-message", "-p", "-t", &name, "#{alternate_on}"]).as_deref(),
        Some("0\n")
    );
    drop(session);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn sigterm_quits_cleanly() {
    let Some((session, dir)) = start("term") else {
        return;
    };
    let name = session.0.clone();
    wait_for(&name, &|s| s.contains("Arteries"), 20).expect("the workbench starts");
    // The pane runs `sh -c`; the workbench is its child.
    let sh = tmux(&["display-message", "-p", "-t", &name, "#{pane_pid}"]).expect("pane pid");
    let sh = sh.trim();
    let children = std::fs::read_to_string(format!("/proc/{sh}/task/{sh}/children"))
        .expect("the shell's children");
    let pid = children
        .split_whitespace()
        .next()
        .expect("the workbench's pid");
    let ok = Command::new("kill")
        .args(["-TERM", pid])
        .status()
        .expect("kill runs");
    assert!(ok.success());
    let after = wait_for(&name, &|s| s.contains("workbench exited:"), 10)
        .expect("the workbench quits on SIGTERM");
    assert!(after.contains("workbench exited: 0"), "{after}");
    assert_eq!(
        tmux(&["display-message", "-p", "-t", &name, "#{alternate_on}"]).as_deref(),
        Some("0\n")
    );
    drop(session);
    let _ = std::fs::remove_dir_all(&dir);
}
