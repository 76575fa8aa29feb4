//! Renders the workbench's main screens from the TestBackend into `screenshots/*.svg` and,
//! with `rsvg-convert` (Debian package `librsvg2-bin`), into `screenshots/*.png`:
//!
//! ```text
//! cargo run --release --example screenshots
//! ```
//!
//! The data are the deterministic fixtures of `pulsescope::tui::fixture` (the real network's
//! arteries and groups, synthetic waveforms and statistics), so the pictures only change when
//! the screen does.

use crossterm::event::{Event as TermEvent, KeyCode, KeyEvent, KeyModifiers};
use pulsescope::tui::data::StudyMsg;
use pulsescope::tui::export::{to_svg, BG};
use pulsescope::tui::fixture;
use pulsescope::tui::theme::Theme;
use pulsescope::tui::{ui, App, Event};
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

fn key(app: &mut App, code: KeyCode) {
    app.update(Event::Input(TermEvent::Key(KeyEvent::new(
        code,
        KeyModifiers::NONE,
    ))));
}

fn study(app: &mut App, case: usize, inputs: &[&str], levels: &[usize], done: usize) {
    let id = fixture::load_study(app, case, inputs, levels, done / 2, &[7]);
    let t0 = Instant::now();
    app.update(Event::Tick(t0));
    let n = app.arteries.len();
    for i in done / 2..done {
        app.update(Event::Study(
            id,
            StudyMsg::SampleDone {
                index: i,
                result: fixture::sample(n, i, true),
            },
        ));
        if let Some(l) = levels.iter().position(|&r| r == i + 1) {
            app.update(Event::Study(
                id,
                StudyMsg::LevelDone(fixture::level(n, inputs.len(), l + 1, i + 1)),
            ));
        }
    }
    app.update(Event::Tick(t0 + Duration::from_secs(3)));
}

fn save(app: &App, name: &str, w: u16, h: u16) -> std::io::Result<()> {
    // What a TestBackend holds after a draw: the screen rendered into one buffer.
    let mut buf = Buffer::empty(Rect::new(0, 0, w, h));
    ui::render(app, buf.area, &mut buf);
    let svg = to_svg(&buf);
    let dir = Path::new("screenshots");
    std::fs::create_dir_all(dir)?;
    let svg_path = dir.join(format!("{name}.svg"));
    std::fs::write(&svg_path, svg)?;
    let png = dir.join(format!("{name}.png"));
    match Command::new("rsvg-convert")
        .arg("-b")
        .arg(BG)
        .arg(&svg_path)
        .arg("-o")
        .arg(&png)
        .status()
    {
        Ok(s) if s.success() => {
            std::fs::remove_file(&svg_path)?;
            println!("wrote {}", png.display());
        }
        _ => println!(
            "wrote {} (install rsvg-convert, Debian package librsvg2-bin, for the PNG)",
            svg_path.display()
        ),
    }
    Ok(())
}

fn main() -> std::io::Result<()> {
    let theme = Theme::default();
    // 1. The inflow study at level 4 of 5, the right radial artery selected.
    let mut app = fixture::app(theme);
    app.start();
    study(
        &mut app,
        0,
        &["T", "Qmean", "Qmax"],
        &[1, 7, 31, 111, 351],
        140,
    );
    for _ in 0..24 {
        key(&mut app, KeyCode::Down);
    }
    save(&app, "workbench", 120, 40)?;
    // 2. Scan mode: T nudged twice, the previous curve faint.
    key(&mut app, KeyCode::Char('s'));
    let n = app.arteries.len();
    for amp in [1.12, 1.25] {
        key(&mut app, KeyCode::Char('+'));
        let g = app.scan.generation;
        app.update(Event::Scan(
            g,
            Ok(Box::new(fixture::scan_result(n, app.scan.params, amp))),
        ));
    }
    save(&app, "scan", 120, 40)?;
    // 3. The proximal-distal case (six inputs) at the smallest size, distensibility.
    let mut app = fixture::app(theme);
    app.start();
    key(&mut app, KeyCode::Char('3'));
    study(
        &mut app,
        2,
        &["T", "Qmean", "Qmax", "xi1", "xi2", "xi3"],
        &[1, 13, 97, 545],
        120,
    );
    key(&mut app, KeyCode::Char('a'));
    save(&app, "proximal-distal-80x24", 80, 24)?;
    // 4. Help.
    key(&mut app, KeyCode::Char('?'));
    save(&app, "help", 100, 30)?;
    Ok(())
}
