//! A `grid.rule = "adaptive"` study: the dimension-adaptive grid of [`crate::uq::adaptive`]
//! run generation by generation, as a level-by-level study runs level by level.
//!
//! ```text
//! replay     start the grid; while its pending generation's points all have a record on
//!            disk: record them (generation order, batch order) -> the grid, index set and
//!            indicators of every finished generation, the next one pending
//! generation run its points without a record on the pool (one sample per task), write each
//!            record as it comes back, then record the values into the grid in batch order:
//!            the grid refines (or stops) and the next generation is planned
//! ```
//!
//! - Generations are the levels: generation `g` is level `g + 1` in the records (`level`),
//!   in the events (`Progress::level`, `LevelCompleted`) and in the statistics, and point `k`
//!   is the `k`-th point in generation order ([`AdaptiveGrid::as_grid`]). The manifest's
//!   `rule` is `adaptive`; a new [`Plan`] is sent at every generation (the grid grows), with
//!   the index sets being added ([`Plan::adding`]).
//! - Resumable: the refinement is a function of the values alone (ties to the smallest index,
//!   sums in a fixed order), so replaying the records on disk rebuilds the same grid, and the
//!   study continues where it stopped. A cancelled generation keeps its finished samples.
//! - Any thread count, the same result: a generation's values enter the grid in batch order
//!   once all are back, and a run's warm start uses only points of earlier generations.
//! - Warm starts: from the linear prediction of the `d + 1` nearest points of earlier
//!   generations that have a state (Euclidean distance of xi, ties to the smallest key text;
//!   [`super::sample::prediction_weights`]), else the nearest one's own state, as the
//!   fallback of a level-by-level study; the root point starts cold (`study --cold`: all).
//! - Statistics: the chaos of the index set of the last complete generation (its sparse
//!   pseudo-spectral projection, the map of [`AdaptiveGrid::pce`], through
//!   [`super::stats::StatsContext::projector`]), so `report`, `figures` and the workbench read
//!   an adaptive store as any other.
//! - The indicators use every kept output (each quantity at every artery and group); a value
//!   a run does not define (null, e.g. AF without its reference artery) counts as 0 there.
//! - A failed run stops the refinement (its generation cannot be judged): the study ends
//!   complete with failures, its statistics those of the generation before.
//! - Not sharded: a generation's points depend on every value of the generations before it,
//!   so shards would wait for each other at every generation (`--shard` is refused).
//! - Not batched (yet): a generation's points run one by one on the pool; `study --batch`
//!   above 1 is refused for an adaptive case rather than ignored.

use super::case::{fnv1a64, Case, CaseError};
use super::event::{Outcome, Plan, Progress, StudyEvent, Summary};
use super::id::StudyId;
use super::record::{SampleRecord, StoredState};
use super::runner::{pool, record_arrivals, Shard, Study, StudyError};
use super::sample::{prediction_weights, run_point, Donor, WarmStart};
use super::stats::{PointResult, StatsContext};
use super::store::{SampleSink, StoredSample};
use crate::uq::adaptive::{AdaptiveGrid, Stop};
use rayon::prelude::*;
use std::collections::HashMap;
use std::ops::Range;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, Sender};
use std::sync::Arc;
use std::time::Instant;

impl Study {
    /// The study of an adaptive case before any run (its root point). A level is refused:
    /// the grid grows to its tolerance or budget.
    pub(super) fn adaptive_start(case: Case, level: Option<usize>) -> Result<Study, StudyError> {
        let settings = case
            .adaptive
            .ok_or_else(|| StudyError::Adaptive(format!("case `{}` is not adaptive", case.name)))?;
        if let Some(l) = level {
            return Err(StudyError::Case(CaseError::Invalid {
                origin: case.origin.clone(),
                field: "--level".into(),
                value: l.to_string(),
                allowed: "no level for a case with grid.rule = \"adaptive\" (it grows to its \
                          grid.tolerance or grid.budget)"
                    .into(),
            }));
        }
        super::sample::check_size(&case)?;
        let grid = AdaptiveGrid::start(case.dim(), settings)?;
        Ok(Study::adaptive_at(case, &grid))
    }

