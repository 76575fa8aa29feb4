//! One comparison of a number with a threshold, the sub-points and findings built from them,
//! and the statistics the criteria use (set means, Spearman's rank correlation, percentiles).
//!
//! ```text
//! margin = value - threshold            (>, >=)     pass: margin > 0 (>), margin >= 0 (>=)
//! margin = threshold - value            (<, <=)     pass: margin > 0 (<), margin >= 0 (<=)
//! margin = min(value - lo, hi - value)  (in [lo, hi], in (lo, hi])
//! ```
//! A margin is the signed distance to the threshold in the compared number's unit: positive
//! when the comparison holds, negative when it fails. A NaN never passes.

use serde::{Serialize, Serializer};

/// A comparison of [`PAPER_FINDINGS.md`]'s criteria ("larger", "lower", "> 0" are strict).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Op {
    Gt(f64),
    Ge(f64),
    Lt(f64),
    Le(f64),
    /// `lo <= value <= hi`.
    Within(f64, f64),
    /// `lo < value <= hi`.
    AboveUpTo(f64, f64),
}

impl Op {
    /// The comparison's sign as printed: `>`, `>=`, `<`, `<=`, `in [..]`, `in (..]`.
    pub fn symbol(self) -> &'static str {
        match self {
            Op::Gt(_) => ">",
            Op::Ge(_) => "≥",
            Op::Lt(_) => "<",
            Op::Le(_) => "≤",
            Op::Within(..) => "in [,]",
            Op::AboveUpTo(..) => "in (,]",
        }
    }

    /// `(margin, pass)` of `value` (see the module docs).
    pub fn judge(self, value: f64) -> (f64, bool) {
        let (m, pass) = match self {
            Op::Gt(t) => (value - t, value > t),
            Op::Ge(t) => (value - t, value >= t),
            Op::Lt(t) => (t - value, value < t),
            Op::Le(t) => (t - value, value <= t),
            Op::Within(lo, hi) => ((value - lo).min(hi - value), lo <= value && value <= hi),
            Op::AboveUpTo(lo, hi) => ((value - lo).min(hi - value), lo < value && value <= hi),
        };
        (m, pass && m.is_finite())
    }

    /// The threshold as a text: `0.5`, `[0.6, 0.8]`, `(0, 0.1]`.
    pub fn threshold_text(self, digits: usize) -> String {
        let f = |v: f64| super::markdown::number(v, digits);
        match self {
            Op::Gt(t) | Op::Ge(t) | Op::Lt(t) | Op::Le(t) => f(t),
            Op::Within(lo, hi) => format!("[{}, {}]", f(lo), f(hi)),
            Op::AboveUpTo(lo, hi) => format!("({}, {}]", f(lo), f(hi)),
        }
    }
}

/// One number compared with its threshold.
#[derive(Clone, Debug, PartialEq)]
pub struct Check {
    /// What the number is (`⟨S_T(PP)⟩ over UA`).
    pub what: String,
    pub value: f64,
    pub op: Op,
    /// Signed distance to the threshold (module docs).
    pub margin: f64,
    pub pass: bool,
}

impl Check {
    pub fn new(what: impl Into<String>, value: f64, op: Op) -> Check {
        let (margin, pass) = op.judge(value);
        Check {
            what: what.into(),
            value,
            op,
            margin,
            pass,
        }
    }
}

impl Serialize for Check {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut st = s.serialize_struct("Check", 6)?;
        st.serialize_field("what", &self.what)?;
        st.serialize_field("value", &finite(self.value))?;
        let (op, threshold): (&str, Vec<f64>) = match self.op {
            Op::Gt(t) => (">", vec![t]),
            Op::Ge(t) => (">=", vec![t]),
            Op::Lt(t) => ("<", vec![t]),
            Op::Le(t) => ("<=", vec![t]),
            Op::Within(lo, hi) => ("in [lo, hi]", vec![lo, hi]),
            Op::AboveUpTo(lo, hi) => ("in (lo, hi]", vec![lo, hi]),
        };
        st.serialize_field("op", op)?;
        match threshold.as_slice() {
            [t] => st.serialize_field("threshold", &finite(*t))?,
            both => st.serialize_field("threshold", both)?,
        }
        st.serialize_field("margin", &finite(self.margin))?;
        st.serialize_field("pass", &self.pass)?;
        st.end()
    }
}

