//! The panes of the extra views, drawn from `&App`: the network map (left pane), the path
//! view (waveform pane), the lower half of the Sobol' pane and the scan pane with the
//! surrogate's answer.

use super::block;
use crate::study::scan::{ScanParam, StiffnessTarget};
use crate::tui::app::{App, Mode, ScanSource};
use crate::tui::data::{unit_suffix, Qoi};
use crate::tui::keys;
use crate::tui::theme::Theme;
use crate::tui::widgets::network::NetworkMap;
use crate::tui::widgets::path::{PathChart, Series};
use crate::tui::widgets::sobol_lower::{Conditional, SobolLower};
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Widget, Wrap};

/// The user ids of the arteries, in network order.
pub fn artery_ids(app: &App) -> Vec<u32> {
    app.arteries.iter().map(|a| a.id).collect()
}

/// The left pane as a network map.
pub fn render_network(app: &App, area: Rect, buf: &mut Buffer) {
    let t = app.theme;
    let q = app.quantity;
    let sel = app.selected_artery();
    let mut title = vec![Span::styled(" Network ", t.title())];
    title.push(Span::styled(
        format!("· {} {} ", q.label(), app.color_label()),
        t.dim(),
    ));
    if let Some(a) = sel.and_then(|v| app.arteries.get(v)) {
        title.push(Span::styled(format!("· {} ", a.name), t.dim()));
    }
    let b = block(t, Line::from(title)).border_style(t.border_focus());
    let inner = b.inner(area);
    b.render(area, buf);
    let Some(layout) = &app.topology.layout else {
        Paragraph::new("This network has no schematic layout.")
            .style(t.dim())
            .wrap(Wrap { trim: true })
            .render(inner, buf);
        return;
    };
    let (values, range) = app.network_values();
    let ids = artery_ids(app);
    let sobol = matches!(app.views.color, crate::tui::app::NetColor::Sobol(_));
    let unit = if sobol { String::new() } else { unit_suffix(q) };
    let format = move |x: f64| {
        if sobol {
            format!("{x:.1}")
        } else {
            q.format(x)
        }
    };
    NetworkMap {
        layout,
        ids: &ids,
        values: &values,
        range,
        selected: sel,
        legend: format!("{} {}{unit}", q.label(), app.color_label()),
        format: &format,
        theme: t,
    }
    .render(inner, buf);
}

/// The waveform pane as the path view of artery `v`.
pub fn render_path(app: &App, v: usize, inner: Rect, buf: &mut Buffer) {
    let t = app.theme;
    let q = app.quantity;
    let pts = app.path_points(v);
    let x = |p: &crate::tui::views::PathPoint| 100.0 * p.distance_m;
    let d = |y: f64| q.to_display(y);
    let mut series = Vec::new();
    let nominal: Vec<(f64, f64)> = pts
        .iter()
        .filter_map(|p| p.nominal.map(|y| (x(p), d(y))))
        .collect();
    let with_std: Vec<_> = pts
        .iter()
        .filter_map(|p| Some((x(p), p.mean?, p.std?)))
        .collect();
    if !with_std.is_empty() {
        for (name, sign) in [("mean-std", -1.0), ("mean+std", 1.0)] {
            series.push(Series {
                name,
                points: with_std
                    .iter()
                    .map(|&(x, m, s)| (x, d(m + sign * s)))
                    .collect(),
                color: t.band_edge(),
            });
        }
    }
    series.push(Series {
        name: "nominal",
        points: nominal,
        color: t.curve(Theme::NOMINAL),
    });
    let (name, tone) = match app.mode {
        Mode::Study => ("mean", Theme::MEAN),
        Mode::Scan => ("scan", Theme::SCAN),
    };
    series.push(Series {
        name,
        points: pts
            .iter()
            .filter_map(|p| p.mean.map(|y| (x(p), d(y))))
            .collect(),
        color: t.curve(tone),
    });
    let unit = unit_suffix(q);
    PathChart {
        series,
        y_title: format!("{}{unit}", q.label()),
        theme: t,
    }
    .render(inner, buf);
}