    /// The study of an adaptive case at the state of `grid`: its points so far, generation
    /// `g` as level `g + 1`. The id does not depend on the grid (events of every generation
    /// carry the same).
    pub fn adaptive_at(case: Case, grid: &AdaptiveGrid) -> Study {
        let mut idtext = case.text.clone().into_bytes();
        idtext.extend_from_slice(b"\nadaptive");
        let id = StudyId(fnv1a64(&idtext));
        let g = grid.as_grid();
        let mut ctx = StatsContext::new(
            id,
            case.input_names(),
            case.quantities.clone(),
            &case.scenario.network,
            case.order,
            g.clone(),
        );
        ctx.adaptive = Some(grid.generations().iter().map(|g| g.added.clone()).collect());
        Study {
            level: g.level(),
            case,
            id,
            grid: g,
            ctx,
            warm_start: true,
            batch: 1,
        }
    }
}

/// What replaying an adaptive study's records gives.
#[derive(Clone, Debug)]
pub struct Replayed {
    /// The grid after every generation whose points all have a record.
    pub grid: AdaptiveGrid,
    /// The study at that grid.
    pub study: Study,
    /// The result of every point of `study.grid`.
    pub points: Vec<PointResult>,
}

/// Replays stored samples (matched by key) through the grid of an adaptive case: each
/// pending generation whose points all have an ok record is recorded, in batch order; the
/// first generation with a missing or failed point is left pending.
pub fn replay(case: &Case, stored: &[StoredSample]) -> Result<Replayed, StudyError> {
    let base = Study::adaptive_start(case.clone(), None)?;
    let mut grid = AdaptiveGrid::start(case.dim(), case.adaptive.expect("an adaptive case"))?;
    let by_key: HashMap<&str, &StoredSample> = stored.iter().map(|s| (s.key.as_str(), s)).collect();
    let mut points = Vec::new();
    while let Some(batch) = grid.pending() {
        let (first, level) = (batch.first, batch.generation + 1);
        let keys: Vec<String> = batch.keys.iter().map(|k| k.to_string()).collect();
        let mut rows = Vec::with_capacity(keys.len());
        for (i, key) in keys.iter().enumerate() {
            let p = match by_key.get(key.as_str()) {
                Some(s) => base.stored_point(s, first + i, level)?,
                None => PointResult::Missing,
            };
            if let PointResult::Ok(v) = &p {
                rows.push(indicator_row(v));
            }
            points.push(p);
        }
        if rows.len() < keys.len() {
            break;
        }
        for (i, row) in rows.iter().enumerate() {
            grid.record(first + i, row)?;
        }
    }
    let study = Study::adaptive_at(case.clone(), &grid);
    Ok(Replayed {
        grid,
        study,
        points,
    })
}

/// The values the indicators see: an output vector with the values a run does not define
/// (NaN) as 0.
fn indicator_row(v: &[f64]) -> Vec<f64> {
    v.iter()
        .map(|&x| if x.is_finite() { x } else { 0.0 })
        .collect()
}

/// Runs (or resumes) an adaptive study into `sink`: replays what the sink holds, then
/// generation by generation to the end of the refinement (see the module docs). Returns the
/// summary, the study at its final grid and the result of every point of that grid.
pub fn run(
    study: &Study,
    sink: &mut dyn SampleSink,
    threads: usize,
    events: &Sender<StudyEvent>,
    cancel: &AtomicBool,
    shard: Option<Shard>,
) -> Result<(Summary, Study, Vec<PointResult>), StudyError> {
    check_shard(shard)?;
    if study.batch > 1 {
        return Err(StudyError::Adaptive(format!(
            "batch {}: an adaptive study runs its points one by one (batch 1)",
            study.batch
        )));
    }
    let pool = pool(threads)?;
    let replayed = replay(&study.case, &sink.stored_samples()?)?;
    let mut run = AdaptiveRun::new(study, replayed, threads.max(1), events);
    run.states = sink
        .stored_states()?
        .into_iter()
        .map(|(k, s)| (k, Arc::new(s)))
        .collect();
    run.plan();
    if let Some(level) = run.complete_generations() {
        run.level_completed(level)?;
    }
    while let Some(batch) = run.grid.pending() {
        let level = batch.generation + 1;
        let range = batch.first..batch.first + batch.len();
        run.run_generation(level, range.clone(), &pool, sink, cancel)?;
        let missing = run.points[range.clone()]
            .iter()
            .any(|p| matches!(p, PointResult::Missing));
        if missing {
            break;
        }
        let failed = run.close_generation(range)?;
        run.level_completed(level)?;
        if failed {
            break;
        }
        run.plan();
    }
    let summary = run.summary();
    let _ = events.send(StudyEvent::Finished {
        study: run.study.id,
        summary: summary.clone(),
    });
    Ok((summary, run.study, run.points))
}

