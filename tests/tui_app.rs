//! The workbench's state machine, driven by scripted events only (no terminal, no threads).

#[path = "common/close.rs"]
mod close;
use close::assert_close;

use crossterm::event::{Event as TermEvent, KeyCode, KeyEvent, KeyModifiers};
use pulsescope::study::scan::{Knob, ScanParam, StiffnessTarget};
use pulsescope::tui::app::{CaseState, Mode, Row};
use pulsescope::tui::data::{Qoi, StudyMsg};
use pulsescope::tui::fixture;
use pulsescope::tui::theme::Theme;
use pulsescope::tui::{App, Effect, Event};
use std::time::{Duration, Instant};

fn key(app: &mut App, code: KeyCode) -> Vec<Effect> {
    app.update(Event::Input(TermEvent::Key(KeyEvent::new(
        code,
        KeyModifiers::NONE,
    ))))
}

fn ch(app: &mut App, c: char) -> Vec<Effect> {
    key(app, KeyCode::Char(c))
}

#[test]
fn start_runs_the_visible_case_and_the_nominal_scan() {
    let mut app = fixture::app(Theme::plain());
    let fx = app.start();
    let id = app.cases()[0].id.expect("the first case has a study id");
    assert_eq!(fx.len(), 4);
    assert_eq!(fx[0], Effect::RunStudy { case: 0, id });
    assert!(matches!(fx[1], Effect::StartScan { generation: 0, .. }));
    // The hidden cases' stores are looked at (a complete one shows done in its tab).
    for (k, case) in [(2, 1), (3, 2)] {
        let peek = app.cases()[case].peek.expect("a hidden case is looked at");
        assert_eq!(fx[k], Effect::PeekStudy { case, id: peek });
        assert_ne!(peek, id);
    }
}

#[test]
fn case_switch_pauses_the_hidden_study_and_drops_foreign_events() {
    let mut app = fixture::app(Theme::plain());
    app.start();
    let id0 = fixture::load_study(&mut app, 0, &["T", "Qmean", "Qmax"], &[1, 7, 31], 10, &[]);
    assert_eq!(app.cases()[0].state, CaseState::Running);
    let fx = key(&mut app, KeyCode::Tab);
    assert_eq!(app.case(), 1);
    let id1 = app.cases()[1].id.expect("the second case got an id");
    assert_ne!(id0, id1);
    assert_eq!(
        fx,
        vec![
            Effect::PauseStudy { case: 0 },
            Effect::RunStudy { case: 1, id: id1 }
        ]
    );
    // A late event of the first study lands in its own slot, never in the visible one.
    let n = app.arteries().len();
    app.update(Event::Study(
        id0,
        StudyMsg::SampleDone {
            index: 10,
            result: fixture::sample(n, 10, false),
        },
    ));
    assert_eq!(app.cases()[0].done, 11);
    assert_eq!(app.cases()[1].done, 0);
    // An unknown id is dropped.
    app.update(Event::Study(
        999,
        StudyMsg::SampleDone {
            index: 0,
            result: fixture::sample(n, 0, false),
        },
    ));
    assert_eq!(app.cases()[1].done, 0);
    // Back to the first: it resumes.
    let fx = ch(&mut app, '1');
    assert_eq!(
        fx,
        vec![
            Effect::PauseStudy { case: 1 },
            Effect::ResumeStudy { case: 0 }
        ]
    );
    assert_eq!(app.cases()[1].state, CaseState::Paused);
    assert_eq!(app.cases()[0].state, CaseState::Running);
}

#[test]
fn failed_samples_are_counted_and_replaced_by_a_later_success() {
    let mut app = fixture::app(Theme::plain());
    app.start();
    let id = fixture::load_study(&mut app, 0, &["T", "Qmean", "Qmax"], &[1, 7], 5, &[2, 3]);
    let c = &app.cases()[0];
    assert_eq!((c.done, c.failures.len()), (3, 2));
    assert!(c.failures[&2].contains("collapse"));
    let n = app.arteries().len();
    app.update(Event::Study(
        id,
        StudyMsg::SampleDone {
            index: 2,
            result: fixture::sample(n, 2, false),
        },
    ));
    let c = &app.cases()[0];
    assert_eq!((c.done, c.failures.len()), (4, 1));
    // A duplicate (replayed) sample is not counted twice.
    app.update(Event::Study(
        id,
        StudyMsg::SampleDone {
            index: 2,
            result: fixture::sample(n, 2, false),
        },
    ));
    assert_eq!(app.cases()[0].done, 4);
}

