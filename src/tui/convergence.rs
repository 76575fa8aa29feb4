//! Converged or not, as the Sobol' pane marks it: the workbench's one use of
//! [`crate::study::convergence`] (issue 19). When a level is complete the engine calls
//! [`of_points`] with every point's result; the App keeps the [`LevelConvergence`] and the
//! pane marks each first-order and total index whose step from the previous level fails
//! [`Thresholds::DEFAULT`] (index change or hold-out error), and `?` says why.
//!
//! Everything the workbench knows about convergence goes through this file, so a change of
//! the core's API is adapted here.

use crate::analysis::qoi::PerQoi;
use crate::study::convergence::{last_step, Check, OutputConvergence, Thresholds, Verdict};
use crate::study::stats::{PointResult, StatsContext};
use crate::study::Qoi;

/// The verdicts on one output (artery × quantity) of the step into the last level.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct OutputMarks {
    /// Per input: whether its first-order index is converged (a constant output counts as
    /// converged: nothing to judge).
    pub first: Vec<bool>,
    /// Per input: whether its total index is converged.
    pub total: Vec<bool>,
    /// The failed checks as text (empty when everything passed).
    pub why: String,
}

/// The step from level `from_level` to `level` for every artery and kept quantity.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LevelConvergence {
    pub from_level: usize,
    pub level: usize,
    /// Per artery (network order), per quantity the case keeps.
    pub arteries: Vec<PerQoi<Option<OutputMarks>>>,
}

impl LevelConvergence {
    /// The marks of quantity `q` at artery `v`.
    pub fn marks(&self, v: usize, q: Qoi) -> Option<&OutputMarks> {
        self.arteries.get(v).and_then(|a| a[q].as_ref())
    }
}

/// What the help says about the marks: the thresholds, as the core states them.
pub fn help_line() -> String {
    let th = Thresholds::DEFAULT;
    format!(
        "~ after S1 or ST: not converged (change from the previous level > {} or {} > {})",
        th.first,
        Check::Holdout.describe(),
        th.holdout
    )
}

fn marks(o: &OutputConvergence, inputs: usize, th: &Thresholds) -> OutputMarks {
    let ok = |v: Verdict| match v {
        Verdict::Converged | Verdict::Constant => true,
        Verdict::NotConverged => false,
    };
    OutputMarks {
        first: (0..inputs)
            .map(|i| ok(o.index_verdict(i, false, th)))
            .collect(),
        total: (0..inputs)
            .map(|i| ok(o.index_verdict(i, true, th)))
            .collect(),
        why: o.explain(th),
    }
}

/// The verdicts of the step into the last complete level of `points` (`None` before two
/// levels are complete, or when the fit fails).
pub fn of_points(ctx: &StatsContext, points: &[PointResult]) -> Option<LevelConvergence> {
    let step = last_step(ctx, points).ok()??;
    let th = Thresholds::DEFAULT;
    let n = ctx.inputs.len();
    let arteries = (0..ctx.arteries.len())
        .map(|a| {
            PerQoi::from_fn(|q| {
                let k = ctx.quantity_index(q)?;
                step.outputs
                    .get(ctx.artery_column(k, a))
                    .map(|o| marks(o, n, &th))
            })
        })
        .collect();
    Some(LevelConvergence {
        from_level: step.from_level,
        level: step.level,
        arteries,
    })
}
