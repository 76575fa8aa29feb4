//! The status bar: the visible case, its level, runs done of planned, failures, rate and ETA
//! on the left; the keys that matter now on the right, as many as fit.

use crate::tui::app::{App, CaseState, Mode};
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Style;
use ratatui::text::{Line, Span};
use ratatui::widgets::Widget;
use std::time::Duration;

pub struct StatusBar<'a> {
    pub app: &'a App,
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

/// The left part as styled spans.
pub fn summary(app: &App) -> Vec<Span<'static>> {
    let t = app.theme;
    let c = app.visible();
    let mut out = vec![Span::styled(format!(" {} ", c.name), t.title())];
    let sep = || Span::styled(" · ", t.dim());
    if app.mode == Mode::Scan {
        out.push(sep());
        out.push(Span::styled("scan", t.key()));
        out.push(sep());
        let s = &app.scan;
        let state = if s.running {
            Span::styled("running…", t.warn())
        } else if s.error.is_some() {
            Span::styled("failed", t.bad())
        } else if let Some(r) = &s.current {
            Span::styled(
                format!(
                    "{:.2} s, {} cycles{}",
                    r.elapsed.as_secs_f64(),
                    r.cycles,
                    if r.converged { "" } else { " (not periodic)" }
                ),
                t.good(),
            )
        } else {
            Span::styled("idle", t.dim())
        };
        out.push(state);
        return out;
    }
    let levels = c.level_runs.len();
    if levels > 0 {
        out.push(Span::raw(format!("L{}/{}", c.current_level(), levels)));
        out.push(sep());
    }
    out.push(Span::raw(format!("{}/{} runs", c.done, c.total())));
    if !c.failures.is_empty() {
        out.push(sep());
        out.push(Span::styled(
            format!("✗ {} failed", c.failures.len()),
            t.bad(),
        ));
    }
    if let Some(r) = c.rate.rate() {
        out.push(sep());
        out.push(Span::raw(format!("{r:.1}/s")));
    }
    if matches!(c.state, CaseState::Running | CaseState::Watching) {
        if let Some(e) = c.eta() {
            out.push(sep());
            out.push(Span::raw(format!("ETA {}", format_duration(e))));
        }
    }
    out.push(sep());
    out.push(match &c.state {
        CaseState::Waiting => Span::styled("starting", t.dim()),
        CaseState::Running => Span::styled("▶ running", t.good()),
        CaseState::Paused if c.user_paused => Span::styled("❚❚ paused", t.warn()),
        CaseState::Paused => Span::styled("❚❚ hidden", t.dim()),
        CaseState::Finished => Span::styled("✓ done", t.good()),
        CaseState::Watching => Span::styled("◉ watching", t.good()),
        CaseState::Error(e) => Span::styled(format!("error: {e}"), t.bad()),
    });
    if let Some(n) = &c.notice {
        out.push(sep());
        out.push(Span::styled(n.clone(), t.warn()));
    }
    out
}

/// The key hints, most useful first.
pub fn keys(app: &App) -> Vec<(&'static str, &'static str)> {
    let mut k = vec![("q", "quit"), ("?", "help")];
    if app.mode == Mode::Scan {
        k.extend([
            ("+/-", "nudge"),
            ("←→", "param"),
            ("s", "back"),
            ("g", "target"),
            ("0", "reset"),
            ("v", "path"),
            ("n", "network"),
        ]);
    } else {
        k.extend([
            ("Tab", "case"),
            ("p/a/r", "qty"),
            ("s", "scan"),
            ("␣", "pause"),
            ("v", "path"),
            ("n", "network"),
            ("⏎", "fold"),
        ]);
    }
    if app.views.network {
        k.push(("c", "colour"));
    }
    k
}

impl Widget for StatusBar<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let t = self.app.theme;
        buf.set_style(area, t.status());
        let left = Line::from(summary(self.app));
        let lw = left.width() as u16;
        buf.set_line(area.x, area.y, &left, area.width);
        // Keys from the right, in priority order, while they fit.
        let mut spans: Vec<Span> = Vec::new();
        let mut used = 0u16;
        let room = area.width.saturating_sub(lw + 1);
        for (key, what) in keys(self.app) {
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