#[test]
fn running_statistics_match_a_direct_computation() {
    // Reference: mean and sample std of PP at artery 0 over the fixture's 20 samples,
    // computed here directly; tolerance 1e-9 relative (Welford vs two-pass).
    let mut app = fixture::app(Theme::plain());
    app.start();
    fixture::load_study(&mut app, 0, &["T", "Qmean", "Qmax"], &[1, 7, 31], 20, &[]);
    let n = app.arteries().len();
    let xs: Vec<f64> = (0..20)
        .map(|i| fixture::sample(n, i, false).values[0][Qoi::Pp])
        .collect();
    let mean = xs.iter().sum::<f64>() / 20.0;
    let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / 19.0;
    let r = app.cases()[0].running[0][Qoi::Pp];
    assert_close(r.mean, mean, 1e-9, 0.0);
    assert_close(r.std(), var.sqrt(), 1e-9, 0.0);
    // After level 2 (7 runs) the tree shows the level's statistics instead.
    let l = app.cases()[0].levels.last().expect("level 2 is done");
    assert_eq!(l.level, 2);
    let (m, s) = app.figure(0).expect("a figure for artery 0");
    assert_eq!(m, l.arteries[0].mean[Qoi::Pp]);
    assert_eq!(s, Some(l.arteries[0].std[Qoi::Pp]));
}

#[test]
fn keys_move_fold_and_pick_the_quantity() {
    let mut app = fixture::app(Theme::plain());
    assert_eq!(app.rows()[0], Row::Group(0));
    assert_eq!(app.selected_artery(), Some(0));
    ch(&mut app, 'j');
    assert_eq!(app.selected_artery(), Some(1));
    // h on an artery folds its group and lands on the group's row.
    ch(&mut app, 'h');
    assert!(app.folded()[0]);
    assert_eq!(app.cursor(), 0);
    assert_eq!(app.rows()[1], Row::Group(1));
    key(&mut app, KeyCode::Enter);
    assert!(!app.folded()[0]);
    ch(&mut app, 'a');
    assert_eq!(app.quantity(), Qoi::Ad);
    ch(&mut app, 'r');
    assert_eq!(app.quantity(), Qoi::Rm);
    key(&mut app, KeyCode::End);
    assert_eq!(app.cursor(), app.rows().len() - 1);
    ch(&mut app, 'k');
    assert_eq!(app.cursor(), app.rows().len() - 2);
    ch(&mut app, '?');
    assert!(app.help_open());
    ch(&mut app, 'j');
    assert!(app.help_open(), "j scrolls the help");
    assert_eq!(app.help_scroll(), 1);
    ch(&mut app, 'k');
    assert_eq!(app.help_scroll(), 0);
    ch(&mut app, 'x');
    assert!(!app.help_open(), "any other key closes the help");
    ch(&mut app, 'q');
    assert!(app.quit());
}

#[test]
fn ctrl_c_quits_and_pause_toggles() {
    let mut app = fixture::app(Theme::plain());
    app.start();
    fixture::load_study(&mut app, 0, &["T", "Qmean", "Qmax"], &[1, 7], 3, &[]);
    assert_eq!(ch(&mut app, ' '), vec![Effect::PauseStudy { case: 0 }]);
    assert_eq!(app.cases()[0].state, CaseState::Paused);
    // A hidden-then-shown paused study stays paused.
    key(&mut app, KeyCode::Tab);
    let fx = key(&mut app, KeyCode::BackTab);
    assert!(!fx.contains(&Effect::ResumeStudy { case: 0 }));
    assert_eq!(ch(&mut app, ' '), vec![Effect::ResumeStudy { case: 0 }]);
    let fx = app.update(Event::Input(TermEvent::Key(KeyEvent::new(
        KeyCode::Char('c'),
        KeyModifiers::CONTROL,
    ))));
    assert!(app.quit());
    assert_eq!(fx, vec![Effect::CancelScan]);
}

