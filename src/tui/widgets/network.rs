//! The network schematic (`preset::layout`) drawn with braille lines: every artery coloured by
//! a per-artery value on the theme's value ramp, the selected artery drawn thick in the
//! highlight colour (so it stands out without colour too), and a legend on the last row (the
//! ramp shortened to fit a narrow pane). Without colour the arteries are drawn in four value
//! classes (quarters of the range), each with its own glyph: `⠒` braille, `•`, `▄`, `█`.
//!
//! ```text
//!        ⢸            head up, legs down, the patient's right on the viewer's left
//!    ⠤⠤⠤⠤⣿⠤⠤⠤⠤
//!        ⡇
//!  PP mean mmHg  31.2 ▇▇▇▇▇▇▇▇▇ 58.0       (no colour: PP mean mmHg 31.2 ⠒ • ▄ █ 58.0)
//! ```

use crate::preset::Layout;
use crate::tui::layout::{map_bounds, map_plot_area};
use crate::tui::theme::Theme;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Style};
use ratatui::symbols::Marker;
use ratatui::widgets::canvas::{Canvas, Line};
use ratatui::widgets::Widget;

pub struct NetworkMap<'a> {
    pub layout: &'a Layout,
    /// User id of each artery (network order), to find its polyline.
    pub ids: &'a [u32],
    /// Per artery, the value coloured (`None`: no value, drawn dim).
    pub values: &'a [Option<f64>],
    /// The range the ramp spans.
    pub range: Option<(f64, f64)>,
    pub selected: Option<usize>,
    /// The legend's text before the ramp, and the formatter of its two ends.
    pub legend: String,
    pub format: &'a dyn Fn(f64) -> String,
    pub theme: Theme,
}

/// Without colour, the value classes (quarters of the range, low to high): each drawn with its
/// own marker, and the glyph the legend shows for it.
const CLASSES: [(Marker, &str); 4] = [
    (Marker::Braille, "⠒"),
    (Marker::Dot, "•"),
    (Marker::Bar, "▄"),
    (Marker::Block, "█"),
];

/// The class of a value at `frac` of the range ([`CLASSES`]).
fn class_of(frac: f64) -> usize {
    ((frac * CLASSES.len() as f64).floor().max(0.0) as usize).min(CLASSES.len() - 1)
}

impl Widget for NetworkMap<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        if area.width < 8 || area.height < 4 {
            return;
        }
        let t = self.theme;
        let plot = map_plot_area(area);
        let (bx, by) = map_bounds(self.layout);
        // Per artery: its fraction of the range (NaN without a value).
        let fracs: Vec<f64> = (0..self.ids.len())
            .map(
                |v| match (self.values.get(v).copied().flatten(), self.range) {
                    (Some(x), Some((lo, hi))) if hi > lo => (x - lo) / (hi - lo),
                    (Some(_), Some(_)) => 0.5,
                    _ => f64::NAN,
                },
            )
            .collect();
        let all: Vec<usize> = (0..self.ids.len()).collect();
        if t.has_color() {
            self.lines(&all, Marker::Braille, &|v| match fracs[v] {
                f if f.is_finite() => t.line(t.value(f).fg.unwrap_or_default()),
                _ => t.line(t.dim().fg.unwrap_or_default()),
            })
            .render(plot, buf);
        } else {
            // Without colour each value class has its own glyph, arteries without a value
            // are plain braille.
            let none: Vec<usize> = all
                .iter()
                .copied()
                .filter(|&v| !fracs[v].is_finite())
                .collect();
            self.lines(&none, Marker::Braille, &|_| Color::Reset)
                .render(plot, buf);
            for (k, (marker, _)) in CLASSES.iter().enumerate() {
                let members: Vec<usize> = all
                    .iter()
                    .copied()
                    .filter(|&v| fracs[v].is_finite() && class_of(fracs[v]) == k)
                    .collect();
                self.lines(&members, *marker, &|_| Color::Reset)
                    .render(plot, buf);
            }
        }
        // The selected artery, three braille dots wide (a dot is half a cell wide).
        if let Some(v) = self.selected.filter(|&v| v < self.ids.len()) {
            let dot = (bx[1] - bx[0]) / (2.0 * plot.width.max(1) as f64);
            let col = t.line(t.highlight());
            let layout = self.layout;
            let id = self.ids[v];
            Canvas::default()
                .marker(Marker::Braille)
                .x_bounds(bx)
                .y_bounds(by)
                .paint(|ctx| {
                    let Some(seg) = layout.segment(id) else {
                        return;
                    };
                    for off in [-dot, 0.0, dot] {
                        for w in seg.windows(2) {
                            ctx.draw(&Line::new(w[0].0 + off, w[0].1, w[1].0 + off, w[1].1, col));
                        }
                    }
                })
                .render(plot, buf);
        }
        self.render_legend(
            Rect::new(area.x, area.y + area.height - 1, area.width, 1),
            buf,
        );
    }
}

