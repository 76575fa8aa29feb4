//! The help box (`?`): one line per key binding, written from the key table
//! ([`crate::tui::keys::help`]) and the case list, and the nominal run's physiology.

use crate::tui::app::App;
use crate::tui::convergence;
use crate::tui::keys;
use crate::tui::widgets::pane;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Clear, Paragraph, Widget};

/// Width of the key column.
const KEY_W: usize = 11;

/// `text` in lines of at most `width` characters, broken between words (a word longer than
/// the width has a line of its own, cut by the box); leading blanks are dropped (the key
/// column does the indenting).
fn wrap(text: &str, width: usize) -> Vec<String> {
    let words: Vec<&str> = text.trim_start_matches(' ').split(' ').collect();
    crate::text::wrap_parts(&words, " ", width.max(1))
}

/// The help box: as wide as its longest line, at most the screen less two columns a side;
/// a description that does not fit wraps under itself.
pub(super) fn render_help(app: &App, area: Rect, buf: &mut Buffer) {
    let t = app.theme();
    let help = keys::help(&app.case_names());
    let mut notes = vec![
        "Hidden cases pause; their runs stay in studies/<case>.".to_string(),
        convergence::help_line(),
    ];
    notes.extend(selected_convergence(app));
    let inputs = input_rows(app);
    let phys = physiology_lines(app);
    let natural = help
        .iter()
        .chain(&inputs)
        .map(|(_, d)| KEY_W + d.chars().count())
        .chain(notes.iter().map(|n| n.chars().count()))
        .chain(phys.iter().map(Line::width))
        .max()
        .unwrap_or(0) as u16
        + 2;
    let w = natural.min(area.width.saturating_sub(4));
    let text_w = (w as usize).saturating_sub(2);
    let mut lines: Vec<Line> = Vec::new();
    push_rows(&mut lines, &help, text_w, app);
    for n in &notes {
        lines.extend(
            wrap(n, text_w)
                .into_iter()
                .map(|l| Line::styled(l, t.dim())),
        );
    }
    if !inputs.is_empty() {
        let c = app.visible();
        lines.push(Line::styled(
            format!("Inputs of {} ({}):", c.name, inputs.len()),
            t.title(),
        ));
        push_rows(&mut lines, &inputs, text_w, app);
    }
    lines.extend(phys);
    let h = (lines.len() as u16 + 2).min(area.height.saturating_sub(2));
    let r = Rect::new(
        area.x + (area.width - w) / 2,
        area.y + (area.height - h) / 2,
        w,
        h,
    );
    Clear.render(r, buf);
    // A box too short for its lines scrolls (↑↓ while it is open).
    let shown = h.saturating_sub(2) as usize;
    let offset = app.help_scroll().min(lines.len().saturating_sub(shown));
    let title = if lines.len() > shown {
        format!(
            " Keys · ↑↓ scroll, lines {}-{} of {} ",
            offset + 1,
            offset + shown,
            lines.len()
        )
    } else {
        " Keys ".to_string()
    };
    let b = pane(t, Line::styled(title, t.title())).border_style(t.border_focus());
    let inner = b.inner(r);
    b.render(r, buf);
    Paragraph::new(lines)
        .scroll((offset as u16, 0))
        .render(inner, buf);
}

/// Rows of a key (or name) column and a description wrapped under itself.
fn push_rows(lines: &mut Vec<Line<'static>>, rows: &[(String, String)], text_w: usize, app: &App) {
    let t = app.theme();
    for (k, d) in rows {
        for (i, part) in wrap(d, text_w.saturating_sub(KEY_W))
            .into_iter()
            .enumerate()
        {
            let key = if i == 0 { k.as_str() } else { "" };
            lines.push(Line::from(vec![
                Span::styled(format!("{key:<KEY_W$}"), t.key()),
                Span::raw(part),
            ]));
        }
    }
}

/// The visible case's inputs: name, then the distribution with its parameters and range in
/// the input's unit, and what it sets.
fn input_rows(app: &App) -> Vec<(String, String)> {
    app.visible()
        .input_info
        .iter()
        .map(|i| {
            (
                crate::text::ellipsize(&i.name, KEY_W - 1),
                format!("{} · {}", i.describe(), i.parameter),
            )
        })
        .collect()
}

/// The nominal run's operating summary (`analysis::physiology`) beside the adult ranges:
/// a title line and one line per row; nothing before the nominal run has finished.
/// Why the selected artery's indices of the shown quantity are marked, or that they are not
/// (nothing before two levels are complete).
fn selected_convergence(app: &App) -> Option<String> {
    let c = app.visible();
    let conv = c.convergence.as_ref()?;
    let v = app.selected_artery()?;
    let q = app.quantity();
    let m = conv.marks(v, q)?;
    let name = app
        .arteries()
        .get(v)
        .map_or_else(String::new, |a| format!("{} {}", a.id, a.name));
    let step = format!("level {} -> {}", conv.from_level, conv.level);
    Some(if m.why.is_empty() {
        format!("{name}, {}: converged ({step})", q.label())
    } else {
        format!("{name}, {}: not converged ({step}): {}", q.label(), m.why)
    })
}

fn physiology_lines(app: &App) -> Vec<Line<'static>> {
    let t = app.theme();
    let Some(ph) = app.nominal().as_ref().and_then(|n| n.physiology.as_ref()) else {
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
