//! Where everything is on the screen, and what a click lands on: a leaf module (it imports
//! nothing else of the workbench), so drawing ([`super::ui`]) and the mouse
//! ([`super::app::App`]) share one geometry without either calling the other.
//!
//! ```text
//! ┌ tabs ───────────────────────────────────────────────────┐  TAB_ROWS
//! ┌ left pane ─────┐┌ waveform pane ─────────────────────────┐  WAVE_SHARE of the body
//! │ tree / network ││                                        │  (at least WAVE_MIN_ROWS)
//! │                │└────────────────────────────────────────┘
//! │                │┌ lower pane: Sobol' / scan ─────────────┐
//! └────────────────┘└────────────────────────────────────────┘
//!  status bar                                                    STATUS_ROWS
//! ```
//!
//! The left pane takes [`LEFT_SHARE`] of the width, clamped to [`LEFT_MIN_W`]..=[`LEFT_MAX_W`].

use crate::preset::Layout as Schematic;
use ratatui::layout::{Constraint, Layout, Position, Rect};
use ratatui::widgets::{Block, Borders};

/// The smallest screen the workbench draws (below it, a message says so).
pub const MIN_WIDTH: u16 = 80;
pub const MIN_HEIGHT: u16 = 24;
/// Rows of the tab line and of the status bar.
pub const TAB_ROWS: u16 = 1;
pub const STATUS_ROWS: u16 = 1;
/// The left pane's share of the width (numerator, denominator) and its bounds [columns].
pub const LEFT_SHARE: (u16, u16) = (2, 5);
pub const LEFT_MIN_W: u16 = 34;
pub const LEFT_MAX_W: u16 = 48;
/// The waveform pane's share of the body's height (numerator, denominator), and its least
/// number of rows.
pub const WAVE_SHARE: (u16, u16) = (11, 20);
pub const WAVE_MIN_ROWS: u16 = 10;
/// The tab line starts one column in, and one column separates two tabs.
pub const TAB_GAP: u16 = 1;
/// How close (in cells) a click must land to an artery of the network map to select it.
pub const MAP_PICK_CELLS: f64 = 2.0;
/// The margin around the schematic in the network map, as a fraction of its extent.
pub const MAP_MARGIN: f64 = 0.04;

/// Where everything is on a screen of `area`: computed once, by [`layout`], for both drawing
/// and the mouse's hit-testing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Areas {
    pub tabs: Rect,
    /// The left pane (tree or network map) with its border, and the cells inside it.
    pub tree: Rect,
    pub tree_rows: Rect,
    pub waves: Rect,
    /// The Sobol' pane, or the scan pane in scan mode.
    pub lower: Rect,
    pub status: Rect,
}

/// The layout of a screen of `area`; `None` below [`MIN_WIDTH`] x [`MIN_HEIGHT`].
pub fn layout(area: Rect) -> Option<Areas> {
    if area.width < MIN_WIDTH || area.height < MIN_HEIGHT {
        return None;
    }
    let [tabs, body, status] = Layout::vertical([
        Constraint::Length(TAB_ROWS),
        Constraint::Min(0),
        Constraint::Length(STATUS_ROWS),
    ])
    .areas(area);
    let left_w = (area.width * LEFT_SHARE.0 / LEFT_SHARE.1).clamp(LEFT_MIN_W, LEFT_MAX_W);
    let [tree, right] =
        Layout::horizontal([Constraint::Length(left_w), Constraint::Min(0)]).areas(body);
    let wave_h = (body.height * WAVE_SHARE.0 / WAVE_SHARE.1).max(WAVE_MIN_ROWS);
    let [waves, lower] =
        Layout::vertical([Constraint::Length(wave_h), Constraint::Min(0)]).areas(right);
    Some(Areas {
        tabs,
        tree,
        tree_rows: Block::default().borders(Borders::ALL).inner(tree),
        waves,
        lower,
        status,
    })
}

/// Where each tab is drawn in the tab row `area`, given each label's width (clipped to the
/// row): [`TAB_GAP`], then each label followed by [`TAB_GAP`].
pub fn tab_rects(widths: &[u16], area: Rect) -> Vec<(usize, Rect)> {
    let mut x = area.x + TAB_GAP;
    let end = area.x + area.width;
    let mut out = Vec::new();
    for (i, &w) in widths.iter().enumerate() {
        if x >= end {
            break;
        }
        out.push((i, Rect::new(x, area.y, w.min(end - x), 1)));
        x = x.saturating_add(w + TAB_GAP);
    }
    out
}

