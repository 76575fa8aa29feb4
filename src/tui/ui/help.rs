//! The help box (`?`): one line per key binding, written from the key table
//! ([`crate::tui::keys::help`]) and the case list, and the nominal run's physiology.

use crate::tui::app::App;
use crate::tui::keys;
use crate::tui::widgets::pane;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Clear, Paragraph, Widget};

pub(super) fn render_help(app: &App, area: Rect, buf: &mut Buffer) {
    let t = app.theme();
    let help = keys::help(&app.case_names());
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
    let b = pane(t, Line::styled(" Keys ", t.title())).border_style(t.border_focus());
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
