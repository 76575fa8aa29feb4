//! The lower half of the Sobol' pane: on the left the correlation of the quantity with each
//! input as a signed bar around a centre line; on the right `E[quantity | input]` of the
//! input with the largest first-order index, as a braille line over that input's range
//! (the polynomial-chaos surrogate's conditional mean: the other inputs averaged out).
//!
//! ```text
//! corr            │            E[PP | T] mmHg        41.2 ┊⠉⠒⠢⢄⡀
//! T         ██████│      -0.81                       35.0 ┊     ⠈⠑⠢⣀
//! Qmax            │█████ +0.62                             0.80 s   1.20 s
//! ```

use super::{left_block, truncate};
use crate::tui::theme::Theme;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::symbols::Marker;
use ratatui::widgets::canvas::{Canvas, Line};
use ratatui::widgets::Widget;

/// `E[quantity | input]` in display units.
pub struct Conditional {
    /// "E[PP | T]" and the quantity's unit.
    pub title: String,
    /// Input values (the input's unit) and the conditional mean at each.
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub x_unit: String,
}

pub struct SobolLower<'a> {
    pub inputs: &'a [String],
    pub corr: &'a [f64],
    pub conditional: Option<Conditional>,
    pub theme: Theme,
}

const NAME_W: usize = 7;
/// Cells on each side of the centre line.
const HALF: usize = 6;
/// Width of the correlation column: name, two half-bars and the centre, a space, the value.
pub const CORR_W: u16 = (NAME_W + 2 * HALF + 1 + 1 + 6) as u16;

/// The cells of a signed bar of `half` cells per side for `r` in [-1, 1]: the negative part
/// (right-aligned whole cells, a half cell `▐` for the remainder) and the positive part
/// (left-aligned eighths).
pub fn signed_bar(r: f64, half: usize) -> (String, String) {
    let r = if r.is_finite() {
        r.clamp(-1.0, 1.0)
    } else {
        0.0
    };
    let mut neg = String::new();
    let mut pos = String::new();
    if r < 0.0 {
        let halves = (-r * half as f64 * 2.0).round() as usize;
        let full = halves / 2;
        let pad = half - full - halves % 2;
        neg.push_str(&" ".repeat(pad));
        if halves % 2 == 1 {
            neg.push('▐');
        }
        neg.push_str(&"█".repeat(full));
    } else {
        neg.push_str(&" ".repeat(half));
        let eighths = (r * half as f64 * 8.0).round() as usize;
        for k in 0..half {
            let e = eighths.saturating_sub(8 * k).min(8);
            pos.push_str(if e == 0 { " " } else { left_block(e) });
        }
    }
    (neg, pos)
}

/// The correlation rows in `rows` rows: every input in order when they fit, else the
/// strongest by |r| (NaN last) and the number left out (one row says `+N more`).
pub fn corr_rows(corr: &[f64], rows: usize) -> (Vec<usize>, usize) {
    let n = corr.len();
    if n <= rows {
        return ((0..n).collect(), 0);
    }
    let key = |i: usize| {
        if corr[i].is_finite() {
            corr[i].abs()
        } else {
            -1.0
        }
    };
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| key(b).total_cmp(&key(a)).then(a.cmp(&b)));
    let shown = rows.saturating_sub(1);
    order.truncate(shown);
    (order, n - shown)
}

impl Widget for SobolLower<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let t = self.theme;
        if area.height < 2 || area.width < CORR_W {
            return;
        }
        buf.set_string(area.x, area.y, "corr", t.dim());
        let centre = area.x + (NAME_W + HALF) as u16;
        let rows = (area.height - 1) as usize;
        let (order, folded) = corr_rows(self.corr, rows);
        for (i, (name, &r)) in order
            .iter()
            .filter_map(|&k| Some((self.inputs.get(k)?, self.corr.get(k)?)))
            .enumerate()
        {
            let y = area.y + 1 + i as u16;
            buf.set_string(area.x, y, truncate(name, NAME_W - 1), t.text());
            let (neg, pos) = signed_bar(r, HALF);
            buf.set_string(area.x + NAME_W as u16, y, &neg, t.bar_negative());
            buf.set_string(centre, y, "│", t.border());
            buf.set_string(centre + 1, y, &pos, t.bar_first());
            // One blank cell between a full bar and its value.
            buf.set_string(centre + 2 + HALF as u16, y, format!("{r:>+5.2}"), t.text());
        }
        if folded > 0 {
            let y = area.y + 1 + order.len() as u16;
            buf.set_string(area.x, y, format!("+{folded} more"), t.dim());
        }
        for y in area.y..area.y + area.height.min(rows as u16 + 1) {
            if buf[(centre, y)].symbol() == " " && y > area.y {
                buf.set_string(centre, y, "│", t.border());
            }
        }
        let right = Rect::new(
            area.x + CORR_W + 2,
            area.y,
            area.width.saturating_sub(CORR_W + 2),
            area.height,
        );
        if let Some(c) = self.conditional {
            render_conditional(&c, right, buf, t);
        }
    }
}

fn render_conditional(c: &Conditional, area: Rect, buf: &mut Buffer, t: Theme) {
    const LW: u16 = 6;
    if area.width < LW + 10 || area.height < 3 || c.x.len() < 2 {
        return;
    }
    buf.set_stringn(area.x, area.y, &c.title, area.width as usize, t.title());
    let finite = c.y.iter().copied().filter(|v| v.is_finite());
    let lo = finite.clone().fold(f64::INFINITY, f64::min);
    let hi = finite.fold(f64::NEG_INFINITY, f64::max);
    if lo > hi {
        return;
    }
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else {
        0.05 * hi.abs().max(1e-9)
    };
    let (lo, hi) = (lo - pad, hi + pad);
    let h = area.height - 2;
    let plot = Rect::new(area.x + LW, area.y + 1, area.width - LW, h);
    let short = super::waveform::short;
    buf.set_string(area.x, plot.y, format!("{:>5}", short(hi)), t.dim());
    buf.set_string(area.x, plot.y + h - 1, format!("{:>5}", short(lo)), t.dim());
    for r in 0..h {
        buf.set_string(area.x + LW - 1, plot.y + r, "┊", t.border());
    }
    let (x0, x1) = (c.x[0], c.x[c.x.len() - 1]);
    let col = t.line(t.curve(Theme::MEAN));
    Canvas::default()
        .marker(Marker::Braille)
        .x_bounds([x0.min(x1), x0.max(x1)])
        .y_bounds([lo, hi])
        .paint(|ctx| {
            for i in 1..c.x.len() {
                let (a, b) = (c.y[i - 1], c.y[i]);
                if a.is_finite() && b.is_finite() {
                    ctx.draw(&Line::new(c.x[i - 1], a, c.x[i], b, col));
                }
            }
        })
        .render(plot, buf);
    let axis = area.y + area.height - 1;
    // A dimensionless input (a KL mode's ξ, a factor) has the unit `1`: no unit is printed.
    let with_unit = |x: f64| match c.x_unit.trim() {
        "" | "1" => short(x),
        u => format!("{} {u}", short(x)),
    };
    let (left, right) = (with_unit(x0), with_unit(x1));
    buf.set_string(plot.x, axis, &left, t.dim());
    let rw = right.chars().count() as u16;
    if plot.width > rw + left.chars().count() as u16 + 1 {
        buf.set_string(plot.x + plot.width - rw, axis, &right, t.dim());
    }
}
