//! Whole screens on ratatui's TestBackend after scripted events, as insta snapshots. The
//! rate and ETA are masked (they depend on the tick times).

use crossterm::event::{Event as TermEvent, KeyCode, KeyEvent, KeyModifiers};
use pulsescope::tui::data::StudyMsg;
use pulsescope::tui::fixture;
use pulsescope::tui::theme::Theme;
use pulsescope::tui::ui;
use pulsescope::tui::{App, Event};
use ratatui::backend::TestBackend;
use ratatui::style::Color;
use ratatui::Terminal;
use std::time::{Duration, Instant};

const INFLOW: [&str; 3] = ["T", "Qmean", "Qmax"];
const INFLOW_LEVELS: [usize; 5] = [1, 7, 31, 111, 351];

fn screen(app: &App, w: u16, h: u16) -> (String, ratatui::buffer::Buffer) {
    let mut t = Terminal::new(TestBackend::new(w, h)).expect("a test terminal");
    t.draw(|f| ui::draw(f, app)).expect("drawing succeeds");
    let buf = t.backend().buffer().clone();
    let text = (0..h)
        .map(|y| {
            let line: String = (0..w).map(|x| buf[(x, y)].symbol()).collect();
            line.trim_end().to_string()
        })
        .collect::<Vec<_>>()
        .join("\n");
    (mask(&text), buf)
}

/// Masks digits of `N.N/s` and `ETA m:ss`.
fn mask(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for line in s.lines() {
        let mut words: Vec<String> = Vec::new();
        let mut eta = false;
        for w in line.split(' ') {
            let masked = if eta || (w.ends_with("/s") && w[..w.len() - 2].parse::<f64>().is_ok()) {
                w.chars()
                    .map(|c| if c.is_ascii_digit() { '#' } else { c })
                    .collect()
            } else {
                w.to_string()
            };
            eta = w == "ETA";
            words.push(masked);
        }
        out.push_str(&words.join(" "));
        out.push('\n');
    }
    out
}

fn key(app: &mut App, code: KeyCode) {
    app.update(Event::Input(TermEvent::Key(KeyEvent::new(
        code,
        KeyModifiers::NONE,
    ))));
}

/// The inflow study 40 runs in (levels 1-3 done), one failed sample, ticking at 20 runs/s.
fn mid_study(theme: Theme) -> App {
    let mut app = fixture::app(theme);
    app.start();
    let id = fixture::load_study(&mut app, 0, &INFLOW, &INFLOW_LEVELS, 20, &[]);
    let t0 = Instant::now();
    app.update(Event::Tick(t0));
    let n = app.arteries().len();
    for i in 20..40 {
        let msg = if i == 33 {
            StudyMsg::SampleFailed {
                index: i,
                reason: "area below collapse in artery 43 (R. Femoral) at t = 5.91 s".into(),
            }
        } else {
            StudyMsg::SampleDone {
                index: i,
                result: fixture::sample(n, i, true),
            }
        };
        app.update(Event::Study(id, msg));
        if i + 1 == 31 {
            app.update(Event::Study(
                id,
                StudyMsg::LevelDone(fixture::level(n, 3, 3, 31)),
            ));
        }
    }
    app.update(Event::Tick(t0 + Duration::from_secs(2)));
    app
}

#[test]
fn main_screen_mid_study() {
    let mut app = mid_study(Theme::plain());
    // Select the right radial artery (id 8): down through the aorta and head groups.
    for _ in 0..24 {
        key(&mut app, KeyCode::Down);
    }
    let (s, _) = screen(&app, 100, 30);
    insta::assert_snapshot!("main_100x30", s);
}

