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
//! Warm starts: a point of level l > 1 starts from a prediction of its periodic state from the
//! stored end-of-cycle states of the levels below l. The prediction is the sparse-grid
//! (Smolyak) interpolant of the complete level l - 1 ([`super::interpolant`]: every unknown of
//! the state treated like a quantity of interest, weights fixed by the xi alone), blended in
//! pressure through each donor's own walls ([`crate::solver::init::predict_state`]) and
//! applied also to the windkessel pressure estimate. When the runner does not hold a state of
//! every point of level l - 1 (a shard, a failed point) it is the first-order (linear)
//! prediction from the d + 1 nearest points of the levels below l that have a stored state
//! (Euclidean distance of the reference coordinates xi in [-1, 1]^d, i.e. every input scaled
//! to [-1, 1] by its range; ties to the smallest key text; d inputs;
//! [`super::sample::prediction_weights`]), and the record says why. When the prediction is
//! refused (extrapolation, a pressure below a wall's collapse pressure) the run starts from
//! the nearest such point's own state (the record says why), and cold when that fails too; the
//! point of level 1, and any point without a donor, starts cold. The record lists the donors
//! and weights used.
//!
//! What limits the cycles (measured with `examples/warm_diag.rs`, proximal-distal level 3):
//! the residual after the first cycle of a warm run is the prediction error of the DG state
//! (the capacitors' share is smaller), decaying by 0.1-0.3 a cycle (fast wave modes, not the
//! slow R_T C_T mode, which the acceleration removes from the first cycle on: starting it at
//! the second cycle instead costs 0.2 cycles a run). A blend of areas across the KL modes'
//! walls started points 10-70 % of the pulse pressure away; in pressure 1 %. What remains is
//! mostly the period: the state at the cycle start holds the waves of the previous beat, whose
//! travel times do not scale with T.
//!
//! The convergence criterion is the solver's: a run stops when two of its own cycles agree or,
//! warm-started, when its first cycle ends where it started (`solver::periodic`), both within
//! the same periodic tolerance.
//! Every lower level is complete before level l starts, so the donors of a point
//! are the same for any thread count and completion order, and after a resume (the state is
//! read back from the record, [`SampleSink::stored_states`], and a fresh record's state is
//! used in its decoded form too, so a fresh and a resumed run start from the same bits).
//!
//! Sharded runs: the donors of a shard are the lower-level points *it owns*. The alternative,
//! every shard's lower-level records, would make a shard wait for the slowest shard at every
//! level (and never finish if the shards of an array run one after the other), or else depend
//! on which records happen to be on disk when it gets there. Owning its donors keeps a shard's
//! results a function of the shard count alone (bit-identical for any thread count, timing and
//! resume); the price is that a sharded study's samples differ from an unsharded one's within
//! the periodic tolerance (different starts converge to the same periodic state within the
//! tolerance, not bit for bit), and that with many shards a shard has fewer, farther donors
//! (at level 2 only shard 0 holds the level-1 point; the others' level-2 points start cold).
//!
//! Cancel: set the `AtomicBool`; running samples stop at their next poll (their partial run is
//! not recorded), no new one starts, and `Finished` reports `Cancelled`.

use super::case::Case;
use super::event::{InputInfo, Outcome, Plan, Progress, StudyEvent, Summary};
use super::id::{FailedPoint, StudyId};
use super::interpolant::smolyak_weights;
use super::record::{SampleOutcome, SampleRecord, StoredState, COLD_BY_REQUEST};
use super::sample::{prediction_weights, Donor, WarmStart};
pub use super::shard::{Shard, ShardError};
use super::stats::{study_statistics, PointResult, StatsContext, StudyStatistics};
use super::store::{SampleSink, StoredSample};
use crate::uq::{PointKey, Rule, SparseGrid, UqError};
use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, Sender};
use std::sync::Arc;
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
    Sink(#[source] super::store::StoreError),
    #[error(
        "stored sample {key} has no `{qoi}` values: the store does not match the case's kept \
         quantities"
    )]
    StoredQuantities { key: String, qoi: String },
    #[error("{0}")]
    Adaptive(String),
}

/// A case bound to a target level: its grid, id and statistics layout.
#[derive(Clone, Debug)]
pub struct Study {
    pub case: Case,
    pub level: usize,
    pub id: StudyId,
    pub grid: SparseGrid,
    pub ctx: StatsContext,
    /// Whether points of levels above 1 start from a donor's state (see the module docs;
    /// on by default, off for `study --cold`).
    pub warm_start: bool,
    /// Points run in lockstep, up to this many at a time (`study --batch`,
    /// [`super::batch`]); 1 (the default) runs them one by one.
    pub batch: usize,
}

