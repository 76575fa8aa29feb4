//! Converged or not: every statistic of a study judged by a hold-out error and a level change
//! it computes itself (issue 19 §1).
//!
//! # What is compared
//!
//! A study's statistics at level L are those of the chaos fitted on the level-L grid, of the
//! order the study uses there ([`StatsContext::projector`]: the case's order, or the largest
//! order the level-L grid integrates exactly). The verdict on them judges the step from level
//! L - 1 to level L, both known as soon as level L is complete (when its statistics are shown):
//!
//! ```text
//! hold-out   e = RMS_k( u_{L-1}(xi_k) - y_k ) / sd_L       k: the points level L adds
//! changes    |E_{L-1} - E_L|, |sd_{L-1} - sd_L|, |S_{i,L-1} - S_{i,L}|, |S_Ti,...|, ...
//! ```
//!
//! `u_{L-1}` never saw the new points (nested grids: no extra run), so `e` is an out-of-sample
//! error ([`crate::uq::holdout`]). It is taken relative to the standard deviation `sd_L` of the
//! quantity at the finer level, not to the RMS of the values: the Sobol' indices are fractions
//! of the variance, and an error `e sd` leaves about `e^2` of the variance misplaced, whatever
//! the mean; relative to the RMS of the values (dominated by the mean, e.g. a 95 mmHg mean
//! pressure that varies by 3 mmHg) the same error would look 30 times smaller. The finer
//! level's `sd` is the better estimate of the spread (the coarser one misses what it cannot
//! resolve). The verdict is conservative: it judges the level-(L-1) chaos, and the level-L one
//! is expected to be no worse.
//!
//! # Thresholds (stated before any result; [`Thresholds::DEFAULT`])
//!
//! | check | converged when | source |
//! |---|---|---|
//! | mean | `|dE| <= 0.01 |E_L|` | PAPER_FINDINGS readings table, "converged / not modified significantly" |
//! | std | `|dsd| <= 0.05 sd_L` | same |
//! | first-order S_i | `max_i |dS_i| <= 0.05` | same |
//! | total S_Ti | `max_i |dS_Ti| <= 0.05` | same |
//! | second-order S_ij | `max_ij |dS_ij| <= 0.05` | the index tolerance above, applied to the other indices shown |
//! | correlation | `max_i |drho_i| <= 0.05` | same |
//! | hold-out | `e <= 0.10` | chosen here, see below |
//!
//! Why 0.10 for the hold-out error: an error of `e sd` misplaces about `e^2` of the variance,
//! 1 % at `e = 0.1`, a fifth of the 0.05 tolerance on the indices, leaving room for the
//! aliasing of the coefficients (which shifts an index by up to `2 e sqrt(S)`) and for the
//! hold-out points being few and on the grid's faces. At `e = 0.22` the misplaced variance
//! alone would use the whole index tolerance.
//!
//! A statistic is converged when its own change and the hold-out error both pass; an output
//! (artery or group x quantity) is converged when every check passes. An output whose finer
//! level has `sd <= 1e-9 |E|` ([`CONSTANT_RELATIVE_STD`], e.g. the amplification at its own
//! reference artery, exactly 1) is constant: its indices are ratios of round-off, so it is
//! reported as [`Verdict::Constant`] instead of being judged (its hold-out error is then
//! relative to `|E|`). A non-finite value (e.g. RM where no forward wave exists) makes every
//! check fail, never pass silently.

mod index;
mod report;

pub use index::{IndexVerdict, IndexVerdicts, SobolIndex};
pub use report::{failing_checks, Status, StudyConvergence};

use super::stats::{PointResult, StatsContext};
use super::Qoi;
use crate::uq::holdout::holdout_rms;
use crate::uq::pce::Projector;
use crate::uq::{OutputStatistics, Pce, SparseGrid, StatisticsDiff, UqError};
use serde::Serialize;

/// An output whose standard deviation is at most this fraction of its |mean| is constant.
pub const CONSTANT_RELATIVE_STD: f64 = 1e-9;

