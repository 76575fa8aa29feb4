//! What every figure shares: the palette, the font, sizes, the two backends and their errors.
//!
//! Palette: Okabe & Ito (2008), "Color Universal Design", the eight colours distinguishable with
//! the common colour-vision deficiencies; sequential maps use viridis (plotters' `ViridisRGB`,
//! perceptually uniform and colour-blind safe). The nominal run is grey, as in the paper.

use super::FiguresError;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;
use std::sync::OnceLock;

/// Okabe-Ito colours in the order series take them (yellow last: weak on white).
pub const OKABE_ITO: [RGBColor; 8] = [
    RGBColor(0, 114, 178),   // blue
    RGBColor(213, 94, 0),    // vermillion
    RGBColor(0, 158, 115),   // bluish green
    RGBColor(204, 121, 167), // reddish purple
    RGBColor(230, 159, 0),   // orange
    RGBColor(86, 180, 233),  // sky blue
    RGBColor(0, 0, 0),       // black
    RGBColor(240, 228, 66),  // yellow
];

/// The nominal run and other reference lines.
pub const NOMINAL_GREY: RGBColor = RGBColor(140, 140, 140);
/// Light background bands (groups) and empty pie slices.
pub const LIGHT_GREY: RGBColor = RGBColor(225, 225, 225);

/// Colour of series `k` (cycles after eight).
pub fn colour(k: usize) -> RGBColor {
    OKABE_ITO[k % OKABE_ITO.len()]
}

/// The viridis colour of `t` in [0, 1] (clamped: the colour bar shows the range).
pub fn viridis(t: f64) -> RGBColor {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    ViridisRGB::get_color(t)
}

/// Font family name the figures ask for; registered with the embedded DejaVu Sans.
pub const FONT: &str = "sans-serif";
/// Title, axis label, tick label and legend sizes [px] for a figure about 1000 px wide.
pub const TITLE: u32 = 24;
pub const LABEL: u32 = 22;
pub const TICK: u32 = 18;
pub const LEGEND: u32 = 18;

/// DejaVu Sans 2.37 (Bitstream Vera licence, assets/fonts/LICENSE-DejaVu.txt): plotters lays
/// out text with it (both backends) and rasterises it into PNGs (ab_glyph, no system fonts).
static FONT_BYTES: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// Registers the embedded font once per process.
pub fn register_font() -> Result<(), FiguresError> {
    static DONE: OnceLock<bool> = OnceLock::new();
    let ok = *DONE.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(FiguresError::Draw(
            "the embedded DejaVu Sans font does not parse".into(),
        ))
    }
}

/// Output format of the figure files.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ImageFormat {
    /// Vector (text stays text; prints at any size).
    #[default]
    Svg,
    /// Raster, 1 px per figure unit.
    Png,
}

impl ImageFormat {
    pub fn extension(self) -> &'static str {
        match self {
            ImageFormat::Svg => "svg",
            ImageFormat::Png => "png",
        }
    }
}

/// Turns plotters' drawing errors into [`FiguresError::Draw`].
pub trait DrawResult<T> {
    fn de(self) -> Result<T, FiguresError>;
}

impl<T, E: std::error::Error + Send + Sync> DrawResult<T> for Result<T, DrawingAreaErrorKind<E>> {
    fn de(self) -> Result<T, FiguresError> {
        self.map_err(|e| FiguresError::Draw(e.to_string()))
    }
}

/// A figure: its size and how to draw it on any backend.
pub trait Figure {
    fn size(&self) -> (u32, u32);
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), FiguresError>;
}

/// Draws `fig` into `path` as SVG or PNG.
pub fn render<F: Figure>(fig: &F, path: &Path, format: ImageFormat) -> Result<(), FiguresError> {
    register_font()?;
    let size = fig.size();
    let io = |e: String| FiguresError::Write {
        path: path.display().to_string(),
        message: e,
    };
    match format {
        ImageFormat::Svg => {
            let root = SVGBackend::new(path, size).into_drawing_area();
            root.fill(&WHITE).de()?;
            fig.draw(&root)?;
            root.present().map_err(|e| io(e.to_string()))?;
        }
        ImageFormat::Png => {
            let root = BitMapBackend::new(path, size).into_drawing_area();
            root.fill(&WHITE).de()?;
            fig.draw(&root)?;
            root.present().map_err(|e| io(e.to_string()))?;
        }
    }
    Ok(())
}

/// Text style of `size` px in the figures' font.
pub fn font(size: u32) -> TextStyle<'static> {
    (FONT, size).into_font().into()
}
