//! Whether the statistics a finding rests on are converged, by criteria applied to every
//! (study, quantity, artery) the finding reads.
//!
//! Today's criterion is the readings table's "converged" of PAPER_FINDINGS.md, on the report's
//! level-to-level change fields (this level against the previous complete one):
//!
//! ```text
//! change_first <= 0.05,  change_total <= 0.05,  change_mean <= 0.01 |E|,  change_std <= 0.05 sd
//! ```
//! The last two are compared as ratios (change_mean / |E| <= 0.01, change_std / sd <= 0.05) so
//! that the worst row over arteries and quantities is well defined. A row whose std is below
//! 1e-9 of its scale is constant by construction (AF at its own reference artery 5, AF = 1):
//! only its mean is compared.
//!
//! The second criterion is the hold-out error of every surrogate
//! ([`crate::study::convergence`]): the previous complete level's chaos evaluated at the runs
//! this level adds, RMS residual / std, at most [`Thresholds::DEFAULT`]'s `holdout` (0.10; the
//! reason for that number is in that module's docs). A constant row is not judged by it (its
//! std is round-off). A finding's statistics are converged when both criteria pass at every
//! row it reads.
//!
//! Criteria are a closed set ([`Criterion`]).

use super::check::{Check, Op};
use super::data::{Level, Stat, Studies, Tag};
use super::scope::Used;
use crate::analysis::Qoi;
use crate::study::convergence::Thresholds;
use serde::Serialize;

/// A test of convergence of one row of statistics.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Criterion {
    /// The change fields against the previous complete level (the readings table's).
    LevelChange,
    /// The hold-out error of the step into the level (RMS / std <= 0.10).
    Holdout,
}

impl Criterion {
    pub const ALL: [Criterion; 2] = [Criterion::LevelChange, Criterion::Holdout];

    pub fn name(self) -> &'static str {
        match self {
            Criterion::LevelChange => "level change",
            Criterion::Holdout => "hold-out error",
        }
    }

    /// The criterion's measures of one row as `(name, value, comparison)`; `None` when the
    /// row lacks what the criterion needs (the first complete level has no change).
    pub fn measures(self, s: &Stat) -> Option<Vec<(&'static str, f64, Op)>> {
        match self {
            Criterion::LevelChange => {
                let c = s.change.as_ref()?;
                let ratio = |d: f64, scale: f64| if d == 0.0 { 0.0 } else { d / scale };
                let mut m = vec![("change_mean/|E|", ratio(c.mean, s.mean.abs()), Op::Le(0.01))];
                if s.std > 1e-9 * s.mean.abs().max(1e-300) {
                    m.push(("change_first", c.first, Op::Le(0.05)));
                    m.push(("change_total", c.total, Op::Le(0.05)));
                    m.push(("change_std/sd", ratio(c.std, s.std), Op::Le(0.05)));
                }
                Some(m)
            }
            Criterion::Holdout => {
                let h = s.holdout?;
                if s.std > 1e-9 * s.mean.abs().max(1e-300) {
                    Some(vec![(
                        "holdout RMS/sd",
                        h,
                        Op::Le(Thresholds::DEFAULT.holdout),
                    )])
                } else {
                    Some(Vec::new())
                }
            }
        }
    }
}

/// One criterion over a set of rows: the worst row of each measure.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CriterionResult {
    pub criterion: Criterion,
    /// `None` when some row lacks the criterion's data.
    pub pass: Option<bool>,
    /// Per measure, the check at the row with the smallest margin.
    pub worst: Vec<Check>,
    /// Why it cannot be assessed.
    pub missing: Option<String>,
}

/// Every criterion over a set of rows.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Assessment {
    /// `(study, level, the level it is compared with)`.
    pub levels: Vec<(Tag, usize, Option<usize>)>,
    pub rows: usize,
    pub criteria: Vec<CriterionResult>,
    /// Every criterion passes (`None`: some cannot be assessed).
    pub converged: Option<bool>,
}

/// A finding's convergence at the scoring levels and at the highest levels read.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Convergence {
    pub scoring: Option<Assessment>,
    /// `None` when the highest level read is the scoring level of every study used.
    pub highest: Option<Assessment>,
}