/// Refuses a shard of more than one (see the module docs: not sharded).
pub fn check_shard(shard: Option<Shard>) -> Result<(), StudyError> {
    match shard.filter(|s| s.count > 1) {
        Some(s) => Err(StudyError::Adaptive(format!(
            "--shard {s}: a study with grid.rule = \"adaptive\" cannot be sharded: the points \
             of each generation depend on every value of the generations before it, so the \
             shards would wait for each other at every generation; run it unsharded (its runs \
             still spread over --threads)"
        ))),
        None => Ok(()),
    }
}

/// The state of an adaptive run: the grid, the study at it, what is known of every point.
struct AdaptiveRun<'a> {
    grid: AdaptiveGrid,
    study: Study,
    points: Vec<PointResult>,
    events: &'a Sender<StudyEvent>,
    threads: usize,
    start: Instant,
    resumed: usize,
    resumed_failed: usize,
    failed: usize,
    ran: usize,
    cycles: usize,
    warm_started: usize,
    last_complete: Option<usize>,
    /// End-of-cycle states by key (the donors of warm starts).
    states: HashMap<String, Arc<StoredState>>,
}

impl<'a> AdaptiveRun<'a> {
    fn new(study: &Study, r: Replayed, threads: usize, events: &'a Sender<StudyEvent>) -> Self {
        let count = |f: fn(&PointResult) -> bool| r.points.iter().filter(|p| f(p)).count();
        let resumed = count(|p| !matches!(p, PointResult::Missing));
        let resumed_failed = count(|p| matches!(p, PointResult::Failed(_)));
        let mut current = r.study;
        current.warm_start = study.warm_start;
        let mut points = r.points;
        points.resize(r.grid.len(), PointResult::Missing);
        AdaptiveRun {
            grid: r.grid,
            study: current,
            points,
            events,
            threads,
            start: Instant::now(),
            resumed,
            resumed_failed,
            failed: resumed_failed,
            ran: 0,
            cycles: 0,
            warm_started: 0,
            last_complete: None,
            states: HashMap::new(),
        }
    }

    fn send(&self, e: StudyEvent) {
        let _ = self.events.send(e);
    }

    /// Generations whose values are all in the grid (the last one as a level), if any.
    fn complete_generations(&self) -> Option<usize> {
        let n = self.grid.generations().len();
        let n = if self.grid.stop().is_some() { n } else { n - 1 };
        (n > 0).then_some(n)
    }

    /// Announces the grid so far and the index sets being added.
    fn plan(&self) {
        let s = &self.study;
        let adding = match (self.grid.stop(), self.grid.generations().last()) {
            (None, Some(g)) => g.added.clone(),
            _ => Vec::new(),
        };
        self.send(StudyEvent::Planned(Box::new(Plan {
            study: s.id,
            case: s.case.name.clone(),
            inputs: s.input_info(),
            quantities: s.case.quantities.clone(),
            arteries: s.ctx.arteries.clone(),
            groups: s.ctx.groups.iter().map(|(n, _)| n.clone()).collect(),
            target_level: s.level,
            points_per_level: (1..=s.level).map(|l| s.ctx.points_at(l)).collect(),
            total: self.grid.len(),
            resumed: self.resumed,
            resumed_failed: self.resumed_failed,
            threads: self.threads,
            adding,
        })));
    }

    /// Sends the statistics after `level` (those of the last complete generation).
    fn level_completed(&mut self, level: usize) -> Result<(), StudyError> {
        let st = self.study.statistics(&self.points)?;
        self.last_complete = st.statistics.as_ref().map(|s| s.level);
        let upto = self.study.ctx.points_at(level);
        self.send(StudyEvent::LevelCompleted {
            study: self.study.id,
            level,
            failures: st.failures.into_iter().filter(|f| f.index < upto).collect(),
            statistics: st.statistics.map(Box::new),
        });
        Ok(())
    }

