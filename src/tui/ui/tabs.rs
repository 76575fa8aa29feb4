//! The tab line: one tab per case (its number, name and state mark), the network's name and
//! the program's name at the right.

use crate::tui::app::App;
use crate::tui::layout::TAB_GAP;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};

/// The text of each case's tab.
fn tab_labels(app: &App) -> Vec<String> {
    app.cases()
        .iter()
        .enumerate()
        .map(|(i, c)| c.tab_label(i))
        .collect()
}

pub(super) fn render_tabs(app: &App, area: Rect, buf: &mut Buffer) {
    let t = app.theme();
    let gap = " ".repeat(TAB_GAP as usize);
    let mut spans = vec![Span::raw(gap.clone())];
    for (i, text) in tab_labels(app).into_iter().enumerate() {
        if i == app.case() {
            spans.push(Span::styled(text, t.tab_active()));
        } else {
            spans.push(Span::styled(text, t.dim()));
        }
        spans.push(Span::raw(gap.clone()));
    }
    buf.set_line(area.x, area.y, &Line::from(spans), area.width);
    // The network the studies run on, then the program's name (the network is dropped when
    // the line is too narrow for both).
    let name = " pulsescope ";
    let x = area.x + area.width.saturating_sub(name.len() as u16);
    if !app.network().is_empty() {
        let net = format!(" {} ", app.network());
        let w = net.chars().count() as u16;
        let used: u16 = tab_labels(app)
            .iter()
            .map(|l| l.chars().count() as u16 + TAB_GAP)
            .sum::<u16>()
            + TAB_GAP;
        if x >= area.x + used + w {
            buf.set_string(x - w, area.y, &net, t.dim());
        }
    }
    buf.set_string(x, area.y, name, t.title());
}
