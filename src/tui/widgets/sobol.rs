//! Sobol' indices of one quantity at one artery as horizontal bars: per input the first-order
//! index (solid) and the total index (the lighter part beyond it), the two values and the
//! change of the first-order index since the previous level; then the largest second-order
//! interactions.
//!
//! ```text
//! input  S1 ████████▌░░      0.71 0.74 +0.02
//! Qmax   ███▏                0.22 0.24 -0.01
//! pairs  T×Qmax 0.02  T×Qmean 0.00
//! ```
//!
//! When the inputs do not all fit (a ten-input case at 80 × 24), they are sorted by total
//! index and the least important are folded into one row, `+N more`, with the sum of their
//! first-order indices and the largest of their totals.

use super::{left_block, truncate};
use crate::tui::data::Sobol;
use crate::tui::theme::Theme;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::widgets::Widget;

pub struct SobolChart<'a> {
    pub inputs: &'a [String],
    pub sobol: &'a Sobol,
    /// The previous level's indices, for the change column (`None`: no previous level, or
    /// one without indices, e.g. level 1's single run: the column shows `–`).
    pub previous: Option<&'a Sobol>,
    /// Per input, whether the first-order and the total index are converged (`None`: not
    /// judged yet); an unconverged one is marked `~` before its value.
    pub converged: Option<(&'a [bool], &'a [bool])>,
    pub theme: Theme,
}

/// Width of the numbers at the right: " 0.71 0.74 +0.02".
const NUM_W: usize = 17;
const NAME_W: usize = 7;
/// The widest name column (longer names are cut with `…`).
const NAME_W_MAX: usize = 11;

/// The width of the name column for these inputs: the longest name and a space, from 7 to
/// 11 cells, and 7 when the pane is too narrow for a bar of 4 cells beside it.
pub fn name_width(inputs: &[String], pane: usize) -> usize {
    let longest = inputs.iter().map(|n| n.chars().count()).max().unwrap_or(0);
    let w = (longest + 1).clamp(NAME_W, NAME_W_MAX);
    if pane >= w + NUM_W + 4 {
        w
    } else {
        NAME_W
    }
}

/// The rows of the chart in `height` rows: every input in the case's order when they fit,
/// else the most important by total index (NaN last) and the number folded into the `+N
/// more` row (with a row left for the pairs from 4 rows on).
pub fn chart_rows(total: &[f64], height: usize) -> (Vec<usize>, usize) {
    let n = total.len();
    if n <= height {
        return ((0..n).collect(), 0);
    }
    let slots = if height >= 4 { height - 1 } else { height };
    let mut order: Vec<usize> = (0..n).collect();
    let key = |i: usize| {
        let t = total[i];
        if t.is_finite() {
            t
        } else {
            f64::NEG_INFINITY
        }
    };
    order.sort_by(|&a, &b| key(b).total_cmp(&key(a)).then(a.cmp(&b)));
    let shown = slots.saturating_sub(1);
    order.truncate(shown);
    (order, n - shown)
}

/// The cells of a bar of `width` cells for first-order `s1` and total `st` (both clamped to
/// [0, 1]): per cell the eighths of first order and of total it holds.
pub fn bar_cells(s1: f64, st: f64, width: usize) -> Vec<(usize, usize)> {
    let clamp = |x: f64| {
        if x.is_finite() {
            x.clamp(0.0, 1.0)
        } else {
            0.0
        }
    };
    let f = (clamp(s1) * width as f64 * 8.0).round() as usize;
    let t = ((clamp(st.max(s1)) * width as f64 * 8.0).round() as usize).max(f);
    (0..width)
        .map(|k| {
            let a = f.saturating_sub(8 * k).min(8);
            let b = t.saturating_sub(8 * k).min(8);
            (a, b)
        })
        .collect()
}

