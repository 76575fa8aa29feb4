//! A study's points run K at a time in lockstep (`pulsescope study --batch K`): the points of
//! a level with the same period T (sparse-grid points lie on the nodes of the nested 1D rule,
//! so many share T) are cut into batches of up to K, in grid order, and each batch is one
//! [`simulate_batch`] (one mesh of K side-by-side copies, one time-step schedule set by its
//! stiffest run; a run leaves the batch when it is periodic).
//!
//! Every run keeps its own start (cold, the prediction from its donors or the nearest donor,
//! chosen as [`run_point`] chooses it) and its own periodicity test; its samples differ from
//! a point-by-point study's within the periodic tolerance (the time step is the batch's), not
//! bit for bit. A point whose start needs [`run_point`]'s fallbacks runs alone through
//! [`run_point`]; so does every member of a batch in which one scenario has another mesh,
//! blood or solver settings than the first's, or which fails as a whole (a failure and its
//! reason are then those of a point-by-point study). A case's points share their mesh and
//! settings unless an input changes them, so that fallback is rare; splitting such a batch
//! instead is not done.
//!
//! The batches are a function of the level's points alone ([`plan`]): not of the thread
//! count, nor of what a resumed study already holds (a batch with a missing point is run
//! whole and only its missing points are recorded), so a batched study's results are the same
//! for any thread count and after a resume.

use super::case::{Case, Parameter};
use super::record::{SampleOutcome, SampleRecord};
use super::runner::Study;
use super::sample::{output_of, predicted, run_point, scenario_at, WarmStart};
use crate::preset::Scenario;
use crate::solver::{simulate_batch, BatchRun, PeriodicState, SolverError};
use rayon::prelude::*;
use std::sync::mpsc::Sender;
use std::time::Instant;

/// The largest batch `--batch` accepts.
pub const MAX_BATCH: usize = 64;

/// The batches of level `level` (see the module docs): the points new at that level that
/// are the shard's (`mine`), each with whether it has no result yet (`missing`). With
/// `study.batch` 1, every missing point alone in grid order. Otherwise the points grouped by
/// period (ascending), each group in grid order cut into batches of up to `study.batch`, of
/// which those holding a missing point are returned (whole, so that a batch is the same
/// after a resume).
pub fn plan_level(
    study: &Study,
    level: usize,
    mine: &dyn Fn(usize) -> bool,
    missing: &dyn Fn(usize) -> bool,
) -> Vec<Vec<(usize, bool)>> {
    let points = study.grid.new_at_level(level).filter(|&k| mine(k));
    if study.batch <= 1 {
        return points
            .filter(|&k| missing(k))
            .map(|k| vec![(k, true)])
            .collect();
    }
    let case = &study.case;
    let period_input = (case.inputs.iter()).position(|i| matches!(i.parameter, Parameter::Period));
    let period = |k: usize| period_input.map_or(0.0, |j| case.physical(study.grid.point(k))[j]);
    let mut sorted: Vec<(f64, usize)> = points.map(|k| (period(k), k)).collect();
    sorted.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let mut batches = Vec::new();
    let mut i = 0;
    while i < sorted.len() {
        let t = sorted[i].0.to_bits();
        let end = (i..sorted.len())
            .find(|&j| sorted[j].0.to_bits() != t)
            .unwrap_or(sorted.len());
        for chunk in sorted[i..end].chunks(study.batch) {
            if chunk.iter().any(|&(_, k)| missing(k)) {
                batches.push(chunk.iter().map(|&(_, k)| (k, missing(k))).collect());
            }
        }
        i = end;
    }
    batches
}

/// The warm start of the point at a position of the level's list, and the note its record
/// gets (both from the runner, which holds the donors).
pub type PointHooks<'h, 'a> = (
    &'h (dyn Fn(usize) -> Option<WarmStart<'a>> + Sync),
    &'h (dyn Fn(usize, &mut SampleRecord) + Sync),
);

/// Runs the batches of a level ([`plan_level`]; position i of the level's list is batch
/// after batch, point after point) on the current rayon pool, one batch per task, and sends
/// the records of the missing points, each after `hooks.1`, to `tx`. A batch of one point is
/// [`run_point`]'s run; `stop` is polled before each batch and inside the runs.
pub fn run_batches<'a>(
    study: &Study,
    batches: &[Vec<(usize, bool)>],
    (warm, note): PointHooks<'_, 'a>,
    tx: Sender<SampleRecord>,
    stop: &(dyn Fn() -> bool + Sync),
) {
    let starts: Vec<usize> = (batches.iter())
        .scan(0, |s, b| {
            *s += b.len();
            Some(*s - b.len())
        })
        .collect();
    let tasks = batches.par_iter().zip(starts.par_iter());
    tasks.with_max_len(1).for_each_with(tx, |tx, (b, &s)| {
        if stop() {
            return;
        }
        let warms: Vec<Option<WarmStart<'a>>> = (0..b.len()).map(|i| warm(s + i)).collect();
        let jobs: Vec<Job> = (b.iter().zip(&warms))
            .map(|(&(k, _), w)| Job {
                index: k,
                key: study.key_text(k),
                level: study.first_level(k),
                xi: study.grid.point(k),
                warm: w.as_ref(),
            })
            .collect();
        for (i, mut r) in run_points(&study.case, &jobs, stop) {
            // A point a resumed study already holds is not recorded again.
            if b[i].1 {
                note(s + i, &mut r);
                let _ = tx.send(r);
            }
        }
    });
}

