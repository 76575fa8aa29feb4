//! The mouse through [`App::update`] (clicks land where drawing put things: the hit-testing
//! uses [`ui::layout`], as drawing does), and resizing on the TestBackend: every size and
//! back, no panic, no stale cell.

use crossterm::event::{
    Event as TermEvent, KeyCode, KeyEvent, KeyModifiers, MouseButton, MouseEvent, MouseEventKind,
};
use pulsescope::tui::app::{Row, WHEEL_ROWS};
use pulsescope::tui::fixture;
use pulsescope::tui::theme::Theme;
use pulsescope::tui::ui;
use pulsescope::tui::{App, Effect, Event};
use ratatui::backend::TestBackend;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::Terminal;

const W: u16 = 100;
const H: u16 = 30;

fn app() -> App {
    let mut app = fixture::app(Theme::default());
    app.start();
    fixture::load_study(&mut app, 0, &["T", "Qmean", "Qmax"], &[1, 7, 31], 12, &[]);
    app.update(Event::Input(TermEvent::Resize(W, H)));
    app
}

fn mouse(app: &mut App, kind: MouseEventKind, x: u16, y: u16) -> Vec<Effect> {
    app.update(Event::Input(TermEvent::Mouse(MouseEvent {
        kind,
        column: x,
        row: y,
        modifiers: KeyModifiers::NONE,
    })))
}

fn click(app: &mut App, x: u16, y: u16) -> Vec<Effect> {
    mouse(app, MouseEventKind::Down(MouseButton::Left), x, y)
}

fn render(app: &App, w: u16, h: u16) -> Buffer {
    let area = Rect::new(0, 0, w, h);
    let mut buf = Buffer::empty(area);
    ui::render(app, area, &mut buf);
    buf
}

fn line(buf: &Buffer, y: u16) -> String {
    (0..buf.area.width).map(|x| buf[(x, y)].symbol()).collect()
}

/// The screen position of the first text `s` on screen, searching rows in `rows`.
fn find(buf: &Buffer, s: &str, rows: std::ops::Range<u16>) -> Option<(u16, u16)> {
    for y in rows {
        let l = line(buf, y);
        if let Some(b) = l.find(s) {
            return Some((l[..b].chars().count() as u16, y));
        }
    }
    None
}

#[test]
fn clicking_an_artery_selects_what_the_screen_shows_there() {
    let mut app = app();
    let areas = pulsescope::tui::layout::layout(Rect::new(0, 0, W, H)).expect("big enough");
    let r = areas.tree_rows;
    // Every row of the tree: clicking on its name selects the artery drawn there.
    for y in r.y..r.y + r.height {
        let buf = render(&app, W, H);
        let text: String = (r.x..r.x + r.width).map(|x| buf[(x, y)].symbol()).collect();
        let rows = app.rows();
        let offset =
            pulsescope::tui::layout::scroll_offset(rows.len(), app.cursor(), r.height as usize);
        let Some(Row::Artery(v)) = rows.get(offset + (y - r.y) as usize).copied() else {
            continue;
        };
        let fx = click(&mut app, r.x + 6, y);
        assert!(fx.is_empty());
        assert_eq!(app.selected_artery(), Some(v));
        let name = &app.arteries()[v].name;
        let shown: String = name.chars().take(8).collect();
        assert!(
            text.contains(&shown),
            "row {y} shows {text:?}, selected {name}"
        );
        // The waveform pane now names it.
        let buf = render(&app, W, H);
        assert!(
            line(&buf, areas.waves.y).contains(&shown),
            "{}",
            line(&buf, areas.waves.y)
        );
    }
}

#[test]
fn clicking_a_group_folds_and_unfolds_it() {
    let mut app = app();
    let buf = render(&app, W, H);
    let r = pulsescope::tui::layout::layout(buf.area)
        .expect("big enough")
        .tree_rows;
    let (x, y) = find(&buf, "▾ aorta", r.y..r.y + r.height).expect("the aorta group");
    let before = app.rows().len();
    click(&mut app, x + 2, y);
    assert!(app.folded()[0]);
    assert!(app.rows().len() < before);
    let buf = render(&app, W, H);
    let (x, y) = find(&buf, "▸ aorta", r.y..r.y + r.height).expect("folded");
    click(&mut app, x, y);
    assert!(!app.folded()[0]);
    assert_eq!(app.rows().len(), before);
}

