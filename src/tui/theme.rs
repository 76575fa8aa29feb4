//! Colours. With `NO_COLOR` set (https://no-color.org) no colour is used at all: selection and
//! emphasis fall back to reverse video and bold, faint curves to the dim attribute.

use ratatui::style::{Color, Modifier, Style};

/// The palette in use; `color: false` means no colours at all.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Theme {
    pub color: bool,
}

impl Default for Theme {
    fn default() -> Self {
        Theme { color: true }
    }
}

/// Stops of the value scale, low to high (a perceptually ordered blue-green-yellow-red ramp).
const RAMP: [(u8, u8, u8); 5] = [
    (86, 156, 214),
    (78, 201, 176),
    (181, 206, 88),
    (229, 192, 82),
    (233, 112, 92),
];

impl Theme {
    /// From the environment: no colours when `NO_COLOR` is set to anything non-empty.
    pub fn from_env() -> Theme {
        let no = std::env::var_os("NO_COLOR").is_some_and(|v| !v.is_empty());
        Theme { color: !no }
    }

    pub fn plain() -> Theme {
        Theme { color: false }
    }

    fn fg(&self, c: Color) -> Style {
        if self.color {
            Style::default().fg(c)
        } else {
            Style::default()
        }
    }

    /// The colour of a canvas line (canvas lines take a colour, not a style).
    pub fn line(&self, c: Color) -> Color {
        if self.color {
            c
        } else {
            Color::Reset
        }
    }

    pub fn text(&self) -> Style {
        Style::default()
    }
    pub fn title(&self) -> Style {
        self.fg(Color::Rgb(220, 220, 170))
            .add_modifier(Modifier::BOLD)
    }
    pub fn dim(&self) -> Style {
        if self.color {
            Style::default().fg(Color::Rgb(128, 128, 128))
        } else {
            Style::default().add_modifier(Modifier::DIM)
        }
    }
    pub fn border(&self) -> Style {
        self.fg(Color::Rgb(90, 90, 90))
    }
    pub fn border_focus(&self) -> Style {
        self.fg(Color::Rgb(86, 156, 214))
    }
    pub fn selected(&self) -> Style {
        if self.color {
            Style::default()
                .bg(Color::Rgb(38, 79, 120))
                .add_modifier(Modifier::BOLD)
        } else {
            Style::default().add_modifier(Modifier::REVERSED)
        }
    }
    pub fn group(&self) -> Style {
        self.fg(Color::Rgb(197, 134, 192))
            .add_modifier(Modifier::BOLD)
    }
    pub fn good(&self) -> Style {
        self.fg(Color::Rgb(106, 153, 85))
    }
    pub fn warn(&self) -> Style {
        self.fg(Color::Rgb(229, 192, 82))
    }
    pub fn bad(&self) -> Style {
        self.fg(Color::Rgb(244, 71, 71))
            .add_modifier(Modifier::BOLD)
    }
    pub fn key(&self) -> Style {
        self.fg(Color::Rgb(86, 156, 214))
            .add_modifier(Modifier::BOLD)
    }
    pub fn status(&self) -> Style {
        if self.color {
            Style::default().bg(Color::Rgb(37, 37, 38))
        } else {
            Style::default()
        }
    }
    pub fn tab_active(&self) -> Style {
        if self.color {
            Style::default()
                .fg(Color::Rgb(30, 30, 30))
                .bg(Color::Rgb(86, 156, 214))
                .add_modifier(Modifier::BOLD)
        } else {
            Style::default().add_modifier(Modifier::REVERSED | Modifier::BOLD)
        }
    }

    /// Curve colours: nominal run, study mean, current scan, previous scan (faint).
    pub const NOMINAL: Color = Color::Rgb(212, 212, 212);
    pub const MEAN: Color = Color::Rgb(78, 201, 176);
    pub const SCAN: Color = Color::Rgb(229, 192, 82);
    pub const PREVIOUS: Color = Color::Rgb(100, 100, 100);

    /// The background of the ± std band, if colours are on.
    pub fn band(&self) -> Option<Color> {
        self.color.then_some(Color::Rgb(33, 66, 60))
    }

    /// First-order bar, and the part of the total index beyond it.
    pub fn bar_first(&self) -> Style {
        self.fg(Color::Rgb(86, 156, 214))
    }
    pub fn bar_total(&self) -> Style {
        if self.color {
            Style::default().fg(Color::Rgb(45, 80, 110))
        } else {
            Style::default().add_modifier(Modifier::DIM)
        }
    }

    /// The colour of a value at `frac` in [0, 1] of the range shown.
    pub fn value(&self, frac: f64) -> Style {
        if !self.color || !frac.is_finite() {
            return Style::default();
        }
        let x = frac.clamp(0.0, 1.0) * (RAMP.len() - 1) as f64;
        let i = (x.floor() as usize).min(RAMP.len() - 2);
        let t = x - i as f64;
        let mix = |a: u8, b: u8| (a as f64 + t * (b as f64 - a as f64)).round() as u8;
        let (a, b) = (RAMP[i], RAMP[i + 1]);
        Style::default().fg(Color::Rgb(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2)))
    }
}
