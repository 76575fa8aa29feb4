//! Colours, for the terminal at hand.
//!
//! The colour depth is detected once at start ([`Depth::detect`]): `NO_COLOR` set to anything
//! non-empty (<https://no-color.org>) means no colour; `COLORTERM=truecolor` (or `24bit`)
//! means 24-bit RGB; a `TERM` that ends in `-256color` means the xterm 256-colour palette;
//! anything else gets the 16 ANSI colours (the Linux console, `screen`, plain `xterm`).
//! `pulsescope tui --color auto|truecolor|256|16|never` overrides it ([`ColorChoice`]).
//!
//! Every colour of the workbench is a [`Tone`]: an RGB value together with a counterpart
//! chosen by hand in the 256-colour palette and among the 16 ANSI colours. The choice is not
//! the nearest match: at 16 colours, where the nearest match would merge colours, the
//! selection becomes white on blue, the ±std band a `░` fill, the status bar loses its
//! background (a black bar hides default-coloured text on light terminals), and the five
//! curves (nominal, mean, scan, previous, compared) take five different ANSI colours (gray,
//! light cyan, light yellow, dark gray, magenta). Without colour, selection and emphasis fall
//! back to reverse video and bold, and each curve has its own pen ([`Theme::pen`]: nominal
//! `•`, mean bold braille, scan plain braille, previous a dim `·`, a compared study's mean a
//! dim `∘`). At 16 colours the run loop writes the named colours as the 16-colour SGR codes
//! ([`super::sgr16`]).

use ratatui::style::{Color, Modifier, Style};

/// How a curve is drawn. With colour every curve is a braille line of its own colour
/// ([`Pen::Line`]); without, each curve has its own glyph or attribute ([`Theme::pen`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Pen {
    /// A braille line.
    #[default]
    Line,
    /// A braille line in bold.
    Bold,
    /// One `•` a column.
    Dots,
    /// One dim `·` a column.
    Faint,
    /// One dim `∘` a column (a compared study's curve, `--compare`).
    Ring,
}

impl Pen {
    /// The glyph of a dotted pen (`None` for the braille lines).
    pub fn dot(self) -> Option<&'static str> {
        match self {
            Pen::Dots => Some("•"),
            Pen::Faint => Some("·"),
            Pen::Ring => Some("∘"),
            Pen::Line | Pen::Bold => None,
        }
    }
}

/// How many colours the terminal shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Depth {
    /// 24-bit RGB.
    TrueColor,
    /// The xterm 256-colour palette (indices 16..=255 are the 6×6×6 cube and a gray ramp).
    Ansi256,
    /// The 16 ANSI colours (8 normal, 8 bright).
    Ansi16,
    /// No colours at all (`NO_COLOR`, `--color never`).
    None,
}

/// What `--color` asks for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ColorChoice {
    /// Detect from `NO_COLOR`, `COLORTERM` and `TERM`.
    #[default]
    Auto,
    TrueColor,
    Ansi256,
    Ansi16,
    Never,
}

impl Depth {
    /// The depth the environment variables describe (pure, for tests: pass the variables'
    /// values). `NO_COLOR` wins when non-empty; then `COLORTERM` `truecolor`/`24bit`; then a
    /// `TERM` ending in `-256color`; otherwise 16 colours.
    pub fn detect(no_color: Option<&str>, colorterm: Option<&str>, term: Option<&str>) -> Depth {
        if no_color.is_some_and(|v| !v.is_empty()) {
            return Depth::None;
        }
        let ct = colorterm.unwrap_or("").trim().to_ascii_lowercase();
        if ct == "truecolor" || ct == "24bit" {
            return Depth::TrueColor;
        }
        let term = term.unwrap_or("").trim().to_ascii_lowercase();
        if term.ends_with("-256color") || term == "256color" {
            return Depth::Ansi256;
        }
        Depth::Ansi16
    }

    /// [`Depth::detect`] on this process's environment.
    pub fn from_env() -> Depth {
        let var = |k: &str| std::env::var(k).ok();
        Depth::detect(
            var("NO_COLOR").as_deref(),
            var("COLORTERM").as_deref(),
            var("TERM").as_deref(),
        )
    }