impl Study {
    /// Binds a case to a level (`None`: the case's default). Errors name the allowed levels.
    pub fn new(case: Case, level: Option<usize>) -> Result<Study, StudyError> {
        if case.adaptive.is_some() {
            return Study::adaptive_start(case, level);
        }
        let level = case.check_level(level.unwrap_or(case.level))?;
        super::sample::check_size(&case)?;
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
            warm_start: true,
            batch: 1,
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
            if let Some(&k) = keys.get(&s.key) {
                points[k] = self.stored_point(s, k, self.first_level(k))?;
            }
        }
        Ok(points)
    }

    /// The point result of a stored sample at point `k` (first level `level`).
    pub(super) fn stored_point(
        &self,
        s: &StoredSample,
        k: usize,
        level: usize,
    ) -> Result<PointResult, StudyError> {
        if !s.is_ok() {
            return Ok(PointResult::Failed(FailedPoint {
                index: k,
                key: s.key.clone(),
                level,
                inputs: s.inputs.clone(),
                reason: s.reason.clone().unwrap_or_default(),
            }));
        }
        let q = s.quantities.as_deref().unwrap_or(&[]);
        let mut values = Vec::with_capacity(self.case.quantities.len());
        for qoi in &self.case.quantities {
            let v =
                q.iter()
                    .find(|v| v.qoi == *qoi)
                    .ok_or_else(|| StudyError::StoredQuantities {
                        key: s.key.clone(),
                        qoi: qoi.name().into(),
                    })?;
            values.push(v.values.clone());
        }
        Ok(PointResult::Ok(self.ctx.output_vector(&values)))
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
///
/// Phases: plan (counts of what the store holds, `Planned`); for each level, run the shard's
/// missing points of the level ([`ShardRun::run_level`]) and project it if every point is in
/// ([`ShardRun::finish_level`]); the summary (`Finished`).
pub fn run_shard(
    study: &Study,
    prior: Vec<PointResult>,
    sink: &mut dyn SampleSink,
    threads: usize,
    events: &Sender<StudyEvent>,
    cancel: &AtomicBool,
    shard: Option<Shard>,
) -> Result<(Summary, Vec<PointResult>), StudyError> {
    if study.case.adaptive.is_some() {
        let (summary, _, points) =
            super::adaptive_run::run(study, sink, threads, events, cancel, shard)?;
        return Ok((summary, points));
    }
    let pool = pool(threads)?;
    let mut run = ShardRun::new(study, prior, shard, events);
    run.states = sink
        .stored_states()?
        .into_iter()
        .map(|(k, s)| (k, Arc::new(s)))
        .collect();
    run.send(StudyEvent::Planned(Box::new(run.plan(threads))));
    for level in 1..=study.level {
        run.run_level(level, &pool, sink, cancel)?;
        match run.finish_level(level)? {
            LevelEnd::Interrupted => break,
            LevelEnd::Waiting | LevelEnd::Projected => {}
        }
    }
    let summary = run.summary();
    run.send(StudyEvent::Finished {
        study: study.id,
        summary: summary.clone(),
    });
    Ok((summary, run.points))
}

/// The study's pool of `threads` (at least 1) threads.
pub(super) fn pool(threads: usize) -> Result<rayon::ThreadPool, StudyError> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads.max(1))
        .thread_name(|i| format!("study-{i}"))
        .build()
        .map_err(|e| StudyError::Pool(e.to_string()))
}

/// What became of a level once its run is over.
enum LevelEnd {
    /// Some of the shard's points of the level are missing: cancelled part-way.
    Interrupted,
    /// The shard's points are in, other shards' points of the level are not yet.
    Waiting,
    /// Every point of the level is known: projected, `LevelCompleted` sent.
    Projected,
}

/// A lower-level point that could lend its end-of-cycle state to a run: its squared distance
/// to the run's point in reference coordinates, its key text and its grid index.
#[derive(Clone, Debug)]
struct Candidate {
    d2: f64,
    key: String,
    index: usize,
}

/// One donor of a warm start: its key text, grid index and stored state.
struct DonorState {
    key: String,
    index: usize,
    state: Arc<StoredState>,
}

/// The candidates the sparse-grid interpolant keeps and their weights.
struct Interpolant {
    chosen: Vec<Candidate>,
    weights: Vec<f64>,
}

