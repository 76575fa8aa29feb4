//! Drawing: a pure function of `&App` ([`draw`]), one region per widget.
//!
//! ```text
//! ┌ tabs: 1 inflow  2 proximal  3 proximal-distal ─────────────── pulsescope ┐  1 row
//! ┌ Arteries · PP mmHg ────┐┌ R. Radial #8 · right upper limb ────────────────┐
//! │ ▾ aorta             10 ││ legend: nominal, mean ± std (n), scan, previous │
//! │    1 Ascending…  37±4  ││ p   braille waveform over one cycle             │  waveforms
//! │ ▸ head & shoulders  11 ││ Q   (band = mean ± std as cell background)      │  ~55 %
//! │ ...                    ││ A                                               │
//! │                        │└─────────────────────────────────────────────────┘
//! │   artery tree          │┌ Sobol' PP · level 4 (545 runs) · Δ vs level 3 ──┐
//! │   (scrolls with the    ││ T      ████████▌░░        0.71 0.74 +0.01       │  Sobol' bars
//! │    cursor)             ││ S_ij Σ0.03 T×Qmax 0.02 ...                      │  (scan mode:
//! └────────────────────────┘└─────────────────────────────────────────────────┘   parameters)
//!  inflow · L3/5 · 212/351 runs · ✗ 2 failed · 41.3/s · ETA 0:03    keys ... q quit  1 row
//! ```
//!
//! The views ([`super::views`]) swap a pane's content: `n` the tree for the network map, `v`
//! the waveforms for the path view; the Sobol' pane's rows below the bars show the
//! correlations and E[q | input]; scan mode's pane shows the run, the surrogate and their
//! difference. Their drawing is in `ui/panes.rs`.
//!
//! Below [`MIN_WIDTH`] x [`MIN_HEIGHT`] only a message that says so is drawn.

use super::app::{App, CaseState, Mode, RunningWave};
use super::data::unit_suffix;
use super::theme::Theme;
use super::widgets::artery_tree::ArteryTree;
use super::widgets::sobol::SobolChart;
use super::widgets::status::StatusBar;
use super::widgets::truncate;
use super::widgets::waveform::{Curve, Waveform};
use crate::units::{m3s_to_mls, pa_to_mmhg};
use ratatui::buffer::Buffer;
use ratatui::layout::{Alignment, Constraint, Layout, Rect};
use ratatui::style::Style;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, BorderType, Borders, Clear, Paragraph, Widget, Wrap};
use ratatui::Frame;

mod panes;

pub const MIN_WIDTH: u16 = 80;
pub const MIN_HEIGHT: u16 = 24;

/// Draws the whole screen.
pub fn draw(frame: &mut Frame, app: &App) {
    render(app, frame.area(), frame.buffer_mut());
}

/// Where everything is on a screen of `area`: computed once, by [`layout`], for both drawing
/// and the mouse's hit-testing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Areas {
    pub tabs: Rect,
    /// The artery tree's pane (with its border) and the rows inside it.
    pub tree: Rect,
    pub tree_rows: Rect,
    pub waves: Rect,
    /// The Sobol' pane, or the scan pane in scan mode.
    pub lower: Rect,
    pub status: Rect,
}

/// The layout of a screen of `area`; `None` below [`MIN_WIDTH`] x [`MIN_HEIGHT`].
pub fn layout(area: Rect) -> Option<Areas> {
    if area.width < MIN_WIDTH || area.height < MIN_HEIGHT {
        return None;
    }
    let [tabs, body, status] = Layout::vertical([
        Constraint::Length(1),
        Constraint::Min(0),
        Constraint::Length(1),
    ])
    .areas(area);
    let left_w = (area.width * 2 / 5).clamp(34, 48);
    let [tree, right] =
        Layout::horizontal([Constraint::Length(left_w), Constraint::Min(0)]).areas(body);
    let wave_h = (body.height * 11 / 20).max(10);
    let [waves, lower] =
        Layout::vertical([Constraint::Length(wave_h), Constraint::Min(0)]).areas(right);
    Some(Areas {
        tabs,
        tree,
        tree_rows: Block::default().borders(Borders::ALL).inner(tree),
        waves,
        lower,
        status,
    })
}

