//! A full frame of the workbench at 120×40 with a 2561-sample study loaded (the
//! proximal-distal case at level 5, every sample with its waveforms, and a level-3 surrogate),
//! in every view: the main screen (with the Sobol' pane's correlations and E[q | input]), scan
//! mode with the surrogate's answer, the path view, the network view. Target: under 16 ms.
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
    assert_eq!(app.cases()[2].done, 2559);
    let id = app.cases()[2].id.unwrap_or(1);
    app.update(Event::Study(
        id,
        pulsescope::tui::data::StudyMsg::Surrogate(fixture::surrogate("proximal-distal", 3)),
    ));
    app
}

fn key(app: &mut App, c: char) {
    app.update(Event::Input(TermEvent::Key(KeyEvent::new(
        KeyCode::Char(c),
        KeyModifiers::NONE,
    ))));
}

fn bench_frame(b: divan::Bencher, keys: &str) {
    let mut app = loaded();
    for c in keys.chars() {
        key(&mut app, c);
    }
    let mut buf = Buffer::empty(Rect::new(0, 0, 120, 40));
    b.bench_local(|| {
        buf.reset();
        ui::render(divan::black_box(&app), buf.area, &mut buf);
    });
}

#[divan::bench]
fn frame_120x40_path_view(b: divan::Bencher) {
    bench_frame(b, "v");
}

#[divan::bench]
fn frame_120x40_network_view(b: divan::Bencher) {
    bench_frame(b, "n");
}

#[divan::bench]
fn frame_120x40_network_and_path_scan_surrogate(b: divan::Bencher) {
    bench_frame(b, "nvs+");
}

/// A nudge in scan mode: the key and the surrogate's prediction at the new inputs (what
/// happens between the key and the frame).
#[divan::bench]
fn scan_nudge_with_surrogate(b: divan::Bencher) {
    let mut app = loaded();
    key(&mut app, 's');
    let mut up = true;
    b.bench_local(|| {
        key(&mut app, if up { '+' } else { '-' });
        up = !up;
    });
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
        let id = app.cases()[0].id.unwrap_or(1);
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