/// The thresholds of the verdict (module docs).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Thresholds {
    /// Hold-out RMS error relative to the finer level's std.
    pub holdout: f64,
    /// Mean change relative to the finer level's |mean|.
    pub mean: f64,
    /// Std change relative to the finer level's std.
    pub std: f64,
    /// Largest change of a first-order index.
    pub first: f64,
    /// Largest change of a second-order index.
    pub second: f64,
    /// Largest change of a total index.
    pub total: f64,
    /// Largest change of a correlation with an input.
    pub correlation: f64,
}

impl Thresholds {
    /// The thresholds stated in the module docs.
    pub const DEFAULT: Thresholds = Thresholds {
        holdout: 0.10,
        mean: 0.01,
        std: 0.05,
        first: 0.05,
        second: 0.05,
        total: 0.05,
        correlation: 0.05,
    };

    /// The threshold of one check.
    pub fn of(&self, c: Check) -> f64 {
        match c {
            Check::Holdout => self.holdout,
            Check::Mean => self.mean,
            Check::Std => self.std,
            Check::First => self.first,
            Check::Second => self.second,
            Check::Total => self.total,
            Check::Correlation => self.correlation,
        }
    }
}

impl Default for Thresholds {
    fn default() -> Self {
        Thresholds::DEFAULT
    }
}

/// One test of the verdict.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Check {
    Holdout,
    Mean,
    Std,
    First,
    Second,
    Total,
    Correlation,
}

impl Check {
    pub const ALL: [Check; 7] = [
        Check::Holdout,
        Check::Mean,
        Check::Std,
        Check::First,
        Check::Second,
        Check::Total,
        Check::Correlation,
    ];

    /// Short name (reports, JSON).
    pub fn name(self) -> &'static str {
        match self {
            Check::Holdout => "holdout",
            Check::Mean => "mean",
            Check::Std => "std",
            Check::First => "first",
            Check::Second => "second",
            Check::Total => "total",
            Check::Correlation => "correlation",
        }
    }

    /// What the value of the check is, in words.
    pub fn describe(self) -> &'static str {
        match self {
            Check::Holdout => "hold-out RMS error / std",
            Check::Mean => "mean change / |mean|",
            Check::Std => "std change / std",
            Check::First => "largest first-order index change",
            Check::Second => "largest second-order index change",
            Check::Total => "largest total index change",
            Check::Correlation => "largest correlation change",
        }
    }
}

/// The verdict on a statistic or an output.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    Converged,
    NotConverged,
    /// The output does not vary (std <= [`CONSTANT_RELATIVE_STD`] |mean|): nothing to judge.
    Constant,
}

impl Verdict {
    /// `yes`, `no` or `constant`.
    pub fn word(self) -> &'static str {
        match self {
            Verdict::Converged => "yes",
            Verdict::NotConverged => "no",
            Verdict::Constant => "constant",
        }
    }

    fn of(pass: bool) -> Verdict {
        if pass {
            Verdict::Converged
        } else {
            Verdict::NotConverged
        }
    }
}

/// The step of one output (artery or group x quantity) from a level to the next.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OutputConvergence {
    /// RMS residual of the coarser level's chaos at the points the finer level adds (the
    /// output's SI unit).
    pub holdout_rms: f64,
    /// `holdout_rms` relative to the finer level's std (to its |mean| if constant).
    pub holdout: f64,
    /// The change of every statistic (coarser against finer).
    pub change: StatisticsDiff,
    /// |mean| at the finer level (the scale of the mean check).
    pub mean_abs: f64,
    /// `|S_i(coarse) - S_i(fine)|` per input (the largest is `change.first`).
    pub first_by_input: Vec<f64>,
    /// `|S_Ti(coarse) - S_Ti(fine)|` per input (the largest is `change.total`).
    pub total_by_input: Vec<f64>,
    /// The finer level's std is at most [`CONSTANT_RELATIVE_STD`] of its |mean|.
    pub constant: bool,
}

/// `x / scale`, 0 for 0 / 0 and infinite for x / 0 (x > 0); NaN stays NaN.
fn ratio(x: f64, scale: f64) -> f64 {
    if scale > 0.0 {
        x / scale
    } else if x == 0.0 {
        0.0
    } else {
        x / 0.0
    }
}

