//! Drawing: a pure function of `&App` ([`draw`]), one file per screen region, each turning
//! what the App knows into the narrow inputs of its widgets ([`super::widgets`]).
//!
//! ```text
//! ┌ tabs: 1 inflow  2 proximal  3 proximal-distal ─────────────── pulsescope ┐  tabs.rs
//! ┌ Arteries · PP mmHg ────┐┌ R. Radial #8 · right upper limb ────────────────┐
//! │ ▾ aorta             10 ││ legend: nominal, mean ± std (n), scan, previous │
//! │    1 Ascending…  37±4  ││ p   braille waveform over one cycle             │  waves.rs
//! │ ▸ head & shoulders  11 ││ Q   (band = mean ± std as cell background)      │  (or the path
//! │ ...                    ││ A                                               │   view)
//! │                        │└─────────────────────────────────────────────────┘
//! │   left.rs: the tree    │┌ Sobol' PP · level 4 (545 runs) · Δ vs level 3 ──┐
//! │   (or the network map) ││ T      ████████▌░░        0.71 0.74 +0.01       │  sobol.rs
//! │                        ││ S_ij Σ0.03 T×Qmax 0.02 ...                      │  (scan mode:
//! └────────────────────────┘└─────────────────────────────────────────────────┘   scan.rs)
//!  inflow · L3/5 · 212/351 runs · ✗ 2 failed · 41.3/s · ETA 0:03    keys ... q quit  status.rs
//! ```
//!
//! The rectangles come from [`super::layout`] (which the mouse's hit-testing uses too); the
//! help box (`?`) is `help.rs`. Below [`MIN_WIDTH`] x [`MIN_HEIGHT`] only a message that
//! says so is drawn.

use super::app::{App, Mode};
use super::layout::{layout, MIN_HEIGHT, MIN_WIDTH};
use ratatui::buffer::Buffer;
use ratatui::layout::{Alignment, Rect};
use ratatui::text::Line;
use ratatui::widgets::{Paragraph, Widget, Wrap};
use ratatui::Frame;

mod help;
mod left;
mod scan;
mod sobol;
mod status;
mod tabs;
mod waves;

pub use left::format_figure;

/// Draws the whole screen.
pub fn draw(frame: &mut Frame, app: &App) {
    render(app, frame.area(), frame.buffer_mut());
}

/// Renders the whole screen into a buffer area (what [`draw`] does, usable without a
/// terminal).
pub fn render(app: &App, area: Rect, buf: &mut Buffer) {
    let Some(a) = layout(area) else {
        too_small(app, area, buf);
        return;
    };
    tabs::render_tabs(app, a.tabs, buf);
    if app.views().network {
        left::render_network(app, a.tree, buf);
    } else {
        left::render_tree(app, a.tree, a.tree_rows, buf);
    }
    waves::render_waves(app, a.waves, buf);
    match app.mode() {
        Mode::Study => sobol::render_sobol(app, a.lower, buf),
        Mode::Scan => scan::render_scan(app, a.lower, buf),
    }
    status::render_status(app, a.status, buf);
    if app.help_open() {
        help::render_help(app, area, buf);
    }
}

fn too_small(app: &App, area: Rect, buf: &mut Buffer) {
    let msg = vec![
        Line::styled("pulsescope", app.theme().title()),
        Line::raw(format!(
            "The terminal is {}×{}: the workbench needs at least {MIN_WIDTH}×{MIN_HEIGHT}.",
            area.width, area.height
        )),
        Line::raw("Enlarge the window, or press q to quit."),
    ];
    let h = (msg.len() as u16 + 2).min(area.height);
    let y = area.y + area.height.saturating_sub(h) / 2;
    Paragraph::new(msg)
        .alignment(Alignment::Center)
        .wrap(Wrap { trim: true })
        .render(Rect::new(area.x, y, area.width, h), buf);
}
