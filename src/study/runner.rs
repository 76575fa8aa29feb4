//! Running a study: level by level through the nested grid, on a rayon pool.
//!
//! For each level l = 1..=target: the points new at l that the store does not hold yet run on
//! the pool (`par_iter`, one sample per task, the solver single-threaded inside); each result
//! comes back over a channel to the calling thread, which appends it to the sink (the store)
//! and emits `SampleFinished`/`SampleFailed`. When every point of the level has finished, the
//! level is projected and `LevelCompleted` carries the statistics of the last complete level.
//! Results are kept by point index and reduced in index order, so the statistics are
//! bit-identical for any thread count and any completion order.
//!
//! Cancel: set the `AtomicBool`; running samples stop at their next poll (their partial run is
//! not recorded), no new one starts, and `Finished` reports `Cancelled`.

use super::case::Case;
use super::event::{InputInfo, Outcome, Plan, Progress, StudyEvent, Summary};
use super::id::{FailedPoint, StudyId};
use super::record::SampleRecord;
use super::sample::run_point;
use super::stats::{study_statistics, PointResult, StatsContext, StudyStatistics};
use super::store::{SampleSink, StoredSample};
use crate::uq::{Rule, SparseGrid, UqError};
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, Sender};
use std::time::Instant;

/// Why a study could not run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StudyError {
    #[error(transparent)]
    Case(#[from] super::case::CaseError),
    #[error(transparent)]
    Store(#[from] super::store::StoreError),
    #[error("sparse grid or projection: {0}")]
    Uq(#[from] UqError),
    #[error("thread pool: {0}")]
    Pool(String),
    #[error("writing a sample failed, the study stopped: {0}")]
    Sink(String),
    #[error(
        "stored sample {key} has no `{qoi}` values: the store does not match the case's kept \
         quantities"
    )]
    StoredQuantities { key: String, qoi: String },
}

/// A case bound to a target level: its grid, id and statistics layout.
#[derive(Clone, Debug)]
pub struct Study {
    pub case: Case,
    pub level: usize,
    pub id: StudyId,
    pub grid: SparseGrid,
    pub ctx: StatsContext,
}

impl Study {
    /// Binds a case to a level (`None`: the case's default). Errors name the allowed levels.
    pub fn new(case: Case, level: Option<usize>) -> Result<Study, StudyError> {
        let level = case.check_level(level.unwrap_or(case.level))?;
        let grid = SparseGrid::new(case.dim(), level, Rule::GaussPatterson)?;
        let mut idtext = case.text.clone().into_bytes();
        idtext.extend_from_slice(format!("\nlevel={level}").as_bytes());
        let id = StudyId(super::case::fnv1a64(&idtext));
        let ctx = StatsContext::new(
            id,
            case.input_names(),
            case.quantities.clone(),
            &case.scenario.network,
            case.order,
            grid.clone(),
        );
        Ok(Study {
            case,
            level,
            id,
            grid,
            ctx,
        })
    }

    /// The inputs as shown to users.
    pub fn input_info(&self) -> Vec<InputInfo> {
        self.case
            .inputs
            .iter()
            .map(|i| {
                let (low, high) = i.distribution.support();
                InputInfo {
                    name: i.name.clone(),
                    unit: i.parameter.unit().into(),
                    low,
                    high,
                }
            })
            .collect()
    }

    /// The key of point k as text.
    pub fn key_text(&self, k: usize) -> String {
        self.grid.keys()[k].to_string()
    }

    /// Level at which point k first appears.
    pub fn first_level(&self, k: usize) -> usize {
        self.grid.first_levels()[k]
    }

    /// The point results of stored samples (matched by key; keys not in the grid, e.g. from a
    /// higher level than this one, are ignored).
    pub fn points_from_store(
        &self,
        stored: &[StoredSample],
    ) -> Result<Vec<PointResult>, StudyError> {
        let index = self.grid.key_index();
        let keys: std::collections::HashMap<String, usize> =
            index.iter().map(|(k, &i)| (k.to_string(), i)).collect();
        let mut points = vec![PointResult::Missing; self.grid.len()];
        for s in stored {
            let Some(&k) = keys.get(&s.key) else { continue };
            points[k] = if s.is_ok() {
                let q = s.quantities.as_deref().unwrap_or(&[]);
                let mut values = Vec::with_capacity(self.case.quantities.len());
                for qoi in &self.case.quantities {
                    let v = q.iter().find(|v| v.qoi == *qoi).ok_or_else(|| {
                        StudyError::StoredQuantities {
                            key: s.key.clone(),
                            qoi: qoi.name().into(),
                        }
                    })?;
                    values.push(v.values.clone());
                }
                PointResult::Ok(self.ctx.output_vector(&values))
            } else {
                PointResult::Failed(FailedPoint {
                    index: k,
                    key: s.key.clone(),
                    level: self.first_level(k),
                    inputs: s.inputs.clone(),
                    reason: s.reason.clone().unwrap_or_default(),
                })
            };
        }
        Ok(points)
    }