impl SobolChart<'_> {
    /// One input's row at `y`: the name, the bar, the two indices and the change.
    fn render_row(&self, i: usize, name_w: usize, bar_w: usize, x0: u16, y: u16, buf: &mut Buffer) {
        let theme = self.theme;
        let s1 = self.sobol.first[i];
        let st = self.sobol.total.get(i).copied().unwrap_or(s1);
        buf.set_stringn(
            x0,
            y,
            truncate(&self.inputs[i], name_w - 1),
            name_w - 1,
            theme.text(),
        );
        for (k, (a, b)) in bar_cells(s1, st, bar_w).into_iter().enumerate() {
            let x = x0 + (name_w + k) as u16;
            let cell = &mut buf[(x, y)];
            if a > 0 {
                cell.set_symbol(left_block(a)).set_style(theme.bar_first());
                if a < 8 && b == 8 {
                    if let Some(bg) = theme.bar_total().fg {
                        cell.set_bg(bg);
                    }
                }
            } else if b > 0 {
                let sym = if theme.has_color() {
                    left_block(b)
                } else {
                    "░"
                };
                cell.set_symbol(sym).set_style(theme.bar_total());
            }
        }
        let delta = self.previous.and_then(|p| p.first.get(i)).map(|p| s1 - p);
        let nx = x0 + (name_w + bar_w) as u16;
        let ok = |flags: &[bool]| flags.get(i).copied().unwrap_or(true);
        let (ok1, okt) = self.converged.map_or((true, true), |(f, t)| (ok(f), ok(t)));
        let mark = |ok: bool| if ok { " " } else { "~" };
        let nums = format!("{}{s1:>4.2}{}{st:>4.2}", mark(ok1), mark(okt));
        buf.set_string(nx, y, &nums, theme.text());
        for (k, ok) in [(0u16, ok1), (5, okt)] {
            if !ok {
                buf.set_string(nx + k, y, "~", theme.warn());
            }
        }
        let (dtext, dstyle) = match delta {
            Some(d) if d.abs() < 0.005 => (format!(" {:>+5.2}", 0.0), theme.good()),
            Some(d) if d.abs() < 0.05 => (format!(" {d:>+5.2}"), theme.warn()),
            Some(d) => (format!(" {d:>+5.2}"), theme.bad()),
            None => (format!(" {:>5}", "–"), theme.dim()),
        };
        buf.set_string(nx + nums.chars().count() as u16, y, &dtext, dstyle);
    }
}

impl Widget for SobolChart<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let theme = self.theme;
        let w = area.width as usize;
        if w < NAME_W + NUM_W + 4 || area.height == 0 {
            return;
        }
        let name_w = name_width(self.inputs, w);
        let bar_w = w - name_w - NUM_W;
        let n = self.inputs.len().min(self.sobol.first.len());
        let total: Vec<f64> = (0..n)
            .map(|i| {
                self.sobol
                    .total
                    .get(i)
                    .copied()
                    .unwrap_or(self.sobol.first[i])
            })
            .collect();
        let (rows, folded) = chart_rows(&total, area.height as usize);
        let mut y = area.y;
        let bottom = area.y + area.height;
        for &i in &rows {
            if y >= bottom {
                return;
            }
            self.render_row(i, name_w, bar_w, area.x, y, buf);
            y += 1;
        }
        if folded > 0 && y < bottom {
            let rest: Vec<usize> = (0..n).filter(|i| !rows.contains(i)).collect();
            let s1: f64 = rest
                .iter()
                .map(|&i| self.sobol.first[i])
                .filter(|x| x.is_finite())
                .sum();
            let st = rest
                .iter()
                .map(|&i| total[i])
                .filter(|x| x.is_finite())
                .fold(0.0, f64::max);
            let text = format!("+{folded} more: S1 sum {s1:.2}, ST at most {st:.2}");
            buf.set_stringn(area.x, y, &text, w, theme.dim());
            y += 1;
        }
        if y >= bottom {
            return;
        }
        // Second order: the largest interactions that fit.
        let mut pairs: Vec<&((usize, usize), f64)> = self.sobol.second.iter().collect();
        pairs.sort_by(|a, b| b.1.total_cmp(&a.1));
        let sum: f64 = self.sobol.second.iter().map(|p| p.1).sum();
        let head = format!("S_ij Σ{sum:.2} ");
        buf.set_stringn(area.x, y, &head, w, theme.dim());
        let mut x = head.chars().count();
        for ((i, j), s) in pairs {
            let (Some(a), Some(b)) = (self.inputs.get(*i), self.inputs.get(*j)) else {
                continue;
            };
            let item = format!("{a}×{b} {s:.2}  ");
            let len = item.chars().count();
            if x + len > w {
                if y + 1 >= bottom {
                    break;
                }
                y += 1;
                x = name_w;
            }
            buf.set_string(area.x + x as u16, y, &item, theme.text());
            x += len;
        }
    }
}