    /// The depth for `--color`: detected for `auto`, as asked otherwise.
    pub fn choose(choice: ColorChoice) -> Depth {
        match choice {
            ColorChoice::Auto => Depth::from_env(),
            ColorChoice::TrueColor => Depth::TrueColor,
            ColorChoice::Ansi256 => Depth::Ansi256,
            ColorChoice::Ansi16 => Depth::Ansi16,
            ColorChoice::Never => Depth::None,
        }
    }
}

/// A colour of the theme at every depth: RGB, a 256-palette index, one of the 16 ANSI colours.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Tone {
    pub rgb: (u8, u8, u8),
    pub c256: u8,
    pub c16: Color,
}

const fn tone(rgb: (u8, u8, u8), c256: u8, c16: Color) -> Tone {
    Tone { rgb, c256, c16 }
}

// The palette. Index comments: the 256-colour cube entry as #rrggbb.
const TITLE: Tone = tone((220, 220, 170), 187, Color::LightYellow); // #d7d7af
const DIM: Tone = tone((128, 128, 128), 244, Color::DarkGray); // #808080
const BORDER: Tone = tone((90, 90, 90), 240, Color::DarkGray); // #585858
const ACCENT: Tone = tone((86, 156, 214), 74, Color::LightBlue); // #5fafd7
const SELECTED_BG: Tone = tone((38, 79, 120), 24, Color::Blue); // #005f87
const GROUP: Tone = tone((197, 134, 192), 176, Color::LightMagenta); // #d787d7
const GOOD: Tone = tone((106, 153, 85), 71, Color::Green); // #5faf5f
const WARN: Tone = tone((229, 192, 82), 179, Color::Yellow); // #d7af5f
const BAD: Tone = tone((244, 71, 71), 203, Color::LightRed); // #ff5f5f
const STATUS_BG: Tone = tone((37, 37, 38), 235, Color::Reset); // #262626; none at 16
const TAB_FG: Tone = tone((30, 30, 30), 234, Color::Black); // #1c1c1c
const TAB_BG: Tone = tone((86, 156, 214), 74, Color::Cyan); // #5fafd7
const BAND: Tone = tone((33, 66, 60), 23, Color::Reset); // #005f5f; a ░ fill at 16
const BAR_TOTAL: Tone = tone((45, 80, 110), 24, Color::Blue); // #005f87
const HIGHLIGHT: Tone = tone((255, 255, 255), 231, Color::White); // #ffffff
                                                                  // Negative correlations: orange against the blue of positive ones (a colour-blind-safe pair).
const NEGATIVE: Tone = tone((233, 140, 60), 208, Color::LightRed); // #ff8700
const BAND_EDGE: Tone = tone((60, 130, 118), 66, Color::Cyan); // #5f8787

/// Stops of the value scale, low to high (a perceptually ordered blue-green-yellow-red ramp),
/// with their 16-colour counterparts (five different ANSI colours).
const RAMP: [(u8, u8, u8); 5] = [
    (86, 156, 214),
    (78, 201, 176),
    (181, 206, 88),
    (229, 192, 82),
    (233, 112, 92),
];
const RAMP16: [Color; 5] = [
    Color::LightBlue,
    Color::LightCyan,
    Color::LightGreen,
    Color::Yellow,
    Color::LightRed,
];
/// The value scale in the 256-colour cube: nine steps along the same ramp
/// (#5fafd7 #5fafaf #5fd7af #87d787 #afd75f #d7d75f #d7af5f #d7875f #d75f5f).
const RAMP256: [u8; 9] = [74, 73, 79, 114, 149, 185, 179, 173, 167];

/// The palette in use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Theme {
    pub depth: Depth,
}

impl Default for Theme {
    /// Truecolor.
    fn default() -> Self {
        Theme {
            depth: Depth::TrueColor,
        }
    }
}

impl Theme {
    /// From the environment ([`Depth::from_env`]).
    pub fn from_env() -> Theme {
        Theme::at(Depth::from_env())
    }

    /// For `--color`.
    pub fn for_choice(choice: ColorChoice) -> Theme {
        Theme::at(Depth::choose(choice))
    }