    /// The point result of a fresh record.
    pub fn point_from_record(&self, rec: &SampleRecord) -> PointResult {
        match rec.output() {
            Some(o) => {
                let values: Vec<Vec<f64>> = self
                    .case
                    .quantities
                    .iter()
                    .map(|q| o.values(*q).map(|v| v.to_vec()).unwrap_or_default())
                    .collect();
                PointResult::Ok(self.ctx.output_vector(&values))
            }
            None => PointResult::Failed(self.failed_point(rec)),
        }
    }

    fn failed_point(&self, rec: &SampleRecord) -> FailedPoint {
        FailedPoint {
            index: rec.index,
            key: rec.key.clone(),
            level: rec.level,
            inputs: rec.inputs.clone(),
            reason: rec.failure().unwrap_or_default().to_string(),
        }
    }

    /// Statistics of a set of point results.
    pub fn statistics(&self, points: &[PointResult]) -> Result<StudyStatistics, StudyError> {
        Ok(study_statistics(&self.ctx, points)?)
    }
}

/// Shard `index` of `count` of a study: the points whose grid index k has
/// `k % count == index`, so every shard has work at every level.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl Shard {
    /// Shard `index` of `count`; errors name the value and what is allowed.
    pub fn new(index: usize, count: usize) -> Result<Shard, String> {
        if count == 0 {
            return Err(format!(
                "shard {index}/{count}: the shard count N must be at least 1"
            ));
        }
        if index >= count {
            return Err(format!(
                "shard {index}/{count}: the shard index K must be in 0..={} (K < N)",
                count - 1
            ));
        }
        Ok(Shard { index, count })
    }

    /// Parses `K/N` (e.g. `3/4`).
    pub fn parse(s: &str) -> Result<Shard, String> {
        let bad =
            || format!("shard `{s}`: expected K/N with whole numbers 0 <= K < N (e.g. 0/4 .. 3/4)");
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let k: usize = k.trim().parse().map_err(|_| bad())?;
        let n: usize = n.trim().parse().map_err(|_| bad())?;
        Shard::new(k, n)
    }

    /// Whether grid point `k` belongs to this shard.
    pub fn owns(&self, k: usize) -> bool {
        k % self.count == self.index
    }

    /// The record file name part, `K-of-N` (`samples-K-of-N.jsonl`).
    pub fn file_tag(&self) -> String {
        format!("{}-of-{}", self.index, self.count)
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// Runs `study` from the point results already known (`prior`, e.g. from the store), sending
/// each new record to `sink` and events to `events`, on a pool of `threads` threads.
/// Returns the summary and the point results at the end.
pub fn run(
    study: &Study,
    prior: Vec<PointResult>,
    sink: &mut dyn SampleSink,
    threads: usize,
    events: &Sender<StudyEvent>,
    cancel: &AtomicBool,
) -> Result<(Summary, Vec<PointResult>), StudyError> {
    run_shard(study, prior, sink, threads, events, cancel, None)
}

/// [`run`] restricted to one shard's points (`None`: every point). Points already known
/// (from any shard's records) are not run again. A level's statistics (`LevelCompleted`) are
/// sent only when every point of the level is known, whichever shard ran it; the summary's
/// counts and outcome are the shard's.
pub fn run_shard(
    study: &Study,
    prior: Vec<PointResult>,
    sink: &mut dyn SampleSink,
    threads: usize,
    events: &Sender<StudyEvent>,
    cancel: &AtomicBool,
    shard: Option<Shard>,
) -> Result<(Summary, Vec<PointResult>), StudyError> {
    let mine = |k: usize| shard.is_none_or(|s| s.owns(k));
    let start = Instant::now();
    let threads = threads.max(1);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .thread_name(|i| format!("study-{i}"))
        .build()
        .map_err(|e| StudyError::Pool(e.to_string()))?;
    let mut points = prior;
    points.resize(study.grid.len(), PointResult::Missing);
    let total = (0..points.len()).filter(|&k| mine(k)).count();
    let resumed = (0..points.len())
        .filter(|&k| mine(k) && !matches!(points[k], PointResult::Missing))
        .count();
    let resumed_failed = (0..points.len())
        .filter(|&k| mine(k) && matches!(points[k], PointResult::Failed(_)))
        .count();
    let send = |e: StudyEvent| {
        let _ = events.send(e);
    };
    send(StudyEvent::Planned(Box::new(Plan {
        study: study.id,
        case: study.case.name.clone(),
        inputs: study.input_info(),
        quantities: study.case.quantities.clone(),
        arteries: study.ctx.arteries.clone(),
        groups: study.ctx.groups.iter().map(|(n, _)| n.clone()).collect(),
        target_level: study.level,
        points_per_level: (1..=study.level).map(|l| study.ctx.points_at(l)).collect(),
        total,
        resumed,
        resumed_failed,
        threads,
    })));
    let mut done = resumed;
    let mut failed = resumed_failed;
    let mut ran = 0;
    let mut last_complete = None;
    let abort = AtomicBool::new(false);
    let mut sink_error = None;
    let stop = || cancel.load(Ordering::Relaxed) || abort.load(Ordering::Relaxed);
    for level in 1..=study.level {
        let todo: Vec<usize> = study
            .grid
            .new_at_level(level)
            .filter(|&k| mine(k) && matches!(points[k], PointResult::Missing))
            .collect();
        if !todo.is_empty() && !stop() {
            let (tx, rx) = mpsc::channel::<SampleRecord>();
            std::thread::scope(|s| {
                let pool = &pool;
                let todo = &todo;
                let stop = &stop;
                s.spawn(move || {
                    pool.install(|| {
                        todo.par_iter().with_max_len(1).for_each_with(tx, |tx, &k| {
                            if stop() {
                                return;
                            }
                            let rec = run_point(
                                &study.case,
                                k,
                                study.key_text(k),
                                study.first_level(k),
                                study.grid.point(k),
                                stop,
                            );
                            if let Some(r) = rec {
                                let _ = tx.send(r);
                            }
                        });
                    });
                });
                for rec in rx {
                    if let Err(e) = sink.record(&rec) {
                        sink_error = Some(e);
                        abort.store(true, Ordering::Relaxed);
                        continue;
                    }
                    let k = rec.index;
                    points[k] = study.point_from_record(&rec);
                    done += 1;
                    ran += 1;
                    let progress = |failed| Progress {
                        level,
                        done,
                        failed,
                        total,
                        resumed,
                        elapsed_s: start.elapsed().as_secs_f64(),
                    };
                    match &points[k] {
                        PointResult::Failed(f) => {
                            failed += 1;
                            send(StudyEvent::SampleFailed {
                                study: study.id,
                                failure: f.clone(),
                                progress: progress(failed),
                            });
                        }
                        _ => send(StudyEvent::SampleFinished {
                            study: study.id,
                            sample: Box::new(rec),
                            progress: progress(failed),
                        }),
                    }
                }
            });
        }
        if let Some(e) = sink_error {
            return Err(StudyError::Sink(e));
        }
        let n = study.ctx.points_at(level);
        if (0..n).any(|k| mine(k) && matches!(points[k], PointResult::Missing)) {
            break; // cancelled part-way through this level
        }
        if points[..n]
            .iter()
            .any(|p| matches!(p, PointResult::Missing))
        {
            continue; // other shards' points of this level are not in yet
        }
        // Project the levels up to this one (cheap next to the runs).
        let st = study.statistics(&points)?;
        let failures: Vec<FailedPoint> = st.failures.clone();
        if failures.is_empty() {
            last_complete = Some(level);
        }
        send(StudyEvent::LevelCompleted {
            study: study.id,
            level,
            failures,
            statistics: st.statistics.map(Box::new),
        });
    }
    let outcome = if (0..points.len()).any(|k| mine(k) && matches!(points[k], PointResult::Missing))
    {
        Outcome::Cancelled
    } else if failed > 0 {
        Outcome::CompleteWithFailures
    } else {
        Outcome::Complete
    };
    let summary = Summary {
        outcome,
        target_level: study.level,
        last_complete_level: last_complete,
        ran,
        resumed,
        failed,
        total,
        wall_s: start.elapsed().as_secs_f64(),
    };
    send(StudyEvent::Finished {
        study: study.id,
        summary: summary.clone(),
    });
    Ok((summary, points))
}