impl NetworkMap<'_> {
    /// A canvas drawing arteries `which` (network order) with `marker`, each in `color(v)`.
    fn lines<'b>(
        &'b self,
        which: &'b [usize],
        marker: Marker,
        color: &'b dyn Fn(usize) -> Color,
    ) -> Canvas<'b, impl Fn(&mut ratatui::widgets::canvas::Context) + 'b> {
        let (bx, by) = map_bounds(self.layout);
        Canvas::default()
            .marker(marker)
            .x_bounds(bx)
            .y_bounds(by)
            .paint(move |ctx| {
                for &v in which {
                    let Some(seg) = self.ids.get(v).and_then(|id| self.layout.segment(*id)) else {
                        continue;
                    };
                    let col = color(v);
                    for w in seg.windows(2) {
                        ctx.draw(&Line::new(w[0].0, w[0].1, w[1].0, w[1].1, col));
                    }
                }
            })
    }

    /// The legend row: the statistic's name, then the range: with colour a ramp of
    /// `steps` cells between its ends, without colour the classes' glyphs.
    fn legend_text(&self, steps: usize) -> Vec<(String, Style)> {
        let t = self.theme;
        let mut parts = vec![(format!("{} ", self.legend), t.dim())];
        let Some((lo, hi)) = self.range else {
            parts.push(("no values yet".into(), t.dim()));
            return parts;
        };
        parts.push((format!("{} ", (self.format)(lo)), t.text()));
        if t.has_color() {
            for k in 0..steps {
                parts.push(("▇".into(), t.value(k as f64 / (steps - 1).max(1) as f64)));
            }
            parts.push((" ".into(), t.text()));
        } else {
            for (_, glyph) in CLASSES {
                parts.push((format!("{glyph} "), t.text()));
            }
        }
        parts.push(((self.format)(hi), t.text()));
        parts
    }

    /// The legend on `row`: the ramp shortened (10, 6, then 4 cells) until it fits, then the
    /// statistic's name cut from the right.
    fn render_legend(&self, row: Rect, buf: &mut Buffer) {
        let width = |p: &[(String, Style)]| p.iter().map(|(s, _)| s.chars().count()).sum::<usize>();
        let mut parts = self.legend_text(10);
        for steps in [6, 4] {
            if width(&parts) <= row.width as usize {
                break;
            }
            parts = self.legend_text(steps);
        }
        let over = width(&parts).saturating_sub(row.width as usize);
        if over > 0 {
            let name = &mut parts[0].0;
            let keep = name.chars().count().saturating_sub(over + 2);
            *name = format!("{}… ", name.chars().take(keep).collect::<String>());
        }
        let mut x = row.x;
        let end = row.x + row.width;
        for (s, st) in &parts {
            if x >= end {
                break;
            }
            x = buf.set_stringn(x, row.y, s, (end - x) as usize, *st).0;
        }
    }
}