/// Renders the whole screen into a buffer area (what [`draw`] does, usable without a
/// terminal).
pub fn render(app: &App, area: Rect, buf: &mut Buffer) {
    let Some(a) = layout(area) else {
        too_small(app, area, buf);
        return;
    };
    render_tabs(app, a.tabs, buf);
    if app.views.network {
        panes::render_network(app, a.tree, buf);
    } else {
        render_tree(app, a.tree, a.tree_rows, buf);
    }
    render_waves(app, a.waves, buf);
    match app.mode {
        Mode::Study => render_sobol(app, a.lower, buf),
        Mode::Scan => panes::render_scan(app, a.lower, buf),
    }
    StatusBar { app }.render(a.status, buf);
    if app.help {
        render_help(app, area, buf);
    }
}

/// What a click at (`x`, `y`) on a screen of `area` lands on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Hit {
    /// The tab of case `i`.
    Tab(usize),
    /// Row `i` of [`App::rows`] in the tree.
    TreeRow(usize),
    /// The tree's pane, but no row (its border, or below the last row; in the network view,
    /// away from every artery).
    Tree,
    /// Artery `v` in the network view.
    Artery(usize),
    Elsewhere,
}

/// Hit-testing with the rectangles of [`layout`] (the ones drawing uses).
pub fn hit(app: &App, area: Rect, x: u16, y: u16) -> Hit {
    let Some(a) = layout(area) else {
        return Hit::Elsewhere;
    };
    let pos = ratatui::layout::Position::new(x, y);
    if a.tabs.contains(pos) {
        return tab_rects(app, a.tabs)
            .into_iter()
            .find(|(_, r)| r.contains(pos))
            .map_or(Hit::Elsewhere, |(i, _)| Hit::Tab(i));
    }
    if app.views.network && a.tree_rows.contains(pos) {
        let ids = panes::artery_ids(app);
        let plot = super::widgets::network::plot_area(a.tree_rows);
        let v = app
            .topology
            .layout
            .as_ref()
            .and_then(|l| super::widgets::network::artery_at(l, &ids, plot, x, y));
        return v.map_or(Hit::Tree, Hit::Artery);
    }
    if a.tree_rows.contains(pos) {
        let n = app.rows().len();
        let h = a.tree_rows.height as usize;
        let offset = super::widgets::artery_tree::scroll_offset(n, app.cursor, h);
        let i = offset + (y - a.tree_rows.y) as usize;
        return if i < n { Hit::TreeRow(i) } else { Hit::Tree };
    }
    if a.tree.contains(pos) {
        return Hit::Tree;
    }
    Hit::Elsewhere
}

/// The text of each case's tab.
fn tab_labels(app: &App) -> Vec<String> {
    app.cases
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let mark = match c.state {
                CaseState::Running => "▶",
                CaseState::Finished => "✓",
                CaseState::Paused => "❚❚",
                CaseState::Watching => "◉",
                CaseState::Error(_) => "✗",
                CaseState::Waiting => "·",
            };
            format!(" {} {} {mark} ", i + 1, c.name)
        })
        .collect()
}

/// Where each case's tab is drawn in the tab row `area` (clipped to it): one space, then each
/// label followed by a space.
pub fn tab_rects(app: &App, area: Rect) -> Vec<(usize, Rect)> {
    let mut x = area.x + 1;
    let end = area.x + area.width;
    let mut out = Vec::new();
    for (i, label) in tab_labels(app).iter().enumerate() {
        let w = Span::raw(label.as_str()).width() as u16;
        if x >= end {
            break;
        }
        out.push((i, Rect::new(x, area.y, w.min(end - x), 1)));
        x = x.saturating_add(w + 1);
    }
    out
}