fn abs_diff(a: &[f64], b: &[f64]) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).collect()
}

impl OutputConvergence {
    /// The step from `coarse` to `fine` statistics, with the coarser chaos's RMS residual at
    /// the finer level's new points.
    pub fn new(coarse: &OutputStatistics, fine: &OutputStatistics, holdout_rms: f64) -> Self {
        let mean_abs = fine.mean.abs();
        let constant = fine.std <= CONSTANT_RELATIVE_STD * mean_abs;
        let scale = if constant { mean_abs } else { fine.std };
        OutputConvergence {
            holdout_rms,
            holdout: ratio(holdout_rms, scale),
            change: StatisticsDiff::between(coarse, fine),
            mean_abs,
            first_by_input: abs_diff(&coarse.first, &fine.first),
            total_by_input: abs_diff(&coarse.total, &fine.total),
            constant,
        }
    }

    /// The value a check compares with its threshold.
    pub fn value(&self, c: Check) -> f64 {
        match c {
            Check::Holdout => self.holdout,
            Check::Mean => ratio(self.change.mean, self.mean_abs),
            Check::Std => self.change.std_relative,
            Check::First => self.change.first,
            Check::Second => self.change.second,
            Check::Total => self.change.total,
            Check::Correlation => self.change.correlation,
        }
    }

    /// Whether a check passes (a NaN value never does).
    pub fn passes(&self, c: Check, th: &Thresholds) -> bool {
        self.value(c) <= th.of(c)
    }

    /// The verdict on one statistic: its own check and the hold-out error (for
    /// [`Check::Holdout`], the hold-out error alone).
    pub fn verdict(&self, statistic: Check, th: &Thresholds) -> Verdict {
        if self.constant {
            return Verdict::Constant;
        }
        Verdict::of(self.passes(Check::Holdout, th) && self.passes(statistic, th))
    }

    /// The verdict on the first-order (`total = false`) or total index of one input.
    pub fn index_verdict(&self, input: usize, total: bool, th: &Thresholds) -> Verdict {
        if self.constant {
            return Verdict::Constant;
        }
        let (v, t) = if total {
            (&self.total_by_input, th.total)
        } else {
            (&self.first_by_input, th.first)
        };
        let change = v.get(input).copied().unwrap_or(f64::NAN);
        Verdict::of(self.passes(Check::Holdout, th) && change <= t)
    }

    /// The verdict on the whole output: every check.
    pub fn overall(&self, th: &Thresholds) -> Verdict {
        if self.constant {
            return Verdict::Constant;
        }
        Verdict::of(Check::ALL.iter().all(|&c| self.passes(c, th)))
    }

    /// The failed checks, with their values and thresholds, in [`Check::ALL`] order (empty
    /// for a constant output).
    pub fn failures(&self, th: &Thresholds) -> Vec<(Check, f64, f64)> {
        if self.constant {
            return Vec::new();
        }
        Check::ALL
            .iter()
            .filter(|&&c| !self.passes(c, th))
            .map(|&c| (c, self.value(c), th.of(c)))
            .collect()
    }

    /// The failed checks as text, e.g. `hold-out RMS error / std 0.23 > 0.1`.
    pub fn explain(&self, th: &Thresholds) -> String {
        self.failures(th)
            .iter()
            .map(|(c, v, t)| format!("{} {v:.3} > {t}", c.describe()))
            .collect::<Vec<_>>()
            .join("; ")
    }
}

/// One level's fit: what [`Step`] compares.
#[derive(Clone, Debug)]
pub struct Fit {
    pub level: usize,
    pub order: usize,
    /// Grid points of the level (a prefix of the target grid).
    pub points: usize,
    pub pce: Pce,
    pub statistics: Vec<OutputStatistics>,
}

/// The step from one complete level to the next, for every output.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Step {
    pub from_level: usize,
    pub from_order: usize,
    pub from_points: usize,
    pub level: usize,
    pub order: usize,
    pub points: usize,
    /// One entry per output column.
    pub outputs: Vec<OutputConvergence>,
}

impl Step {
    /// The points of the hold-out set (those the finer level adds).
    pub fn holdout_points(&self) -> usize {
        self.points - self.from_points
    }
}

