//! The scan pane (scan mode): the parameters (T, Qmean, Qmax, the stiffness factor, then the
//! visible case's other inputs; a window around the selected one when they do not all fit),
//! then per quantity the run, the surrogate, their difference and the nominal value; then
//! where the surrogate stands.

use crate::study::scan::{Knob, ScanParam, StiffnessTarget};
use crate::tui::app::App;
use crate::tui::data::{unit_suffix, Qoi};
use crate::tui::keys;
use crate::tui::scan_mode::ScanSource;
use crate::tui::theme::Theme;
use crate::tui::widgets::pane;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Widget, Wrap};

/// The scan pane: the parameters, then per quantity the run, the surrogate, their
/// difference and the nominal value; then where the surrogate stands.
pub(super) fn render_scan(app: &App, area: Rect, buf: &mut Buffer) {
    let t = app.theme();
    let s = &app.scan();
    let b = pane(t, Line::styled(" Scan · deterministic model ", t.title()));
    let inner = b.inner(area);
    b.render(area, buf);
    // The parameters leave room for two quantities and the surrogate's line.
    let mut lines = param_lines(app, (inner.height as usize).saturating_sub(3).max(3));
    if let Some(e) = &s.error {
        lines.push(Line::styled(format!("✗ {e}"), t.bad()));
    }
    let level = s.surrogate.as_ref().map_or(0, |a| a.level());
    if let Some(v) = app.selected_artery() {
        // One row per quantity while they fit above the surrogate's line; when they do not,
        // the selected quantity keeps its row and the others fill what is left, in order.
        let budget = (inner.height as usize).saturating_sub(lines.len() + 1);
        let all: Vec<Qoi> = keys::shown().collect();
        let mut others = budget.saturating_sub(1);
        for q in all.iter().copied() {
            let keep = if all.len() <= budget || q == app.quantity() {
                true
            } else if others > 0 {
                others -= 1;
                true
            } else {
                false
            };
            if keep {
                lines.push(quantity_line(app, v, q, inner.width));
            }
        }
    }
    lines.push(surrogate_line(app, level));
    Paragraph::new(lines)
        .wrap(Wrap { trim: false })
        .render(inner, buf);
}

/// The scan pane's row of quantity `q` at artery `v`: the run, the surrogate, their
/// difference and the nominal value (the last two dropped when the pane is narrower).
fn quantity_line(app: &App, v: usize, q: Qoi, width: u16) -> Line<'static> {
    let t = app.theme();
    let s = &app.scan();
    let run = s.current.as_ref().filter(|r| s.is_current(r));
    // Labels padded to the longest one, and a space.
    let label_width = 1 + keys::shown().map(|q| q.label().len()).max().unwrap_or(0);
    let f = |x: Option<f64>| x.map_or("–".to_string(), |x| q.format(x));
    let r = run.and_then(|r| r.value(v, q));
    let g = app.surrogate_now().and_then(|p| p.get(v)).map(|p| p[q]);
    let nom = app.nominal().as_ref().and_then(|r| r.value(v, q));
    let style = if q == app.quantity() {
        t.title()
    } else {
        t.text()
    };
    let run_text = match r {
        Some(_) => f(r),
        None if s.running => "…".into(),
        None => "–".into(),
    };
    let diff = match (r, g) {
        (Some(r), Some(g)) => signed(q, r - g),
        _ => "     –".into(),
    };
    let mut spans = vec![
        Span::styled(format!("  {:<w$}", q.label(), w = label_width), style),
        Span::styled(
            format!("run {run_text:>6}{:<6}", unit_suffix(q)),
            t.value(0.6),
        ),
        Span::styled(
            format!("surrogate {:>6}", f(g)),
            ratatui::style::Style::default().fg(t.curve(Theme::SCAN)),
        ),
        Span::styled(format!("  Δ {diff}"), t.dim()),
        Span::styled(format!("  nominal {:>6}", f(nom)), t.dim()),
    ];
    // A row never wraps (the rows below would be pushed out): narrow panes drop the nominal
    // value (it is in the tree's scan-off view), then the difference.
    while spans.len() > 3 && Line::from(spans.clone()).width() > width as usize {
        spans.pop();
    }
    Line::from(spans)
}

/// A difference in display units, signed, one decimal finer than the quantity's values.
fn signed(q: Qoi, si: f64) -> String {
    format!("{:>+6.*}", q.decimals() + 1, q.to_display(si))
}

