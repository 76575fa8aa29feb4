//! The interactive scan's job slot: one cancellable background run of
//! [`crate::study::scan::run_scan_point_from`], superseded by the next key press, started from
//! the end-of-cycle state of the last finished run (a warm start; cold for the first run, or
//! when the mesh differs). The scan's parameters, their ranges and the model runs are in
//! [`crate::study::scan`].

use crate::preset::Scenario;
use crate::solver::PeriodicState;
use crate::study::scan::{run_point_from, CaseKnobs, ScanFailure, ScanPoint, ScanResult};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

/// The interactive scan's single job slot: starting a job supersedes (cancels) the one before.
///
/// Each job gets a generation number; a job is cancelled as soon as the slot's generation moves
/// on, and its result is tagged with its generation so a late result is recognised as stale.
pub struct ScanJobs {
    generation: Arc<AtomicU64>,
    /// The end-of-cycle state of the last finished run: the warm start of the next one.
    last: Arc<Mutex<Option<Arc<PeriodicState>>>>,
}

impl Default for ScanJobs {
    fn default() -> Self {
        ScanJobs {
            generation: Arc::new(AtomicU64::new(0)),
            last: Arc::new(Mutex::new(None)),
        }
    }
}

impl ScanJobs {
    /// Cancels whatever runs.
    pub fn cancel(&self) {
        self.generation.fetch_add(1, Ordering::SeqCst);
    }

    /// Starts a job for `params` as generation `gen` (which must be larger than any before) on
    /// its own thread (not the study pool: a scan must not queue behind study runs), and calls
    /// `done` with the result unless it was superseded (a superseded job reports nothing, so
    /// `done` never sees [`ScanFailure::Cancelled`]).
    pub fn start<F>(
        &self,
        gen: u64,
        base: Arc<Scenario>,
        (point, knobs): (ScanPoint, Option<Arc<CaseKnobs>>),
        done: F,
    ) where
        F: FnOnce(u64, Result<ScanResult, ScanFailure>) + Send + 'static,
    {
        self.generation.store(gen, Ordering::SeqCst);
        let current = Arc::clone(&self.generation);
        let last = Arc::clone(&self.last);
        let spawned = std::thread::Builder::new()
            .name("scan".into())
            .spawn(move || {
                let cancelled = || current.load(Ordering::Relaxed) != gen;
                let start = last.lock().ok().and_then(|g| g.clone());
                let r = run_point_from(
                    &base,
                    knobs.as_deref(),
                    &point,
                    start.as_deref(),
                    &cancelled,
                );
                let r = r.map(|(res, state)| {
                    if let Ok(mut g) = last.lock() {
                        *g = Some(Arc::new(state));
                    }
                    res
                });
                match r {
                    Err(ScanFailure::Cancelled) => {}
                    _ if cancelled() => {}
                    r => done(gen, r),
                }
            });
        // Without a thread there is no result: the scan pane keeps showing "running" and the
        // next key press tries again (printing would garble the screen).
        drop(spawned);
    }
}
