//! The status bar: a summary on the left (the visible case, its level, runs done of planned,
//! failures, rate and ETA; written by the status region, `ui/status.rs`); the keys that
//! matter now on the right, as many as fit.

use crate::tui::theme::Theme;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Style;
use ratatui::text::{Line, Span};
use ratatui::widgets::Widget;
use std::time::Duration;

/// The status bar: `left` at the left, then as many `keys` (key, what) as fit from the right
/// (the first key at the right end).
pub struct StatusBar<'a> {
    pub left: Line<'a>,
    pub keys: &'a [(&'a str, &'a str)],
    pub theme: Theme,
}

/// `m:ss`, or `h:mm:ss` from an hour on.
pub fn format_duration(d: Duration) -> String {
    let s = d.as_secs();
    if s >= 3600 {
        format!("{}:{:02}:{:02}", s / 3600, (s / 60) % 60, s % 60)
    } else {
        format!("{}:{:02}", s / 60, s % 60)
    }
}

impl Widget for StatusBar<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let t = self.theme;
        buf.set_style(area, t.status());
        let left = self.left;
        let lw = left.width() as u16;
        buf.set_line(area.x, area.y, &left, area.width);
        // Keys from the right, in priority order, while they fit.
        let mut spans: Vec<Span> = Vec::new();
        let mut used = 0u16;
        // At least two blank cells between the summary and the keys.
        let room = area.width.saturating_sub(lw + 2);
        for &(key, what) in self.keys {
            let w = (key.chars().count() + what.chars().count() + 2) as u16;
            if used + w > room {
                break;
            }
            used += w;
            spans.push(Span::styled(key, t.key()));
            spans.push(Span::styled(format!(" {what} "), Style::default()));
        }
        if !spans.is_empty() {
            // Priority order is right to left on screen: quit ends the line.
            let mut pairs: Vec<[Span; 2]> = Vec::new();
            let mut it = spans.into_iter();
            while let (Some(a), Some(b)) = (it.next(), it.next()) {
                pairs.push([a, b]);
            }
            pairs.reverse();
            let line = Line::from(pairs.into_iter().flatten().collect::<Vec<_>>());
            let x = area.x + area.width - used;
            buf.set_line(x, area.y, &line, used);
        }
    }
}