/// An adaptive study's generation (issue 20): the status bar says which index sets it adds,
/// from the `adding` of its plan, and stops saying it on a level grid's plan.
#[test]
fn adaptive_generation_named_in_the_status_bar() {
    let mut app = mid_study(Theme::plain());
    key(&mut app, KeyCode::Tab);
    let proximal = app.cases()[1].id.expect("the proximal case was started");
    let plan = |adding: &str| StudyMsg::Planned {
        case: "proximal".into(),
        inputs: ["T", "Qmean", "Qmax", "c0"].map(String::from).to_vec(),
        level_runs: vec![1, 9, 15],
        resumed: 0,
        adding: adding.into(),
    };
    app.update(Event::Study(proximal, plan("adding (2,1,1,1) +2 more")));
    let (s, _) = screen(&app, 120, 30);
    let status = s.lines().last().expect("a screen has lines").to_string();
    assert!(
        s.contains("adding (2,1,1,1) +2 more"),
        "the generation is not named:\n{s}"
    );
    app.update(Event::Study(proximal, plan("")));
    let (s, _) = screen(&app, 120, 30);
    assert!(
        !s.contains("adding ("),
        "a level grid names no index set:\n{s}\n(before: {status})"
    );
}

#[test]
fn case_switch_in_the_middle_of_a_study() {
    let mut app = mid_study(Theme::plain());
    key(&mut app, KeyCode::Tab);
    let proximal = app.cases()[1].id.expect("the proximal case was started");
    let inflow = app.cases()[0].id.expect("inflow keeps its id");
    let n = app.arteries().len();
    app.update(Event::Study(
        proximal,
        StudyMsg::Planned {
            case: "proximal".into(),
            inputs: ["T", "Qmean", "Qmax", "c0"].map(String::from).to_vec(),
            level_runs: vec![1, 9, 49, 209, 769],
            resumed: 0,
            adding: String::new(),
        },
    ));
    for i in 0..3 {
        // Late inflow results arrive in between: they must not show up in the proximal case.
        app.update(Event::Study(
            inflow,
            StudyMsg::SampleDone {
                index: 40 + i,
                result: fixture::sample(n, 40 + i, true),
            },
        ));
        app.update(Event::Study(
            proximal,
            StudyMsg::SampleDone {
                index: i,
                result: fixture::sample(n, 100 + i, true),
            },
        ));
    }
    assert_eq!(app.cases()[0].done, 42);
    assert_eq!(app.cases()[1].done, 3);
    let (s, _) = screen(&app, 100, 30);
    assert!(s.contains("3/769 runs"));
    insta::assert_snapshot!("case_switch_100x30", s);
}

#[test]
fn failed_sample_and_quantity_switch() {
    let mut app = mid_study(Theme::plain());
    key(&mut app, KeyCode::Char('r'));
    app.update(Event::Study(
        app.cases()[0].id.expect("running"),
        StudyMsg::SampleFailed {
            index: 41,
            reason: "Newton did not converge at junction 12".into(),
        },
    ));
    let (s, _) = screen(&app, 100, 30);
    assert!(s.contains("✗ 2 failed"));
    insta::assert_snapshot!("failed_rm_100x30", s);
}

#[test]
fn scan_mode_with_previous_curve() {
    let mut app = mid_study(Theme::plain());
    key(&mut app, KeyCode::Char('s'));
    key(&mut app, KeyCode::Char('+'));
    let n = app.arteries().len();
    let g = app.scan().generation;
    app.update(Event::Scan(
        g,
        Ok(Box::new(fixture::scan_result(n, app.scan().params, 1.1))),
    ));
    key(&mut app, KeyCode::Char('+'));
    let g = app.scan().generation;
    app.update(Event::Scan(
        g,
        Ok(Box::new(fixture::scan_result(n, app.scan().params, 1.25))),
    ));
    let (s, _) = screen(&app, 100, 30);
    assert!(s.contains("previous"));
    insta::assert_snapshot!("scan_100x30", s);
}

#[test]
fn smallest_usable_size_with_six_inputs() {
    let mut app = fixture::app(Theme::plain());
    app.start();
    key(&mut app, KeyCode::Char('3'));
    fixture::load_study(
        &mut app,
        2,
        &["T", "Qmean", "Qmax", "xi1", "xi2", "xi3"],
        &[1, 13, 97, 545],
        97,
        &[],
    );
    let (s, _) = screen(&app, 80, 24);
    insta::assert_snapshot!("proximal_distal_80x24", s);
}

#[test]
fn help_and_too_small() {
    let mut app = mid_study(Theme::plain());
    key(&mut app, KeyCode::Char('?'));
    let (s, _) = screen(&app, 100, 30);
    insta::assert_snapshot!("help_100x30", s);
    let (s, _) = screen(&app, 70, 20);
    assert!(s.contains("The terminal is 70×20: the workbench needs at least 80×24."));
    insta::assert_snapshot!("too_small_70x20", s);
}

