//! End to end: the real binary in a detached tmux session (100×30) in a temporary working
//! directory: it starts and shows the tree, Tab switches the case, q quits, and the terminal
//! is back on the main screen with the shell's output. Skipped (with a message) without tmux;
//! CI installs it.

use pulsescope::tui::engine::SHUTDOWN_DEADLINE;
use std::path::PathBuf;
use std::process::Command;
use std::time::{Duration, Instant};

#[path = "common/tmux.rs"]
mod tmux_util;
use tmux_util::{tmux, wait_for, Session};

/// Starts the workbench in a new session `tag`; None (after saying so) without tmux.
fn start(tag: &str) -> Option<(Session, PathBuf)> {
    if !tmux_util::available() {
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
    a_signal_quits_cleanly("TERM", 143);
}

#[test]
fn sigint_quits_cleanly() {
    a_signal_quits_cleanly("INT", 130);
}

/// A signal: the workbench quits as on `q`, restores the terminal, and exits with 128 + the
/// signal's number (SIGHUP: below, with the store).
fn a_signal_quits_cleanly(signal: &str, code: i32) {
    let Some((session, dir)) = start(&signal.to_lowercase()) else {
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
        .args([&format!("-{signal}"), pid])
        .status()
        .expect("kill runs");
    assert!(ok.success());
    let after = wait_for(&name, &|s| s.contains("workbench exited:"), 10)
        .expect("the workbench quits on the signal");
    assert!(
        after.contains(&format!("workbench exited: {code}")),
        "{after}"
    );
    assert_eq!(
        tmux(&["display-message", "-p", "-t", &name, "#{alternate_on}"]).as_deref(),
        Some("0\n")
    );
    drop(session);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Sends `bytes` to the pane as they are (`send-keys -H`: one hex byte per argument), e.g. a
/// raw SGR mouse report, which `send-keys -M` cannot fabricate in a detached session.
fn send_raw(session: &str, bytes: &[u8]) -> Option<String> {
    let hex: Vec<String> = bytes.iter().map(|b| format!("{b:02x}")).collect();
    let mut args = vec!["send-keys", "-t", session, "-H"];
    args.extend(hex.iter().map(String::as_str));
    tmux(&args)
}

/// A left click at the 0-based cell (`x`, `y`): SGR press `ESC [ < 0 ; X ; Y M` and release
/// (`m`), 1-based coordinates.
fn sgr_click(session: &str, x: usize, y: usize) {
    let press = format!("\x1b[<0;{};{}M", x + 1, y + 1);
    let release = format!("\x1b[<0;{};{}m", x + 1, y + 1);
    send_raw(session, press.as_bytes()).expect("send the press");
    send_raw(session, release.as_bytes()).expect("send the release");
}

fn status_line(s: &str) -> String {
    s.lines()
        .rfind(|l| !l.trim().is_empty())
        .unwrap_or("")
        .to_string()
}

#[test]
fn mouse_clicks_switch_the_case_and_select_an_artery() {
    let Some((session, dir)) = start("mouse") else {
        return;
    };
    let name = session.0.clone();
    let screen = wait_for(
        &name,
        &|s| s.contains("Arteries") && s.contains("aorta"),
        20,
    )
    .expect("the workbench starts");
    let top = screen.lines().next().unwrap_or("");
    let col = top
        .find("2 proximal")
        .map(|b| top[..b].chars().count())
        .expect("the proximal tab");
    sgr_click(&name, col + 2, 0);
    wait_for(&name, &|s| status_line(s).starts_with(" proximal "), 10)
        .expect("a click on the tab switches to the proximal case");
    // Click on the row of an artery: the waveform pane names it.
    let screen = wait_for(&name, &|s| s.contains("Thoracic"), 10).expect("the tree");
    let (y, line) = screen
        .lines()
        .enumerate()
        .find(|(_, l)| l.contains("Thoracic"))
        .expect("a Thoracic aorta row");
    let x = line
        .find("Thoracic")
        .map(|b| line[..b].chars().count())
        .unwrap_or(6);
    sgr_click(&name, x, y);
    wait_for(
        &name,
        &|s| s.lines().nth(1).is_some_and(|l| l.contains("Thoracic")),
        10,
    )
    .expect("the waveform pane's title names the clicked artery");
    tmux(&["send-keys", "-t", &name, "q"]).expect("send q");
    wait_for(&name, &|s| s.contains("workbench exited: 0"), 10).expect("quits");
    drop(session);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn resizing_the_window_redraws_without_stale_cells() {
    let Some((session, dir)) = start("resize") else {
        return;
    };
    let name = session.0.clone();
    wait_for(&name, &|s| s.contains("Arteries"), 20).expect("the workbench starts");
    let resize = |w: &str, h: &str| {
        tmux(&["resize-window", "-t", &name, "-x", w, "-y", h]).expect("resize-window");
    };
    resize("40", "12");
    wait_for(
        &name,
        &|s| s.contains("40×12") && !s.contains("Arteries"),
        10,
    )
    .expect("the too-small message, and nothing else");
    resize("200", "60");
    let big = wait_for(
        &name,
        &|s| s.contains("Arteries") && !s.contains("40×12"),
        10,
    )
    .expect("the full screen at 200×60");
    assert!(big.lines().count() <= 60);
    assert!(status_line(&big).starts_with(" inflow "), "{big}");
    resize("80", "24");
    let small = wait_for(
        &name,
        &|s| s.contains("Arteries") && s.lines().all(|l| l.chars().count() <= 80),
        10,
    )
    .expect("the full screen at 80×24");
    assert!(!small.contains("40×12"), "{small}");
    tmux(&["send-keys", "-t", &name, "q"]).expect("send q");
    wait_for(&name, &|s| s.contains("workbench exited: 0"), 10).expect("quits");
    drop(session);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Bytes per second the pane's program writes (tmux `pipe-pane` into a file), over `secs`.
fn rate(file: &std::path::Path, secs: f64) -> f64 {
    let size = || std::fs::metadata(file).map_or(0, |m| m.len());
    let n0 = size();
    std::thread::sleep(Duration::from_secs_f64(secs));
    (size() - n0) as f64 / secs
}

/// The byte rates of the README: streaming (the default inflow study at full speed) and idle
/// (paused), at 120×40 and 80×24. Prints them (`--nocapture`) and checks the targets:
/// streaming < 5 KB/s, idle < 200 B/s.
#[test]
fn bytes_per_second_streaming_and_idle() {
    let Some((session, dir)) = start("bytes") else {
        return;
    };
    let name = session.0.clone();
    let out = dir.join("pane.out");
    let resize = |w: &str, h: &str| {
        tmux(&["resize-window", "-t", &name, "-x", w, "-y", h]).expect("resize-window");
        std::thread::sleep(Duration::from_millis(500));
    };
    resize("120", "40");
    wait_for(&name, &|s| s.contains("▶ running"), 60).expect("the study streams");
    let cmd = format!("cat >> '{}'", out.display());
    tmux(&["pipe-pane", "-t", &name, "-o", &cmd]).expect("pipe-pane");
    std::thread::sleep(Duration::from_secs(1));
    let stream_120 = rate(&out, 6.0);
    resize("80", "24");
    let stream_80 = rate(&out, 6.0);
    // Idle: paused, or already done (the inflow study takes ~7 s on 2 idle cores, so it may
    // finish within the two streaming windows; a finished study's screen is as idle).
    tmux(&["send-keys", "-t", &name, "Space"]).expect("pause");
    wait_for(
        &name,
        &|s| s.contains("paused") || status_line(s).contains("✓ done"),
        10,
    )
    .expect("paused or done");
    std::thread::sleep(Duration::from_secs(2));
    let idle_80 = rate(&out, 6.0);
    resize("120", "40");
    std::thread::sleep(Duration::from_secs(1));
    let idle_120 = rate(&out, 6.0);
    eprintln!(
        "bytes/s: streaming 120x40 {stream_120:.0}, 80x24 {stream_80:.0}; \
         idle 120x40 {idle_120:.0}, 80x24 {idle_80:.0}"
    );
    assert!(stream_120 > 0.0, "the study streams");
    assert!(stream_120 < 5000.0 && stream_80 < 5000.0);
    assert!(idle_120 < 200.0 && idle_80 < 200.0);
    tmux(&["send-keys", "-t", &name, "q"]).expect("send q");
    wait_for(&name, &|s| s.contains("workbench exited: 0"), 10).expect("quits");
    drop(session);
    let _ = std::fs::remove_dir_all(&dir);
}

/// The workbench's pid: the child of the pane's shell.
fn workbench_pid(name: &str) -> String {
    let sh = tmux(&["display-message", "-p", "-t", name, "#{pane_pid}"]).expect("pane pid");
    let sh = sh.trim();
    let children = std::fs::read_to_string(format!("/proc/{sh}/task/{sh}/children"))
        .expect("the shell's children");
    children
        .split_whitespace()
        .next()
        .expect("the workbench's pid")
        .to_string()
}

fn alive(pid: &str) -> bool {
    std::fs::read_to_string(format!("/proc/{pid}/stat")).is_ok_and(|s| {
        s.rsplit_once(") ")
            .is_some_and(|(_, rest)| !rest.starts_with('Z'))
    })
}

/// Whether a process holds the lock of a record file now (taking it, if free, for a moment).
fn locked(lock: &std::path::Path) -> bool {
    std::fs::File::open(lock)
        .is_ok_and(|f| matches!(f.try_lock_shared(), Err(std::fs::TryLockError::WouldBlock)))
}

/// An SSH drop: SIGHUP ends the workbench like SIGTERM (exit 128 + 1, main screen back), its
/// finished runs are in the store, and the store's lock is free for a resume.
#[test]
fn sighup_quits_cleanly_and_keeps_the_study_resumable() {
    let Some((session, dir)) = start("hup") else {
        return;
    };
    let name = session.0.clone();
    wait_for(&name, &|s| s.contains("Arteries"), 20).expect("the workbench starts");
    let records = dir.join("studies/inflow/samples.jsonl");
    let t0 = Instant::now();
    while std::fs::read(&records).map_or(0, |b| b.iter().filter(|&&c| c == b'\n').count()) < 1 {
        assert!(
            t0.elapsed() < Duration::from_secs(120),
            "no sample in 120 s"
        );
        std::thread::sleep(Duration::from_millis(100));
    }
    let pid = workbench_pid(&name);
    let ok = Command::new("kill")
        .args(["-HUP", &pid])
        .status()
        .expect("kill runs");
    assert!(ok.success());
    let after = wait_for(&name, &|s| s.contains("workbench exited:"), 10)
        .expect("the workbench quits on SIGHUP");
    assert!(after.contains("workbench exited: 129"), "{after}");
    assert_eq!(
        tmux(&["display-message", "-p", "-t", &name, "#{alternate_on}"]).as_deref(),
        Some("0\n")
    );
    let (kept, _) =
        pulsescope::study::store::read_samples(&dir.join("studies/inflow")).expect("a valid store");
    assert!(!kept.is_empty());
    assert!(!locked(&dir.join("studies/inflow/samples.jsonl.lock")));
    drop(session);
    let _ = std::fs::remove_dir_all(&dir);
}

/// `D` hands the visible study to a detached `pulsescope study`: closing the workbench (even
/// by killing its terminal) leaves it running, and a workbench opened again follows it.
#[test]
fn a_detached_study_outlives_the_workbench_and_is_followed_on_reopening() {
    let Some((session, dir)) = start("detach") else {
        return;
    };
    let name = session.0.clone();
    wait_for(&name, &|s| s.contains("Arteries"), 20).expect("the workbench starts");
    let study = dir.join("studies/inflow");
    let lock = study.join("samples.jsonl.lock");
    let wb = workbench_pid(&name);
    tmux(&["send-keys", "-t", &name, "D"]).expect("send D");
    // The detached study holds the lock under its own pid.
    let holder = |want_other: &str| {
        std::fs::read_to_string(&lock).ok().and_then(|t| {
            let pid = t.split_whitespace().nth(1)?.to_string();
            (pid != want_other && locked(&lock)).then_some(pid)
        })
    };
    let t0 = Instant::now();
    let detached = loop {
        if let Some(p) = holder(&wb) {
            break p;
        }
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "no detached study took the lock"
        );
        std::thread::sleep(Duration::from_millis(100));
    };
    struct KillPid(String);
    impl Drop for KillPid {
        fn drop(&mut self) {
            let _ = Command::new("kill").arg(&self.0).status();
        }
    }
    let _guard = KillPid(detached.clone());
    assert!(
        study.join("study.log").is_file(),
        "no log of the detached study"
    );
    // `D` again: refused, and the workbench says so (it goes on following the first).
    tmux(&["send-keys", "-t", &name, "D"]).expect("send D again");
    wait_for(&name, &|s| s.contains("D refused"), 20).expect("the second D is refused on screen");
    assert_eq!(holder(&wb).as_deref(), Some(detached.as_str()));
    // The terminal goes away (as with a dropped SSH session): the workbench ends within its
    // own shutdown deadline (polled up to twice that, which bounds a hang without racing it).
    drop(session);
    let t_end = Instant::now();
    while alive(&wb) && t_end.elapsed() < 2 * SHUTDOWN_DEADLINE {
        std::thread::sleep(Duration::from_millis(50));
    }
    assert!(!alive(&wb), "the workbench outlived its terminal");
    assert!(
        alive(&detached),
        "the detached study ended with the workbench"
    );

    // Reopened: it follows the running study (no second writer, no error).
    let name2 = format!("pulsescope-e2e-detach2-{}", std::process::id());
    let session2 = Session(name2.clone());
    let script = format!(
        "cd '{}' && '{}'; echo \"workbench exited: $?\"; sleep 30",
        dir.display(),
        env!("CARGO_BIN_EXE_pulsescope")
    );
    tmux(&[
        "new-session",
        "-d",
        "-s",
        &name2,
        "-x",
        "100",
        "-y",
        "30",
        "sh",
        "-c",
        &script,
    ])
    .expect("tmux starts a session");
    // It says it follows the study another process runs (issue 23: not `▶ running` with a
    // rate of the records already on disk), and space says why it cannot pause it.
    let screen = wait_for(
        &name2,
        &|s| status_line(s).contains("◉ watching") && s.contains("followed: pid"),
        30,
    )
    .expect("the reopened workbench watches the detached study");
    assert!(
        !screen.contains("being written by another process") && !screen.contains("▶ running"),
        "{screen}"
    );
    tmux(&["send-keys", "-t", &name2, "Space"]).expect("send space");
    wait_for(&name2, &|s| s.contains("cannot pause"), 10).expect("space says why not");
    assert!(
        status_line(&tmux(&["capture-pane", "-t", &name2, "-p"]).unwrap_or_default())
            .contains("◉ watching")
    );
    assert!(alive(&detached));
    assert_eq!(holder("").as_deref(), Some(detached.as_str()));
    tmux(&["send-keys", "-t", &name2, "q"]).expect("send q");
    wait_for(&name2, &|s| s.contains("workbench exited: 0"), 10).expect("quits");
    assert!(alive(&detached), "quitting the follower stopped the study");
    drop(session2);
    drop(_guard);
    let _ = std::fs::remove_dir_all(&dir);
}

/// The new views end to end: `v` the path view, `n` the network map, a click on an artery of
/// the map selects it, `c` cycles its colours, and in scan mode (`s`, `+`) the real study's
/// surrogate answers once the first level is complete (level 1 of the inflow case: one run).
#[test]
fn path_and_network_views_click_and_the_surrogate_in_scan_mode() {
    let Some((session, dir)) = start("views") else {
        return;
    };
    let name = session.0.clone();
    wait_for(
        &name,
        &|s| s.contains("Arteries") && s.contains("aorta"),
        20,
    )
    .expect("the workbench starts");
    tmux(&["send-keys", "-t", &name, "v"]).expect("send v");
    // The ascending aorta (a path of one artery) over its own length.
    wait_for(&name, &|s| s.contains("PP along Ascending Aorta"), 10).expect("the path view");
    tmux(&["send-keys", "-t", &name, "n"]).expect("send n");
    // A braille cell in the lower third of the map (the legs) belongs to an artery; the pane
    // is read once the map is drawn there (a capture may catch a frame being written).
    let legs = |screen: &str| {
        let lines: Vec<&str> = screen.lines().collect();
        (18..26).rev().find_map(|y| {
            let l = lines.get(y)?;
            l.chars()
                .take(40)
                .position(|c| ('\u{2801}'..='\u{28ff}').contains(&c))
                .map(|x| (x, y))
        })
    };
    let screen = wait_for(&name, &|s| s.contains("Network ·") && legs(s).is_some(), 10)
        .expect("the network view draws the legs");
    assert!(screen.contains("Ascending Aorta"), "{screen}");
    let (x, y) = legs(&screen).expect("the map draws the legs");
    sgr_click(&name, x, y);
    wait_for(
        &name,
        &|s| {
            // The map's title (the left pane's 40 columns) names the selected artery.
            s.lines().nth(1).is_some_and(|l| {
                let left: String = l.chars().take(40).collect();
                left.contains("Network ·") && !left.contains("Ascending Aorta")
            })
        },
        10,
    )
    .expect("a click on the map selects another artery");
    tmux(&["send-keys", "-t", &name, "c"]).expect("send c");
    wait_for(&name, &|s| s.contains("PP std"), 10).expect("coloured by the std");
    tmux(&["send-keys", "-t", &name, "s"]).expect("send s");
    tmux(&["send-keys", "-t", &name, "+"]).expect("send +");
    wait_for(&name, &|s| s.contains("surrogate L"), 90)
        .expect("the surrogate answers in scan mode once level 1 is complete");
    tmux(&["send-keys", "-t", &name, "q"]).expect("send q");
    wait_for(&name, &|s| s.contains("workbench exited: 0"), 10).expect("quits");
    drop(session);
    let _ = std::fs::remove_dir_all(&dir);
}