    /// Records a complete generation's values into the grid (batch order) and moves the
    /// study to the grid's next state. Returns whether a point of it failed (the refinement
    /// then stops there).
    fn close_generation(&mut self, range: Range<usize>) -> Result<bool, StudyError> {
        let mut rows = Vec::with_capacity(range.len());
        for p in &self.points[range.clone()] {
            match p {
                PointResult::Ok(v) => rows.push(indicator_row(v)),
                _ => return Ok(true),
            }
        }
        for (i, row) in rows.iter().enumerate() {
            self.grid.record(range.start + i, row)?;
        }
        let mut next = Study::adaptive_at(self.study.case.clone(), &self.grid);
        next.warm_start = self.study.warm_start;
        self.study = next;
        self.points.resize(self.grid.len(), PointResult::Missing);
        Ok(false)
    }

    /// The warm start of point `k`: the `d + 1` nearest points before `first` (earlier
    /// generations) that have a state, and the linear prediction's weights.
    fn donors(&self, k: usize, first: usize) -> Option<(Vec<(String, usize)>, WeightsOrWhy)> {
        if !self.study.warm_start || first == 0 {
            return None;
        }
        let grid = &self.study.grid;
        let x = grid.point(k);
        let mut all: Vec<(f64, String, usize)> = (0..first)
            .filter_map(|j| {
                let key = grid.keys()[j].to_string();
                self.states.contains_key(&key).then(|| {
                    let d2: f64 = grid
                        .point(j)
                        .iter()
                        .zip(x)
                        .map(|(a, b)| (a - b) * (a - b))
                        .sum();
                    (d2, key, j)
                })
            })
            .collect();
        all.sort_by(|a, b| a.0.total_cmp(&b.0).then_with(|| a.1.cmp(&b.1)));
        all.truncate(x.len() + 1);
        if all.is_empty() {
            return None;
        }
        let xs: Vec<&[f64]> = all.iter().map(|c| grid.point(c.2)).collect();
        let weights = prediction_weights(x, &xs);
        Some((
            all.into_iter().map(|(_, key, j)| (key, j)).collect(),
            weights,
        ))
    }

    /// Runs the points of `range` (generation `level`) without a result on the pool; the
    /// calling thread writes each record and announces it as it comes back. A sink error
    /// stops the runs that have not started and is returned once the running ones are back.
    fn run_generation(
        &mut self,
        level: usize,
        range: Range<usize>,
        pool: &rayon::ThreadPool,
        sink: &mut dyn SampleSink,
        cancel: &AtomicBool,
    ) -> Result<(), StudyError> {
        let todo: Vec<usize> = range
            .clone()
            .filter(|&k| matches!(self.points[k], PointResult::Missing))
            .collect();
        let abort = AtomicBool::new(false);
        let stop = || cancel.load(Ordering::Relaxed) || abort.load(Ordering::Relaxed);
        if todo.is_empty() || stop() {
            return Ok(());
        }
        let donors: Vec<_> = todo.iter().map(|&k| self.donors(k, range.start)).collect();
        let (tx, rx) = mpsc::channel::<SampleRecord>();
        let mut result = Ok(());
        // The workers' own copies: the records are taken in (into `self`) as they come back.
        let (study, states) = (&self.study.clone(), &self.states.clone());
        std::thread::scope(|s| {
            let (todo, stop, donors) = (&todo, &stop, &donors);
            s.spawn(move || {
                pool.install(|| {
                    let jobs = todo.par_iter().zip(donors.par_iter());
                    jobs.with_max_len(1).for_each_with(tx, |tx, (&k, d)| {
                        if stop() {
                            return;
                        }
                        let warm = d.as_ref().map(|(ds, w)| WarmStart {
                            donors: ds
                                .iter()
                                .map(|(key, j)| Donor {
                                    key,
                                    xi: study.grid.point(*j),
                                    state: states[key].as_ref(),
                                })
                                .collect(),
                            weights: w.clone(),
                        });
                        let key = study.grid.keys()[k].to_string();
                        let xi = study.grid.point(k);
                        let rec = run_point(&study.case, k, key, level, xi, warm.as_ref(), stop);
                        if let Some(r) = rec {
                            let _ = tx.send(r);
                        }
                    });
                });
            });
            result = record_arrivals(rx, (study.warm_start, level), sink, &abort, |rec| {
                self.take(level, rec)
            });
        });
        result
    }

