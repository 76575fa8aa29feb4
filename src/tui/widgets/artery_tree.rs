//! The artery tree: the network's groups (foldable) and their arteries, each row with a
//! compact figure of the selected quantity (coloured by where it lies in the range over all
//! arteries), the cursor's row highlighted and kept in view.

use super::{abbreviate, truncate};
use crate::tui::layout::scroll_offset;
use crate::tui::theme::Theme;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::widgets::Widget;

/// One row of the tree, as drawn.
#[derive(Clone, Debug, PartialEq)]
pub enum TreeLine<'a> {
    Group {
        name: &'a str,
        folded: bool,
        /// Arteries in the group.
        count: usize,
    },
    Artery {
        id: u32,
        name: &'a str,
        /// The figure's text and where its value lies in the range shown, in [0, 1].
        figure: Option<(String, f64)>,
    },
}

/// Renders every row of the tree, scrolled so that the cursor's row is visible.
pub struct ArteryTree<'a> {
    pub rows: &'a [TreeLine<'a>],
    pub cursor: usize,
    pub theme: Theme,
}

/// Width of the figure column: `mean±std` of the widest quantity.
const FIGURE_W: usize = 13;
/// Width of an artery row's prefix: two blanks, the id, a blank.
const PREFIX_W: usize = 5;

impl Widget for ArteryTree<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let theme = self.theme;
        let h = area.height as usize;
        let w = area.width as usize;
        if h == 0 || w < 8 {
            return;
        }
        let fig_w = FIGURE_W.min(w.saturating_sub(10));
        let offset = scroll_offset(self.rows.len(), self.cursor, h);
        for (k, row) in self.rows.iter().skip(offset).take(h).enumerate() {
            let y = area.y + k as u16;
            match row {
                TreeLine::Group {
                    name,
                    folded,
                    count,
                } => {
                    let mark = if *folded { "▸" } else { "▾" };
                    let count = format!("{count}");
                    let name_w = w.saturating_sub(count.len() + 3);
                    let text = format!("{mark} {}", truncate(name, name_w));
                    buf.set_stringn(area.x, y, &text, w, theme.group());
                    let cx = area.x + (w - count.len()) as u16;
                    buf.set_string(cx, y, &count, theme.dim());
                }
                TreeLine::Artery { id, name, figure } => {
                    // The name takes what the row's own figure leaves (one blank between).
                    let f = figure.as_ref().map(|(f, frac)| (truncate(f, fig_w), *frac));
                    let f_w = f.as_ref().map_or(0, |(f, _)| f.chars().count() + 1);
                    let name_w = w.saturating_sub(PREFIX_W + f_w);
                    let text = format!("  {id:>2} {}", abbreviate(name, name_w));
                    buf.set_stringn(area.x, y, &text, w, theme.text());
                    if let Some((f, frac)) = f {
                        let fx = area.x + (w - f.chars().count()) as u16;
                        buf.set_string(fx, y, &f, theme.value(frac));
                    }
                }
            }
            if offset + k == self.cursor {
                let r = Rect::new(area.x, y, area.width, 1);
                buf.set_style(r, theme.selected());
            }
        }
    }
}
