//! The scan pane (scan mode): the four parameters, then per quantity the run, the
//! surrogate, their difference and the nominal value; then where the surrogate stands.

use crate::study::scan::{ScanParam, StiffnessTarget};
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
    let mut lines = param_lines(app);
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
    let run = s.current.as_ref().filter(|r| r.params == s.params);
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

/// The four scan parameters, the selected one marked.
fn param_lines(app: &App) -> Vec<Line<'static>> {
    let t = app.theme();
    let s = &app.scan();
    ScanParam::ALL
        .iter()
        .map(|&p| {
            let val = s.params.get(p);
            let nominal = s.nominal_params.get(p);
            let text = match p {
                ScanParam::Period => format!("{val:.2} s"),
                ScanParam::QMean | ScanParam::QMax => format!("{val:.0} ml/s"),
                ScanParam::Stiffness => {
                    let target = match s.params.target {
                        StiffnessTarget::Aorta => "aorta".to_string(),
                        StiffnessTarget::Artery(v) => {
                            app.arteries().get(v).map_or("?".into(), |a| a.name.clone())
                        }
                    };
                    format!("×{val:.2} {target}")
                }
            };
            let nom = match p {
                ScanParam::Period | ScanParam::Stiffness => format!("{nominal:.2}"),
                ScanParam::QMean | ScanParam::QMax => format!("{nominal:.0}"),
            };
            let sel = p == s.selected;
            let style = if sel { t.selected() } else { t.text() };
            Line::from(vec![
                Span::styled(if sel { "▸ " } else { "  " }, style),
                Span::styled(format!("{:<6}{:<20}", p.label(), text), style),
                Span::styled(format!(" nominal {nom}"), t.dim()),
            ])
        })
        .collect()
}
