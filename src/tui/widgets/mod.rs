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

/// `name` in at most `w` characters: as it is if it fits, else with its middle words cut to
/// their initial from the centre outwards (`Thoracic Aorta II` → `Thoracic A. II`: the first
/// word and the last, often a numeral or a side, stay whole), and only then cut with `…`.
pub fn abbreviate(name: &str, w: usize) -> String {
    if name.chars().count() <= w {
        return name.to_string();
    }
    let mut words: Vec<String> = name.split(' ').map(str::to_string).collect();
    let n = words.len();
    if n >= 3 {
        let centre = (n - 1) as f64 / 2.0;
        let mut middle: Vec<usize> = (1..n - 1).collect();
        middle.sort_by(|a, b| {
            (*a as f64 - centre)
                .abs()
                .total_cmp(&(*b as f64 - centre).abs())
        });
        for i in middle {
            if let Some(c) = words[i]
                .chars()
                .next()
                .filter(|_| words[i].chars().count() > 2)
            {
                words[i] = format!("{c}.");
            }
            let joined = words.join(" ");
            if joined.chars().count() <= w {
                return joined;
            }
        }
    }
    truncate(&words.join(" "), w)
}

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
