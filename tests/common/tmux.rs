//! tmux helpers of the workbench's end-to-end tests (`tests/tui_tmux.rs`, `tests/tui_flood.rs`):
//! run tmux, wait for a pane to show something, kill a session on drop, and skip (or, under
//! `PULSESCOPE_REQUIRE_TMUX`, fail) without tmux. Included with `#[path]`.
#![allow(dead_code)]

use std::process::Command;
use std::time::{Duration, Instant};

/// tmux's stdout, or None if it did not run or failed.
pub fn tmux(args: &[&str]) -> Option<String> {
    let out = Command::new("tmux").args(args).output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).into_owned())
}

/// The pane of `session` once `what` holds for it, or None after `secs` (the last pane is
/// printed to stderr).
pub fn wait_for(session: &str, what: &dyn Fn(&str) -> bool, secs: u64) -> Option<String> {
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

/// A tmux session, killed when dropped.
pub struct Session(pub String);

impl Drop for Session {
    fn drop(&mut self) {
        let _ = tmux(&["kill-session", "-t", &self.0]);
    }
}

/// Whether tmux runs. Without it the test is skipped (with a message), unless
/// `PULSESCOPE_REQUIRE_TMUX` is set (`.ci/run` sets it once tmux is installed): then it fails.
pub fn available() -> bool {
    if tmux(&["-V"]).is_some() {
        return true;
    }
    assert!(
        std::env::var_os("PULSESCOPE_REQUIRE_TMUX").is_none(),
        "tmux is required (PULSESCOPE_REQUIRE_TMUX is set) but `tmux -V` does not run"
    );
    eprintln!("SKIPPED: tmux is not installed (CI installs it: apt-get install tmux)");
    false
}
