//! The workbench's widgets: each renders into a buffer area from borrowed data and nothing
//! else, so each is tested on a [`ratatui::buffer::Buffer`].

pub mod artery_tree;
pub mod network;
pub mod path;
pub mod sobol;
pub mod sobol_lower;
pub mod status;
pub mod waveform;

use crate::tui::theme::Theme;
use ratatui::text::Line;
use ratatui::widgets::{Block, BorderType, Borders};

/// A pane's frame: rounded borders in the theme's border colour, with `title`.
pub fn pane(theme: Theme, title: Line<'static>) -> Block<'static> {
    Block::default()
        .borders(Borders::ALL)
        .border_type(BorderType::Rounded)
        .border_style(theme.border())
        .title(title)
}

/// Truncates `s` to `w` characters, ending with `…` when cut.
pub use crate::text::ellipsize as truncate;

/// A left-aligned partial block of `eighths` (1..=8) eighths of a cell.
pub fn left_block(eighths: usize) -> &'static str {
    match eighths {
        0 => " ",
        1 => "▏",
        2 => "▎",
        3 => "▍",
        4 => "▌",
        5 => "▋",
        6 => "▊",
        7 => "▉",
        _ => "█",
    }
}
