//! A full frame of the workbench at 120×40 with a 2561-sample study loaded (the
//! proximal-distal case at level 5, every sample with its waveforms). Target: under 16 ms.
//!
//! ```text
//! cargo bench --bench tui
//! ```

use crossterm::event::{Event as TermEvent, KeyCode, KeyEvent, KeyModifiers};
use pulsescope::tui::fixture;
use pulsescope::tui::theme::Theme;
use pulsescope::tui::{ui, App, Event};
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;

fn main() {
    divan::main();
}

fn loaded() -> App {
    let mut app = fixture::app(Theme::default());
    app.start();
    app.update(Event::Input(TermEvent::Key(KeyEvent::new(
        KeyCode::Char('3'),
        KeyModifiers::NONE,
    ))));
    fixture::load_study(
        &mut app,
        2,
        &["T", "Qmean", "Qmax", "xi1", "xi2", "xi3"],
        &[1, 13, 97, 545, 2561],
        2561,
        &[17, 400],
    );
    assert_eq!(app.cases[2].done, 2559);
    app
}

#[divan::bench]
fn frame_120x40(b: divan::Bencher) {
    let app = loaded();
    let mut buf = Buffer::empty(Rect::new(0, 0, 120, 40));
    b.bench_local(|| {
        buf.reset();
        ui::render(divan::black_box(&app), buf.area, &mut buf);
    });
}

#[divan::bench]
fn frame_120x40_scan_mode(b: divan::Bencher) {
    let mut app = loaded();
    app.update(Event::Input(TermEvent::Key(KeyEvent::new(
        KeyCode::Char('s'),
        KeyModifiers::NONE,
    ))));
    let mut buf = Buffer::empty(Rect::new(0, 0, 120, 40));
    b.bench_local(|| {
        buf.reset();
        ui::render(divan::black_box(&app), buf.area, &mut buf);
    });
}

/// Applying one streamed sample (what the loop does hundreds of times a second).
#[divan::bench]
fn apply_one_sample(b: divan::Bencher) {
    let n = 55;
    b.with_inputs(|| {
        let mut app = fixture::app(Theme::default());
        app.start();
        let id = app.cases[0].id.unwrap_or(1);
        let s = fixture::sample(n, 0, true);
        (app, id, s)
    })
    .bench_local_values(|(mut app, id, s)| {
        app.update(Event::Study(
            id,
            pulsescope::tui::data::StudyMsg::SampleDone {
                index: 0,
                result: s,
            },
        ));
        app
    });
}