/// The donors of a point, nearest first (key and state), and the weights of the prediction
/// from them (the sparse-grid interpolant, else the linear [`prediction_weights`]) or why
/// there is none.
struct Donors {
    states: Vec<DonorState>,
    weights: Result<Vec<f64>, String>,
    /// Why the sparse-grid interpolant was not used (the weights are then the linear ones).
    note: Option<String>,
}

/// Notes in a warm-started record why its start was the linear prediction rather than the
/// sparse-grid interpolant (before any reason the linear prediction was refused for).
fn note_linear(rec: &mut SampleRecord, d: Option<&Donors>) {
    let (SampleOutcome::Ok(o), Some(why)) = (&mut rec.outcome, d.and_then(|d| d.note.as_ref()))
    else {
        return;
    };
    if o.warm_from.is_none() {
        return;
    }
    let head = format!("sparse-grid interpolant: {why}");
    o.warm_refused = Some(match o.warm_refused.take() {
        Some(r) => format!("{head}; {r}"),
        None if o.warm_weights.is_empty() => format!("{head}; started from the nearest donor"),
        None => format!("{head}; started from the linear prediction"),
    });
}

/// The state of one runner: what is known of every point, and the shard's counters.
struct ShardRun<'a> {
    study: &'a Study,
    shard: Option<Shard>,
    events: &'a Sender<StudyEvent>,
    start: Instant,
    /// `points[k]`: point k of the target grid.
    points: Vec<PointResult>,
    /// Points of the target grid the shard owns.
    total: usize,
    /// Of those, known before the run (ok or failed), and failed among them.
    resumed: usize,
    resumed_failed: usize,
    /// Known (resumed included), failed among them, and run by this runner.
    done: usize,
    failed: usize,
    ran: usize,
    /// Last level whose every point finished without failure.
    last_complete: Option<usize>,
    /// End-of-cycle states by key: the stored ones and those of this run's points (of levels
    /// below the target, the only possible donors).
    states: HashMap<String, Arc<StoredState>>,
    /// Cycles of the ok samples this runner ran, and how many of them started warm.
    cycles: usize,
    warm_started: usize,
}

impl<'a> ShardRun<'a> {
    fn new(
        study: &'a Study,
        mut points: Vec<PointResult>,
        shard: Option<Shard>,
        events: &'a Sender<StudyEvent>,
    ) -> Self {
        points.resize(study.grid.len(), PointResult::Missing);
        let mine = |k: usize| shard.is_none_or(|s| s.owns(k));
        let count = |f: fn(&PointResult) -> bool| {
            (0..points.len())
                .filter(|&k| mine(k) && f(&points[k]))
                .count()
        };
        let total = count(|_| true);
        let resumed = count(|p| !matches!(p, PointResult::Missing));
        let resumed_failed = count(|p| matches!(p, PointResult::Failed(_)));
        ShardRun {
            study,
            shard,
            events,
            start: Instant::now(),
            points,
            total,
            resumed,
            resumed_failed,
            done: resumed,
            failed: resumed_failed,
            ran: 0,
            last_complete: None,
            states: HashMap::new(),
            cycles: 0,
            warm_started: 0,
        }
    }

    /// The donors of point `k` of level `level`, nearest first (key and state), and the
    /// weights of the prediction from them: the sparse-grid interpolant of the level below
    /// ([`smolyak_weights`]: every point of that grid, of which those with a nonzero weight
    /// are kept, and the nearest point in any case) when the runner holds a state of every one
    /// of its points, else the linear prediction from the `d + 1` nearest points of the lower
    /// levels that the shard owns and that have a state (see the module docs), with the reason
    /// the interpolant was not used.
    ///
    /// `d + 1` donors determine an affine function of the d inputs (an interpolant when they
    /// are in general position). Measured with `study_bench` (cycles a run, proximal-distal
    /// level 3 / inflow level 4): the nearest donor alone 5.01 / 4.28; 2 donors 4.78 / 3.64;
    /// 3 to d + 1 donors 4.10 / 3.34-3.37; 2d + 1 donors 4.57 / 3.71 (a least-squares fit over
    /// farther points blurs the local slope); the sparse-grid interpolant, blending areas
    /// 4.02 / 2.92, blending pressures 3.48 / 2.92.
    fn donors(&self, k: usize, level: usize) -> Option<Donors> {
        if level <= 1 || !self.study.warm_start {
            return None;
        }
        let grid = &self.study.grid;
        let x = grid.point(k);
        let lower = 0..self.study.ctx.points_at(level - 1);
        let mut all: Vec<Candidate> = Vec::new();
        for j in lower.filter(|&j| self.mine(j)) {
            let key = self.study.key_text(j);
            if !self.states.contains_key(&key) {
                continue;
            }
            let d2: f64 = grid
                .point(j)
                .iter()
                .zip(x)
                .map(|(a, b)| (a - b) * (a - b))
                .sum();
            all.push(Candidate { d2, key, index: j });
        }
        // Nearest first, ties to the smallest key text: the same order for any thread count.
        all.sort_by(|a, b| a.d2.total_cmp(&b.d2).then_with(|| a.key.cmp(&b.key)));
        if all.is_empty() {
            return None;
        }
        let (chosen, weights, note) = match self.interpolant(x, level - 1, &all) {
            Ok(i) => (i.chosen, Ok(i.weights), None),
            Err(why) => {
                all.truncate(x.len() + 1);
                let xs: Vec<&[f64]> = all.iter().map(|c| grid.point(c.index)).collect();
                (all, prediction_weights(x, &xs), Some(why))
            }
        };
        let states = chosen
            .into_iter()
            .map(|c| DonorState {
                state: Arc::clone(&self.states[&c.key]),
                key: c.key,
                index: c.index,
            })
            .collect();
        Some(Donors {
            states,
            weights,
            note,
        })
    }

