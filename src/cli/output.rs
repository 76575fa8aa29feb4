//! Output helpers shared by the commands: aligned tables, cutting names to a column,
//! durations, number lists and the default thread count.

use crate::study::convergence::CONSTANT_RELATIVE_STD;
use crate::uq::sobol::OutputStatistics;
use std::fmt::Write;

/// Which spread statistics of one output a level's chaos defines.
///
/// A chaos of order 0 (one run: level 1) estimates the mean only: its std, Sobol' indices and
/// correlations are not estimates of 0 but undefined. An output whose variance is zero (to
/// round-off: std <= 1e-9 |mean|, [`CONSTANT_RELATIVE_STD`], the threshold of the convergence
/// verdict; e.g. AF at its own reference artery, PP / PP = 1) has a std of 0 but indices and
/// correlations of 0/0.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Defined {
    pub std: bool,
    /// Sobol' indices (first, second, total) and correlations.
    pub indices: bool,
}

impl Defined {
    /// What the statistics `s` of a chaos of total order `order` define.
    pub fn of(order: usize, s: &OutputStatistics) -> Defined {
        let std = order > 0;
        let varies = s.variance > 0.0 && s.std > CONSTANT_RELATIVE_STD * s.mean.abs();
        Defined {
            std,
            indices: std && varies,
        }
    }

    /// `value` where the std is defined.
    pub fn std(self, value: f64) -> Option<f64> {
        self.std.then_some(value)
    }

    /// `value` where the indices and correlations are defined.
    pub fn index(self, value: f64) -> Option<f64> {
        self.indices.then_some(value)
    }
}

/// The mark of a value a table cannot show (undefined or not applicable).
pub const MISSING: &str = "–";

/// Appends a table with right-aligned columns as wide as their widest cell, two spaces
/// apart, header first.
pub fn write_aligned(s: &mut String, header: &[String], rows: &[Vec<String>]) {
    let mut widths: Vec<usize> = header.iter().map(|h| h.len()).collect();
    for r in rows {
        for (w, c) in widths.iter_mut().zip(r) {
            *w = (*w).max(c.len());
        }
    }
    let line = |s: &mut String, cells: &[String]| {
        let parts: Vec<String> = cells
            .iter()
            .zip(&widths)
            .map(|(c, w)| format!("{c:>w$}"))
            .collect();
        let _ = writeln!(s, "{}", parts.join("  ").trim_end());
    };
    line(s, header);
    for r in rows {
        line(s, r);
    }
}

/// A right-aligned column of a wide table: its label and one cell per row.
pub struct Column {
    pub label: String,
    pub cells: Vec<String>,
}

impl Column {
    fn width(&self) -> usize {
        self.cells
            .iter()
            .chain([&self.label])
            .map(|c| c.chars().count())
            .max()
            .unwrap_or(0)
    }
}

/// The narrowest `--columns` a wide table accepts (besides 0, no limit).
pub const MIN_COLUMNS: usize = 40;

/// The width a table fits when no `--columns` is given: the terminal's, 100 when the output
/// is not a terminal.
pub fn default_columns() -> usize {
    use std::io::IsTerminal;
    if std::io::stdout().is_terminal() {
        if let Ok((w, _)) = crossterm::terminal::size() {
            return usize::from(w).max(MIN_COLUMNS);
        }
    }
    100
}

/// `--columns N` checked: 0 (no limit) or at least [`MIN_COLUMNS`].
pub fn check_columns(n: usize) -> Result<usize, String> {
    if n == 0 || n >= MIN_COLUMNS {
        Ok(n)
    } else {
        Err(format!(
            "--columns {n}: a table line needs at least {MIN_COLUMNS} characters (id, name and \
             a value); allowed: 0 (each row on one line) or {MIN_COLUMNS} and more"
        ))
    }
}

/// The columns of `groups` in blocks of lines at most `width` characters wide (0: one
/// block), each block after the key (`key_width` characters, repeated in every block). A group
/// (e.g. every S1 column) starts a new block rather than being split when it fits in one.
pub fn blocks(key_width: usize, groups: &[Vec<Column>], width: usize) -> Vec<Vec<&Column>> {
    let fits = |used: usize, w: usize| width == 0 || used + w <= width;
    let mut out: Vec<Vec<&Column>> = Vec::new();
    let mut cur: Vec<&Column> = Vec::new();
    let mut used = key_width;
    for g in groups {
        let gw: usize = g.iter().map(|c| 1 + c.width()).sum();
        if !cur.is_empty() && !fits(used, gw) && fits(key_width, gw) {
            out.push(std::mem::take(&mut cur));
            used = key_width;
        }
        for c in g {
            let cw = 1 + c.width();
            if !cur.is_empty() && !fits(used, cw) {
                out.push(std::mem::take(&mut cur));
                used = key_width;
            }
            cur.push(c);
            used += cw;
        }
    }
    if !cur.is_empty() || out.is_empty() {
        out.push(cur);
    }
    out
}

