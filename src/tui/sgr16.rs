//! The terminal's writer at 16 colours: crossterm writes even the 16 named colours as
//! 256-palette indices (`ESC[38;5;14m`), which a 16-colour terminal (the Linux console, old
//! `screen`) misreads or ignores. [`TermOut`] keeps a frame until it is flushed (ratatui
//! flushes once per frame) and then rewrites every `38;5;n` / `48;5;n` with n < 16 of its SGR
//! sequences into the codes every terminal reads ([`sgr16`]): foreground 30–37 and 90–97,
//! background 40–47 and 100–107. At the other depths it writes straight through.

use std::io::{self, Write};

/// A writer that turns palette indices 0–15 into the 16-colour SGR codes when `sixteen`.
pub struct TermOut<W: Write> {
    inner: W,
    sixteen: bool,
    frame: Vec<u8>,
}

impl<W: Write> TermOut<W> {
    pub fn new(inner: W, sixteen: bool) -> Self {
        TermOut {
            inner,
            sixteen,
            frame: Vec::new(),
        }
    }
}

impl<W: Write> Write for TermOut<W> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        if self.sixteen {
            self.frame.extend_from_slice(buf);
            Ok(buf.len())
        } else {
            self.inner.write(buf)
        }
    }

    fn flush(&mut self) -> io::Result<()> {
        if !self.frame.is_empty() {
            let frame = std::mem::take(&mut self.frame);
            self.inner.write_all(&sgr16(&frame))?;
        }
        self.inner.flush()
    }
}

/// `bytes` with the palette indices 0–15 of every SGR sequence (`ESC [ params m`) written as
/// the 16-colour codes; everything else (other sequences, text, RGB and indices ≥ 16, which
/// the 16-colour theme never uses) unchanged.
pub fn sgr16(bytes: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == 0x1b && bytes.get(i + 1) == Some(&b'[') {
            let start = i + 2;
            let mut j = start;
            while j < bytes.len() && (bytes[j].is_ascii_digit() || bytes[j] == b';') {
                j += 1;
            }
            if bytes.get(j) == Some(&b'm') {
                out.extend_from_slice(b"\x1b[");
                out.extend_from_slice(rewrite_params(&bytes[start..j]).as_bytes());
                out.push(b'm');
                i = j + 1;
                continue;
            }
        }
        out.push(bytes[i]);
        i += 1;
    }
    out
}

/// The parameters of one SGR sequence (digits and `;` only) with `38;5;n` / `48;5;n`,
/// n < 16, replaced.
fn rewrite_params(params: &[u8]) -> String {
    let text = String::from_utf8_lossy(params);
    let toks: Vec<&str> = text.split(';').collect();
    let mut out: Vec<String> = Vec::with_capacity(toks.len());
    let mut k = 0;
    while k < toks.len() {
        let index = toks.get(k + 2).and_then(|n| n.parse::<u8>().ok());
        let (take, code) = match (toks[k], toks.get(k + 1).copied(), index) {
            ("38", Some("5"), Some(n)) if n < 16 => (3, Some(named(30, 90, n))),
            ("48", Some("5"), Some(n)) if n < 16 => (3, Some(named(40, 100, n))),
            ("38" | "48", Some("5"), _) => (3, None),
            ("38" | "48", Some("2"), _) => (5, None),
            _ => (1, None),
        };
        let end = (k + take).min(toks.len());
        match code {
            Some(c) => out.push(c.to_string()),
            None => out.extend(toks[k..end].iter().map(|t| t.to_string())),
        }
        k = end;
    }
    out.join(";")
}

/// The SGR code of palette colour `n` (0–7 normal from `normal`, 8–15 bright from `bright`).
fn named(normal: u8, bright: u8, n: u8) -> u8 {
    if n < 8 {
        normal + n
    } else {
        bright + (n - 8)
    }
}

#[cfg(test)]
mod tests {
    use super::sgr16;

    fn s(b: &[u8]) -> String {
        String::from_utf8_lossy(&sgr16(b)).into_owned()
    }

    #[test]
    fn palette_indices_below_16_become_the_16_colour_codes() {
        // Reference: ECMA-48 SGR, 30-37/40-47 normal and the aixterm 90-97/100-107 bright.
        assert_eq!(s(b"\x1b[38;5;14;48;5;4mA"), "\x1b[96;44mA");
        assert_eq!(s(b"\x1b[38;5;8m\x1b[48;5;15m"), "\x1b[90m\x1b[107m");
        assert_eq!(s(b"\x1b[38;5;0;48;5;7m"), "\x1b[30;47m");
        // Resets, attributes, other sequences and text are untouched.
        assert_eq!(
            s(b"\x1b[39;49m\x1b[1m\x1b[2;5Hx"),
            "\x1b[39;49m\x1b[1m\x1b[2;5Hx"
        );
        // 256-colour indices and RGB keep their form (their numbers are not colours).
        assert_eq!(s(b"\x1b[38;5;79m"), "\x1b[38;5;79m");
        assert_eq!(s(b"\x1b[38;2;38;5;10m"), "\x1b[38;2;38;5;10m");
        // A sequence cut at the end of the frame is kept as it is.
        assert_eq!(s(b"x\x1b[38;5"), "x\x1b[38;5");
    }
}