/// One point of a batch, as [`run_point`] takes it.
pub struct Job<'a> {
    pub index: usize,
    pub key: String,
    pub level: usize,
    pub xi: &'a [f64],
    pub warm: Option<&'a WarmStart<'a>>,
}

/// Where a batched run's start came from (the record's warm-start fields).
#[derive(Default)]
struct Provenance {
    from: Option<String>,
    weights: Vec<(String, f64)>,
}

/// What a job needs before the batch runs.
enum Prepared {
    /// Its record is known without a run (its scenario failed).
    Done(Box<SampleRecord>),
    /// It runs alone ([`run_point`]).
    Alone,
    /// It joins the batch with this scenario and start.
    Batch(Box<(Scenario, Option<PeriodicState>, Provenance)>),
}

/// Runs the jobs of one batch (see the module docs); the records of the jobs that finished
/// (none of a batch that was cancelled), each with its position in `jobs`.
pub fn run_points(
    case: &Case,
    jobs: &[Job<'_>],
    cancelled: &dyn Fn() -> bool,
) -> Vec<(usize, SampleRecord)> {
    if let [j] = jobs {
        let key = j.key.clone();
        let rec = run_point(case, j.index, key, j.level, j.xi, j.warm, cancelled);
        return rec.map(|r| (0, r)).into_iter().collect();
    }
    let prepared: Vec<Prepared> = jobs.iter().map(|j| prepare(case, j)).collect();
    let mut out = Vec::new();
    let mut alone = Vec::new();
    let mut batch = Vec::new();
    for (i, p) in prepared.into_iter().enumerate() {
        match p {
            Prepared::Done(r) => out.push((i, *r)),
            Prepared::Alone => alone.push(i),
            Prepared::Batch(b) => {
                let (sc, start, prov) = *b;
                batch.push((i, sc, start, prov));
            }
        }
    }
    let same_solver = batch.iter().all(|b| b.1.solver == batch[0].1.solver);
    if !same_solver {
        alone.extend(batch.drain(..).map(|b| b.0));
    }
    if !batch.is_empty() {
        let runs: Vec<BatchRun> = batch
            .iter()
            .map(|(_, sc, start, _)| BatchRun {
                net: &sc.network,
                inflow: &sc.inflow,
                start: start.as_ref(),
            })
            .collect();
        let clock = Instant::now();
        match simulate_batch(&runs, &batch[0].1.solver, cancelled) {
            Ok(sims) => {
                let share = clock.elapsed().as_secs_f64() / sims.len() as f64;
                for ((i, sc, _, prov), sim) in batch.iter().zip(&sims) {
                    let mut o = output_of(case, sc, sim, share);
                    o.warm_from = prov.from.clone();
                    o.warm_weights = prov.weights.clone();
                    out.push((*i, record(&jobs[*i], case, SampleOutcome::Ok(o))));
                }
            }
            Err(SolverError::Cancelled) => return out,
            Err(_) => alone.extend(batch.iter().map(|b| b.0)),
        }
    }
    for i in alone {
        let j = &jobs[i];
        let key = j.key.clone();
        if let Some(r) = run_point(case, j.index, key, j.level, j.xi, j.warm, cancelled) {
            out.push((i, r));
        }
    }
    out.sort_by_key(|(i, _)| *i);
    out
}

/// The record of job `j` with `outcome`.
fn record(j: &Job<'_>, case: &Case, outcome: SampleOutcome) -> SampleRecord {
    SampleRecord {
        index: j.index,
        key: j.key.clone(),
        level: j.level,
        xi: j.xi.to_vec(),
        inputs: case.physical(j.xi),
        outcome,
    }
}

/// A job's scenario and start: cold without donors; the prediction from its donors when
/// [`run_point`] would start from it (weights given, every donor decoded, the prediction
/// accepted); the nearest donor's state when it is the only donor; anything else runs alone.
fn prepare(case: &Case, j: &Job<'_>) -> Prepared {
    let x = case.physical(j.xi);
    let sized = scenario_at(case, &x)
        .map_err(|e| e.to_string())
        .and_then(|sc| sc.check_size().map(|_| sc).map_err(|e| e.to_string()));
    let sc = match sized {
        Ok(sc) => sc,
        Err(reason) => {
            let failed = record(j, case, SampleOutcome::Failed { reason });
            return Prepared::Done(Box::new(failed));
        }
    };
    let Some((warm, d0)) = j.warm.and_then(|w| w.donors.first().map(|d0| (w, d0))) else {
        return Prepared::Batch(Box::new((sc, None, Provenance::default())));
    };
    let Ok(nearest) = d0.state.decode() else {
        return Prepared::Alone;
    };
    let from = Some(d0.key.to_string());
    if warm.donors.len() < 2 {
        let prov = Provenance {
            from,
            weights: vec![],
        };
        return Prepared::Batch(Box::new((sc, Some(nearest), prov)));
    }
    match predicted(case, &sc, warm, &nearest).ok() {
        Some((state, weights)) => {
            Prepared::Batch(Box::new((sc, Some(state), Provenance { from, weights })))
        }
        None => Prepared::Alone,
    }
}