    pub fn at(depth: Depth) -> Theme {
        Theme { depth }
    }

    /// No colours.
    pub fn plain() -> Theme {
        Theme::at(Depth::None)
    }

    /// Whether any colour is used.
    pub fn has_color(&self) -> bool {
        self.depth != Depth::None
    }

    /// The colour of `t` at this depth (`Color::Reset` without colours).
    pub fn color(&self, t: Tone) -> Color {
        match self.depth {
            Depth::TrueColor => Color::Rgb(t.rgb.0, t.rgb.1, t.rgb.2),
            Depth::Ansi256 => Color::Indexed(t.c256),
            Depth::Ansi16 => t.c16,
            Depth::None => Color::Reset,
        }
    }

    fn fg(&self, t: Tone) -> Style {
        if self.has_color() {
            Style::default().fg(self.color(t))
        } else {
            Style::default()
        }
    }

    /// The colour of a curve tone (the curves are [`Theme::NOMINAL`] and its siblings).
    pub fn curve(&self, t: Tone) -> Color {
        self.color(t)
    }

    /// The colour of a canvas line (canvas lines take a colour, not a style): `c` itself, or
    /// `Color::Reset` without colours.
    pub fn line(&self, c: Color) -> Color {
        if self.has_color() {
            c
        } else {
            Color::Reset
        }
    }

    pub fn text(&self) -> Style {
        Style::default()
    }
    pub fn title(&self) -> Style {
        self.fg(TITLE).add_modifier(Modifier::BOLD)
    }
    pub fn dim(&self) -> Style {
        if self.has_color() {
            self.fg(DIM)
        } else {
            Style::default().add_modifier(Modifier::DIM)
        }
    }
    pub fn border(&self) -> Style {
        self.fg(BORDER)
    }
    pub fn border_focus(&self) -> Style {
        self.fg(ACCENT)
    }
    pub fn selected(&self) -> Style {
        match self.depth {
            Depth::None => Style::default().add_modifier(Modifier::REVERSED),
            // Blue is dark on every 16-colour palette; white text keeps the row readable
            // whatever colour its figure had.
            Depth::Ansi16 => Style::default()
                .fg(Color::White)
                .bg(self.color(SELECTED_BG))
                .add_modifier(Modifier::BOLD),
            _ => Style::default()
                .bg(self.color(SELECTED_BG))
                .add_modifier(Modifier::BOLD),
        }
    }
    pub fn group(&self) -> Style {
        self.fg(GROUP).add_modifier(Modifier::BOLD)
    }
    pub fn good(&self) -> Style {
        self.fg(GOOD)
    }
    pub fn warn(&self) -> Style {
        self.fg(WARN)
    }
    pub fn bad(&self) -> Style {
        self.fg(BAD).add_modifier(Modifier::BOLD)
    }
    pub fn key(&self) -> Style {
        self.fg(ACCENT).add_modifier(Modifier::BOLD)
    }
    pub fn status(&self) -> Style {
        match self.depth {
            Depth::TrueColor | Depth::Ansi256 => Style::default().bg(self.color(STATUS_BG)),
            Depth::Ansi16 | Depth::None => Style::default(),
        }
    }
    pub fn tab_active(&self) -> Style {
        if self.has_color() {
            Style::default()
                .fg(self.color(TAB_FG))
                .bg(self.color(TAB_BG))
                .add_modifier(Modifier::BOLD)
        } else {
            Style::default().add_modifier(Modifier::REVERSED | Modifier::BOLD)
        }
    }

    /// Curve tones: nominal run, study mean, current scan, previous scan (faint).
    pub const NOMINAL: Tone = tone((212, 212, 212), 252, Color::Gray); // #d0d0d0
    pub const MEAN: Tone = tone((78, 201, 176), 79, Color::LightCyan); // #5fd7af
    pub const SCAN: Tone = tone((229, 192, 82), 179, Color::LightYellow); // #d7af5f
    pub const PREVIOUS: Tone = tone((100, 100, 100), 241, Color::DarkGray); // #626262
    /// A compared study's mean (`--compare`), faint behind the visible study's curves.
    pub const COMPARED: Tone = tone((95, 95, 135), 60, Color::Magenta); // #5f5f87

