//! The status bar's content: the visible case, its level, runs done of planned, failures,
//! rate, ETA and state on the left; the keys that matter now on the right.

use crate::tui::app::{App, Mode};
use crate::tui::case::CaseState;
use crate::tui::widgets::status::{format_duration, StatusBar};
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::Widget;

/// The left part as styled spans.
pub fn summary(app: &App) -> Vec<Span<'static>> {
    let t = app.theme();
    let c = app.visible();
    let sep = || Span::styled(" · ", t.dim());
    if app.mode() == Mode::Scan {
        let mut out = vec![Span::styled(format!(" {}", c.name), t.title())];
        out.push(sep());
        out.push(Span::styled("scan", t.key()));
        out.push(sep());
        let s = &app.scan();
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
    let mut out = vec![Span::styled(format!(" {} ", c.name), t.title())];
    let levels = c.level_runs.len();
    if levels > 0 {
        out.push(Span::raw(format!("L{}/{}", c.current_level(), levels)));
        out.push(sep());
    }
    // An adaptive study's generation in progress: the index sets it adds.
    if !c.adding.is_empty() && c.state != CaseState::Finished {
        out.push(Span::raw(c.adding.clone()));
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
    if let Some(r) = c.rate.rate().filter(|_| c.counting()) {
        out.push(sep());
        out.push(Span::raw(format!("{r:.1}/s")));
    }
    if c.counting() {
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
        CaseState::Error(_) => {
            Span::styled("✗ error (in the Sobol' pane; printed on quit)", t.bad())
        }
    });
    if let Some(n) = &c.notice {
        out.push(sep());
        out.push(Span::styled(n.clone(), t.warn()));
    }
    out
}

/// The key hints, most useful first.
pub fn keys(app: &App) -> Vec<(&'static str, &'static str)> {
    let c = app.visible();
    let pause = if c.state == CaseState::Paused && c.user_paused {
        "resume"
    } else {
        "pause"
    };
    let mut k = vec![("q", "quit"), ("?", "help")];
    if app.mode() == Mode::Scan {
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
            ("␣", pause),
            ("v", "path"),
            ("n", "network"),
            ("⏎", "fold"),
        ]);
    }
    if app.views().network {
        k.push(("c", "colour"));
    }
    k
}

pub(super) fn render_status(app: &App, area: Rect, buf: &mut Buffer) {
    StatusBar {
        left: Line::from(summary(app)),
        keys: &keys(app),
        theme: app.theme(),
    }
    .render(area, buf);
}
