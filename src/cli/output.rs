//! Output helpers shared by the commands: aligned tables, cutting names to a column,
//! durations, number lists and the default thread count.

use crate::uq::sobol::OutputStatistics;
use std::fmt::Write;

/// Which spread statistics of one output a level's chaos defines.
///
/// A chaos of order 0 (one run: level 1) estimates the mean only: its std, Sobol' indices and
/// correlations are not estimates of 0 but undefined. An output whose variance is zero (to
/// round-off: std <= 1e-10 |mean|, e.g. AF at its own reference artery, PP / PP = 1) has a
/// std of 0 but indices and correlations of 0/0.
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
        let varies = s.variance > 0.0 && s.std > 1e-10 * s.mean.abs();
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
    }
}