fn block(theme: Theme, title: Line<'static>) -> Block<'static> {
    Block::default()
        .borders(Borders::ALL)
        .border_type(BorderType::Rounded)
        .border_style(theme.border())
        .title(title)
}

fn too_small(app: &App, area: Rect, buf: &mut Buffer) {
    let msg = vec![
        Line::styled("pulsescope", app.theme.title()),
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

fn render_tabs(app: &App, area: Rect, buf: &mut Buffer) {
    let t = app.theme;
    let mut spans = vec![Span::raw(" ")];
    for (i, text) in tab_labels(app).into_iter().enumerate() {
        if i == app.case {
            spans.push(Span::styled(text, t.tab_active()));
        } else {
            spans.push(Span::styled(text, t.dim()));
        }
        spans.push(Span::raw(" "));
    }
    buf.set_line(area.x, area.y, &Line::from(spans), area.width);
    // The network the studies run on, then the program's name (the network is dropped when
    // the line is too narrow for both).
    let name = " pulsescope ";
    let x = area.x + area.width.saturating_sub(name.len() as u16);
    if !app.network.is_empty() {
        let net = format!(" {} ", app.network);
        let w = net.chars().count() as u16;
        let used: u16 = tab_labels(app)
            .iter()
            .map(|l| l.chars().count() as u16 + 1)
            .sum::<u16>()
            + 1;
        if x >= area.x + used + w {
            buf.set_string(x - w, area.y, &net, t.dim());
        }
    }
    buf.set_string(x, area.y, name, t.title());
}

fn render_tree(app: &App, area: Rect, rows: Rect, buf: &mut Buffer) {
    let q = app.quantity;
    let unit = unit_suffix(q);
    let title = Line::from(vec![
        Span::styled(" Arteries ", app.theme.title()),
        Span::styled(
            format!("· {}{unit} · {} ", q.label(), app.figure_source()),
            app.theme.dim(),
        ),
    ]);
    block(app.theme, title)
        .border_style(app.theme.border_focus())
        .render(area, buf);
    ArteryTree { app }.render(rows, buf);
}

/// Display conversion of the three waveforms: pressure mmHg, flow ml/s, area cm².
const SERIES: [(&str, &str); 3] = [("p", "mmHg"), ("Q", "ml/s"), ("A", "cm²")];

fn to_display(k: usize, v: f64) -> f64 {
    match k {
        0 => pa_to_mmhg(v),
        1 => m3s_to_mls(v),
        _ => v * 1e4,
    }
}

fn conv(k: usize, d: &[f64]) -> Vec<f64> {
    d.iter().map(|&v| to_display(k, v)).collect()
}

fn render_waves(app: &App, area: Rect, buf: &mut Buffer) {
    let t = app.theme;
    let v = app.selected_artery();
    let title = match v.and_then(|v| app.arteries.get(v)) {
        Some(a) => Line::from(vec![
            Span::styled(format!(" {} ", a.name), t.title()),
            Span::styled(
                format!(
                    "#{} · {} ",
                    a.id,
                    app.groups.get(a.group).map_or("", |s| s.as_str())
                ),
                t.dim(),
            ),
        ]),
        None => Line::styled(" Waveforms ", t.title()),
    };
    let title = match v {
        Some(v) if app.views.path => panes::path_title(app, v),
        _ => title,
    };
    let b = block(t, title);
    let inner = b.inner(area);
    b.render(area, buf);
    let Some(v) = v else { return };
    if inner.height < 4 {
        return;
    }
    if app.views.path {
        panes::render_path(app, v, inner, buf);
        return;
    }
    let c = app.visible();
    let waves = c.waves.get(v).filter(|w| w[0].n() > 0);
    let legend = waves_legend(app, waves, c.done);
    let units = SERIES
        .iter()
        .map(|(n, u)| format!("{n} {u}"))
        .collect::<Vec<_>>()
        .join(" · ");
    let lw: usize = legend.iter().map(|s| s.width()).sum();
    buf.set_line(inner.x, inner.y, &Line::from(legend), inner.width);
    if lw + units.chars().count() + 1 < inner.width as usize {
        let x = inner.x + inner.width - units.chars().count() as u16;
        buf.set_string(x, inner.y, &units, t.dim());
    }
    let plots = Rect::new(inner.x, inner.y + 1, inner.width, inner.height - 1);
    let each = plots.height / 3;
    for k in 0..3 {
        let extra = if k == 2 { plots.height - 3 * each } else { 0 };
        let r = Rect::new(
            plots.x,
            plots.y + k as u16 * each,
            plots.width,
            each + extra,
        );
        let (curves, band) = waves_curves(app, v, waves, k);
        Waveform {
            label: SERIES[k].0,
            curves,
            band,
            theme: t,
        }
        .render(r, buf);
    }
}

/// The legend of the waveform pane: which curves and band are drawn.
fn waves_legend(app: &App, waves: Option<&[RunningWave; 3]>, done: usize) -> Vec<Span<'static>> {
    let t = app.theme;
    let mut legend = vec![Span::styled(
        "━ nominal ",
        Style::default().fg(t.curve(Theme::NOMINAL)),
    )];
    match app.mode {
        Mode::Study => {
            if let Some(w) = waves {
                legend.push(Span::styled(
                    "━ mean ",
                    Style::default().fg(t.curve(Theme::MEAN)),
                ));
                let band = match t.band() {
                    Some(bg) => Span::styled("  ", Style::default().bg(bg)),
                    None => Span::styled("░░", t.band_fill()),
                };
                legend.push(band);
                legend.push(Span::raw(format!(" ±std, n={} ", w[0].n())));
            } else if done > 0 {
                legend.push(Span::styled("(no waveforms in this study)", t.dim()));
            }
        }
        Mode::Scan => {
            legend.push(Span::styled(
                "━ scan ",
                Style::default().fg(t.curve(Theme::SCAN)),
            ));
            if app.scan.previous.is_some() {
                legend.push(Span::styled(
                    "━ previous ",
                    Style::default().fg(t.curve(Theme::PREVIOUS)),
                ));
            }
        }
    }
    legend
}

/// Lower and upper edges of a ±std band.
type Band = (Vec<f64>, Vec<f64>);

/// The curves (and band) of series `k` (p, Q, A) of artery `v` in the waveform pane.
fn waves_curves(
    app: &App,
    v: usize,
    waves: Option<&[RunningWave; 3]>,
    k: usize,
) -> (Vec<Curve>, Option<Band>) {
    let mut curves = Vec::new();
    let mut band = None;
    let series = |w: &crate::study::scan::MidpointWaveforms| conv(k, w.series()[k]);
    match app.mode {
        Mode::Study => {
            if let Some(n) = app.nominal_waves(v) {
                curves.push(Curve {
                    data: series(n),
                    color: app.theme.curve(Theme::NOMINAL),
                });
            }
            if let Some(w) = waves {
                let m = w[k].mean();
                let s = w[k].std();
                let lo: Vec<f64> = m.iter().zip(&s).map(|(m, s)| m - s).collect();
                let hi: Vec<f64> = m.iter().zip(&s).map(|(m, s)| m + s).collect();
                band = Some((conv(k, &lo), conv(k, &hi)));
                curves.push(Curve {
                    data: conv(k, &m),
                    color: app.theme.curve(Theme::MEAN),
                });
            }
        }
        Mode::Scan => {
            if let Some(w) = app.scan.previous.as_ref().and_then(|r| r.waveforms.get(v)) {
                curves.push(Curve {
                    data: series(w),
                    color: app.theme.curve(Theme::PREVIOUS),
                });
            }
            if let Some(n) = app.nominal_waves(v) {
                curves.push(Curve {
                    data: series(n),
                    color: app.theme.curve(Theme::NOMINAL),
                });
            }
            if let Some(w) = app.scan.current.as_ref().and_then(|r| r.waveforms.get(v)) {
                curves.push(Curve {
                    data: series(w),
                    color: app.theme.curve(Theme::SCAN),
                });
            }
        }
    }
    (curves, band)
}

fn render_sobol(app: &App, area: Rect, buf: &mut Buffer) {
    let t = app.theme;
    let q = app.quantity;
    let c = app.visible();
    let (last, prev) = c.last_levels();
    let mut title = vec![Span::styled(format!(" Sobol' {} ", q.label()), t.title())];
    if let Some(l) = last {
        title.push(Span::styled(
            format!("· level {} ({} runs) ", l.level, l.runs),
            t.dim(),
        ));
        if let Some(p) = prev {
            title.push(Span::styled(format!("· Δ vs level {} ", p.level), t.dim()));
        }
    }
    let b = block(t, Line::from(title));
    let inner = b.inner(area);
    b.render(area, buf);
    let v = app.selected_artery();
    let stats = last.zip(v).and_then(|(l, v)| l.arteries.get(v));
    let Some(s) = stats else {
        let msg = if c.total() > 0 {
            format!(
                "The indices appear when the first level is done ({}/{} runs).",
                c.done,
                c.level_runs.first().copied().unwrap_or(0).max(1)
            )
        } else {
            "The indices appear when the first level is done.".into()
        };
        Paragraph::new(msg)
            .style(t.dim())
            .wrap(Wrap { trim: true })
            .render(inner, buf);
        return;
    };
    let header = format!(
        "{:<7}{:<w$}{:>5} {:>4} {:>5}",
        "input",
        "first order █ total ░",
        "S1",
        "ST",
        "ΔS1",
        w = (inner.width as usize).saturating_sub(7 + 17)
    );
    buf.set_stringn(
        inner.x,
        inner.y,
        truncate(&header, inner.width as usize),
        inner.width as usize,
        t.dim(),
    );
    let previous = prev
        .zip(v)
        .and_then(|(p, v)| p.arteries.get(v))
        .map(|a| &a.sobol[q]);
    // The bars take one row per input and one for the pairs; the rest (when there are at
    // least three rows left) shows the correlations and E[q | input].
    let rows = inner.height.saturating_sub(1);
    let bars = (c.inputs.len() as u16 + 1).min(rows);
    let lower = rows - bars;
    let chart = Rect::new(inner.x, inner.y + 1, inner.width, bars);
    let sobol = &s.sobol[q];
    SobolChart {
        inputs: &c.inputs,
        sobol,
        previous,
        theme: t,
    }
    .render(chart, buf);
    if lower >= 3 {
        let r = Rect::new(inner.x, inner.y + 1 + bars + 1, inner.width, lower - 1);
        if let Some(v) = v {
            panes::render_sobol_lower(app, v, r, buf);
        }
    }
}

/// The help text: key, what it does. The quantity keys' line is
/// [`crate::tui::keys::quantity_help`], from the same table the keys are handled by.
pub fn help() -> Vec<(String, String)> {
    let mut lines: Vec<(String, String)> = HELP_HEAD
        .iter()
        .map(|(k, d)| (k.to_string(), d.to_string()))
        .collect();
    lines.push(super::keys::quantity_help());
    lines.extend(HELP.iter().map(|(k, d)| (k.to_string(), d.to_string())));
    lines
}

/// The help lines before the quantity keys.
const HELP_HEAD: &[(&str, &str)] = &[
    ("Tab 1 2 3", "inflow / proximal / proximal-distal case"),
    ("↑↓ j k", "move in the artery tree (PgUp PgDn Home End)"),
    ("⏎ h l ←→", "fold / unfold the group"),
];

/// The help lines after the quantity keys.
const HELP: &[(&str, &str)] = &[
    ("space", "pause or resume the visible study"),
    ("D", "detach: run on in the background and follow it"),
    ("v", "waveforms / the quantity along the path from the root"),
    (
        "n",
        "artery tree / network map (click an artery to select it)",
    ),
    ("c", "network colour: mean, std, S1 of each input"),
    ("s", "scan mode: re-run the model with nudged parameters"),
    ("  ←→ h l", "  pick T, Qmean, Qmax or the stiffness factor"),
    (
        "  + -",
        "  nudge it: the surrogate answers at once, then the run",
    ),
    ("  g", "  stiffness of the aorta / of the selected artery"),
    ("  0", "  back to the nominal parameters"),
    ("?", "this help (any key closes it)"),
    ("q Ctrl-C", "quit (studies keep what they have)"),
];

fn render_help(app: &App, area: Rect, buf: &mut Buffer) {
    let t = app.theme;
    let help = help();
    let phys = physiology_lines(app);
    let w = if phys.is_empty() { 66 } else { 72 }.min(area.width - 4);
    let h = (help.len() as u16 + 4 + phys.len() as u16).min(area.height - 2);
    let r = Rect::new(
        area.x + (area.width - w) / 2,
        area.y + (area.height - h) / 2,
        w,
        h,
    );
    Clear.render(r, buf);
    let b = block(t, Line::styled(" Keys ", t.title())).border_style(t.border_focus());
    let inner = b.inner(r);
    b.render(r, buf);
    let mut lines: Vec<Line> = help
        .into_iter()
        .map(|(k, d)| {
            Line::from(vec![
                Span::styled(format!("{k:<11}"), t.key()),
                Span::raw(d),
            ])
        })
        .collect();
    lines.push(Line::styled(
        "Hidden cases pause; their runs stay in studies/<case>.",
        t.dim(),
    ));
    lines.extend(phys);
    Paragraph::new(lines).render(inner, buf);
}

/// The nominal run's operating summary (`analysis::physiology`) beside the adult ranges:
/// a title line and one line per row; nothing before the nominal run has finished.
fn physiology_lines(app: &App) -> Vec<Line<'static>> {
    let t = app.theme;
    let Some(ph) = app.nominal.as_ref().and_then(|n| n.physiology.as_ref()) else {
        return Vec::new();
    };
    let mut out = vec![Line::styled(
        format!("Nominal run, root {} {}:", ph.root_id, ph.root_name),
        t.title(),
    )];
    for r in ph.rows() {
        let value = r
            .value
            .map_or_else(|| "n/a".to_string(), |v| format!("{v:.*}", r.digits));
        let adult = r.adult.map_or_else(String::new, |[lo, hi]| {
            format!("  adult {lo}-{hi}: {}", r.verdict.unwrap_or("n/a"))
        });
        out.push(Line::from(vec![
            Span::raw(format!("{:<31}", crate::text::ellipsize(&r.label, 30))),
            Span::styled(format!("{value:>7} {}", r.unit), t.key()),
            Span::styled(adult, t.dim()),
        ]));
    }
    out
}