#[test]
fn clicking_a_tab_switches_the_case() {
    let mut app = app();
    let buf = render(&app, W, H);
    let (x, y) = find(&buf, "2 proximal", 0..1).expect("the proximal tab");
    let fx = click(&mut app, x + 3, y);
    assert_eq!(app.case(), 1);
    assert!(fx.contains(&Effect::PauseStudy { case: 0 }), "{fx:?}");
    assert!(fx
        .iter()
        .any(|f| matches!(f, Effect::RunStudy { case: 1, .. })));
    let buf = render(&app, W, H);
    let (x, y) = find(&buf, "1 inflow", 0..1).expect("the inflow tab");
    click(&mut app, x, y);
    assert_eq!(app.case(), 0);
    // Between the tabs, and on the title: nothing.
    let (x, _) = find(&buf, "pulsescope", 0..1).expect("the title");
    click(&mut app, x, 0);
    assert_eq!(app.case(), 0);
    // Every tab rectangle is on its label.
    for (i, rect) in pulsescope::tui::layout::tab_rects(&app.tab_widths(), Rect::new(0, 0, W, 1)) {
        let buf = render(&app, W, H);
        let label: String = (rect.x..rect.x + rect.width)
            .map(|x| buf[(x, 0)].symbol())
            .collect();
        assert!(label.contains(&app.cases()[i].name), "tab {i}: {label:?}");
    }
}

#[test]
fn the_wheel_scrolls_the_tree_and_other_events_change_nothing() {
    let mut app = app();
    let r = pulsescope::tui::layout::layout(Rect::new(0, 0, W, H))
        .expect("big enough")
        .tree_rows;
    let c0 = app.cursor();
    mouse(&mut app, MouseEventKind::ScrollDown, r.x + 1, r.y + 1);
    assert_eq!(app.cursor(), c0 + WHEEL_ROWS as usize);
    for _ in 0..40 {
        mouse(&mut app, MouseEventKind::ScrollDown, r.x + 1, r.y + 1);
    }
    assert_eq!(app.cursor(), app.rows().len() - 1);
    let buf = render(&app, W, H);
    let last = app.arteries()[app.selected_artery().expect("an artery")]
        .name
        .clone();
    assert!(
        (r.y..r.y + r.height).any(|y| line(&buf, y).contains(&last[..6])),
        "the tree scrolled to {last}"
    );
    for _ in 0..60 {
        mouse(&mut app, MouseEventKind::ScrollUp, r.x + 1, r.y + 1);
    }
    assert_eq!(app.cursor(), 0);
    // Outside the tree, motion, other buttons, releases: nothing changes.
    let before = app.clone();
    mouse(&mut app, MouseEventKind::ScrollDown, W - 5, 10);
    mouse(&mut app, MouseEventKind::Moved, r.x + 1, r.y + 3);
    mouse(
        &mut app,
        MouseEventKind::Down(MouseButton::Right),
        r.x + 1,
        r.y + 3,
    );
    mouse(
        &mut app,
        MouseEventKind::Up(MouseButton::Left),
        r.x + 1,
        r.y + 3,
    );
    click(&mut app, W - 5, 10);
    click(&mut app, W + 50, H + 50);
    assert_eq!(app, before);
}

#[test]
fn a_click_closes_the_help_and_a_too_small_screen_ignores_clicks() {
    let mut app = app();
    app.update(Event::Input(TermEvent::Key(KeyEvent::new(
        KeyCode::Char('?'),
        KeyModifiers::NONE,
    ))));
    assert!(app.help_open());
    let c = app.cursor();
    click(&mut app, 5, 5);
    assert!(!app.help_open());
    assert_eq!(
        app.cursor(),
        c,
        "the click that closes the help selects nothing"
    );
    app.update(Event::Input(TermEvent::Resize(40, 12)));
    let before = app.clone();
    for y in 0..12 {
        for x in 0..40 {
            click(&mut app, x, y);
        }
    }
    assert_eq!(app, before);
}

#[test]
fn resizing_to_any_size_and_back_leaves_no_stale_cell() {
    let mut app = app();
    let mut t = Terminal::new(TestBackend::new(W, H)).expect("a test terminal");
    let sizes = [
        (100, 30),
        (40, 12),
        (80, 24),
        (200, 60),
        (1, 1),
        (79, 23),
        (200, 60),
        (40, 12),
        (100, 30),
    ];
    for (k, (w, h)) in sizes.into_iter().enumerate() {
        t.backend_mut().resize(w, h);
        app.update(Event::Input(TermEvent::Resize(w, h)));
        if k % 2 == 1 {
            app.update(Event::Input(TermEvent::Key(KeyEvent::new(
                KeyCode::Down,
                KeyModifiers::NONE,
            ))));
        }
        t.draw(|f| ui::draw(f, &app)).expect("drawing succeeds");
        let fresh = render(&app, w, h);
        let shown = t.backend().buffer();
        assert_eq!(shown.area, fresh.area);
        for y in 0..h {
            for x in 0..w {
                assert_eq!(
                    shown[(x, y)],
                    fresh[(x, y)],
                    "{w}×{h}: stale cell at ({x}, {y})"
                );
            }
        }
    }
}
