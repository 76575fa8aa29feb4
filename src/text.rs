//! Text helpers shared by the two front ends (the CLI's tables and the workbench's widgets),
//! kept below both so that neither imports the other.

/// `s` cut to `w` characters, with `…` as the last one when it was longer.
pub fn ellipsize(s: &str, w: usize) -> String {
    let n = s.chars().count();
    if n <= w {
        return s.to_string();
    }
    if w == 0 {
        return String::new();
    }
    let mut out: String = s.chars().take(w - 1).collect();
    out.push('…');
    out
}
