//! The study's progress on stderr: an [`indicatif`] bar (runs done/total, level, rate, ETA,
//! failures), hidden when stderr is not a terminal or with `--quiet`; failed samples and
//! completed levels (and an adaptive study's generations, with the index sets they add) are
//! printed as lines above it.

use super::output::fmt_secs;
use crate::study::StudyEvent;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::sync::mpsc::Receiver;
use std::time::Instant;

/// The bar, or a hidden one.
fn bar(quiet: bool) -> ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some(0), ProgressDrawTarget::stderr_with_hz(10));
    if let Ok(style) = ProgressStyle::with_template("[{bar:30}] {pos}/{len} {wide_msg}") {
        bar.set_style(style.progress_chars("##."));
    }
    bar
}

/// Shows the events of one study until its sender is dropped.
pub fn progress_loop(rx: Receiver<StudyEvent>, quiet: bool) {
    let bar = bar(quiet);
    let start = Instant::now();
    let mut resumed = 0;
    let mut target = 0;
    let mut adding = String::new();
    for ev in rx {
        match ev {
            StudyEvent::Planned(p) => {
                resumed = p.resumed;
                target = p.target_level;
                // An adaptive study plans each generation: say which index sets it adds.
                adding = crate::study::adaptive_run::adding_text(&p.adding);
                if !quiet && !adding.is_empty() {
                    let n = p.total - p.points_per_level.iter().rev().nth(1).unwrap_or(&0);
                    let runs = if n == 1 { "run" } else { "runs" };
                    bar.suspend(|| eprintln!("level {target}: {adding} ({n} {runs})"));
                }
            }
            StudyEvent::SampleFinished { progress, .. }
            | StudyEvent::SampleFailed { progress, .. } => {
                if let StudyEvent::SampleFailed { failure, .. } = &ev {
                    bar.suspend(|| {
                        eprintln!(
                            "sample {} (key {}, level {}, inputs {:?}) failed: {}",
                            failure.index,
                            failure.key,
                            failure.level,
                            failure.inputs,
                            failure.reason
                        )
                    });
                }
                let ran = progress.done - resumed;
                let rate = ran as f64 / start.elapsed().as_secs_f64().max(1e-9);
                let eta = (progress.total - progress.done) as f64 / rate;
                bar.set_length(progress.total as u64);
                bar.set_position(progress.done as u64);
                bar.set_message(format!(
                    "level {}/{}{}{} {:.2} runs/s ETA {} failures {}",
                    progress.level,
                    target,
                    if adding.is_empty() { "" } else { " " },
                    adding,
                    rate,
                    fmt_secs(eta),
                    progress.failed
                ));
            }
            StudyEvent::LevelCompleted {
                level,
                failures,
                statistics,
                ..
            } => {
                if quiet {
                    continue;
                }
                let used = statistics.as_ref().map(|s| s.level);
                let what = match (failures.len(), used) {
                    (0, _) => "statistics updated".to_string(),
                    (n, Some(u)) => format!("{n} failed points; statistics stay at level {u}"),
                    (n, None) => format!("{n} failed points; no complete level"),
                };
                let el = fmt_secs(start.elapsed().as_secs_f64());
                bar.suspend(|| eprintln!("level {level} complete ({el}): {what}"));
            }
            StudyEvent::Finished { .. } => bar.finish_and_clear(),
        }
    }
    bar.finish_and_clear();
}

/// How long a run goes before a terminal shows its spinner [s] (a run of network55 at its
/// defaults takes under a second and shows nothing).
const SPINNER_AFTER_S: f64 = 1.0;
/// When a run without a terminal on stderr says it is still running [s]: at this time, then
/// at each doubling (10, 20, 40, ... s), so that a log gets a few lines for a long run.
const FIRST_NOTE_S: f64 = 10.0;

/// The progress of one long deterministic run (`run`) on stderr, driven by the solver's
/// cancel poll (every few hundred time steps and at each cycle's end): on a terminal a
/// spinner with the elapsed time once the run has taken [`SPINNER_AFTER_S`], cleared at the
/// end; otherwise a line at [`FIRST_NOTE_S`] and each doubling of it. The solver reports no
/// cycle count while it runs, so the line gives the elapsed time and the cycle cap.
pub struct RunProgress {
    what: String,
    start: Instant,
    bar: Option<ProgressBar>,
    /// The elapsed time of the next spinner update or note [s].
    next: std::cell::Cell<f64>,
}

impl RunProgress {
    /// The progress of a run described by `what` (`network55, T = 0.86 s, at most 30 cycles`).
    pub fn new(what: String) -> Self {
        let bar = std::io::stderr().is_terminal().then(|| {
            let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr_with_hz(4));
            if let Ok(style) = ProgressStyle::with_template("{spinner} {wide_msg}") {
                bar.set_style(style);
            }
            bar
        });
        let next = if bar.is_some() {
            SPINNER_AFTER_S
        } else {
            FIRST_NOTE_S
        };
        RunProgress {
            what,
            start: Instant::now(),
            bar,
            next: std::cell::Cell::new(next),
        }
    }

    /// One poll of the solver: updates the spinner (at most 4 times a second) or writes the
    /// note that is due. Never cancels the run.
    pub fn poll(&self) -> bool {
        let t = self.start.elapsed().as_secs_f64();
        if t < self.next.get() {
            return false;
        }
        match &self.bar {
            Some(bar) => {
                self.next.set(t + 0.25);
                bar.set_message(format!("run {}: {} so far", self.what, fmt_secs(t)));
                bar.tick();
            }
            None => {
                self.next.set(2.0 * self.next.get());
                eprintln!("run {}: still running after {}", self.what, fmt_secs(t));
            }
        }
        false
    }

    /// Clears the spinner.
    pub fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}
