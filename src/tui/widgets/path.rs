//! The path view: one quantity along the path from the aortic root to the selected artery
//! (one point per artery, at its midpoint's distance from the root), the paper's
//! amplification figure: mean, mean ± std and the nominal run as braille lines of a chart.
//!
//! ```text
//! 58 ┤         ⣀⠤⠔⠒       ━ mean  ┄ ±std  ━ nominal
//!    │    ⣀⠤⠒⠉
//! 31 ┤⠒⠉
//!    └──────────────────
//!     0    path distance cm    64
//! ```

use crate::tui::theme::Theme;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Style};
use ratatui::symbols::Marker;
use ratatui::text::Span;
use ratatui::widgets::{Axis, Chart, Dataset, GraphType, Widget};

/// One series, in display units: (x, y) points and its colour.
pub struct Series {
    pub name: &'static str,
    pub points: Vec<(f64, f64)>,
    pub color: Color,
}

pub struct PathChart {
    /// Drawn in order: later series over earlier ones.
    pub series: Vec<Series>,
    /// The x axis [cm]: from the root to the end of the selected artery (`None`: the points'
    /// own range).
    pub x_bounds: Option<[f64; 2]>,
    /// The y axis' title (quantity and unit).
    pub y_title: String,
    pub theme: Theme,
}

impl PathChart {
    /// The (x, y) range over every series' finite points, y padded by 5 %.
    pub fn bounds(&self) -> Option<([f64; 2], [f64; 2])> {
        let pts = self
            .series
            .iter()
            .flat_map(|s| s.points.iter())
            .filter(|(x, y)| x.is_finite() && y.is_finite());
        let (mut x0, mut x1, mut y0, mut y1) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for &(x, y) in pts {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
        if x0 > x1 {
            return None;
        }
        if let Some([a, b]) = self.x_bounds.filter(|[a, b]| b > a) {
            (x0, x1) = (a.min(x0), b.max(x1));
        }
        if x1 - x0 < 1e-9 {
            x1 = x0 + 1.0;
        }
        let pad = if y1 > y0 {
            0.05 * (y1 - y0)
        } else {
            0.05 * y1.abs().max(1e-9)
        };
        Some(([x0, x1], [y0 - pad, y1 + pad]))
    }
}

/// The marker of series `name` and its legend glyph: braille lines of their colours, or
/// without colour the nominal run `•` and the ±std edges quadrant blocks `▀▄` (the mean stays
/// braille).
fn marker(t: Theme, name: &str) -> (Marker, &'static str) {
    match name {
        _ if t.has_color() => (Marker::Braille, "━"),
        "nominal" => (Marker::Dot, "•"),
        "mean-std" | "mean+std" => (Marker::Quadrant, "▀▄"),
        _ => (Marker::Braille, "⠤"),
    }
}

impl Widget for PathChart {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let t = self.theme;
        let Some((bx, by)) = self.bounds() else {
            buf.set_stringn(
                area.x,
                area.y,
                "no values yet",
                area.width as usize,
                t.dim(),
            );
            return;
        };
        // One legend row (the chart's own legend box would hide the curves).
        let mut x = area.x;
        let mut seen: Vec<&str> = Vec::new();
        for s in &self.series {
            let name = s
                .name
                .trim_start_matches("mean-")
                .trim_start_matches("mean+");
            let name = if name == "std" { "±std" } else { name };
            if seen.contains(&name) || x >= area.x + area.width {
                continue;
            }
            seen.push(name);
            let item = format!("{} {name} ", marker(t, s.name).1);
            let st = Style::default().fg(t.line(s.color));
            x = buf
                .set_stringn(x, area.y, &item, (area.x + area.width - x) as usize, st)
                .0;
        }
        let plot = Rect::new(
            area.x,
            area.y + 1,
            area.width,
            area.height.saturating_sub(1),
        );
        let label = |v: f64| Span::styled(super::waveform::short(v), t.dim());
        let datasets: Vec<Dataset> = self
            .series
            .iter()
            .map(|s| {
                Dataset::default()
                    .name(s.name)
                    .marker(marker(t, s.name).0)
                    .graph_type(GraphType::Line)
                    .style(Style::default().fg(t.line(s.color)))
                    .data(&s.points)
            })
            .collect();
        Chart::new(datasets)
            .x_axis(
                Axis::default()
                    .title(Span::styled("path distance cm", t.dim()))
                    .style(t.border())
                    .bounds(bx)
                    .labels([label(bx[0]), label(0.5 * (bx[0] + bx[1])), label(bx[1])]),
            )
            .y_axis(
                Axis::default()
                    .title(Span::styled(self.y_title.clone(), t.dim()))
                    .style(t.border())
                    .bounds(by)
                    .labels([label(by[0]), label(by[1])]),
            )
            .legend_position(None)
            .render(plot, buf);
    }
}