/// Chooses the projector of a level: `Ok(None)` to skip the level (e.g. an order it does not
/// integrate exactly).
pub type ProjectorRule<'a> = dyn Fn(usize) -> Result<Option<(usize, Projector)>, UqError> + 'a;

/// The fit of every complete level of `rows` (`rows[k]`: the output vector of point k of
/// `grid`, the target grid, or `None` if it did not run or failed) that `rule` accepts.
pub fn fits(
    grid: &SparseGrid,
    rows: &[Option<&[f64]>],
    n_outputs: usize,
    rule: &ProjectorRule<'_>,
) -> Result<Vec<Fit>, UqError> {
    let mut out = Vec::new();
    for level in 1..=grid.level() {
        let n = grid.new_at_level(level).end;
        if rows.len() < n || rows[..n].iter().any(Option::is_none) {
            break;
        }
        let Some((order, projector)) = rule(level)? else {
            continue;
        };
        let mat =
            faer::Mat::<f64>::from_fn(n, n_outputs, |k, j| rows[k].map_or(f64::NAN, |r| r[j]));
        let pce = projector.project(mat.as_ref())?;
        let statistics = pce.statistics();
        out.push(Fit {
            level,
            order,
            points: n,
            pce,
            statistics,
        });
    }
    Ok(out)
}

/// The steps between consecutive fitted levels (l - 1, l): the hold-out error of the level
/// l - 1 chaos at the points level l adds, and the change of every statistic.
pub fn steps(
    grid: &SparseGrid,
    rows: &[Option<&[f64]>],
    fits: &[Fit],
) -> Result<Vec<Step>, UqError> {
    let d = grid.dim();
    let mut out = Vec::new();
    for pair in fits.windows(2) {
        let (a, b) = (&pair[0], &pair[1]);
        if b.level != a.level + 1 {
            continue;
        }
        let new = grid.new_at_level(b.level);
        let m = a.pce.n_outputs();
        let values = faer::Mat::<f64>::from_fn(new.len(), m, |k, j| {
            rows[new.start + k].map_or(f64::NAN, |r| r[j])
        });
        let pts = &grid.points()[new.start * d..new.end * d];
        let rms = holdout_rms(&a.pce, pts, values.as_ref())?;
        let outputs = (0..m)
            .map(|o| OutputConvergence::new(&a.statistics[o], &b.statistics[o], rms[o]))
            .collect();
        out.push(Step {
            from_level: a.level,
            from_order: a.order,
            from_points: a.points,
            level: b.level,
            order: b.order,
            points: b.points,
            outputs,
        });
    }
    Ok(out)
}

/// The output vectors of point results (`None` for a missing or failed point).
pub fn rows_of(points: &[PointResult]) -> Vec<Option<&[f64]>> {
    points
        .iter()
        .map(|p| match p {
            PointResult::Ok(v) => Some(v.as_slice()),
            PointResult::Missing | PointResult::Failed(_) => None,
        })
        .collect()
}

/// The steps of a study's statistics, with the order rule of its report
/// ([`StatsContext::projector`]), for every pair of consecutive complete levels.
pub fn study_steps(ctx: &StatsContext, points: &[PointResult]) -> Result<Vec<Step>, UqError> {
    let rows = rows_of(points);
    let rule = |l: usize| ctx.projector(l).map(Some);
    let fits = fits(&ctx.grid, &rows, ctx.n_outputs(), &rule)?;
    steps(&ctx.grid, &rows, &fits)
}

/// The step into the last complete level (the level a report shows), with the study's order
/// rule; `None` when fewer than two levels are complete. Fits those two levels only.
pub fn last_step(ctx: &StatsContext, points: &[PointResult]) -> Result<Option<Step>, UqError> {
    let rows = rows_of(points);
    let complete = (1..=ctx.grid.level())
        .take_while(|&l| {
            let n = ctx.points_at(l);
            rows.len() >= n && rows[..n].iter().all(Option::is_some)
        })
        .last();
    let Some(top) = complete.filter(|&l| l >= 2) else {
        return Ok(None);
    };
    let rule = |l: usize| {
        if l + 1 >= top {
            ctx.projector(l).map(Some)
        } else {
            Ok(None)
        }
    };
    let fits = fits(&ctx.grid, &rows, ctx.n_outputs(), &rule)?;
    Ok(steps(&ctx.grid, &rows, &fits)?.pop())
}

