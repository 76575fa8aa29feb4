//! One waveform over one cycle (braille lines on a phase axis 0..1), with an optional band
//! (mean ± std) painted as the background of the cells it covers, and a label column with the
//! name and the y range (as many decimals as tell its two ends apart, [`ends`]).
//!
//! ```text
//! 121 ┊⠀⠀⡠⠊⠑⢄⠀⠀⠀⠀⠀
//! p   ┊⠀⡰⠁⠀⠀⠀⠑⠤⣀⡀⠀   curves, later ones on top: previous scan (faint), nominal, mean, scan
//!  78 ┊⠔⠁⠀⠀⠀⠀⠀⠀⠀⠈⠉   band cells: background colour (NO_COLOR: ░)
//! ```
//!
//! Without colour each curve has its own pen ([`Pen`]): `•`, a dim `·` or `∘` one a column (under
//! the braille lines), a braille line plain or bold.

use crate::tui::theme::{Pen, Theme};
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
    /// How it is drawn ([`Theme::pen`]: a braille line with colour).
    pub pen: Pen,
}

/// A waveform pane.
pub struct Waveform<'a> {
    pub label: &'a str,
    /// Drawn in order: later curves over earlier ones.
    pub curves: Vec<Curve>,
    /// Lower and upper edges of the band.
    pub band: Option<(Vec<f64>, Vec<f64>)>,
    /// The label column's width, at least [`LABEL_W`] and what the range's labels need (give
    /// stacked panes the same, [`Waveform::label_width`], so that their time axes align).
    pub label_w: u16,
    pub theme: Theme,
}

/// The narrowest label column.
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

/// The two ends of an axis from `lo` to `hi`, with as many decimals as show the range's first
/// significant digit and one more (`0.071`/`0.060`, not `0.07`/`0.06`), at least those of
/// [`short`] below 10; [`short`] itself from 10 000 up.
pub fn ends(lo: f64, hi: f64) -> (String, String) {
    let range = (hi - lo).abs();
    let big = lo.abs().max(hi.abs());
    if !(range.is_finite() && range > 0.0) || big >= 1e4 {
        return (short(lo), short(hi));
    }
    let want = (1.0 - range.log10().floor()).max(0.0) as usize;
    let base = if big >= 100.0 {
        0
    } else if big >= 10.0 {
        1
    } else {
        2
    };
    let d = want.max(base).min(6);
    (format!("{lo:.d$}"), format!("{hi:.d$}"))
}

impl Waveform<'_> {
    /// The label column this pane needs: the wider of its range's labels and its name, plus
    /// the `┊` (at least [`LABEL_W`]).
    pub fn label_width(&self) -> u16 {
        let w = self.bounds().map_or(0, |(lo, hi)| {
            let (a, b) = ends(lo, hi);
            a.chars().count().max(b.chars().count())
        });
        (w.max(self.label.chars().count()) as u16 + 1).max(LABEL_W)
    }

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
        let lw = self.label_w.max(LABEL_W);
        if area.width <= lw + 2 || area.height == 0 {
            return;
        }
        let theme = self.theme;
        let Some((lo, hi)) = self.bounds() else {
            buf.set_string(area.x, area.y, self.label, theme.title());
            buf.set_string(area.x + lw, area.y, "no data yet", theme.dim());
            return;
        };
        // Label column: max, name, min.
        let h = area.height;
        let (lo_s, hi_s) = ends(lo, hi);
        let n = (lw - 1) as usize;
        let lab = |buf: &mut Buffer, row: u16, s: &str, st| {
            buf.set_stringn(area.x, area.y + row, s, n, st);
        };
        if h >= 3 {
            lab(buf, 0, &format!("{hi_s:>n$}"), theme.dim());
            lab(buf, h / 2, self.label, theme.title());
            lab(buf, h - 1, &format!("{lo_s:>n$}"), theme.dim());
        } else {
            lab(buf, 0, self.label, theme.title());
            if h == 2 {
                lab(buf, 1, &format!("{lo_s:>n$}"), theme.dim());
            }
        }
        for row in 0..h {
            buf.set_string(area.x + lw - 1, area.y + row, "┊", theme.border());
        }
        let plot = Rect::new(area.x + lw, area.y, area.width - lw, h);
        for c in &self.curves {
            match c.pen.dot() {
                Some(glyph) => dots(c, glyph, (lo, hi), plot, theme, buf),
                None => line(c, (lo, hi), plot, theme, buf),
            }
        }
        if let Some(band) = &self.band {
            paint_band(band, (lo, hi), plot, theme, buf);
        }
    }
}

/// Whether a plot cell is empty (blank, or a braille cell without dots).
fn blank(cell: &ratatui::buffer::Cell) -> bool {
    cell.symbol() == " " || cell.symbol() == "\u{2800}"
}

/// Draws curve `c` as a braille line over `plot` (its cells replace those below them).
fn line(c: &Curve, (lo, hi): (f64, f64), plot: Rect, theme: Theme, buf: &mut Buffer) {
    let n = c.data.len();
    if n < 2 {
        return;
    }
    let mut own = Buffer::empty(plot);
    Canvas::default()
        .marker(Marker::Braille)
        .x_bounds([0.0, 1.0])
        .y_bounds([lo, hi])
        .paint(|ctx| {
            for i in 1..n {
                let (y1, y2) = (c.data[i - 1], c.data[i]);
                if !(y1.is_finite() && y2.is_finite()) {
                    continue;
                }
                let x1 = (i - 1) as f64 / (n - 1) as f64;
                let x2 = i as f64 / (n - 1) as f64;
                ctx.draw(&Line::new(x1, y1, x2, y2, Color::Reset));
            }
        })
        .render(plot, &mut own);
    let style = theme.pen_style(c.pen, c.color);
    for y in plot.y..plot.y + plot.height {
        for x in plot.x..plot.x + plot.width {
            if !blank(&own[(x, y)]) {
                let sym = own[(x, y)].symbol().to_string();
                buf[(x, y)].set_symbol(&sym).set_style(style);
            }
        }
    }
}

/// Draws curve `c` as one `glyph` a column, in the cells the braille lines left empty.
fn dots(c: &Curve, glyph: &str, (lo, hi): (f64, f64), plot: Rect, theme: Theme, buf: &mut Buffer) {
    let rows = plot.height as f64;
    let style = theme.pen_style(c.pen, c.color);
    for cx in 0..plot.width {
        let y = at_phase(&c.data, (cx as f64 + 0.5) / plot.width as f64);
        if !y.is_finite() {
            continue;
        }
        let r = ((hi - y) / (hi - lo) * rows).clamp(0.0, rows - 1e-9) as u16;
        let cell = &mut buf[(plot.x + cx, plot.y + r)];
        if blank(cell) || matches!(cell.symbol(), "•" | "·" | "∘") {
            cell.set_symbol(glyph).set_style(style);
        }
    }
}

/// Paints the band between `blo` and `bhi`: the background of its cells, or a `░` fill of
/// its empty cells where the theme has no band colour.
fn paint_band(
    (blo, bhi): &(Vec<f64>, Vec<f64>),
    (lo, hi): (f64, f64),
    plot: Rect,
    theme: Theme,
    buf: &mut Buffer,
) {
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
                    if blank(cell) {
                        cell.set_symbol("░").set_style(theme.band_fill());
                    }
                }
            }
        }
    }
}