#[test]
fn no_color_means_no_colour_anywhere() {
    let mut app = mid_study(Theme::plain());
    key(&mut app, KeyCode::Char('s'));
    for (w, h) in [(100, 30), (80, 24)] {
        let (_, buf) = screen(&app, w, h);
        for c in buf.content() {
            assert_eq!((c.fg, c.bg), (Color::Reset, Color::Reset), "cell {c:?}");
        }
    }
    // And the colour theme does use colours.
    let app = mid_study(Theme::default());
    let (_, buf) = screen(&app, 100, 30);
    assert!(buf.content().iter().any(|c| c.bg != Color::Reset));
}

/// The inflow study at level 3 with its (synthetic) surrogate, R. Radial selected.
fn with_surrogate(theme: Theme) -> App {
    let mut app = fixture::app(theme);
    app.start();
    let id = fixture::load_study(&mut app, 0, &INFLOW, &INFLOW_LEVELS, 31, &[]);
    app.update(Event::Study(
        id,
        StudyMsg::Surrogate(fixture::surrogate("inflow", 3)),
    ));
    for _ in 0..24 {
        key(&mut app, KeyCode::Down);
    }
    app
}

#[test]
fn path_view_and_sobol_lower_half() {
    let mut app = with_surrogate(Theme::plain());
    key(&mut app, KeyCode::Char('v'));
    insta::assert_snapshot!("path_view_and_sobol_lower_half", screen(&app, 120, 40).0);
}

#[test]
fn network_view_coloured_by_a_sobol_index() {
    let mut app = with_surrogate(Theme::plain());
    key(&mut app, KeyCode::Char('n'));
    key(&mut app, KeyCode::Char('c'));
    key(&mut app, KeyCode::Char('c'));
    insta::assert_snapshot!("network_view_s1_t", screen(&app, 120, 40).0);
}

#[test]
fn scan_mode_surrogate_then_run() {
    let mut app = with_surrogate(Theme::plain());
    key(&mut app, KeyCode::Char('s'));
    key(&mut app, KeyCode::Char('+'));
    insta::assert_snapshot!("scan_surrogate_first", screen(&app, 120, 40).0);
    let n = app.arteries().len();
    let g = app.scan().generation;
    app.update(Event::Scan(
        g,
        Ok(Box::new(fixture::scan_result(n, app.scan().params, 1.05))),
    ));
    insta::assert_snapshot!("scan_surrogate_then_run", screen(&app, 120, 40).0);
}

/// The left pane's row that holds `what` at 80×24, up to the pane's right border.
fn left_row(s: &str, what: &str) -> String {
    let line = s
        .lines()
        .find(|l| l.contains(what))
        .unwrap_or_else(|| panic!("no row with {what:?}:\n{s}"));
    line.split("││").next().unwrap_or("").to_string()
}

/// 80×24 (issue 23): the network map's legend whole (it was cut: `PP mean mmHg 31.2 ▇▇▇▇▇▇▇▇`),
/// and without colour its value classes as glyphs with their legend (was `(no colours)`).
#[test]
fn network_view_at_80x24() {
    for (theme, name) in [(Theme::plain(), "plain"), (Theme::default(), "colour")] {
        let mut app = with_surrogate(theme);
        key(&mut app, KeyCode::Char('n'));
        let (s, _) = screen(&app, 80, 24);
        let legend = left_row(&s, "PP mean mmHg");
        let end = legend.trim_end_matches('│').trim_end();
        assert!(
            end.ends_with(|c: char| c.is_ascii_digit()),
            "{name}: the legend's upper end is cut: {legend:?}"
        );
        assert!(!s.contains("no colours"), "{name}");
        if name == "plain" {
            assert!(legend.contains("⠒ • ▄ █"), "{legend:?}");
            // Each class is on the map: a `•`, `▄` and `█` artery besides the legend.
            for g in ["•", "▄", "█"] {
                assert!(s.matches(g).count() > 1, "no {g} artery on the map:\n{s}");
            }
            insta::assert_snapshot!("network_view_80x24", s);
        }
    }
}