/// JSON has no NaN or infinity: those become `null`.
fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

/// Why a sub-point (or a finding) cannot be computed from what the studies keep.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Unscorable(pub String);

impl Unscorable {
    pub fn new(why: impl Into<String>) -> Self {
        Unscorable(why.into())
    }
}

pub type Scored<T> = Result<T, Unscorable>;

/// One sub-point (a), (b), ... of a finding (id `""` when the finding has one criterion).
#[derive(Clone, Debug, PartialEq)]
pub struct SubPoint {
    pub id: &'static str,
    /// The criterion in PAPER_FINDINGS.md's words, shortened.
    pub criterion: &'static str,
    pub outcome: Scored<Vec<Check>>,
}

/// The state of a sub-point.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    Pass,
    Fail,
    NotScorable,
}

impl Status {
    pub fn word(self) -> &'static str {
        match self {
            Status::Pass => "passes",
            Status::Fail => "fails",
            Status::NotScorable => "not scorable",
        }
    }
}

impl SubPoint {
    pub fn status(&self) -> Status {
        match &self.outcome {
            Err(_) => Status::NotScorable,
            Ok(c) if !c.is_empty() && c.iter().all(|c| c.pass) => Status::Pass,
            Ok(_) => Status::Fail,
        }
    }

    /// The check that decides: the failing one with the smallest margin, or, when all pass,
    /// the passing one closest to its threshold.
    pub fn deciding(&self) -> Option<&Check> {
        let checks = self.outcome.as_ref().ok()?;
        let by_margin = |a: &&Check, b: &&Check| a.margin.total_cmp(&b.margin);
        checks
            .iter()
            .filter(|c| !c.pass)
            .min_by(by_margin)
            .or_else(|| checks.iter().min_by(by_margin))
    }
}

/// The verdict of a finding: reproduced when every scorable sub-point holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    Reproduced,
    NotReproduced,
    NotScorable,
}

impl Verdict {
    pub fn word(self) -> &'static str {
        match self {
            Verdict::Reproduced => "reproduced",
            Verdict::NotReproduced => "not reproduced",
            Verdict::NotScorable => "not scorable",
        }
    }

    /// The verdict of sub-points (pass rule of PAPER_FINDINGS.md).
    pub fn of(subs: &[SubPoint]) -> Verdict {
        let scored: Vec<Status> = subs
            .iter()
            .map(SubPoint::status)
            .filter(|s| *s != Status::NotScorable)
            .collect();
        if scored.is_empty() {
            Verdict::NotScorable
        } else if scored.iter().all(|s| *s == Status::Pass) {
            Verdict::Reproduced
        } else {
            Verdict::NotReproduced
        }
    }
}

/// Arithmetic mean (NaN for an empty slice).
pub fn mean(v: &[f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.iter().sum::<f64>() / v.len() as f64
}

/// Population variance (divisor n).
pub fn population_variance(v: &[f64]) -> f64 {
    let m = mean(v);
    mean(&v.iter().map(|x| (x - m) * (x - m)).collect::<Vec<_>>())
}

/// Ranks 1..n with ties given the average of the ranks they span.
pub fn ranks(v: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..v.len()).collect();
    order.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
    let mut r = vec![0.0; v.len()];
    let mut i = 0;
    while i < order.len() {
        let mut j = i;
        while j + 1 < order.len() && v[order[j + 1]] == v[order[i]] {
            j += 1;
        }
        let avg = (i + j) as f64 / 2.0 + 1.0;
        for &k in &order[i..=j] {
            r[k] = avg;
        }
        i = j + 1;
    }
    r
}

