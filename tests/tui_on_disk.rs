//! What the workbench learns from studies already on disk (issue 23): a hidden case complete
//! on disk says so in its tab before it is visited, and a reopened finished study (run here
//! or watched) delivers each level's own statistics, so that ΔS1 is the real change between
//! its last two levels. Synthetic stores (no solver run) of a two-input case at level 3:
//! `PP = 5000 (1 + 0.3 xi1 + 0.4 xi2^2 + 0.2 xi1^3)` Pa at every artery.

#[path = "common/close.rs"]
mod close;
#[path = "common/synthetic.rs"]
mod synthetic;
use close::assert_close;

use pulsescope::study::Qoi;
use pulsescope::tui::app::CaseState;
use pulsescope::tui::data::{LevelStats, StudyMsg};
use pulsescope::tui::engine::{StudyConfig, Workers};
use pulsescope::tui::open_cases;
use pulsescope::tui::theme::Theme;
use pulsescope::tui::{channel, App, Effect, Engine, Event};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

fn model(q: Qoi, _a: usize, xi: &[f64]) -> f64 {
    let pp = 5000.0 * (1.0 + 0.3 * xi[0] + 0.4 * xi[1] * xi[1] + 0.2 * xi[0].powi(3));
    match q {
        Qoi::Pp => pp,
        Qoi::PMean | Qoi::Ad | Qoi::Rm | Qoi::Af | Qoi::PSys | Qoi::PDia | Qoi::RmRms => f64::NAN,
    }
}