    /// The sparse-grid interpolant of level `below` at `x` from the candidates `all`
    /// (nearest first): the candidates with a nonzero weight and the nearest one, in the
    /// same order, with their weights; or why it cannot be used (a sharded run, a point of
    /// the level without a state).
    fn interpolant(
        &self,
        x: &[f64],
        below: usize,
        all: &[Candidate],
    ) -> Result<Interpolant, String> {
        if self.shard.is_some_and(|s| s.count > 1) {
            return Err("a shard holds only its own points".into());
        }
        let grid = &self.study.grid;
        let keys: Vec<PointKey> = all.iter().map(|c| grid.keys()[c.index].clone()).collect();
        let w = smolyak_weights(x, below, &keys)?;
        let keep: Vec<usize> = (0..all.len()).filter(|&i| i == 0 || w[i] != 0.0).collect();
        Ok(Interpolant {
            chosen: keep.iter().map(|&i| all[i].clone()).collect(),
            weights: keep.iter().map(|&i| w[i]).collect(),
        })
    }

    /// Whether grid point `k` is the shard's.
    fn mine(&self, k: usize) -> bool {
        self.shard.is_none_or(|s| s.owns(k))
    }

    /// Whether one of the shard's points among the first `n` has no result yet.
    fn missing_mine(&self, n: usize) -> bool {
        (0..n).any(|k| self.mine(k) && matches!(self.points[k], PointResult::Missing))
    }

    /// Sends an event (a consumer that went away does not stop the study).
    fn send(&self, e: StudyEvent) {
        let _ = self.events.send(e);
    }

    fn plan(&self, threads: usize) -> Plan {
        let study = self.study;
        Plan {
            study: study.id,
            case: study.case.name.clone(),
            inputs: study.input_info(),
            quantities: study.case.quantities.clone(),
            arteries: study.ctx.arteries.clone(),
            groups: study.ctx.groups.iter().map(|(n, _)| n.clone()).collect(),
            target_level: study.level,
            points_per_level: (1..=study.level).map(|l| study.ctx.points_at(l)).collect(),
            total: self.total,
            resumed: self.resumed,
            resumed_failed: self.resumed_failed,
            threads: threads.max(1),
            adding: Vec::new(),
        }
    }