/// Writes a wide table: per block of [`blocks`], the key header and the block's labels, then
/// per row its key and cells (right-aligned), blocks separated by an empty line. Every key
/// (header and rows) is `key_width` characters wide.
pub fn write_wide(
    out: &mut impl std::io::Write,
    key_header: &str,
    keys: &[String],
    groups: &[Vec<Column>],
    width: usize,
) -> std::io::Result<()> {
    let key_width = key_header.chars().count();
    for (b, cols) in blocks(key_width, groups, width).iter().enumerate() {
        if b > 0 {
            writeln!(out)?;
        }
        let widths: Vec<usize> = cols.iter().map(|c| c.width()).collect();
        let mut head = key_header.to_string();
        for (c, w) in cols.iter().zip(&widths) {
            let _ = write!(head, " {:>w$}", c.label);
        }
        writeln!(out, "{}", head.trim_end())?;
        for (r, key) in keys.iter().enumerate() {
            let mut line = key.clone();
            for (c, w) in cols.iter().zip(&widths) {
                let _ = write!(line, " {:>w$}", c.cells.get(r).map_or("", String::as_str));
            }
            writeln!(out, "{}", line.trim_end())?;
        }
    }
    Ok(())
}

pub use crate::text::wrap_parts;

/// A number with `digits` decimals, never `-0.00`; [`MISSING`] for `None` or a non-finite
/// value.
pub fn fixed(v: Option<f64>, digits: usize) -> String {
    match v.filter(|v| v.is_finite()) {
        None => MISSING.to_string(),
        Some(v) => {
            let s = format!("{v:.digits$}");
            if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
                s[1..].to_string()
            } else {
                s
            }
        }
    }
}

/// The first `n` characters of `s` (a column of a plain table).
pub fn truncate(s: &str, n: usize) -> String {
    s.chars().take(n).collect()
}

pub use crate::text::ellipsize;

/// A duration in seconds as `42s`, `3m07s` or `2h05m` (`?` when not finite).
pub fn fmt_secs(s: f64) -> String {
    if !s.is_finite() {
        return "?".into();
    }
    let s = s.round() as u64;
    if s >= 3600 {
        format!("{}h{:02}m", s / 3600, (s % 3600) / 60)
    } else if s >= 60 {
        format!("{}m{:02}s", s / 60, s % 60)
    } else {
        format!("{s}s")
    }
}

/// Numbers with `digits` decimals, space-separated.
pub fn join(v: &[f64], digits: usize) -> String {
    v.iter()
        .map(|x| format!("{x:.digits$}"))
        .collect::<Vec<_>>()
        .join(" ")
}

/// Worker threads when none are asked for: the available cores (at least 1).
pub fn default_threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cuts_and_durations() {
        assert_eq!(truncate("Ascending Aorta", 4), "Asce");
        assert_eq!(ellipsize("Ascending Aorta", 4), "Asc…");
        assert_eq!(ellipsize("Aorta", 5), "Aorta");
        assert_eq!(ellipsize("Aorta", 0), "");
        assert_eq!(fmt_secs(42.0), "42s");
        assert_eq!(fmt_secs(187.0), "3m07s");
        assert_eq!(fmt_secs(7500.0), "2h05m");
        assert_eq!(fmt_secs(f64::INFINITY), "?");
        assert_eq!(join(&[0.5, 0.25], 2), "0.50 0.25");
        assert_eq!(fixed(Some(-0.001), 2), "0.00");
        let parts = ["aaa".to_string(), "bb".into(), "cccc".into()];
        assert_eq!(wrap_parts(&parts, "; ", 9), ["aaa; bb", "cccc"]);
        assert_eq!(wrap_parts(&parts, "; ", 0), ["aaa; bb; cccc"]);
        assert_eq!(fixed(Some(-0.5), 2), "-0.50");
        assert_eq!(fixed(None, 2), MISSING);
        assert_eq!(fixed(Some(f64::NAN), 1), MISSING);
    }

    fn col(label: &str, w: usize) -> Column {
        Column {
            label: label.into(),
            cells: vec!["x".repeat(w)],
        }
    }

    /// Key 10 wide, columns 5 wide (6 with the gap): 40 columns hold 5 of them; a group of
    /// 3 that does not fit after 4 starts a block; a group wider than any block (7) fills
    /// the current one, then the next.
    #[test]
    fn blocks_keep_groups_and_the_width() {
        let groups = vec![
            (0..4).map(|k| col(&format!("a{k}"), 5)).collect(),
            (0..3).map(|k| col(&format!("b{k}"), 5)).collect(),
            (0..7).map(|k| col(&format!("c{k}"), 5)).collect::<Vec<_>>(),
        ];
        let labels = |b: &Vec<&Column>| b.iter().map(|c| c.label.clone()).collect::<Vec<_>>();
        let b = blocks(10, &groups, 40);
        let got: Vec<Vec<String>> = b.iter().map(labels).collect();
        assert_eq!(
            got,
            [
                vec!["a0", "a1", "a2", "a3"],
                vec!["b0", "b1", "b2", "c0", "c1"],
                vec!["c2", "c3", "c4", "c5", "c6"],
            ]
        );
        assert_eq!(blocks(10, &groups, 0).len(), 1, "0: no limit");
    }
}