/// A case file `<root>/<name>.toml` (level 3, order 3) and its store with levels `1..=levels`
/// written in the case's study directory under `<root>/studies`.
fn case_with_store(root: &Path, name: &str, levels: usize) -> String {
    let text = synthetic::two_input_case(name, 3, 3, r#""pp""#);
    let file = root.join(format!("{name}.toml"));
    std::fs::write(&file, &text).expect("write the case file");
    let spec = file.display().to_string();
    let dirs = open_cases::resolve(std::slice::from_ref(&spec), None, &root.join("studies"))
        .expect("case");
    synthetic::write_store(&dirs[0].dir, &text, levels, &model);
    spec
}

fn fresh(tag: &str) -> PathBuf {
    let root = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("tui_on_disk")
        .join(tag);
    let _ = std::fs::remove_dir_all(&root);
    std::fs::create_dir_all(&root).expect("temp dir");
    root
}

fn config(root: &Path) -> StudyConfig {
    StudyConfig {
        root: root.join("studies"),
        level: None,
        threads: 1,
        network: None,
    }
}

/// The messages of study `id` until `until` holds (or 60 s).
fn collect(
    rx: &std::sync::mpsc::Receiver<Event>,
    id: u64,
    until: fn(&StudyMsg) -> bool,
) -> Vec<StudyMsg> {
    let t0 = Instant::now();
    let mut out = Vec::new();
    while t0.elapsed() < Duration::from_secs(60) {
        if let Ok(Event::Study(i, m)) = rx.recv_timeout(Duration::from_millis(100)) {
            if i != id {
                continue;
            }
            let stop = until(&m);
            out.push(m);
            if stop {
                break;
            }
        }
    }
    out
}

fn levels(msgs: &[StudyMsg]) -> Vec<&LevelStats> {
    msgs.iter()
        .filter_map(|m| match m {
            StudyMsg::LevelDone(l) => Some(l),
            _ => None,
        })
        .collect()
}

fn done(m: &StudyMsg) -> bool {
    matches!(m, StudyMsg::Finished | StudyMsg::Error(_))
}

#[test]
fn a_hidden_case_complete_on_disk_shows_done_in_its_tab() {
    let root = fresh("peek");
    let first = case_with_store(&root, "first", 1);
    let complete = case_with_store(&root, "complete", 3);
    let partial = case_with_store(&root, "partial", 2);
    let specs = [first, complete, partial];
    let cases = open_cases::resolve(&specs, None, &root.join("studies")).expect("cases");
    let sc = pulsescope::preset::resolve("network55").expect("preset");
    let mut app = App::for_cases(
        &sc.network,
        &cases,
        pulsescope::study::scan::ScanParams::nominal(&sc),
        Theme::plain(),
    );
    let fx = app.start();
    let peeks: Vec<(usize, u64)> = fx
        .iter()
        .filter_map(|e| match e {
            Effect::PeekStudy { case, id } => Some((*case, *id)),
            _ => None,
        })
        .collect();
    assert_eq!(
        peeks.iter().map(|p| p.0).collect::<Vec<_>>(),
        vec![1, 2],
        "{fx:?}"
    );
    // The real engine looks at both hidden stores: only the complete one is finished.
    let (tx, rx) = channel();
    let mut w = Workers::for_cases(tx, Arc::new(sc), config(&root), &cases);
    for &(case, id) in &peeks {
        w.apply(Effect::PeekStudy { case, id });
    }
    let t0 = Instant::now();
    let mut got = Vec::new();
    // Both looks take milliseconds; a second more lets a wrong answer of the partial one in.
    while t0.elapsed() < Duration::from_secs(2) {
        if let Ok(Event::Study(id, m)) = rx.recv_timeout(Duration::from_millis(100)) {
            got.push(id);
            app.update(Event::Study(id, m));
        }
    }
    assert_eq!(got, vec![peeks[0].1], "only the complete case answers");
    w.shutdown();
    assert_eq!(app.cases()[1].state, CaseState::Finished);
    assert!(app.cases()[1].tab_label(1).contains('✓'));
    assert_eq!(app.cases()[2].state, CaseState::Waiting);
    // Visited, it starts its study (a replay: nothing left to run) and stays done.
    let fx = app.update(Event::Input(crossterm::event::Event::Key(
        crossterm::event::KeyEvent::from(crossterm::event::KeyCode::Char('2')),
    )));
    let id = app.cases()[1].id.expect("the visited case got a study id");
    assert!(fx.contains(&Effect::RunStudy { case: 1, id }), "{fx:?}");
    app.update(Event::Study(
        id,
        StudyMsg::Planned {
            case: "complete".into(),
            inputs: vec!["T".into(), "Qmean".into()],
            level_runs: vec![1, 5, 13],
            resumed: 13,
            adding: String::new(),
        },
    ));
    assert_eq!(app.cases()[1].state, CaseState::Finished);
}

/// The first-order index of T for PP at the ascending aorta.
fn s1_t(l: &LevelStats) -> f64 {
    l.arteries[0].sobol[pulsescope::tui::data::Qoi::Pp].first[0]
}

#[test]
fn a_reopened_finished_study_sends_each_levels_own_statistics() {
    let root = fresh("levels");
    // Reference: the level-2 statistics as the study sent them when level 2 completed
    // (a store holding levels 1-2 only, watched).
    let two = case_with_store(&root, "two", 2);
    let cases = open_cases::resolve(&[two], None, &root.join("studies")).expect("case");
    let sc = Arc::new(pulsescope::preset::resolve("network55").expect("preset"));
    let (tx, rx) = channel();
    let mut w = Workers::new(tx.clone(), Arc::clone(&sc), config(&root), &[]);
    w.watch(cases[0].dir.clone(), 1);
    let msgs = collect(
        &rx,
        1,
        |m| matches!(m, StudyMsg::LevelDone(l) if l.level == 2),
    );
    w.shutdown();
    let at2 = levels(&msgs)
        .into_iter()
        .find(|l| l.level == 2)
        .expect("level 2's statistics")
        .clone();

    let full = case_with_store(&root, "full", 3);
    let cases = open_cases::resolve(&[full], None, &root.join("studies")).expect("case");
    // Watched: every level at once, each with its own statistics.
    let mut w = Workers::new(tx.clone(), Arc::clone(&sc), config(&root), &[]);
    w.watch(cases[0].dir.clone(), 2);
    let watched = collect(&rx, 2, done);
    w.shutdown();
    // Reopened here: the runner replays the store and runs nothing.
    let mut w = Workers::for_cases(tx, sc, config(&root), &cases);
    w.apply(Effect::RunStudy { case: 0, id: 3 });
    let reopened = collect(&rx, 3, done);
    w.shutdown();
    for (how, msgs) in [("watched", &watched), ("reopened", &reopened)] {
        let ls = levels(msgs);
        let got: Vec<usize> = ls.iter().map(|l| l.level).collect();
        assert_eq!(got, vec![1, 2, 3], "{how}: one message per level");
        assert_eq!(ls[1].runs, at2.runs, "{how}");
        assert!(ls[2].runs > at2.runs, "{how}");
        // Level 2 equals what the study said at level 2 (same points, same projection).
        assert_close(s1_t(ls[1]), s1_t(&at2), 1e-12, 1e-12);
        // ...and differs from level 3 (the cubic term needs level 3's points): ΔS1 ≠ 0.
        assert!(
            (s1_t(ls[2]) - s1_t(ls[1])).abs() > 1e-3,
            "{how}: S1 {} at level 3, {} at level 2",
            s1_t(ls[2]),
            s1_t(ls[1])
        );
    }
    // On screen: the Sobol' pane's ΔS1 of T is that change (it was empty after a reopen).
    let sc = pulsescope::preset::resolve("network55").expect("preset");
    let mut app = App::for_cases(
        &sc.network,
        &cases,
        pulsescope::study::scan::ScanParams::nominal(&sc),
        Theme::plain(),
    );
    app.set_study_id(0, 3);
    for m in reopened.clone() {
        app.update(Event::Study(3, m));
    }
    let ls = levels(&reopened);
    let delta = format!("{:+.2}", s1_t(ls[2]) - s1_t(ls[1]));
    let area = ratatui::layout::Rect::new(0, 0, 120, 40);
    let mut buf = ratatui::buffer::Buffer::empty(area);
    pulsescope::tui::ui::render(&app, area, &mut buf);
    let row = (0..40)
        .map(|y| (0..120).map(|x| buf[(x, y)].symbol()).collect::<String>())
        .find(|l| l.contains("││T "))
        .expect("the Sobol' row of T");
    assert!(row.contains(&delta), "ΔS1 {delta} missing: {row}");
    assert!(!row.contains("–"), "{row}");
    let _ = std::fs::remove_dir_all(&root);
}