/// Where the surrogate stands, in one line.
fn surrogate_line(app: &App, level: usize) -> Line<'static> {
    let t = app.theme();
    let c = app.visible();
    match (&app.scan().surrogate, app.surrogate_now()) {
        (Some(a), Some(_)) => {
            let s = &a.fit.0;
            let now = if app.scan_source() == ScanSource::Surrogate(level) {
                "shown until the run is in"
            } else {
                "Δ = run − surrogate"
            };
            Line::styled(
                format!(
                    "surrogate L{level} of {} ({} runs, order {}): {now}",
                    c.name, s.points, s.order
                ),
                t.dim(),
            )
        }
        (Some(a), None) => match &a.values {
            Err(e) => Line::styled(format!("surrogate not shown: {e}"), t.warn()),
            Ok(_) => Line::styled("surrogate: updating", t.dim()),
        },
        (None, _) if c.levels.is_empty() => Line::styled(
            format!(
                "surrogate: after the first complete level of {} ({}/{} runs)",
                c.name,
                c.done.min(c.level_runs.first().copied().unwrap_or(0)),
                c.level_runs.first().copied().unwrap_or(0)
            ),
            t.dim(),
        ),
        (None, _) => Line::styled(format!("surrogate: none for {}", c.name), t.dim()),
    }
}

/// One parameter's label, value and nominal value as shown.
fn knob_text(app: &App, k: Knob) -> (String, String, String) {
    let s = app.scan();
    let val = s.point().get(k);
    match k {
        Knob::Param(p) => {
            let nominal = s.nominal_params.get(p);
            let text = match p {
                ScanParam::Period => format!("{val} s"),
                ScanParam::QMean | ScanParam::QMax => format!("{val} ml/s"),
                ScanParam::Stiffness => {
                    let target = match s.params.target {
                        StiffnessTarget::Aorta => "aorta".to_string(),
                        StiffnessTarget::Artery(v) => {
                            app.arteries().get(v).map_or("?".into(), |a| a.name.clone())
                        }
                    };
                    format!("×{val} {target}")
                }
            };
            (p.label().to_string(), text, nominal.to_string())
        }
        Knob::Input(i) => {
            let Some(kn) = s.knobs.as_ref().and_then(|c| c.knobs.get(i)) else {
                return (String::new(), String::new(), String::new());
            };
            let text = if kn.unit == "1" {
                format!("×{val}")
            } else {
                format!("{val} {}", kn.unit)
            };
            (kn.name.clone(), text, kn.nominal.to_string())
        }
    }
}

/// The scan parameters, the selected one marked: all of them, or a window of `rows` around
/// the selected one whose first and last rows say how many are above and below (←→ reach
/// them).
fn param_lines(app: &App, rows: usize) -> Vec<Line<'static>> {
    let t = app.theme();
    let s = &app.scan();
    let all = s.all_knobs();
    let texts: Vec<(String, String, String)> = all.iter().map(|&k| knob_text(app, k)).collect();
    let label_w = 1 + texts
        .iter()
        .map(|(l, _, _)| l.chars().count())
        .max()
        .unwrap_or(0);
    let label_w = label_w.clamp(6, 12);
    let sel = all.iter().position(|k| *k == s.selected).unwrap_or(0);
    let n = all.len();
    let (start, end) = if n <= rows {
        (0, n)
    } else {
        // The selected row, and one row of `more` on each side that has hidden rows.
        let inner = rows.saturating_sub(2).max(1);
        let start = sel.saturating_sub(inner / 2).min(n - inner);
        (start, start + inner)
    };
    let mut out = Vec::new();
    if start > 0 {
        out.push(Line::styled(format!("  ↑ {start} more (←)"), t.dim()));
    }
    for (i, (label, text, nom)) in texts.iter().enumerate().take(end).skip(start) {
        let sel = i == sel;
        let style = if sel { t.selected() } else { t.text() };
        out.push(Line::from(vec![
            Span::styled(if sel { "▸ " } else { "  " }, style),
            Span::styled(
                format!(
                    "{:<label_w$}{:<20}",
                    crate::text::ellipsize(label, label_w - 1),
                    text
                ),
                style,
            ),
            Span::styled(format!(" nominal {nom}"), t.dim()),
        ]));
    }
    if end < n {
        out.push(Line::styled(format!("  ↓ {} more (→)", n - end), t.dim()));
    }
    out
}
