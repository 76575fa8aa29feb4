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
use crate::tui::layout::{map_bounds, map_plot_area};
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

impl Widget for NetworkMap<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        if area.width < 8 || area.height < 4 {
            return;
        }
        let t = self.theme;
        let plot = map_plot_area(area);
        let (bx, by) = map_bounds(self.layout);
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
