//! The runner in process: events, failed samples and what the statistics fall back to,
//! cancellation.

mod common;

use pulsescope::study::case;
use pulsescope::study::stats::PointResult;
use pulsescope::study::store::NullSink;
use pulsescope::study::{run, Outcome, Study, StudyEvent};
use pulsescope::uq::Distribution;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{mpsc, Arc};

fn small_case(qmax: Option<(f64, f64)>) -> case::Case {
    let text = common::small_inflow_case("small", 2, 2, 1, r#""pp""#, 8);
    let mut c = case::parse(&text, "small.toml", None).expect("case");
    if let Some((a, b)) = qmax {
        // Bypasses the loader's check on purpose: some points then have no Stevens phase.
        c.inputs[2].distribution = Distribution::uniform(a, b).expect("uniform");
    }
    c
}

/// Points whose Qmax/Qmean ratio admits no Stevens phase (ratio < ~4.8 for n = 13) fail with
/// their reason; level 2 is then incomplete, the statistics stay at level 1 and say so, and
/// nothing is dropped silently: every failure is in the events and in the statistics.
#[test]
fn failed_samples_make_the_level_incomplete() {
    // Qmax in [100, 1200] ml/s: the centre (650) works, the level-2 point at
    // xi = -sqrt(3/5) (Qmax = 224 ml/s) cannot.
    let study = Study::new(small_case(Some((100.0, 1200.0))), None).expect("study");
    let (tx, rx) = mpsc::channel();
    let cancel = AtomicBool::new(false);
    let (summary, points) = run(&study, Vec::new(), &mut NullSink, 2, &tx, &cancel).expect("run");
    drop(tx);
    let events: Vec<StudyEvent> = rx.iter().collect();
    assert!(matches!(events.first(), Some(StudyEvent::Planned(_))));
    assert!(matches!(events.last(), Some(StudyEvent::Finished { .. })));
    assert!(events.iter().all(|e| e.study() == study.id));
    let failures: Vec<_> = events
        .iter()
        .filter_map(|e| match e {
            StudyEvent::SampleFailed { failure, .. } => Some(failure.clone()),
            _ => None,
        })
        .collect();
    assert_eq!(failures.len(), 1, "{failures:?}");
    assert!(
        failures[0].reason.contains("no phase angle"),
        "{}",
        failures[0].reason
    );
    assert!((failures[0].inputs[2] - (650.0 - 550.0 * 0.6f64.sqrt())).abs() < 1e-9);
    let levels: Vec<_> = events
        .iter()
        .filter_map(|e| match e {
            StudyEvent::LevelCompleted {
                level,
                failures,
                statistics,
                ..
            } => Some((*level, failures.len(), statistics.as_ref().map(|s| s.level))),
            _ => None,
        })
        .collect();
    assert_eq!(levels, vec![(1, 0, Some(1)), (2, 1, Some(1))]);
    assert_eq!(summary.outcome, Outcome::CompleteWithFailures);
    assert_eq!(summary.last_complete_level, Some(1));
    let st = study.statistics(&points).expect("statistics");
    assert!(st.finished && !st.levels[1].complete);
    assert_eq!(st.statistics.as_ref().map(|s| s.level), Some(1));
    assert_eq!(st.failures.len(), 1);
}

/// Cancelling after the first finished sample stops the study: outcome Cancelled, fewer runs
/// than points, and the finished samples are kept (a later run resumes from them).
#[test]
fn cancel_stops_and_keeps_finished_samples() {
    let study = Study::new(small_case(None), None).expect("study");
    let (tx, rx) = mpsc::channel();
    let cancel = Arc::new(AtomicBool::new(false));
    let flag = cancel.clone();
    let watcher = std::thread::spawn(move || {
        let mut seen = 0;
        for e in rx {
            if let StudyEvent::SampleFinished { .. } = e {
                seen += 1;
                flag.store(true, Ordering::Relaxed);
            }
        }
        seen
    });
    let (summary, points) = run(&study, Vec::new(), &mut NullSink, 2, &tx, &cancel).expect("run");
    drop(tx);
    let seen = watcher.join().expect("watcher");
    assert_eq!(summary.outcome, Outcome::Cancelled);
    assert!(summary.ran < 7 && summary.ran >= 1, "ran {}", summary.ran);
    assert_eq!(seen, summary.ran);
    let kept = points
        .iter()
        .filter(|p| matches!(p, PointResult::Ok(_)))
        .count();
    assert_eq!(kept, summary.ran);
    // Resume from the kept points, to the end.
    let (tx, _rx) = mpsc::channel();
    let (s2, _) = run(
        &study,
        points,
        &mut NullSink,
        1,
        &tx,
        &AtomicBool::new(false),
    )
    .expect("resume");
    assert_eq!(s2.outcome, Outcome::Complete);
    assert_eq!(s2.resumed + s2.ran, 7);
}
