//! The network schematic (`preset::layout`) drawn with braille lines: every artery coloured by
//! a per-artery value on the theme's value ramp, the selected artery drawn thick in the
//! highlight colour (so it stands out without colour too), and a colour legend on the last
//! row.
//!
//! ```text
//!        ⢸            head up, legs down, the patient's right on the viewer's left
//!    ⠤⠤⠤⠤⣿⠤⠤⠤⠤
//!        ⡇
//!  PP mean mmHg  31.2 ▇▇▇▇▇▇▇▇▇ 58.0
//! ```

use crate::preset::Layout;
use crate::tui::theme::Theme;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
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

/// The canvas bounds of a layout: its bounding box with a 4 % margin.
pub fn bounds(layout: &Layout) -> ([f64; 2], [f64; 2]) {
    let ((x0, x1), (y0, y1)) = layout.bounds();
    let pad = |a: f64, b: f64| 0.04 * (b - a).max(1e-9);
    (
        [x0 - pad(x0, x1), x1 + pad(x0, x1)],
        [y0 - pad(y0, y1), y1 + pad(y0, y1)],
    )
}

/// The map's plot area in a pane `area` (all rows but the legend's).
pub fn plot_area(area: Rect) -> Rect {
    Rect::new(area.x, area.y, area.width, area.height.saturating_sub(1))
}

/// The artery nearest to the centre of cell (`col`, `row`) of `plot`, within two cells.
pub fn artery_at(layout: &Layout, ids: &[u32], plot: Rect, col: u16, row: u16) -> Option<usize> {
    if plot.width == 0 || plot.height == 0 || !plot.contains((col, row).into()) {
        return None;
    }
    let (bx, by) = bounds(layout);
    // Canvas coordinates of the cell's centre; distances in cell units (a cell is about
    // twice as tall as wide, so y counts double).
    let sx = (bx[1] - bx[0]) / plot.width as f64;
    let sy = (by[1] - by[0]) / plot.height as f64;
    let px = (col - plot.x) as f64 + 0.5;
    let py = (row - plot.y) as f64 + 0.5;
    let to_cell = |(x, y): (f64, f64)| ((x - bx[0]) / sx, (by[1] - y) / sy);
    let mut best: Option<(f64, usize)> = None;
    for (v, id) in ids.iter().enumerate() {
        let Some(seg) = layout.segment(*id) else {
            continue;
        };
        for w in seg.windows(2) {
            let (a, b) = (to_cell(w[0]), to_cell(w[1]));
            let d = seg_distance((px, py), a, b);
            if best.is_none_or(|(bd, _)| d < bd) {
                best = Some((d, v));
            }
        }
    }
    best.filter(|(d, _)| *d <= 2.0).map(|(_, v)| v)
}

/// Distance from `p` to the segment `a`-`b`, with y weighted by 2 (cell aspect).
fn seg_distance(p: (f64, f64), a: (f64, f64), b: (f64, f64)) -> f64 {
    let scale = |q: (f64, f64)| (q.0, 2.0 * q.1);
    let (p, a, b) = (scale(p), scale(a), scale(b));
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (cx, cy) = (a.0 + t * dx, a.1 + t * dy);
    ((p.0 - cx).powi(2) + (p.1 - cy).powi(2)).sqrt()
}

impl Widget for NetworkMap<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        if area.width < 8 || area.height < 4 {
            return;
        }
        let t = self.theme;
        let plot = plot_area(area);
        let (bx, by) = bounds(self.layout);
        let frac = |x: f64| match self.range {
            Some((lo, hi)) if hi > lo => (x - lo) / (hi - lo),
            Some(_) => 0.5,
            None => f64::NAN,
        };
        // A braille dot is half a cell wide: the selected artery is drawn three dots wide.
        let dot = (bx[1] - bx[0]) / (2.0 * plot.width.max(1) as f64);
        let layout = self.layout;
        Canvas::default()
            .marker(Marker::Braille)
            .x_bounds(bx)
            .y_bounds(by)
            .paint(|ctx| {
                for (v, id) in self.ids.iter().enumerate() {
                    let Some(seg) = layout.segment(*id) else {
                        continue;
                    };
                    let col = match self.values.get(v).copied().flatten() {
                        Some(x) => t.line(t.value(frac(x)).fg.unwrap_or_default()),
                        None => t.line(t.dim().fg.unwrap_or_default()),
                    };
                    for w in seg.windows(2) {
                        ctx.draw(&Line::new(w[0].0, w[0].1, w[1].0, w[1].1, col));
                    }
                }
                ctx.layer();
                let Some(seg) = self.selected.and_then(|v| self.ids.get(v)) else {
                    return;
                };
                let Some(seg) = layout.segment(*seg) else {
                    return;
                };
                let col = t.line(t.highlight());
                for off in [-dot, 0.0, dot] {
                    for w in seg.windows(2) {
                        ctx.draw(&Line::new(w[0].0 + off, w[0].1, w[1].0 + off, w[1].1, col));
                    }
                }
            })
            .render(plot, buf);
        self.render_legend(
            Rect::new(area.x, area.y + area.height - 1, area.width, 1),
            buf,
        );
    }
}

impl NetworkMap<'_> {
    fn render_legend(&self, row: Rect, buf: &mut Buffer) {
        let t = self.theme;
        let mut x = row.x;
        let end = row.x + row.width;
        let put = |buf: &mut Buffer, x: &mut u16, s: &str, st| {
            if *x < end {
                let n = buf.set_stringn(*x, row.y, s, (end - *x) as usize, st).0;
                *x = n;
            }
        };
        put(buf, &mut x, &format!("{} ", self.legend), t.dim());
        let Some((lo, hi)) = self.range else {
            put(buf, &mut x, "no values yet", t.dim());
            return;
        };
        put(buf, &mut x, &format!("{} ", (self.format)(lo)), t.text());
        if !t.has_color() {
            // Without colour the map cannot show values: say so rather than draw a ramp.
            put(
                buf,
                &mut x,
                &format!("… {} (no colours)", (self.format)(hi)),
                t.text(),
            );
            return;
        }
        const STEPS: usize = 10;
        for k in 0..STEPS {
            put(buf, &mut x, "▇", t.value(k as f64 / (STEPS - 1) as f64));
        }
        put(buf, &mut x, &format!(" {}", (self.format)(hi)), t.text());
    }
}
