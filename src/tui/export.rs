//! A rendered buffer as SVG, for the README's screenshots (no terminal, no fonts for the
//! graphics): one `<rect>` per cell with a background colour, one `<text>` per glyph, block
//! elements (`▁…█`, `▏…▉`, `▀ ▐`, shades) drawn as rectangles and braille as dots, so bars,
//! bands and curves have no seams. Convert with `rsvg-convert -b '#1e1e1e' x.svg -o x.png`.

use ratatui::buffer::Buffer;
use ratatui::style::{Color, Modifier};
use std::fmt::Write;

/// Cell size in pixels.
pub const CELL_W: f64 = 9.0;
pub const CELL_H: f64 = 19.0;
/// The default foreground and background.
pub const FG: &str = "#d4d4d4";
pub const BG: &str = "#1e1e1e";

/// A colour as `#rrggbb`; `None` for the terminal default.
pub fn hex(c: Color) -> Option<String> {
    let rgb = match c {
        Color::Reset => return None,
        Color::Rgb(r, g, b) => (r, g, b),
        Color::Black => (0, 0, 0),
        Color::Red => (205, 49, 49),
        Color::Green => (13, 188, 121),
        Color::Yellow => (229, 229, 16),
        Color::Blue => (36, 114, 200),
        Color::Magenta => (188, 63, 188),
        Color::Cyan => (17, 168, 205),
        Color::Gray => (204, 204, 204),
        Color::DarkGray => (118, 118, 118),
        Color::LightRed => (241, 76, 76),
        Color::LightGreen => (35, 209, 139),
        Color::LightYellow => (245, 245, 67),
        Color::LightBlue => (59, 142, 234),
        Color::LightMagenta => (214, 112, 214),
        Color::LightCyan => (41, 184, 219),
        Color::White => (229, 229, 229),
        Color::Indexed(i) => {
            let v = i.saturating_mul(10);
            (v, v, v)
        }
    };
    Some(format!("#{:02x}{:02x}{:02x}", rgb.0, rgb.1, rgb.2))
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A rectangle in fractions of the cell: x, y, width, height, and its opacity.
type CellRect = (f64, f64, f64, f64, f64);

/// Rectangles that draw a block element, or None for other glyphs.
fn block_rects(ch: char) -> Option<Vec<CellRect>> {
    let c = ch as u32;
    Some(match c {
        // Lower blocks ▁..█
        0x2581..=0x2588 => {
            let f = (c - 0x2580) as f64 / 8.0;
            vec![(0.0, 1.0 - f, 1.0, f, 1.0)]
        }
        // Left blocks ▉..▏ (U+2589 seven eighths .. U+258F one eighth)
        0x2589..=0x258F => {
            let f = (0x2590 - c) as f64 / 8.0;
            vec![(0.0, 0.0, f, 1.0, 1.0)]
        }
        0x2580 => vec![(0.0, 0.0, 1.0, 0.5, 1.0)],
        0x2590 => vec![(0.5, 0.0, 0.5, 1.0, 1.0)],
        0x2591 => vec![(0.0, 0.0, 1.0, 1.0, 0.25)],
        0x2592 => vec![(0.0, 0.0, 1.0, 1.0, 0.5)],
        0x2593 => vec![(0.0, 0.0, 1.0, 1.0, 0.75)],
        _ => return None,
    })
}

/// The dots (column, row) of a braille pattern.
fn braille_dots(ch: char) -> Option<Vec<(u32, u32)>> {
    let c = ch as u32;
    if !(0x2800..=0x28FF).contains(&c) {
        return None;
    }
    let bits = c - 0x2800;
    // Dot numbering: 1 2 3 7 down the left column, 4 5 6 8 down the right.
    const POS: [(u32, u32); 8] = [
        (0, 0),
        (0, 1),
        (0, 2),
        (1, 0),
        (1, 1),
        (1, 2),
        (0, 3),
        (1, 3),
    ];
    Some(
        (0..8)
            .filter(|b| bits & (1 << b) != 0)
            .map(|b| POS[b as usize])
            .collect(),
    )
}

/// The buffer as an SVG document.
pub fn to_svg(buf: &Buffer) -> String {
    let area = buf.area;
    let (w, h) = (area.width as f64 * CELL_W, area.height as f64 * CELL_H);
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}">"#
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="{BG}"/>"#);
    let _ = writeln!(
        s,
        r#"<g font-family="DejaVu Sans Mono, monospace" font-size="15" xml:space="preserve">"#
    );
    for y in 0..area.height {
        for x in 0..area.width {
            let cell = &buf[(area.x + x, area.y + y)];
            let px = x as f64 * CELL_W;
            let py = y as f64 * CELL_H;
            let reversed = cell.modifier.contains(Modifier::REVERSED);
            let (mut fg, mut bg) = (hex(cell.fg), hex(cell.bg));
            if reversed {
                std::mem::swap(&mut fg, &mut bg);
                fg = fg.or(Some(BG.into()));
                bg = bg.or(Some(FG.into()));
            }
            if let Some(bg) = &bg {
                let _ = writeln!(
                    s,
                    r#"<rect x="{px}" y="{py}" width="{CELL_W}" height="{CELL_H}" fill="{bg}"/>"#
                );
            }
            let sym = cell.symbol();
            let Some(ch) = sym.chars().next() else {
                continue;
            };
            if ch == ' ' {
                continue;
            }
            let mut fg = fg.unwrap_or_else(|| FG.into());
            if cell.modifier.contains(Modifier::DIM) {
                fg = "#808080".into();
            }
            if let Some(rects) = block_rects(ch) {
                for (rx, ry, rw, rh, op) in rects {
                    let _ = writeln!(
                        s,
                        r#"<rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="{fg}" fill-opacity="{op}"/>"#,
                        px + rx * CELL_W,
                        py + ry * CELL_H,
                        rw * CELL_W,
                        rh * CELL_H
                    );
                }
                continue;
            }
            if let Some(dots) = braille_dots(ch) {
                for (cx, cy) in dots {
                    let _ = writeln!(
                        s,
                        r#"<circle cx="{:.2}" cy="{:.2}" r="1.5" fill="{fg}"/>"#,
                        px + (cx as f64 + 0.5) * CELL_W / 2.0,
                        py + (cy as f64 + 0.5) * CELL_H / 4.0
                    );
                }
                continue;
            }
            let bold = if cell.modifier.contains(Modifier::BOLD) {
                r#" font-weight="bold""#
            } else {
                ""
            };
            let _ = writeln!(
                s,
                r#"<text x="{px}" y="{:.2}" fill="{fg}"{bold}>{}</text>"#,
                py + CELL_H * 0.76,
                escape(sym)
            );
        }
    }
    s.push_str("</g>\n</svg>\n");
    s
}