/// The path view's title: the path's ends and its length in arteries.
pub fn path_title(app: &App, v: usize) -> Line<'static> {
    let t = app.theme;
    let path = app.topology.path_to(v);
    let name = |i: usize| app.arteries.get(i).map_or("?".into(), |a| a.name.clone());
    let first = path.first().map_or_else(String::new, |&i| name(i));
    Line::from(vec![
        Span::styled(
            format!(" {} along the path ", app.quantity.label()),
            t.title(),
        ),
        Span::styled(
            format!("· {first} → {} · {} arteries ", name(v), path.len()),
            t.dim(),
        ),
    ])
}

/// The lower half of the Sobol' pane for artery `v`, if the level has correlations.
pub fn render_sobol_lower(app: &App, v: usize, area: Rect, buf: &mut Buffer) {
    let q = app.quantity;
    let c = app.visible();
    let Some(stats) = c.levels.last().and_then(|l| l.arteries.get(v)) else {
        return;
    };
    let corr = stats.corr[q].as_slice();
    let conditional = stats.sobol[q]
        .first
        .iter()
        .enumerate()
        .filter(|(_, x)| x.is_finite())
        .max_by(|a, b| a.1.total_cmp(b.1))
        .and_then(|(i, _)| conditional(app, v, q, i));
    SobolLower {
        inputs: &c.inputs,
        corr,
        conditional,
        theme: app.theme,
    }
    .render(area, buf);
}

/// `E[q | input i]` at artery `v` from the visible study's surrogate (41 points over the
/// input's range; a few microseconds).
fn conditional(app: &App, v: usize, q: Qoi, i: usize) -> Option<Conditional> {
    let s = &app.visible().surrogate.as_ref()?.0;
    let input = s.inputs.get(i)?;
    const N: usize = 41;
    let ts: Vec<f64> = (0..N)
        .map(|k| -1.0 + 2.0 * k as f64 / (N - 1) as f64)
        .collect();
    let y = s.conditional_mean(q, v, i, &ts)?;
    let unit = unit_suffix(q);
    Some(Conditional {
        title: format!(
            "E[{} | {}]{unit} · surrogate L{}",
            q.label(),
            input.name,
            s.level
        ),
        x: ts
            .iter()
            .map(|&t| input.distribution.to_physical(t))
            .collect(),
        y: y.into_iter().map(|y| q.to_display(y)).collect(),
        x_unit: input.unit.clone(),
    })
}

/// The scan pane: the parameters, then per quantity the run, the surrogate, their
/// difference and the nominal value; then where the surrogate stands.
pub fn render_scan(app: &App, area: Rect, buf: &mut Buffer) {
    let t = app.theme;
    let s = &app.scan;
    let b = block(t, Line::styled(" Scan · deterministic model ", t.title()));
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
            let keep = if all.len() <= budget || q == app.quantity {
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
    let t = app.theme;
    let s = &app.scan;
    let run = s.current.as_ref().filter(|r| r.params == s.params);
    // Labels padded to the longest one, and a space.
    let label_width = 1 + keys::shown().map(|q| q.label().len()).max().unwrap_or(0);
    let f = |x: Option<f64>| x.map_or("–".to_string(), |x| q.format(x));
    let r = run.and_then(|r| r.value(v, q));
    let g = app.surrogate_now().and_then(|p| p.get(v)).map(|p| p[q]);
    let nom = app.nominal.as_ref().and_then(|r| r.value(v, q));
    let style = if q == app.quantity {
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
    let t = app.theme;
    let c = app.visible();
    match (&app.scan.surrogate, app.surrogate_now()) {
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
    let t = app.theme;
    let s = &app.scan;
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
                            app.arteries.get(v).map_or("?".into(), |a| a.name.clone())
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
