//! End to end (issue 23), the real binary in detached tmux sessions in temporary directories:
//! without colour the curves have distinct glyphs; at 80×24 the tree's names and the network
//! map's legend are whole; a study's error is shown whole and printed to stderr on quit with a
//! non-zero status; `--color 16` writes no 256-palette sequence. Skipped (with a message)
//! without tmux; CI installs it.

#[path = "common/synthetic.rs"]
mod synthetic;
#[path = "common/tmux.rs"]
mod tmux_util;
use tmux_util::{tmux, wait_for, Session};

use std::path::{Path, PathBuf};
use std::time::Duration;

/// Starts `pulsescope ARGS` (stderr to `err.txt`) in a new `w`×`h` session in a fresh
/// directory; it prints `workbench exited: N` when it ends. None without tmux.
fn start(tag: &str, args: &str, w: u16, h: u16) -> Option<(Session, PathBuf)> {
    if !tmux_util::available() {
        return None;
    }
    let dir = std::env::temp_dir().join(format!("pulsescope-labels-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    Some((launch(tag, &dir, args, w, h), dir))
}

fn launch(tag: &str, dir: &Path, args: &str, w: u16, h: u16) -> Session {
    let name = format!("pulsescope-labels-{tag}-{}", std::process::id());
    let script = format!(
        "cd '{}' && '{}' {args} 2>err.txt; echo \"workbench exited: $?\"; sleep 30",
        dir.display(),
        env!("CARGO_BIN_EXE_pulsescope")
    );
    let (w, h) = (w.to_string(), h.to_string());
    tmux(&[
        "new-session",
        "-d",
        "-s",
        &name,
        "-x",
        &w,
        "-y",
        &h,
        "sh",
        "-c",
        &script,
    ])
    .expect("tmux starts a session");
    Session(name)
}

fn send(session: &Session, keys: &str) {
    tmux(&["send-keys", "-t", &session.0, keys]).expect("send-keys");
}

/// Quits with `q` and returns the exit status the shell printed.
fn quit(session: &Session) -> i32 {
    send(session, "q");
    let s = wait_for(&session.0, &|s| s.contains("workbench exited:"), 15).expect("it quits");
    s.lines()
        .find_map(|l| l.split("workbench exited: ").nth(1))
        .and_then(|c| c.trim().parse().ok())
        .expect("an exit status")
}

/// The rows of the waveform pane (right of the tree, between its title and its bottom).
fn waves_rows(screen: &str) -> Vec<String> {
    let lines: Vec<&str> = screen.lines().collect();
    let end = lines
        .iter()
        .position(|l| l.contains("s╯"))
        .unwrap_or(lines.len());
    lines[2.min(end)..end]
        .iter()
        .map(|l| l.split("││").nth(1).unwrap_or("").to_string())
        .collect()
}

/// Without colour, scan mode's nominal run is `•` and the scan a braille line, the legend
/// names both glyphs, and after a second nudge the previous scan is a dim `·` (issue 23: they
/// were the same braille with no attribute).
#[test]
fn without_colour_the_curves_have_distinct_glyphs() {
    let Some((session, dir)) = start("nocolour", "tui --color never --level 1", 120, 40) else {
        return;
    };
    wait_for(&session.0, &|s| s.contains("Arteries"), 30).expect("the workbench starts");
    send(&session, "s");
    // The nominal run first (a nudge before it is in would supersede it).
    let nominal_in = |s: &str| {
        s.lines()
            .any(|l| l.contains("  PP ") && l.contains("nominal") && !l.contains("nominal      –"))
    };
    wait_for(&session.0, &nominal_in, 60).expect("the nominal run");
    send(&session, "+");
    let braille = |r: &str| r.chars().any(|c| ('\u{2801}'..='\u{28ff}').contains(&c));
    let screen = wait_for(
        &session.0,
        &|s| {
            let rows = waves_rows(s);
            s.contains("•• nominal ⠤⠤ scan")
                && rows.iter().skip(1).any(|r| r.contains('•'))
                && rows.iter().skip(1).any(|r| braille(r))
        },
        60,
    )
    .expect("the nominal run as • and the scan as braille");
    assert!(!screen.contains("━ nominal"), "{screen}");
    // Qmax five nudges up, then (once that run is in) five down: the previous scan (Qmax
    // up) stands apart from the nominal run and the scan.
    send(&session, "Right");
    send(&session, "Right");
    // The scan pane's `PP run` figure, which changes when a run is in.
    let pp_run = |s: &str| {
        s.lines()
            .find(|l| l.contains("  PP ") && l.contains(" run "))
            .and_then(|l| l.split(" run ").nth(1))
            .and_then(|r| r.split_whitespace().next())
            .map(str::to_string)
    };
    let before = pp_run(&screen);
    for _ in 0..5 {
        send(&session, "+");
    }
    wait_for(
        &session.0,
        &|s| pp_run(s).is_some() && pp_run(s) != before,
        60,
    )
    .expect("the run of Qmax up");
    for _ in 0..5 {
        send(&session, "-");
    }
    wait_for(
        &session.0,
        &|s| s.contains("·· previous") && waves_rows(s).iter().skip(1).any(|r| r.contains('·')),
        60,
    )
    .expect("the previous scan as ·");
    assert_eq!(quit(&session), 0);
    drop(session);
    let _ = std::fs::remove_dir_all(&dir);
}

/// At 80×24: the tree shows `18 Thoracic Aorta I` and `27 Thoracic Aorta II` whole (they were
/// `Thoracic Aor…`), and the network map's legend ends with the range's upper end and, without
/// colour, lists the glyph classes (it was cut, and said `(no colours)`).
#[test]
fn labels_at_80x24() {
    let Some((session, dir)) = start("80x24", "tui --color never --level 1", 80, 24) else {
        return;
    };
    let screen = wait_for(&session.0, &|s| s.contains("Arteries"), 30).expect("starts");
    for name in ["18 Thoracic Aorta I ", "27 Thoracic Aorta II"] {
        assert!(screen.contains(name), "{name:?} cut:\n{screen}");
    }
    send(&session, "n");
    let legend_whole = |s: &str| {
        s.lines().any(|l| {
            let left = l.split("││").next().unwrap_or("");
            left.contains("PP mean mmHg")
                && left.contains("⠒ • ▄ █")
                && left
                    .trim_end_matches('│')
                    .trim_end()
                    .ends_with(|c: char| c.is_ascii_digit())
        })
    };
    let screen = wait_for(&session.0, &|s| legend_whole(s), 60).expect("the legend, whole");
    assert!(!screen.contains("no colours"), "{screen}");
    assert_eq!(quit(&session), 0);
    drop(session);
    let _ = std::fs::remove_dir_all(&dir);
}

/// The PP of the synthetic store's records (no solver run).
fn model(q: pulsescope::study::Qoi, _a: usize, _xi: &[f64]) -> f64 {
    match q {
        pulsescope::study::Qoi::Pp => 5000.0,
        _ => f64::NAN,
    }
}

/// A study that stops with an error (the inflow tab finds a store of another case in
/// `studies/inflow`): the whole message is on screen, and on quit it is printed to stderr and
/// the status is non-zero.
#[test]
fn a_study_error_is_shown_whole_and_printed_on_quit() {
    if !tmux_util::available() {
        return;
    }
    let dir = std::env::temp_dir().join(format!("pulsescope-labels-error-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    let other = synthetic::two_input_case("other", 1, 1, r#""pp""#);
    synthetic::write_store(&dir.join("studies/inflow"), &other, 1, &model);
    let session = launch("error", &dir, "tui --level 1", 120, 40);
    let screen = wait_for(&session.0, &|s| s.contains("✗ inflow stopped:"), 60)
        .expect("the error on screen");
    let status = quit(&session);
    assert_ne!(status, 0, "a study stopped with an error: non-zero status");
    let err = std::fs::read_to_string(dir.join("err.txt")).expect("stderr");
    let msg = err
        .lines()
        .find_map(|l| l.strip_prefix("error: inflow: "))
        .unwrap_or_else(|| panic!("the error on stderr: {err:?}"))
        .to_string();
    // Every word of it was on screen (wrapped in the Sobol' pane), the last one included.
    let shown: String = screen
        .lines()
        .filter_map(|l| l.split("││").nth(1))
        .collect::<Vec<_>>()
        .join(" ");
    for word in msg.split_whitespace() {
        assert!(
            shown.contains(word),
            "{word:?} of {msg:?} not on screen:\n{screen}"
        );
    }
    assert!(
        msg.split_whitespace().count() > 8,
        "a message with its remedy: {msg}"
    );
    drop(session);
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--color 16` over tmux: the bytes the workbench writes hold 16-colour SGR codes and no
/// `38;5;n` / `48;5;n` (issue 23).
#[test]
fn sixteen_colours_write_the_16_colour_codes() {
    let Some((session, dir)) = start("c16", "tui --color 16 --level 1", 100, 30) else {
        return;
    };
    let out = dir.join("pane.out");
    let cmd = format!("cat >> '{}'", out.display());
    tmux(&["pipe-pane", "-t", &session.0, "-o", &cmd]).expect("pipe-pane");
    wait_for(&session.0, &|s| s.contains("Arteries"), 30).expect("starts");
    // A redraw of everything: out of the help box and back.
    send(&session, "?");
    std::thread::sleep(Duration::from_millis(500));
    send(&session, "?");
    std::thread::sleep(Duration::from_secs(1));
    let bytes = std::fs::read(&out).expect("the pane's output");
    let text = String::from_utf8_lossy(&bytes);
    assert!(text.len() > 1000, "{} bytes", text.len());
    assert!(
        !text.contains("38;5;") && !text.contains("48;5;"),
        "a 256-palette sequence"
    );
    // DarkGray borders (90), LightCyan … (96) or the selected row's white on blue (97;44).
    assert!(text.contains("\x1b[90"), "no bright-black (90) foreground");
    assert!(text.contains("97;44m"), "no white-on-blue selection");
    assert_eq!(quit(&session), 0);
    drop(session);
    let _ = std::fs::remove_dir_all(&dir);
}

/// `pulsescope tui --studies DIR` with the proximal study complete on disk (level 1, a
/// synthetic store of the built-in case) and the proximal-distal one empty: the proximal tab
/// shows `✓` before it is visited, the other `·` (issue 23); visited, it says `✓ done`.
#[test]
fn a_case_complete_on_disk_is_done_in_its_tab_before_it_is_visited() {
    if !tmux_util::available() {
        return;
    }
    let dir = std::env::temp_dir().join(format!("pulsescope-labels-done-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    let text = pulsescope::study::case::builtin("proximal").expect("the built-in case");
    synthetic::write_store(&dir.join("studies/proximal"), text, 1, &model);
    let session = launch("done", &dir, "tui --studies studies --level 1", 100, 30);
    let tabs = wait_for(
        &session.0,
        &|s| s.lines().next().is_some_and(|l| l.contains("2 proximal ✓")),
        30,
    )
    .expect("the proximal tab marked done");
    assert!(tabs.contains("3 proximal-distal ·"), "{tabs}");
    send(&session, "2");
    wait_for(&session.0, &|s| s.contains("✓ done"), 30).expect("done when visited");
    assert_eq!(quit(&session), 0);
    drop(session);
    let _ = std::fs::remove_dir_all(&dir);
}