/// Pearson's correlation (NaN when either series is constant).
pub fn pearson(x: &[f64], y: &[f64]) -> f64 {
    let (mx, my) = (mean(x), mean(y));
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx) * (a - mx);
        syy += (b - my) * (b - my);
    }
    sxy / (sxx * syy).sqrt()
}

/// Spearman's rank correlation: Pearson's correlation of the ranks, ties averaged.
pub fn spearman(x: &[f64], y: &[f64]) -> f64 {
    pearson(&ranks(x), &ranks(y))
}

/// The p-th percentile (p in [0, 100]) by linear interpolation between the order statistics:
/// `h = (n - 1) p / 100`, `x[floor h] + (h - floor h) (x[floor h + 1] - x[floor h])`.
pub fn percentile(v: &[f64], p: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let h = (s.len() - 1) as f64 * p / 100.0;
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(s.len() - 1);
    s[lo] + (h - lo as f64) * (s[hi] - s[lo])
}

/// Largest element (NaN for an empty slice).
pub fn max(v: &[f64]) -> f64 {
    v.iter().copied().reduce(f64::max).unwrap_or(f64::NAN)
}

/// Smallest element (NaN for an empty slice).
pub fn min(v: &[f64]) -> f64 {
    v.iter().copied().reduce(f64::min).unwrap_or(f64::NAN)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, tol: f64) {
        assert!((a - b).abs() <= tol, "{a} vs {b} (tolerance {tol})");
    }

    /// Spearman with ties: x = [1, 2, 2, 3], y = [1, 3, 2, 4]. Ranks of x: 1, 2.5, 2.5, 4;
    /// of y: 1, 3, 2, 4. Pearson of the ranks by hand: mean 2.5 each; sum of products of
    /// deviations (-1.5)(-1.5) + 0 + 0 + 1.5*1.5 = 4.5; sum of squares 4.5 and 5: 4.5 /
    /// sqrt(22.5) = 0.948683 (the value `scipy.stats.spearmanr` gives).
    #[test]
    fn spearman_averages_ties() {
        assert_eq!(ranks(&[1.0, 2.0, 2.0, 3.0]), vec![1.0, 2.5, 2.5, 4.0]);
        close(
            spearman(&[1.0, 2.0, 2.0, 3.0], &[1.0, 3.0, 2.0, 4.0]),
            4.5 / 22.5f64.sqrt(),
            1e-12,
        );
        close(spearman(&[1.0, 2.0, 3.0], &[9.0, 4.0, 1.0]), -1.0, 1e-12);
    }

    /// Percentile with linear interpolation (numpy's default): [1, 2, 3, 4, 10], p = 75:
    /// h = 4 * 0.75 = 3, exactly the 4th order statistic 4; p = 90: h = 3.6, 4 + 0.6 * 6 = 7.6.
    #[test]
    fn percentile_interpolates_linearly() {
        let v = [10.0, 1.0, 3.0, 2.0, 4.0];
        close(percentile(&v, 75.0), 4.0, 1e-12);
        close(percentile(&v, 90.0), 7.6, 1e-12);
        close(percentile(&v, 50.0), 3.0, 1e-12);
        close(percentile(&[1.0, 2.0], 50.0), 1.5, 1e-12);
    }

    /// Margins are signed distances; strict comparisons fail at equality.
    #[test]
    fn margins_are_signed_and_strictness_holds() {
        let c = Check::new("x", 0.4, Op::Ge(0.5));
        close(c.margin, -0.1, 1e-12);
        assert!(!c.pass);
        assert!(!Check::new("x", 0.5, Op::Gt(0.5)).pass);
        assert!(Check::new("x", 0.5, Op::Ge(0.5)).pass);
        assert!(!Check::new("x", 0.0, Op::AboveUpTo(0.0, 0.1)).pass);
        assert!(Check::new("x", 0.1, Op::AboveUpTo(0.0, 0.1)).pass);
        let w = Check::new("x", 0.62, Op::Within(0.6, 0.8));
        close(w.margin, 0.02, 1e-12);
        assert!(!Check::new("x", f64::NAN, Op::Le(1.0)).pass);
    }
}
