//! The verdict on one Sobol' index, for a front end that marks each bar (the workbench's
//! Sobol' pane): built once per complete level, then read per (artery, quantity, input,
//! index) without any fitting.
//!
//! ```text
//! let v = IndexVerdicts::of_study(&study.ctx, &points, &Thresholds::DEFAULT)?;   // one fit
//! v.get(artery, Qoi::Rm, input, SobolIndex::Total)  ->  IndexVerdict { converged, reason }
//! ```
//!
//! `artery` is the vessel index (network order, as [`StatsContext::arteries`] and the
//! workbench's artery lists), `input` the case's input order. The verdict is that of
//! [`OutputConvergence::index_verdict`] at the step into the last complete level: the index's
//! own change from the previous complete level at most the threshold (0.05) and the output's
//! hold-out error at most 0.10 (module docs of [`super`]). Decisions:
//!
//! - An index of a constant output (std <= 1e-9 |mean|, e.g. AF at its own reference artery)
//!   is reported not converged: its value is a ratio of round-off, so a bar of it should not
//!   look trustworthy; the reason says so.
//! - With fewer than two complete levels every index is not converged, with the reason
//!   `cannot be judged: one level`.
//! - An artery, quantity or input the study does not have gives not converged with the reason
//!   naming what is missing (never a panic).

use super::{OutputConvergence, Status, Step, Thresholds, Verdict};
use crate::analysis::Qoi;
use crate::study::stats::{PointResult, StatsContext};
use crate::uq::UqError;
use serde::Serialize;

/// Which Sobol' index of an input.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SobolIndex {
    /// First-order S1.
    First,
    /// Total ST.
    Total,
}

impl SobolIndex {
    /// `S1` or `ST`.
    pub fn symbol(self) -> &'static str {
        match self {
            SobolIndex::First => "S1",
            SobolIndex::Total => "ST",
        }
    }
}

/// The verdict on one index, with its reason in words (for the workbench's `?` text).
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct IndexVerdict {
    pub converged: bool,
    /// Why, with the numbers and thresholds: e.g. `level 4 -> 5: ST change 0.120 > 0.05;
    /// hold-out RMS error / std 0.23 > 0.1`.
    pub reason: String,
}

/// Every index verdict of a study at its last complete level.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct IndexVerdicts {
    status: Status,
    thresholds: Thresholds,
    /// `(from_level, level)` of the step judged.
    step: Option<(usize, usize)>,
    quantities: Vec<Qoi>,
    inputs: Vec<String>,
    arteries: usize,
    /// The artery columns of the step, `q * arteries + a` (empty unless judged).
    outputs: Vec<OutputConvergence>,
}

impl IndexVerdicts {
    /// The verdicts of the study whose point results are `points` (fits the last two
    /// complete levels once).
    pub fn of_study(
        ctx: &StatsContext,
        points: &[PointResult],
        th: &Thresholds,
    ) -> Result<IndexVerdicts, UqError> {
        let c = super::StudyConvergence::of_study(ctx, points, th)?;
        Ok(IndexVerdicts::from_step(ctx, c.status, c.step.as_ref(), th))
    }

    /// The verdicts of a step already computed (`status` says why there is none).
    pub fn from_step(
        ctx: &StatsContext,
        status: Status,
        step: Option<&Step>,
        th: &Thresholds,
    ) -> IndexVerdicts {
        let n = ctx.arteries.len();
        let outputs = step.map_or_else(Vec::new, |s| {
            (0..ctx.quantities.len())
                .flat_map(|q| (0..n).map(move |a| (q, a)))
                .map(|(q, a)| s.outputs[ctx.artery_column(q, a)].clone())
                .collect()
        });
        IndexVerdicts {
            status: if step.is_some() {
                Status::Judged
            } else {
                status
            },
            thresholds: *th,
            step: step.map(|s| (s.from_level, s.level)),
            quantities: ctx.quantities.clone(),
            inputs: ctx.inputs.clone(),
            arteries: n,
            outputs,
        }
    }

    /// The level whose indices are judged (`None` when they cannot be).
    pub fn level(&self) -> Option<usize> {
        self.step.map(|(_, l)| l)
    }

    /// The verdict on index `index` of input `input` (case order) for quantity `qoi` at
    /// artery `artery` (vessel index).
    pub fn get(&self, artery: usize, qoi: Qoi, input: usize, index: SobolIndex) -> IndexVerdict {
        let not = |reason: String| IndexVerdict {
            converged: false,
            reason,
        };
        let Some((from, to)) = self.step else {
            return not(self.status.note().to_string());
        };
        let Some(q) = self.quantities.iter().position(|&x| x == qoi) else {
            return not(format!("the study does not keep {}", qoi.name()));
        };
        if artery >= self.arteries {
            return not(format!(
                "artery index {artery}: the study has {}",
                self.arteries
            ));
        }
        let Some(name) = self.inputs.get(input) else {
            return not(format!(
                "input {input}: the study has {}",
                self.inputs.len()
            ));
        };
        let o = &self.outputs[q * self.arteries + artery];
        let th = &self.thresholds;
        let (changes, limit) = match index {
            SobolIndex::First => (&o.first_by_input, th.first),
            SobolIndex::Total => (&o.total_by_input, th.total),
        };
        let change = changes.get(input).copied().unwrap_or(f64::NAN);
        let label = format!("{}_{name}", index.symbol());
        let total = matches!(index, SobolIndex::Total);
        match o.index_verdict(input, total, th) {
            Verdict::Constant => not(format!(
                "level {from} -> {to}: {} is constant here (std <= 1e-9 |mean|): its indices \
                 are ratios of round-off",
                qoi.name()
            )),
            v => {
                let cmp = |x: f64, t: f64| if x <= t { "<=" } else { ">" };
                IndexVerdict {
                    converged: v == Verdict::Converged,
                    reason: format!(
                        "level {from} -> {to}: {label} change {change:.3} {} {limit}; hold-out \
                         RMS error / std {:.3} {} {}",
                        cmp(change, limit),
                        o.holdout,
                        cmp(o.holdout, th.holdout),
                        th.holdout
                    ),
                }
            }
        }
    }
}
