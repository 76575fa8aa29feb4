//! The workbench at every colour depth: detection from the environment, and the main screen's
//! cell colours as insta snapshots (a compact dump: one letter per distinct style, with the
//! legend of letters), plus the contrasts that must survive 16 colours.

use crossterm::event::{Event as TermEvent, KeyCode, KeyEvent, KeyModifiers};
use pulsescope::tui::fixture;
use pulsescope::tui::theme::{ColorChoice, Depth, Theme};
use pulsescope::tui::ui;
use pulsescope::tui::{App, Event};
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier};
use std::collections::HashSet;

const INFLOW: [&str; 3] = ["T", "Qmean", "Qmax"];
const INFLOW_LEVELS: [usize; 5] = [1, 7, 31, 111, 351];
const DEPTHS: [(Depth, &str); 4] = [
    (Depth::TrueColor, "truecolor"),
    (Depth::Ansi256, "256"),
    (Depth::Ansi16, "16"),
    (Depth::None, "none"),
];

fn key(app: &mut App, code: KeyCode) {
    app.update(Event::Input(TermEvent::Key(KeyEvent::new(
        code,
        KeyModifiers::NONE,
    ))));
}

/// The inflow study 31 runs in (three levels done), R. Radial selected. No ticks: no rate.
fn study(theme: Theme) -> App {
    let mut app = fixture::app(theme);
    app.start();
    fixture::load_study(&mut app, 0, &INFLOW, &INFLOW_LEVELS, 31, &[5]);
    for _ in 0..24 {
        key(&mut app, KeyCode::Down);
    }
    app
}

fn render(app: &App, w: u16, h: u16) -> Buffer {
    let area = Rect::new(0, 0, w, h);
    let mut buf = Buffer::empty(area);
    ui::render(app, area, &mut buf);
    buf
}

/// One letter per distinct (fg, bg, modifiers) of the cells, `.` for the default style; the
/// grid, then the legend.
fn color_dump(buf: &Buffer) -> String {
    let mut styles: Vec<(Color, Color, Modifier)> = Vec::new();
    let letters: Vec<char> = ('A'..='Z').chain('a'..='z').chain('0'..='9').collect();
    let mut grid = String::new();
    for y in 0..buf.area.height {
        for x in 0..buf.area.width {
            let c = &buf[(x, y)];
            let s = (c.fg, c.bg, c.modifier);
            if s == (Color::Reset, Color::Reset, Modifier::empty()) {
                grid.push('.');
                continue;
            }
            let i = styles.iter().position(|t| *t == s).unwrap_or_else(|| {
                styles.push(s);
                styles.len() - 1
            });
            grid.push(letters.get(i).copied().unwrap_or('?'));
        }
        grid.push('\n');
    }
    grid.push('\n');
    for (i, (fg, bg, m)) in styles.iter().enumerate() {
        let l = letters.get(i).copied().unwrap_or('?');
        grid.push_str(&format!("{l} fg={fg:?} bg={bg:?} {m:?}\n"));
    }
    grid
}

#[test]
fn depth_from_the_environment() {
    let d = Depth::detect;
    assert_eq!(
        d(Some("1"), Some("truecolor"), Some("xterm-256color")),
        Depth::None
    );
    assert_eq!(d(Some(""), Some("truecolor"), None), Depth::TrueColor);
    assert_eq!(d(None, Some("24bit"), Some("screen")), Depth::TrueColor);
    assert_eq!(d(None, None, Some("xterm-256color")), Depth::Ansi256);
    assert_eq!(d(None, Some(""), Some("tmux-256color")), Depth::Ansi256);
    assert_eq!(d(None, None, Some("screen")), Depth::Ansi16);
    assert_eq!(d(None, None, Some("linux")), Depth::Ansi16);
    assert_eq!(d(None, None, None), Depth::Ansi16);
    assert_eq!(Depth::choose(ColorChoice::Ansi256), Depth::Ansi256);
    assert_eq!(Depth::choose(ColorChoice::Never), Depth::None);
    assert_eq!(Depth::choose(ColorChoice::TrueColor), Depth::TrueColor);
    assert_eq!(Depth::choose(ColorChoice::Ansi16), Depth::Ansi16);
}

#[test]
fn main_screen_colours_at_every_depth() {
    for (depth, name) in DEPTHS {
        let app = study(Theme::at(depth));
        let buf = render(&app, 100, 30);
        insta::assert_snapshot!(format!("colors_main_{name}_100x30"), color_dump(&buf));
        let mut scan = app.clone();
        key(&mut scan, KeyCode::Char('s'));
        let n = scan.arteries().len();
        for amp in [1.1, 1.25] {
            key(&mut scan, KeyCode::Char('+'));
            let g = scan.scan().generation;
            scan.update(Event::Scan(
                g,
                Ok(Box::new(fixture::scan_result(n, scan.scan().params, amp))),
            ));
        }
        let buf = render(&scan, 100, 30);
        insta::assert_snapshot!(format!("colors_scan_{name}_100x30"), color_dump(&buf));
    }
}

