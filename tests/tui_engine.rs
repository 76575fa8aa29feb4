//! The engine behind the workbench on a real (one-run) study: the inflow case at level 1 in a
//! temporary directory. A run, a resume that replays the store, and a watcher of the same
//! directory must each deliver the plan, the sample and the level's statistics, tagged with
//! the workbench's id.

#[path = "common/close.rs"]
mod close;
use close::assert_close;

use pulsescope::tui::data::StudyMsg;
use pulsescope::tui::engine::{StudyConfig, Workers, CASES};
use pulsescope::tui::{channel, Effect, Engine, Event};
use std::sync::Arc;
use std::time::{Duration, Instant};

fn collect(
    rx: &std::sync::mpsc::Receiver<Event>,
    until: fn(&StudyMsg) -> bool,
) -> Vec<(u64, StudyMsg)> {
    let t0 = Instant::now();
    let mut out = Vec::new();
    while t0.elapsed() < Duration::from_secs(60) {
        if let Ok(Event::Study(id, m)) = rx.recv_timeout(Duration::from_millis(200)) {
            let stop = until(&m);
            out.push((id, m));
            if stop {
                break;
            }
        }
    }
    out
}

#[test]
fn run_resume_and_watch_a_one_point_study() {
    let root = std::env::temp_dir().join(format!("pulsescope-engine-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    let sc = Arc::new(pulsescope::preset::resolve("network55").expect("preset"));
    let config = StudyConfig {
        root: root.clone(),
        level: Some(1),
        threads: 1,
        network: None,
    };
    let (tx, rx) = channel();
    let mut w = Workers::new(tx.clone(), Arc::clone(&sc), config.clone(), CASES);
    w.apply(Effect::RunStudy { case: 0, id: 7 });
    let msgs = collect(&rx, |m| {
        matches!(m, StudyMsg::Finished | StudyMsg::Error(_))
    });
    assert!(msgs.iter().all(|(id, _)| *id == 7));
    let kinds: Vec<&StudyMsg> = msgs.iter().map(|(_, m)| m).collect();
    assert!(
        matches!(kinds[0], StudyMsg::Planned { level_runs, inputs, .. } if level_runs == &vec![1] && inputs.len() == 3),
        "{kinds:?}"
    );
    let StudyMsg::SampleDone { index: 0, result } = kinds[1] else {
        panic!("the one sample: {:?}", kinds[1]);
    };
    assert_eq!(result.values.len(), 55);
    // PP at the ascending aorta of the nominal run: positive and a few tens of mmHg.
    let pp = pulsescope::units::pa_to_mmhg(result.values[0][pulsescope::study::Qoi::Pp]);
    assert!(pp > 5.0 && pp < 100.0, "PP {pp} mmHg");
    assert!(result
        .waveforms
        .as_ref()
        .is_some_and(|w| !w[0].p.is_empty()));
    assert!(matches!(kinds[2], StudyMsg::LevelDone(l) if l.level == 1 && l.arteries.len() == 55));
    // The level's surrogate, fitted once by the engine right after it. Reference: a one-point
    // level projects on the constant (order 0), so the surrogate is that run everywhere.
    let StudyMsg::Surrogate(fit) = kinds[3] else {
        panic!("the level's surrogate: {:?}", kinds[3]);
    };
    assert_eq!((fit.0.level, fit.0.points, fit.0.order), (1, 1, 0));
    let p = fit.0.predict(&[]).expect("a prediction at the means");
    let sur_pp = p
        .value(&fit.0.quantities, 0, pulsescope::study::Qoi::Pp)
        .expect("PP kept");
    let run_pp = result.values[0][pulsescope::study::Qoi::Pp];
    assert_close(sur_pp, run_pp, 1e-9, 0.0);
    assert!(matches!(kinds.last(), Some(StudyMsg::Finished)));
    w.shutdown();
    assert!(root.join("inflow").join("manifest.json").is_file());

    // A new session resumes: the stored sample is replayed, nothing runs again.
    let mut w = Workers::new(tx.clone(), Arc::clone(&sc), config, CASES);
    w.apply(Effect::RunStudy { case: 0, id: 8 });
    let msgs = collect(&rx, |m| {
        matches!(m, StudyMsg::Finished | StudyMsg::Error(_))
    });
    assert!(
        matches!(msgs[0], (8, StudyMsg::SampleDone { index: 0, .. })),
        "{msgs:?}"
    );
    assert!(matches!(&msgs[1].1, StudyMsg::Planned { resumed: 1, .. }));
    assert!(
        msgs.iter()
            .any(|(_, m)| matches!(m, StudyMsg::Surrogate(_))),
        "a resumed complete level brings its surrogate: {msgs:?}"
    );
    w.shutdown();

    // A watcher of the directory sees the same.
    let watch = StudyConfig {
        root: root.clone(),
        level: None,
        threads: 1,
        network: None,
    };
    let mut w = Workers::new(tx, sc, watch, &[]);
    w.watch(root.join("inflow"), 9);
    let msgs = collect(&rx, |m| {
        matches!(m, StudyMsg::Finished | StudyMsg::Error(_))
    });
    let kinds: Vec<&StudyMsg> = msgs.iter().map(|(_, m)| m).collect();
    assert!(matches!(kinds[0], StudyMsg::Planned { .. }), "{kinds:?}");
    assert!(matches!(kinds[1], StudyMsg::SampleDone { index: 0, .. }));
    assert!(matches!(kinds[2], StudyMsg::LevelDone(l) if l.level == 1));
    assert!(matches!(kinds[3], StudyMsg::Surrogate(f) if f.0.level == 1));
    assert!(matches!(kinds[4], StudyMsg::Finished));
    w.shutdown();
    let _ = std::fs::remove_dir_all(&root);
}