/// The first row shown so that `cursor` is visible, roughly centred, in `height` rows.
pub fn scroll_offset(rows: usize, cursor: usize, height: usize) -> usize {
    if rows <= height || height == 0 {
        return 0;
    }
    cursor.saturating_sub(height / 2).min(rows - height)
}

/// The canvas bounds of a schematic: its bounding box with a [`MAP_MARGIN`] margin.
pub fn map_bounds(layout: &Schematic) -> ([f64; 2], [f64; 2]) {
    let ((x0, x1), (y0, y1)) = layout.bounds();
    let pad = |a: f64, b: f64| MAP_MARGIN * (b - a).max(1e-9);
    (
        [x0 - pad(x0, x1), x1 + pad(x0, x1)],
        [y0 - pad(y0, y1), y1 + pad(y0, y1)],
    )
}

/// The map's plot area in a pane `area` (all rows but the legend's).
pub fn map_plot_area(area: Rect) -> Rect {
    Rect::new(area.x, area.y, area.width, area.height.saturating_sub(1))
}

/// The artery nearest to the centre of cell (`col`, `row`) of `plot`, within
/// [`MAP_PICK_CELLS`] cells.
pub fn artery_at(layout: &Schematic, ids: &[u32], plot: Rect, col: u16, row: u16) -> Option<usize> {
    if plot.width == 0 || plot.height == 0 || !plot.contains((col, row).into()) {
        return None;
    }
    let (bx, by) = map_bounds(layout);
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
    best.filter(|(d, _)| *d <= MAP_PICK_CELLS).map(|(_, v)| v)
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

/// What a click at (`x`, `y`) lands on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Hit {
    /// The tab of case `i`.
    Tab(usize),
    /// Row `i` of the tree's rows.
    TreeRow(usize),
    /// The left pane, but no row (its border, or below the last row; in the network view,
    /// away from every artery).
    Tree,
    /// Artery `v` in the network view.
    Artery(usize),
    Elsewhere,
}

impl Hit {
    /// Whether the hit is in the left pane (where the wheel moves the tree's cursor).
    pub fn in_tree(self) -> bool {
        match self {
            Hit::Tree | Hit::TreeRow(_) | Hit::Artery(_) => true,
            Hit::Tab(_) | Hit::Elsewhere => false,
        }
    }
}

/// What the left pane shows, as far as a click cares.
#[derive(Clone, Copy, Debug)]
pub enum LeftPane<'a> {
    /// The tree: its number of rows and the cursor's row (which sets the scroll).
    Tree { rows: usize, cursor: usize },
    /// The network map: the schematic (if the network has one) and the arteries' user ids
    /// in network order.
    Map {
        schematic: Option<&'a Schematic>,
        ids: &'a [u32],
    },
}

/// Hit-testing with the rectangles of [`layout`] (the ones drawing uses): `tabs` are the tab
/// labels' widths.
pub fn hit(area: Rect, tabs: &[u16], left: LeftPane, x: u16, y: u16) -> Hit {
    let Some(a) = layout(area) else {
        return Hit::Elsewhere;
    };
    let pos = Position::new(x, y);
    if a.tabs.contains(pos) {
        return tab_rects(tabs, a.tabs)
            .into_iter()
            .find(|(_, r)| r.contains(pos))
            .map_or(Hit::Elsewhere, |(i, _)| Hit::Tab(i));
    }
    if a.tree_rows.contains(pos) {
        return match left {
            LeftPane::Map { schematic, ids } => schematic
                .and_then(|l| artery_at(l, ids, map_plot_area(a.tree_rows), x, y))
                .map_or(Hit::Tree, Hit::Artery),
            LeftPane::Tree { rows, cursor } => {
                let offset = scroll_offset(rows, cursor, a.tree_rows.height as usize);
                let i = offset + (y - a.tree_rows.y) as usize;
                if i < rows {
                    Hit::TreeRow(i)
                } else {
                    Hit::Tree
                }
            }
        };
    }
    if a.tree.contains(pos) {
        return Hit::Tree;
    }
    Hit::Elsewhere
}
