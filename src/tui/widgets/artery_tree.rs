//! The artery tree: the network's groups (foldable) and their arteries, each row with a
//! compact figure of the selected quantity (mean ± std, coloured by where the mean lies in the
//! range over all arteries).

use super::truncate;
use crate::tui::app::{App, Row};
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::widgets::Widget;

/// Renders [`App::rows`] with the cursor kept in view.
pub struct ArteryTree<'a> {
    pub app: &'a App,
}

/// The first row shown so that `cursor` is visible, roughly centred, in `height` rows.
pub fn scroll_offset(rows: usize, cursor: usize, height: usize) -> usize {
    if rows <= height || height == 0 {
        return 0;
    }
    cursor.saturating_sub(height / 2).min(rows - height)
}

/// `mean±std` (or the mean alone) in display units.
pub fn format_figure(app: &App, mean: f64, std: Option<f64>) -> String {
    let q = app.quantity;
    match std {
        Some(s) => format!("{}±{}", q.format(mean), q.format(s)),
        None => q.format(mean),
    }
}

impl Widget for ArteryTree<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let app = self.app;
        let theme = app.theme;
        let rows = app.rows();
        let h = area.height as usize;
        let w = area.width as usize;
        if h == 0 || w < 8 {
            return;
        }
        let figures: Vec<Option<(f64, Option<f64>)>> =
            (0..app.arteries.len()).map(|v| app.figure(v)).collect();
        let (lo, hi) = figures
            .iter()
            .flatten()
            .map(|f| f.0)
            .filter(|x| x.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                (a.min(x), b.max(x))
            });
        let span = if hi > lo { hi - lo } else { 1.0 };
        let fig_w = 13.min(w.saturating_sub(10));
        let offset = scroll_offset(rows.len(), app.cursor, h);
        for (k, row) in rows.iter().skip(offset).take(h).enumerate() {
            let y = area.y + k as u16;
            let selected = offset + k == app.cursor;
            match *row {
                Row::Group(g) => {
                    let mark = if app.folded[g] { "▸" } else { "▾" };
                    let count = format!("{}", app.members[g].len());
                    let name_w = w.saturating_sub(count.len() + 3);
                    let text = format!("{mark} {}", truncate(&app.groups[g], name_w));
                    buf.set_stringn(area.x, y, &text, w, theme.group());
                    let cx = area.x + (w - count.len()) as u16;
                    buf.set_string(cx, y, &count, theme.dim());
                }
                Row::Artery(v) => {
                    let a = &app.arteries[v];
                    let name_w = w.saturating_sub(fig_w + 6);
                    let text = format!("  {:>2} {}", a.id, truncate(&a.name, name_w));
                    buf.set_stringn(area.x, y, &text, w, theme.text());
                    if let Some((m, s)) = figures[v] {
                        let f = format_figure(app, m, s);
                        let f = truncate(&f, fig_w);
                        let fx = area.x + (w - f.chars().count()) as u16;
                        buf.set_string(fx, y, &f, theme.value((m - lo) / span));
                    }
                }
            }
            if selected {
                let r = Rect::new(area.x, y, area.width, 1);
                buf.set_style(r, theme.selected());
            }
        }
    }
}
