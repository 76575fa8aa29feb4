//! The Sobol' pane (study mode): the first-order and total indices of the selected quantity
//! at the selected artery with their change since the previous level, the largest
//! interactions, and below them the correlations and E[q | input].

use crate::tui::app::App;
use crate::tui::case::CaseState;
use crate::tui::data::{unit_suffix, Qoi};
use crate::tui::widgets::sobol::SobolChart;
use crate::tui::widgets::sobol_lower::{Conditional, SobolLower};
use crate::tui::widgets::{pane, truncate};
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Widget, Wrap};

pub(super) fn render_sobol(app: &App, area: Rect, buf: &mut Buffer) {
    let t = app.theme();
    let q = app.quantity();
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
    let b = pane(t, Line::from(title));
    let inner = b.inner(area);
    b.render(area, buf);
    // A study that stopped with an error: the whole message, wrapped (the status bar only
    // says that there is one).
    if let CaseState::Error(e) = &c.state {
        Paragraph::new(vec![
            Line::styled(format!("✗ {} stopped:", c.name), t.bad()),
            Line::raw(e.clone()),
        ])
        .wrap(Wrap { trim: false })
        .render(inner, buf);
        return;
    }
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
    let name_w = crate::tui::widgets::sobol::name_width(&c.inputs, inner.width as usize);
    let bar_w = (inner.width as usize).saturating_sub(name_w + 17);
    // The legend of the bars, shorter where a long name column leaves them less room.
    let legend = if bar_w >= 20 {
        "first order █ total ░"
    } else {
        "S1 █ ST ░"
    };
    let header = format!(
        "{:<name_w$}{legend:<bar_w$}{:>5} {:>4} {:>5}",
        "input", "S1", "ST", "ΔS1",
    );
    buf.set_stringn(
        inner.x,
        inner.y,
        truncate(&header, inner.width as usize),
        inner.width as usize,
        t.dim(),
    );
    // A previous level without a spread (level 1: one run) has no indices to compare with.
    let previous = prev
        .zip(v)
        .and_then(|(p, v)| p.arteries.get(v))
        .filter(|a| a.std[q].is_finite() && a.std[q] > 0.0)
        .map(|a| &a.sobol[q]);
    let marks = c
        .convergence
        .as_ref()
        .filter(|m| last.is_some_and(|l| l.level == m.level))
        .zip(v)
        .and_then(|(m, v)| m.marks(v, q));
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
        converged: marks.map(|m| (m.first.as_slice(), m.total.as_slice())),
        theme: t,
    }
    .render(chart, buf);
    if lower >= 3 {
        let r = Rect::new(inner.x, inner.y + 1 + bars + 1, inner.width, lower - 1);
        if let Some(v) = v {
            render_sobol_lower(app, v, r, buf);
        }
    }
}

/// The lower half of the Sobol' pane for artery `v`, if the level has correlations.
fn render_sobol_lower(app: &App, v: usize, area: Rect, buf: &mut Buffer) {
    let q = app.quantity();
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
        theme: app.theme(),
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
