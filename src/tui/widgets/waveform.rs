//! One waveform over one cycle (braille lines on a phase axis 0..1), with an optional band
//! (mean ± std) painted as the background of the cells it covers, and a label column with the
//! name and the y range.
//!
//! ```text
//! 121 ┊⠀⠀⡠⠊⠑⢄⠀⠀⠀⠀⠀
//! p   ┊⠀⡰⠁⠀⠀⠀⠑⠤⣀⡀⠀   curves, later ones on top: previous scan (faint), nominal, mean, scan
//!  78 ┊⠔⠁⠀⠀⠀⠀⠀⠀⠀⠈⠉   band cells: background colour (NO_COLOR: ░)
//! ```

use crate::tui::theme::Theme;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Color;
use ratatui::symbols::Marker;
use ratatui::widgets::canvas::{Canvas, Line};
use ratatui::widgets::Widget;

/// A curve in display units, sampled uniformly over one cycle.
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    pub data: Vec<f64>,
    pub color: Color,
}

/// A waveform pane.
pub struct Waveform<'a> {
    pub label: &'a str,
    /// Drawn in order: later curves over earlier ones.
    pub curves: Vec<Curve>,
    /// Lower and upper edges of the band.
    pub band: Option<(Vec<f64>, Vec<f64>)>,
    pub theme: Theme,
}

/// Width of the label column.
pub const LABEL_W: u16 = 6;

/// Linear interpolation of a uniformly sampled cycle at phase `s` in [0, 1].
fn at_phase(d: &[f64], s: f64) -> f64 {
    match d.len() {
        0 => f64::NAN,
        1 => d[0],
        n => {
            let x = s.clamp(0.0, 1.0) * (n - 1) as f64;
            let i = (x.floor() as usize).min(n - 2);
            let t = x - i as f64;
            d[i] + t * (d[i + 1] - d[i])
        }
    }
}

/// A compact number for the label column (at most 5 characters).
pub fn short(v: f64) -> String {
    let a = v.abs();
    let s = if !v.is_finite() {
        "–".to_string()
    } else if a >= 1000.0 {
        format!("{:.0}k", v / 1000.0)
    } else if a >= 100.0 {
        format!("{v:.0}")
    } else if a >= 10.0 {
        format!("{v:.1}")
    } else {
        format!("{v:.2}")
    };
    s.chars().take(5).collect()
}

impl Waveform<'_> {
    /// The y range over every curve and the band, padded by 5 %.
    pub fn bounds(&self) -> Option<(f64, f64)> {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        let all = self
            .curves
            .iter()
            .map(|c| &c.data)
            .chain(self.band.iter().flat_map(|(a, b)| [a, b]));
        for d in all {
            for &x in d.iter().filter(|x| x.is_finite()) {
                lo = lo.min(x);
                hi = hi.max(x);
            }
        }
        if lo > hi {
            return None;
        }
        let pad = if hi > lo {
            0.05 * (hi - lo)
        } else {
            0.05 * hi.abs().max(1e-12)
        };
        Some((lo - pad, hi + pad))
    }
}

impl Widget for Waveform<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        if area.width <= LABEL_W + 2 || area.height == 0 {
            return;
        }
        let theme = self.theme;
        let Some((lo, hi)) = self.bounds() else {
            buf.set_string(area.x, area.y, self.label, theme.title());
            buf.set_string(area.x + LABEL_W, area.y, "no data yet", theme.dim());
            return;
        };
        // Label column: max, name, min.
        let h = area.height;
        let lab = |buf: &mut Buffer, row: u16, s: &str, st| {
            buf.set_stringn(area.x, area.y + row, s, (LABEL_W - 1) as usize, st);
        };
        if h >= 3 {
            lab(buf, 0, &format!("{:>5}", short(hi)), theme.dim());
            lab(buf, h / 2, self.label, theme.title());
            lab(buf, h - 1, &format!("{:>5}", short(lo)), theme.dim());
        } else {
            lab(buf, 0, self.label, theme.title());
            if h == 2 {
                lab(buf, 1, &format!("{:>5}", short(lo)), theme.dim());
            }
        }
        for row in 0..h {
            buf.set_string(area.x + LABEL_W - 1, area.y + row, "┊", theme.border());
        }
        let plot = Rect::new(area.x + LABEL_W, area.y, area.width - LABEL_W, h);
        let curves = &self.curves;
        Canvas::default()
            .marker(Marker::Braille)
            .x_bounds([0.0, 1.0])
            .y_bounds([lo, hi])
            .paint(|ctx| {
                for c in curves {
                    let n = c.data.len();
                    if n < 2 {
                        continue;
                    }
                    let col = theme.line(c.color);
                    for i in 1..n {
                        let (y1, y2) = (c.data[i - 1], c.data[i]);
                        if !(y1.is_finite() && y2.is_finite()) {
                            continue;
                        }
                        let x1 = (i - 1) as f64 / (n - 1) as f64;
                        let x2 = i as f64 / (n - 1) as f64;
                        ctx.draw(&Line::new(x1, y1, x2, y2, col));
                    }
                    ctx.layer();
                }
            })
            .render(plot, buf);
        if let Some((blo, bhi)) = &self.band {
            let rows = plot.height as f64;
            let to_row = |y: f64| ((hi - y) / (hi - lo) * rows).clamp(0.0, rows - 1e-9);
            for cx in 0..plot.width {
                let s = (cx as f64 + 0.5) / plot.width as f64;
                let (a, b) = (at_phase(blo, s), at_phase(bhi, s));
                if !(a.is_finite() && b.is_finite()) {
                    continue;
                }
                let (top, bottom) = (to_row(a.max(b)) as u16, to_row(a.min(b)) as u16);
                for r in top..=bottom {
                    let cell = &mut buf[(plot.x + cx, plot.y + r)];
                    match theme.band() {
                        Some(bg) => {
                            cell.set_bg(bg);
                        }
                        None => {
                            if cell.symbol() == " " || cell.symbol() == "\u{2800}" {
                                cell.set_symbol("░").set_style(theme.band_fill());
                            }
                        }
                    }
                }
            }
        }
    }
}