/// The steps at one fixed total order: only the levels whose grid integrates that order's
/// basis exactly (discrete Gram test) are fitted.
pub fn fixed_order_steps(
    grid: &SparseGrid,
    rows: &[Option<&[f64]>],
    n_outputs: usize,
    order: usize,
) -> Result<Vec<Step>, UqError> {
    let rule = |l: usize| {
        let g = SparseGrid::new(grid.dim(), l, grid.rule())?;
        let p = Projector::for_grid(crate::uq::Basis::total_degree(grid.dim(), order)?, &g)?;
        Ok(p.ensure_resolved().is_ok().then_some((order, p)))
    };
    let fits = fits(grid, rows, n_outputs, &rule)?;
    steps(grid, rows, &fits)
}

/// The convergence of one quantity over the arteries at one step.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct QuantitySummary {
    pub qoi: Qoi,
    /// The step judged (from_level -> level).
    pub from_level: usize,
    pub level: usize,
    /// User id of the artery with the largest first-order or total index change, that change,
    /// which index (first or total) and of which input (case order).
    pub worst_index_artery: u32,
    pub largest_index_change: f64,
    pub largest_index: Check,
    pub largest_index_input: usize,
    /// User id of the artery with the largest relative hold-out error, and that error.
    pub worst_holdout_artery: u32,
    pub worst_holdout: f64,
    /// Arteries (of this quantity) not converged by [`OutputConvergence::overall`]; constant
    /// ones count as converged.
    pub not_converged: usize,
    pub arteries: usize,
    /// Every artery converged (or constant).
    pub converged: bool,
}

/// `(value, index)` of the largest value, NaN counting as largest (a NaN is never hidden).
fn argmax(v: impl Iterator<Item = f64>) -> (f64, usize) {
    v.enumerate()
        .fold((f64::NEG_INFINITY, 0), |(best, bi), (i, x)| {
            if x.is_nan() && !best.is_nan() || x > best {
                (x, i)
            } else {
                (best, bi)
            }
        })
}

/// Per quantity of the case: the worst arteries and the verdict at one step of the study's
/// steps ([`study_steps`]). Constant outputs are left out of the worst-artery search.
pub fn summarize(ctx: &StatsContext, step: &Step, th: &Thresholds) -> Vec<QuantitySummary> {
    let n = ctx.arteries.len();
    ctx.quantities
        .iter()
        .enumerate()
        .map(|(q, &qoi)| {
            let outs: Vec<&OutputConvergence> = (0..n)
                .map(|a| &step.outputs[ctx.artery_column(q, a)])
                .collect();
            let judged = |o: &&OutputConvergence, x: f64| if o.constant { 0.0 } else { x };
            let index_change =
                |o: &&OutputConvergence| judged(o, o.change.first.max(o.change.total));
            let (largest, a_idx) = argmax(outs.iter().map(index_change));
            let o = outs[a_idx];
            let total = o.change.total >= o.change.first || o.change.first.is_nan();
            let by_input = if total {
                &o.total_by_input
            } else {
                &o.first_by_input
            };
            let (_, input) = argmax(by_input.iter().copied());
            let (worst_holdout, h_idx) = argmax(outs.iter().map(|o| judged(o, o.holdout)));
            let not_converged = outs
                .iter()
                .filter(|o| o.overall(th) == Verdict::NotConverged)
                .count();
            QuantitySummary {
                qoi,
                from_level: step.from_level,
                level: step.level,
                worst_index_artery: ctx.arteries[a_idx].id,
                largest_index_change: largest,
                largest_index: if total { Check::Total } else { Check::First },
                largest_index_input: input,
                worst_holdout_artery: ctx.arteries[h_idx].id,
                worst_holdout,
                not_converged,
                arteries: n,
                converged: not_converged == 0,
            }
        })
        .collect()
}