    /// Runs the shard's points new at `level` that have no result yet on the pool, one sample
    /// per task; the calling thread records each result as it comes back. A sink error stops
    /// the runs that have not started and is returned once the running ones are back.
    fn run_level(
        &mut self,
        level: usize,
        pool: &rayon::ThreadPool,
        sink: &mut dyn SampleSink,
        cancel: &AtomicBool,
    ) -> Result<(), StudyError> {
        let study = self.study;
        let missing = |k: usize| matches!(self.points[k], PointResult::Missing);
        let batches = super::batch::plan_level(study, level, &|k| self.mine(k), &missing);
        let todo: Vec<usize> = batches.iter().flatten().map(|&(k, _)| k).collect();
        let abort = AtomicBool::new(false);
        let stop = || cancel.load(Ordering::Relaxed) || abort.load(Ordering::Relaxed);
        if todo.is_empty() || stop() {
            return Ok(());
        }
        let mut result = Ok(());
        let donors: Vec<_> = todo.iter().map(|&k| self.donors(k, level)).collect();
        let (tx, rx) = mpsc::channel::<SampleRecord>();
        std::thread::scope(|s| {
            let (batches, stop, donors) = (&batches, &stop, &donors);
            s.spawn(move || {
                pool.install(|| {
                    // The warm start and the record's note of the point at position i of todo.
                    let warm = |i: usize| {
                        donors[i].as_ref().map(|d| WarmStart {
                            donors: d
                                .states
                                .iter()
                                .map(|s| Donor {
                                    key: &s.key,
                                    xi: study.grid.point(s.index),
                                    state: s.state.as_ref(),
                                })
                                .collect(),
                            weights: d.weights.clone(),
                        })
                    };
                    let note = |i: usize, r: &mut SampleRecord| note_linear(r, donors[i].as_ref());
                    super::batch::run_batches(study, batches, (&warm, &note), tx, stop);
                });
            });
            result = record_arrivals(rx, (study.warm_start, level), sink, &abort, |rec| {
                self.record(level, rec)
            });
        });
        result
    }

    /// Takes in a record the sink has kept, and announces it.
    fn record(&mut self, level: usize, rec: SampleRecord) {
        let k = rec.index;
        if let Some(o) = rec.output() {
            self.cycles += o.cycles;
            self.warm_started += usize::from(o.warm_from.is_some());
            if let Some(st) = o.state.as_ref().filter(|_| rec.level < self.study.level) {
                self.states
                    .insert(rec.key.clone(), Arc::new(st.as_ref().clone()));
            }
        }
        self.points[k] = self.study.point_from_record(&rec);
        self.done += 1;
        self.ran += 1;
        let failure = match &self.points[k] {
            PointResult::Failed(f) => Some(f.clone()),
            _ => None,
        };
        if failure.is_some() {
            self.failed += 1;
        }
        let progress = Progress {
            level,
            done: self.done,
            failed: self.failed,
            total: self.total,
            resumed: self.resumed,
            elapsed_s: self.start.elapsed().as_secs_f64(),
        };
        self.send(StudyEvent::of_sample(self.study.id, failure, rec, progress));
    }

    /// After a level's runs: projects the levels up to `level` (cheap next to the runs) and
    /// sends `LevelCompleted` if every point of it is known, whichever shard ran it.
    fn finish_level(&mut self, level: usize) -> Result<LevelEnd, StudyError> {
        let n = self.study.ctx.points_at(level);
        if self.missing_mine(n) {
            return Ok(LevelEnd::Interrupted);
        }
        if self.points[..n]
            .iter()
            .any(|p| matches!(p, PointResult::Missing))
        {
            return Ok(LevelEnd::Waiting);
        }
        let st = self.study.statistics(&self.points)?;
        if st.failures.is_empty() {
            self.last_complete = Some(level);
        }
        self.send(StudyEvent::LevelCompleted {
            study: self.study.id,
            level,
            failures: st.failures,
            statistics: st.statistics.map(Box::new),
        });
        Ok(LevelEnd::Projected)
    }

    fn summary(&self) -> Summary {
        let outcome = if self.missing_mine(self.points.len()) {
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
            total: self.total,
            wall_s: self.start.elapsed().as_secs_f64(),
            cycles: self.cycles,
            warm_started: self.warm_started,
        }
    }
}

/// Records the samples arriving on `rx` in their order: a cold-by-request note on those above
/// level 1 of a study run cold, then `sink`, then `take` (what the study learns from a kept
/// record). After a failed write nothing more is written and `abort` is raised; the first
/// error is returned once the workers have sent their last record.
pub(super) fn record_arrivals(
    rx: mpsc::Receiver<SampleRecord>,
    (warm_start, level): (bool, usize),
    sink: &mut dyn SampleSink,
    abort: &AtomicBool,
    mut take: impl FnMut(SampleRecord),
) -> Result<(), StudyError> {
    let mut sink_error = None;
    for mut rec in rx {
        if sink_error.is_some() {
            continue;
        }
        if !warm_start && level > 1 {
            if let SampleOutcome::Ok(o) = &mut rec.outcome {
                o.warm_refused = Some(COLD_BY_REQUEST.into());
            }
        }
        if let Err(e) = sink.record(&rec) {
            sink_error = Some(e);
            abort.store(true, Ordering::Relaxed);
            continue;
        }
        take(rec);
    }
    match sink_error {
        Some(e) => Err(StudyError::Sink(e)),
        None => Ok(()),
    }
}
