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

/// `parts` joined by `sep` into lines of at most `width` characters where they fit (0: one
/// line); a part is never cut (one longer than `width` has a line of its own).
pub fn wrap_parts<S: AsRef<str>>(parts: &[S], sep: &str, width: usize) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    for p in parts {
        let p = p.as_ref();
        match lines.last_mut() {
            Some(l)
                if width == 0
                    || l.chars().count() + sep.chars().count() + p.chars().count() <= width =>
            {
                l.push_str(sep);
                l.push_str(p);
            }
            _ => lines.push(p.to_string()),
        }
    }
    lines
}
