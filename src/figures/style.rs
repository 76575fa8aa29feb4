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

/// The size and density of the files (`--size`, `--dpi`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Output {
    /// Every figure this many pixels wide and high (default: each figure's own size).
    pub size: Option<(u32, u32)>,
    /// The pixel density a PNG records (its pHYs chunk), for printing [dots per inch].
    pub dpi: Option<u32>,
}

/// Width and height a `--size` may have [px].
pub const SIZE_RANGE: std::ops::RangeInclusive<u32> = 100..=10_000;
/// Densities `--dpi` may have.
pub const DPI_RANGE: std::ops::RangeInclusive<u32> = 30..=2_400;

thread_local! {
    /// The factors (x, y) from a figure's own size to the size drawn, set by [`render`] for
    /// the time of one drawing.
    static SCALE: std::cell::Cell<(f64, f64)> = const { std::cell::Cell::new((1.0, 1.0)) };
}

/// Restores the scale of 1 when a drawing ends (also on an error).
struct ScaleGuard;

impl Drop for ScaleGuard {
    fn drop(&mut self) {
        SCALE.with(|s| s.set((1.0, 1.0)));
    }
}

fn scaled(v: u32, k: f64) -> u32 {
    ((f64::from(v) * k).round() as u32).max(1)
}

/// A length of the figure's own size [px] at the size drawn (text, margins, marks: the
/// smaller of the two factors, so that nothing outgrows the figure).
pub fn px(v: u32) -> u32 {
    SCALE.with(|s| {
        let (kx, ky) = s.get();
        scaled(v, kx.min(ky))
    })
}

/// A horizontal length of the figure's own size at the width drawn.
pub fn sx(v: u32) -> u32 {
    SCALE.with(|s| scaled(v, s.get().0))
}

/// A vertical length of the figure's own size at the height drawn.
pub fn sy(v: u32) -> u32 {
    SCALE.with(|s| scaled(v, s.get().1))
}

/// The margin around every figure [px at its own size]: the title sits below it.
pub const MARGIN: u32 = 16;

/// `root` less the margin, with `title` at its top in `size` px.
pub fn titled<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    size: u32,
) -> Result<DrawingArea<DB, Shift>, FiguresError> {
    let m = px(MARGIN);
    root.margin(m, m, m, m).titled(title, font(size)).de()
}

/// A tick label on an axis spanning `span`: three significant digits of the span at most,
/// trailing zeros dropped (`2`, not `2.00`), never `-0`.
pub fn tick(v: f64, span: f64) -> String {
    let span = span.abs();
    let digits = if span > 0.0 && span.is_finite() {
        (2.0 - span.log10().floor()).clamp(0.0, 6.0) as usize
    } else {
        2
    };
    let s = format!("{v:.digits$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

/// Writes `dpi` into the PNG at `path` as its pHYs chunk (pixels per metre), after IHDR.
fn set_png_dpi(path: &Path, dpi: u32) -> Result<(), String> {
    let mut b = std::fs::read(path).map_err(|e| e.to_string())?;
    // Signature (8), IHDR: length (4), type (4), data (13), CRC (4).
    if b.len() < 33 || &b[12..16] != b"IHDR" {
        return Err("not a PNG with its IHDR first".into());
    }
    let ppm = (f64::from(dpi) / 0.0254).round() as u32;
    let mut chunk = b"pHYs".to_vec();
    chunk.extend(ppm.to_be_bytes());
    chunk.extend(ppm.to_be_bytes());
    chunk.push(1); // unit: the metre
    let mut out = 9u32.to_be_bytes().to_vec();
    out.extend(&chunk);
    out.extend(crc32(&chunk).to_be_bytes());
    b.splice(33..33, out);
    std::fs::write(path, b).map_err(|e| e.to_string())
}

/// The CRC-32 of PNG chunks (ISO 3309, polynomial 0xEDB88320, reflected).
fn crc32(bytes: &[u8]) -> u32 {
    let mut c = 0xFFFF_FFFFu32;
    for &byte in bytes {
        c ^= u32::from(byte);
        for _ in 0..8 {
            c = if c & 1 == 1 {
                0xEDB8_8320 ^ (c >> 1)
            } else {
                c >> 1
            };
        }
    }
    !c
}

/// Draws `fig` into `path` as SVG or PNG, at `output.size` if given (lengths and text scaled
/// from the figure's own size), a PNG with `output.dpi`.
pub fn render<F: Figure>(
    fig: &F,
    path: &Path,
    format: ImageFormat,
    output: Output,
) -> Result<(), FiguresError> {
    register_font()?;
    let own = fig.size();
    let size = output.size.unwrap_or(own);
    SCALE.with(|s| {
        s.set((
            f64::from(size.0) / f64::from(own.0),
            f64::from(size.1) / f64::from(own.1),
        ))
    });
    let _guard = ScaleGuard;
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
            drop(root);
            if let Some(dpi) = output.dpi {
                set_png_dpi(path, dpi).map_err(io)?;
            }
        }
    }
    Ok(())
}

/// Text style of `size` px (at the figure's own size) in the figures' font.
pub fn font(size: u32) -> TextStyle<'static> {
    (FONT, px(size)).into_font().into()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_have_the_decimals_of_their_step() {
        assert_eq!(tick(2.0, 16.0), "2");
        assert_eq!(tick(2.5, 16.0), "2.5");
        assert_eq!(tick(0.25, 1.0), "0.25");
        assert_eq!(tick(-0.0001, 2.0), "0");
        assert_eq!(tick(100.0, 200.0), "100");
        assert_eq!(tick(0.0125, 0.05), "0.0125");
    }

    /// The CRC of "IEND" (every PNG ends with it: AE 42 60 82).
    #[test]
    fn png_crc_of_iend() {
        assert_eq!(crc32(b"IEND"), 0xAE42_6082);
    }
}