#[test]
fn scan_supersedes_and_drops_stale_results() {
    let mut app = fixture::app(Theme::plain());
    app.start();
    ch(&mut app, 's');
    assert_eq!(app.mode(), Mode::Scan);
    let fx = ch(&mut app, '+');
    let p1 = app.scan().params;
    assert_close(p1.period_s, 0.88, 0.0, 1e-12);
    assert_eq!(
        fx,
        vec![Effect::StartScan {
            generation: 1,
            params: p1,
            inputs: Vec::new(),
            knobs: None,
        }]
    );
    ch(&mut app, 'l');
    assert_eq!(app.scan().selected, Knob::Param(ScanParam::QMean));
    let fx = ch(&mut app, '-');
    assert!(matches!(fx[0], Effect::StartScan { generation: 2, .. }));
    // Generation 1 finishing late is stale: dropped.
    let n = app.arteries().len();
    let stale = fixture::scan_result(n, p1, 1.1);
    app.update(Event::Scan(1, Ok(Box::new(stale))));
    assert!(app.scan().current.is_none());
    assert!(app.scan().running);
    let fresh = fixture::scan_result(n, app.scan().params, 1.2);
    app.update(Event::Scan(2, Ok(Box::new(fresh.clone()))));
    assert_eq!(app.scan().current.as_deref(), Some(&fresh));
    assert!(!app.scan().running);
    // The next result keeps this one as the faint previous curve.
    ch(&mut app, '-');
    let next = fixture::scan_result(n, app.scan().params, 1.3);
    app.update(Event::Scan(3, Ok(Box::new(next))));
    assert_eq!(app.scan().previous.as_deref(), Some(&fresh));
    // g targets the selected artery; 0 resets.
    ch(&mut app, 'g');
    assert_eq!(app.scan().params.target, StiffnessTarget::Artery(0));
    ch(&mut app, '0');
    assert_eq!(app.scan().params, app.scan().nominal_params);
    // An invalid point is reported, not a panic.
    app.update(Event::Scan(
        app.scan().generation,
        Err("no phase reaches Qmax".into()),
    ));
    assert_eq!(app.scan().error.as_deref(), Some("no phase reaches Qmax"));
    key(&mut app, KeyCode::Esc);
    assert_eq!(app.mode(), Mode::Study);
}

#[test]
fn rate_and_eta_come_from_the_ticks() {
    let mut app = fixture::app(Theme::plain());
    app.start();
    let id = fixture::load_study(
        &mut app,
        0,
        &["T", "Qmean", "Qmax"],
        &[1, 7, 31, 111],
        0,
        &[],
    );
    let t0 = Instant::now();
    let n = app.arteries().len();
    app.update(Event::Tick(t0));
    for i in 0..20 {
        app.update(Event::Study(
            id,
            StudyMsg::SampleDone {
                index: i,
                result: fixture::sample(n, i, false),
            },
        ));
    }
    app.update(Event::Tick(t0 + Duration::from_secs(2)));
    let c = &app.cases()[0];
    assert_eq!(c.rate.rate(), Some(10.0));
    assert_eq!(c.eta(), Some(Duration::from_millis(9100))); // 91 left at 10/s
}

/// Issue 19: the Sobol' pane marks an index whose step from the previous level fails
/// (`~` before it), and `?` says why for the selected artery and quantity. The verdicts are
/// given by hand (as the engine would send them): artery 1's PP fails by a hold-out error of
/// 0.23 > 0.1 at T's first-order index; the text is the core's `OutputConvergence::explain`.
#[test]
fn an_unconverged_index_is_marked_and_help_says_why() {
    use pulsescope::tui::convergence::{LevelConvergence, OutputMarks};
    use pulsescope::tui::data::PerQoi;
    use ratatui::backend::TestBackend;
    use ratatui::Terminal;
    let mut app = fixture::app(Theme::plain());
    let id = fixture::load_study(&mut app, 0, &["T", "Qmean", "Qmax"], &[1, 7, 31], 31, &[]);
    let n = app.arteries().len();
    let why = "hold-out RMS error / std 0.230 > 0.1";
    let conv = LevelConvergence {
        from_level: 2,
        level: 3,
        arteries: (0..n)
            .map(|a| {
                PerQoi::from_fn(|_| {
                    Some(OutputMarks {
                        first: vec![a != 0, true, true],
                        total: vec![true; 3],
                        why: if a == 0 { why.into() } else { String::new() },
                    })
                })
            })
            .collect(),
    };
    app.update(Event::Study(id, StudyMsg::Convergence(conv)));
    let draw = |app: &App| {
        let mut t = Terminal::new(TestBackend::new(120, 40)).expect("terminal");
        t.draw(|f| pulsescope::tui::ui::draw(f, app)).expect("draw");
        let buf = t.backend().buffer().clone();
        (0..40)
            .map(|y| (0..120).map(|x| buf[(x, y)].symbol()).collect::<String>() + "\n")
            .collect::<String>()
    };
    assert_eq!(app.selected_artery(), Some(0));
    let screen = draw(&app);
    assert!(
        screen.lines().any(|l| l.contains("~0.")),
        "no marked index:\n{screen}"
    );
    ch(&mut app, '?');
    let help = draw(&app);
    assert!(
        help.contains("not converged (level 2 -> 3): hold-out RMS error"),
        "{help}"
    );
    // Another artery passes: help says converged.
    ch(&mut app, '?');
    key(&mut app, KeyCode::Down);
    key(&mut app, KeyCode::Down);
    let v = app.selected_artery().expect("an artery");
    assert_ne!(v, 0);
    ch(&mut app, '?');
    let help = draw(&app);
    assert!(help.contains(": converged (level 2 -> 3)"), "{help}");
    assert!(!help.contains("not converged (level"), "{help}");
}
