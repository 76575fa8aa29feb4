//! Building blocks of the criteria: sub-points, comparisons, "the largest index", the HR grid.

use super::check::{Check, Op, Scored, SubPoint, Unscorable};
use super::scope::{View, X};
use crate::analysis::Qoi;

/// A sub-point computed by `f` (not scorable when `f` lacks data).
pub fn sub(
    id: &'static str,
    criterion: &'static str,
    f: impl FnOnce() -> Scored<Vec<Check>>,
) -> SubPoint {
    SubPoint {
        id,
        criterion,
        outcome: f(),
    }
}

/// A sub-point PAPER_FINDINGS.md marks not scorable.
pub fn never(id: &'static str, criterion: &'static str, why: &'static str) -> SubPoint {
    SubPoint {
        id,
        criterion,
        outcome: Err(Unscorable::new(why)),
    }
}

pub fn gt(what: impl Into<String>, v: f64, t: f64) -> Check {
    Check::new(what, v, Op::Gt(t))
}
pub fn ge(what: impl Into<String>, v: f64, t: f64) -> Check {
    Check::new(what, v, Op::Ge(t))
}
pub fn lt(what: impl Into<String>, v: f64, t: f64) -> Check {
    Check::new(what, v, Op::Lt(t))
}
pub fn le(what: impl Into<String>, v: f64, t: f64) -> Check {
    Check::new(what, v, Op::Le(t))
}
pub fn within(what: impl Into<String>, v: f64, lo: f64, hi: f64) -> Check {
    Check::new(what, v, Op::Within(lo, hi))
}

/// A quantity's label (`PP`, `AD`, `RM`, ...: the quantity's own).
pub fn q(qoi: Qoi) -> &'static str {
    qoi.label()
}

/// ⟨S_X(q)⟩ over `ids` for every input of the study, in its input order, with the names.
pub fn set_firsts(v: &View, qoi: Qoi, ids: &[u32]) -> Scored<Vec<(String, f64)>> {
    let n = v.study.inputs.len();
    let mut sums = vec![0.0; n];
    for &a in ids {
        let s = v.stat(qoi, a)?;
        for (k, x) in s.first.iter().enumerate() {
            sums[k] += x;
        }
    }
    Ok(v.study
        .inputs
        .iter()
        .zip(sums)
        .map(|(i, s)| (i.name.clone(), s / ids.len() as f64))
        .collect())
}

/// "`x`'s index is the largest": its value against the largest of the others (named).
pub fn largest(v: &View, what: &str, list: &[(String, f64)], x: X) -> Scored<Check> {
    let k = v.input(x)?;
    let (name, other) = list
        .iter()
        .enumerate()
        .filter(|(i, _)| *i != k)
        .map(|(_, p)| p)
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .ok_or_else(|| Unscorable::new("a study with one input"))?;
    Ok(gt(
        format!("{what}: S_{} > the next largest (S_{name})", x.label()),
        list[k].1,
        *other,
    ))
}

/// ⟨S_X(q)⟩ over `ids` is the largest of the set-mean first-order indices.
pub fn largest_over(v: &View, qoi: Qoi, ids: &[u32], x: X, set: &str) -> Scored<Check> {
    let list = set_firsts(v, qoi, ids)?;
    largest(
        v,
        &format!("set means of S({}) over {set}", q(qoi)),
        &list,
        x,
    )
}

/// ρ_s(path distance, f) over `ids`.
pub fn spearman_path(v: &View, ids: &[u32], f: impl Fn(u32) -> Scored<f64>) -> Scored<f64> {
    let d = ids.iter().map(|&a| v.path(a)).collect::<Scored<Vec<_>>>()?;
    let y = ids.iter().map(|&a| f(a)).collect::<Scored<Vec<_>>>()?;
    Ok(super::check::spearman(&d, &y))
}

/// The HR grid of PAPER_FINDINGS.md: 61 heart rates equally spaced from 58.14 to 87.21 bpm
/// and the periods T = 60 / HR clipped to `[t_low, t_high]` [s].
pub fn hr_grid(t_low: f64, t_high: f64) -> Vec<(f64, f64)> {
    (0..61)
        .map(|k| {
            let hr = 58.14 + (87.21 - 58.14) * k as f64 / 60.0;
            (hr, (60.0 / hr).clamp(t_low, t_high))
        })
        .collect()
}

/// E(q, a | HR) on the HR grid: `(HR, value)` pairs, lowest HR first.
pub fn pp_against_hr(v: &View, qoi: Qoi, id: u32) -> Scored<Vec<(f64, f64)>> {
    let t = &v.study.inputs[v.input(X::T)?];
    let grid = hr_grid(t.low, t.high);
    let ts: Vec<f64> = grid.iter().map(|g| g.1).collect();
    let vals = v.conditional_on_t(qoi, id, &ts)?;
    Ok(grid.iter().map(|g| g.0).zip(vals).collect())
}

/// Which of `ids` has the largest (`max = true`) or smallest value of `f`, and the value.
pub fn arg_extreme(ids: &[u32], f: impl Fn(u32) -> Scored<f64>, max: bool) -> Scored<(u32, f64)> {
    let mut best: Option<(u32, f64)> = None;
    for &a in ids {
        let x = f(a)?;
        let better = match best {
            None => true,
            Some((_, b)) => (max && x > b) || (!max && x < b),
        };
        if better {
            best = Some((a, x));
        }
    }
    best.ok_or_else(|| Unscorable::new("an empty artery set"))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The HR grid: 58.14 and 87.21 bpm at its ends (T = 1.03199 s, 0.68799 s -> 0.688 s, the
    /// inflow case's T range 0.86 s ± 20 %), 61 points 0.4845 bpm apart.
    #[test]
    fn hr_grid_matches_the_specification() {
        let g = hr_grid(0.688, 1.032);
        assert_eq!(g.len(), 61);
        assert!((g[0].0 - 58.14).abs() < 1e-12 && (g[60].0 - 87.21).abs() < 1e-12);
        assert!((g[0].1 - 60.0 / 58.14).abs() < 1e-12);
        assert_eq!(g[60].1, 0.688);
        assert!((g[1].0 - g[0].0 - 0.4845).abs() < 1e-12);
    }
}
