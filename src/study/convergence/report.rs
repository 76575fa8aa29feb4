//! The convergence of a study as `pulsescope report` shows it: per quantity, the verdict on
//! the step into the last complete level (the level the report's statistics are of).
//!
//! Decisions (issue 19 §1 is silent on them):
//!
//! - The step judged is the one into the last complete level L (from L - 1, with the order
//!   rule of the report, [`StatsContext::projector`]): the statistics shown are judged, not
//!   those of a lower level.
//! - A study with fewer than two complete levels cannot be judged ([`Status::OneLevel`],
//!   [`Status::NoLevel`]): it is never reported as converged.
//! - The verdict is over the arteries only (the report's artery rows); a group's averaged
//!   quantity is a smoother function and is not the statistic a Sobol' bar of an artery shows.
//! - A quantity is converged when every artery is ([`OutputConvergence::overall`], every
//!   check of [`Thresholds`]); constant outputs count as converged and are left out of the
//!   worst-artery search.

use super::{last_step, summarize, Check, QuantitySummary, Step, Thresholds, Verdict};
use crate::study::stats::{PointResult, StatsContext};
use crate::uq::UqError;
use serde::Serialize;

/// Whether a study's statistics can be judged.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Two complete levels or more: the step into the last one is judged.
    Judged,
    /// One complete level: nothing to compare it with.
    OneLevel,
    /// No complete level: no statistics.
    NoLevel,
}

impl Status {
    /// The words a report prints.
    pub fn note(self) -> &'static str {
        match self {
            Status::Judged => "judged by the step into the last complete level",
            Status::OneLevel => "cannot be judged: one level",
            Status::NoLevel => "cannot be judged: no complete level",
        }
    }
}

/// The convergence section of a report.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StudyConvergence {
    pub status: Status,
    pub thresholds: Thresholds,
    /// The step judged (`None` unless [`Status::Judged`]).
    pub step: Option<Step>,
    /// One summary per quantity of the case, in its order (empty unless judged).
    pub quantities: Vec<QuantitySummary>,
}

impl StudyConvergence {
    /// The convergence of the study whose point results are `points`, by `th`.
    pub fn of_study(
        ctx: &StatsContext,
        points: &[PointResult],
        th: &Thresholds,
    ) -> Result<StudyConvergence, UqError> {
        let step = last_step(ctx, points)?;
        let complete = (1..=ctx.grid.level())
            .take_while(|&l| {
                let n = ctx.points_at(l);
                points.len() >= n && points[..n].iter().all(|p| matches!(p, PointResult::Ok(_)))
            })
            .count();
        let status = match (&step, complete) {
            (Some(_), _) => Status::Judged,
            (None, 0) => Status::NoLevel,
            (None, _) => Status::OneLevel,
        };
        let quantities = step
            .as_ref()
            .map_or_else(Vec::new, |s| summarize(ctx, s, th));
        Ok(StudyConvergence {
            status,
            thresholds: *th,
            step,
            quantities,
        })
    }

    /// Every quantity converged (`None` when the study cannot be judged).
    pub fn converged(&self) -> Option<bool> {
        match self.status {
            Status::Judged => Some(self.quantities.iter().all(|q| q.converged)),
            Status::OneLevel | Status::NoLevel => None,
        }
    }

    /// The thresholds as one line of text: `hold-out RMS error / std <= 0.1, ...`.
    pub fn thresholds_text(&self) -> String {
        Check::ALL
            .iter()
            .map(|&c| format!("{} <= {}", c.describe(), self.thresholds.of(c)))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// How many arteries of quantity `q` (case index) fail each check at `step`, in
/// [`Check::ALL`] order (checks no artery fails are left out).
pub fn failing_checks(
    ctx: &StatsContext,
    step: &Step,
    q: usize,
    th: &Thresholds,
) -> Vec<(Check, usize)> {
    let outs: Vec<_> = (0..ctx.arteries.len())
        .map(|a| &step.outputs[ctx.artery_column(q, a)])
        .filter(|o| o.overall(th) == Verdict::NotConverged)
        .collect();
    Check::ALL
        .iter()
        .map(|&c| (c, outs.iter().filter(|o| !o.passes(c, th)).count()))
        .filter(|&(_, n)| n > 0)
        .collect()
}