    /// How the curve of tone `t` is drawn: a braille line with colour; without colour nominal
    /// `•`, mean bold braille, scan plain braille, previous dim `·`, compared dim `∘` (the ±std
    /// band is `░`).
    pub fn pen(&self, t: Tone) -> Pen {
        if self.has_color() {
            Pen::Line
        } else if t == Theme::NOMINAL {
            Pen::Dots
        } else if t == Theme::MEAN {
            Pen::Bold
        } else if t == Theme::PREVIOUS {
            Pen::Faint
        } else if t == Theme::COMPARED {
            Pen::Ring
        } else {
            Pen::Line
        }
    }

    /// The style of a pen's cells: its colour `c` and attribute.
    pub fn pen_style(&self, pen: Pen, c: Color) -> Style {
        let st = Style::default().fg(self.line(c));
        match pen {
            Pen::Bold => st.add_modifier(Modifier::BOLD),
            Pen::Faint | Pen::Ring => st.add_modifier(Modifier::DIM),
            Pen::Line | Pen::Dots => st,
        }
    }

    /// A legend's sample of the curve of tone `t` (`━` in its colour; without colour its glyph
    /// and attribute) and its style.
    pub fn pen_sample(&self, t: Tone) -> (&'static str, Style) {
        let pen = self.pen(t);
        let text = match pen {
            _ if self.has_color() => "━",
            Pen::Line | Pen::Bold => "⠤⠤",
            Pen::Dots => "••",
            Pen::Faint => "··",
            Pen::Ring => "∘∘",
        };
        (text, self.pen_style(pen, self.curve(t)))
    }

    /// The background of the ± std band; `None` where the band is drawn as a `░` fill
    /// instead (16 colours and no colours).
    pub fn band(&self) -> Option<Color> {
        match self.depth {
            Depth::TrueColor | Depth::Ansi256 => Some(self.color(BAND)),
            Depth::Ansi16 | Depth::None => None,
        }
    }

    /// The style of the band's `░` fill where [`Theme::band`] is `None`.
    pub fn band_fill(&self) -> Style {
        self.fg(DIM)
    }

    /// First-order bar, and the part of the total index beyond it.
    pub fn bar_first(&self) -> Style {
        self.fg(ACCENT)
    }
    pub fn bar_total(&self) -> Style {
        if self.has_color() {
            self.fg(BAR_TOTAL)
        } else {
            Style::default().add_modifier(Modifier::DIM)
        }
    }

    /// The selected artery in the network view (drawn thick, so it shows without colour).
    pub fn highlight(&self) -> Color {
        self.color(HIGHLIGHT)
    }

    /// A negative bar (correlations): positive ones use [`Theme::bar_first`].
    pub fn bar_negative(&self) -> Style {
        if self.has_color() {
            self.fg(NEGATIVE)
        } else {
            Style::default().add_modifier(Modifier::DIM)
        }
    }

    /// The lines of mean ± std in the path view (a chart has no cell band).
    pub fn band_edge(&self) -> Color {
        self.color(BAND_EDGE)
    }

    /// The colour of a value at `frac` in [0, 1] of the range shown: interpolated along the
    /// ramp in RGB, the nearest of nine steps at 256 colours, of five at 16.
    pub fn value(&self, frac: f64) -> Style {
        if !self.has_color() || !frac.is_finite() {
            return Style::default();
        }
        let f = frac.clamp(0.0, 1.0);
        let step = |n: usize| ((f * (n - 1) as f64).round() as usize).min(n - 1);
        let c = match self.depth {
            Depth::Ansi256 => Color::Indexed(RAMP256[step(RAMP256.len())]),
            Depth::Ansi16 => RAMP16[step(RAMP16.len())],
            _ => {
                let x = f * (RAMP.len() - 1) as f64;
                let i = (x.floor() as usize).min(RAMP.len() - 2);
                let t = x - i as f64;
                let mix = |a: u8, b: u8| (a as f64 + t * (b as f64 - a as f64)).round() as u8;
                let (a, b) = (RAMP[i], RAMP[i + 1]);
                Color::Rgb(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
            }
        };
        Style::default().fg(c)
    }
}