#[test]
fn only_the_colours_of_the_depth_are_used() {
    for (depth, _) in DEPTHS {
        let app = study(Theme::at(depth));
        let buf = render(&app, 100, 30);
        for c in buf.content() {
            for col in [c.fg, c.bg] {
                let ok = match (depth, col) {
                    (_, Color::Reset) => true,
                    (Depth::TrueColor, Color::Rgb(..)) => true,
                    (Depth::TrueColor, Color::Indexed(_)) => false,
                    (Depth::Ansi256, Color::Indexed(_)) => true,
                    (Depth::Ansi256 | Depth::Ansi16, Color::Rgb(..)) => false,
                    (Depth::Ansi16, Color::Indexed(_)) => false,
                    (Depth::Ansi16 | Depth::Ansi256 | Depth::TrueColor, _) => {
                        // Named ANSI colours: only at 16 (and White/Black for contrast).
                        depth == Depth::Ansi16
                    }
                    (Depth::None, _) => false,
                };
                assert!(ok, "{depth:?}: cell {c:?}");
            }
        }
    }
}

#[test]
fn sixteen_colours_keep_every_distinction() {
    let t = Theme::at(Depth::Ansi16);
    // The four curves: four different colours, none of them the terminal's default.
    let curves: HashSet<Color> = [Theme::NOMINAL, Theme::MEAN, Theme::SCAN, Theme::PREVIOUS]
        .into_iter()
        .map(|c| t.curve(c))
        .collect();
    assert_eq!(curves.len(), 4);
    assert!(!curves.contains(&Color::Reset));
    // The value scale: five different colours from low to high.
    let ramp: Vec<Option<Color>> = [0.0, 0.25, 0.5, 0.75, 1.0]
        .into_iter()
        .map(|f| t.value(f).fg)
        .collect();
    let distinct: HashSet<_> = ramp.iter().collect();
    assert_eq!(distinct.len(), 5, "{ramp:?}");
    // Selection: its own background and a foreground that is none of the scale's colours.
    let sel = t.selected();
    assert!(sel.bg.is_some_and(|b| b != Color::Reset));
    assert!(!ramp.contains(&sel.fg));
    // On screen: the selected row's cells differ from every other tree row's.
    let app = study(t);
    let buf = render(&app, 100, 30);
    let areas = pulsescope::tui::layout::layout(buf.area).expect("big enough");
    let r = areas.tree_rows;
    let sel_y = (r.y..r.y + r.height)
        .find(|&y| buf[(r.x + 2, y)].bg == Color::Blue)
        .expect("a selected row");
    let row = |y: u16| -> String { (r.x..r.x + r.width).map(|x| buf[(x, y)].symbol()).collect() };
    assert!(row(sel_y).contains("Radial"), "{}", row(sel_y));
    for y in r.y..r.y + r.height {
        if y != sel_y {
            assert!((r.x..r.x + r.width).all(|x| buf[(x, y)].bg != Color::Blue));
        }
    }
    // The band is a ░ fill at 16 colours (no background that would hide the mean curve).
    let fills = buf.content().iter().filter(|c| c.symbol() == "░").count();
    assert!(fills > 0);
}

/// The bytes a frame of the 16-colour theme puts on the terminal: crossterm's backend writes
/// through the workbench's writer ([`pulsescope::tui::sgr16::TermOut`]), as in the run loop.
fn frame_bytes(depth: Depth, sixteen: bool) -> String {
    use ratatui::backend::{Backend, CrosstermBackend};
    let app = study(Theme::at(depth));
    let buf = render(&app, 100, 30);
    let bytes = Shared::default();
    let out = pulsescope::tui::sgr16::TermOut::new(bytes.clone(), sixteen);
    let mut backend = CrosstermBackend::new(out);
    let cells = buf.content().iter().enumerate().map(|(i, c)| {
        let (x, y) = buf.pos_of(i);
        (x, y, c)
    });
    backend.draw(cells).expect("draw into memory");
    Backend::flush(&mut backend).expect("flush");
    let text = String::from_utf8_lossy(&bytes.0.borrow()).into_owned();
    text
}

/// A writer whose bytes the test reads after the backend wrote them.
#[derive(Clone, Default)]
struct Shared(std::rc::Rc<std::cell::RefCell<Vec<u8>>>);

impl std::io::Write for Shared {
    fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
        self.0.borrow_mut().extend_from_slice(b);
        Ok(b.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

#[test]
fn sixteen_colours_are_written_as_the_16_colour_sgr_codes() {
    // Without the rewrite, crossterm writes the named colours as palette indices (issue 23:
    // `--color 16` wrote `38;5;n`), which a 16-colour terminal cannot read.
    let raw = frame_bytes(Depth::Ansi16, false);
    assert!(raw.contains("38;5;14"), "crossterm's own form (LightCyan)");
    let out = frame_bytes(Depth::Ansi16, true);
    assert!(!out.contains("38;5;") && !out.contains("48;5;"), "{out:?}");
    // ECMA-48 / aixterm codes: LightCyan (the mean) 96, DarkGray (borders) 90, the selected
    // row's white on blue 97;44.
    for code in ["\x1b[96;49m", "\x1b[90;49m", "\x1b[97;44m"] {
        assert!(out.contains(code), "{code:?} missing");
    }
    let sgr_count = |s: &str| s.matches("\x1b[").count();
    assert_eq!(sgr_count(&raw), sgr_count(&out), "one sequence for one");
}
