//! The study's progress on stderr: an [`indicatif`] bar (runs done/total, level, rate, ETA,
//! failures), hidden when stderr is not a terminal or with `--quiet`; failed samples and
//! completed levels are printed as lines above it.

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
    for ev in rx {
        match ev {
            StudyEvent::Planned(p) => {
                resumed = p.resumed;
                target = p.target_level;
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
                    "level {}/{} {:.2} runs/s ETA {} failures {}",
                    progress.level,
                    target,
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