    /// Takes in a record the sink has kept, and announces it.
    fn take(&mut self, level: usize, rec: SampleRecord) {
        let k = rec.index;
        if let Some(o) = rec.output() {
            self.cycles += o.cycles;
            self.warm_started += usize::from(o.warm_from.is_some());
            if let Some(st) = o.state.as_ref() {
                self.states
                    .insert(rec.key.clone(), Arc::new(st.as_ref().clone()));
            }
        }
        self.points[k] = self.study.point_from_record(&rec);
        self.ran += 1;
        let failure = match &self.points[k] {
            PointResult::Failed(f) => Some(f.clone()),
            _ => None,
        };
        self.failed += usize::from(failure.is_some());
        let progress = Progress {
            level,
            done: self
                .points
                .iter()
                .filter(|p| !matches!(p, PointResult::Missing))
                .count(),
            failed: self.failed,
            total: self.grid.len(),
            resumed: self.resumed,
            elapsed_s: self.start.elapsed().as_secs_f64(),
        };
        self.send(StudyEvent::of_sample(self.study.id, failure, rec, progress));
    }

    fn summary(&self) -> Summary {
        let missing = self
            .points
            .iter()
            .any(|p| matches!(p, PointResult::Missing));
        let outcome = if missing {
            Outcome::Cancelled
        } else if self.failed > 0 {
            Outcome::CompleteWithFailures
        } else {
            Outcome::Complete
        };
        Summary {
            outcome,
            target_level: self.study.level,
            last_complete_level: self.last_complete,
            ran: self.ran,
            resumed: self.resumed,
            failed: self.failed,
            total: self.grid.len(),
            wall_s: self.start.elapsed().as_secs_f64(),
            cycles: self.cycles,
            warm_started: self.warm_started,
        }
    }
}

/// The linear prediction's weights, or why there are none (then the nearest donor's state).
type WeightsOrWhy = Result<Vec<f64>, String>;

/// An index as users read it: its Gauss-Patterson level per input, `(2,1,1)`.
pub fn index_text(k: &[u8]) -> String {
    let parts: Vec<String> = k.iter().map(u8::to_string).collect();
    format!("({})", parts.join(","))
}

/// What a generation adds, in a few characters: `adding (2,1,1) +2 more` (its first index,
/// the refined one's neighbour in the first input it can grow in, and how many others);
/// empty if nothing.
pub fn adding_text(added: &[Vec<u8>]) -> String {
    match added {
        [] => String::new(),
        [k] => format!("adding {}", index_text(k)),
        [k, rest @ ..] => format!("adding {} +{} more", index_text(k), rest.len()),
    }
}

/// One line on an adaptive grid: its settings, generations, runs, index set, the highest
/// level per input, its error estimate and why it stopped (or what it adds next).
pub fn describe(grid: &AdaptiveGrid, inputs: &[String]) -> String {
    let s = grid.settings();
    let highest: Vec<String> = grid
        .index_set()
        .max_levels()
        .iter()
        .zip(inputs)
        .map(|(l, n)| format!("{n} {l}"))
        .collect();
    let state = match grid.stop() {
        Some(Stop::Tolerance) => "stopped: the estimate reached the tolerance".to_string(),
        Some(Stop::Budget) => "stopped: the next refinement would pass the budget".to_string(),
        Some(Stop::Exhausted) => "stopped: every direction is at level 7".to_string(),
        None => match grid.generations().last() {
            Some(g) => format!("not finished: {}", adding_text(&g.added)),
            None => String::new(),
        },
    };
    format!(
        "adaptive grid (tolerance {:e}, budget {} runs): {} generations, {} runs, {} index sets, \
         highest levels {}; error estimate {:.3e}; {state}",
        s.tolerance,
        s.budget,
        grid.generations().len(),
        grid.len(),
        grid.index_set().len(),
        highest.join(" · "),
        grid.error_estimate(),
    )
}