/// The rows of `used`, each from the level `pick` chooses for its study.
fn rows<'a>(
    studies: &'a Studies,
    used: &[Used],
    pick: impl Fn(&'a super::data::Study) -> &'a Level,
) -> Vec<(Tag, Qoi, u32, &'a Level, Option<&'a Stat>)> {
    used.iter()
        .filter_map(|&(t, q, id)| {
            let l = pick(studies.get(t)?);
            Some((t, q, id, l, l.artery(id).and_then(|a| a.stat(q))))
        })
        .collect()
}

/// The criteria over rows given as `(study, quantity, artery, level, row)`.
pub fn assess(rows: &[(Tag, Qoi, u32, &Level, Option<&Stat>)]) -> Option<Assessment> {
    if rows.is_empty() {
        return None;
    }
    let mut levels: Vec<(Tag, usize, Option<usize>)> = rows
        .iter()
        .map(|(t, _, _, l, _)| (*t, l.level, l.previous.map(|p| p.0)))
        .collect();
    levels.sort();
    levels.dedup();
    let criteria: Vec<CriterionResult> = Criterion::ALL
        .iter()
        .map(|&c| criterion_over(c, rows))
        .collect();
    let converged = criteria
        .iter()
        .try_fold(true, |acc, r| r.pass.map(|p| acc && p));
    Some(Assessment {
        levels,
        rows: rows.len(),
        criteria,
        converged,
    })
}

fn criterion_over(
    c: Criterion,
    rows: &[(Tag, Qoi, u32, &Level, Option<&Stat>)],
) -> CriterionResult {
    let mut worst: Vec<(&'static str, Check)> = Vec::new();
    for (t, q, id, l, s) in rows {
        let Some(m) = s.and_then(|s| c.measures(s)) else {
            return CriterionResult {
                criterion: c,
                pass: None,
                worst: Vec::new(),
                missing: Some(format!(
                    "{} at A{id} of {} level {} has no {}",
                    super::criteria::q(*q),
                    t.name(),
                    l.level,
                    c.name()
                )),
            };
        };
        for (name, value, op) in m {
            let (margin, _) = op.judge(value);
            let slot = worst.iter_mut().find(|(n, _)| *n == name);
            if slot.as_ref().is_some_and(|(_, w)| !(margin < w.margin)) {
                continue;
            }
            let what = format!(
                "{name} of {} at A{id} ({} level {} vs {})",
                super::criteria::q(*q),
                t.name(),
                l.level,
                l.previous.map_or("-".into(), |p| p.0.to_string())
            );
            let chk = Check::new(what, value, op);
            match slot {
                Some(w) => w.1 = chk,
                None => worst.push((name, chk)),
            }
        }
    }
    let worst: Vec<Check> = worst.into_iter().map(|(_, c)| c).collect();
    CriterionResult {
        criterion: c,
        pass: Some(worst.iter().all(|w| w.pass)),
        worst,
        missing: None,
    }
}

/// The convergence column of a finding that read `used`.
pub fn of_finding(studies: &Studies, used: &[Used]) -> Convergence {
    let scoring = assess(&rows(studies, used, |s| s.scoring()));
    let same = used.iter().all(|&(t, _, _)| {
        studies
            .get(t)
            .is_none_or(|s| s.highest().level == s.scoring().level)
    });
    let highest = if same {
        None
    } else {
        assess(&rows(studies, used, |s| s.highest()))
    };
    Convergence { scoring, highest }
}

/// The readings' "converged" at every artery for PP, AD and RM of one level (F4-F6).
pub fn whole_level(tag: Tag, level: &Level) -> Result<Vec<Check>, super::check::Unscorable> {
    let rows: Vec<(Tag, Qoi, u32, &Level, Option<&Stat>)> = level
        .arteries
        .iter()
        .flat_map(|a| {
            [Qoi::Pp, Qoi::Ad, Qoi::Rm]
                .into_iter()
                .map(move |q| (tag, q, a.id, level, a.stat(q)))
        })
        .collect();
    let r = criterion_over(Criterion::LevelChange, &rows);
    match r.missing {
        Some(m) => Err(super::check::Unscorable::new(m)),
        None => Ok(r.worst),
    }
}
