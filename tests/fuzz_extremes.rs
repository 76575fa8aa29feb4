//! Extreme but valid inputs, at the corners of the input box: T at -20 % and +20 % of 0.86 s
//! (Brault et al. 2017, Table 1), Qmean at +-10 % of 100 ml/s, Qmax at the smallest ratio
//! Qmax/Qmean that still has a Stevens phase (computed by the inflow module itself, n = 13)
//! and at the largest Qmax the workbench's scan allows (2000 ml/s), and the ascending aorta's
//! c0 at both ends of the scan's stiffness range (beta x 0.2 and x 5, so c0 x sqrt(0.2) and
//! x sqrt(5)). Each corner is a one-point study (level 1: the point is the centre of a box
//! of relative width 2e-9 around the corner) run by the real runner into a real store, on
//! network55 with a coarse mesh (5 elements/m, at most 3 cycles: the test checks that nothing
//! aborts, not the physics).
//!
//! Expected: the study returns normally for every corner, and its store holds exactly one
//! record, either a finished sample or a failed one with a non-empty reason.

use pulsescope::inflow::{InflowError, Stevens};
use pulsescope::study::scan::ScanParam;
use pulsescope::study::store::{read_samples, Store};
use pulsescope::study::{case, run, Outcome, Study, StudyEvent};
use std::sync::atomic::AtomicBool;
use std::sync::mpsc;

/// The smallest Qmax/Qmean ratio with a phase, as the inflow module reports it.
fn min_ratio() -> f64 {
    match Stevens::new(0.86, 1e-4, 1e-5, Stevens::DEFAULT_N) {
        Err(InflowError::NoPhase { min_ratio, .. }) => min_ratio,
        other => panic!("a ratio of 0.1 has no phase: {other:?}"),
    }
}

/// An input whose support is the value `x` +- 1e-9 relative (so the level-1 point is `x`).
fn at(name: &str, parameter: &str, x: f64, extra: &str) -> String {
    let e = 1e-9 * x.abs();
    format!(
        "[[input]]\nname = \"{name}\"\nparameter = \"{parameter}\"\n{extra}min = {:e}\nmax = {:e}\n",
        x - e,
        x + e
    )
}

fn corner_case(tag: &str, t: f64, qmean: f64, qmax: f64, c0: f64) -> String {
    format!(
        "name = \"corner-{tag}\"\nnetwork = \"network55\"\n[grid]\nlevel = 1\n[pce]\norder = 0\n\
         [output]\nquantities = [\"pp\", \"ad\"]\nwaveform_samples = 8\n\
         [solver]\nelements_per_m = 5.0\nperiodic_tolerance = 1e-2\nmax_cycles = 3\n{}{}{}{}",
        at("T", "period_s", t, ""),
        at("Qmean", "q_mean_ml_s", qmean, ""),
        at("Qmax", "q_max_ml_s", qmax, ""),
        at("c0_1", "c0_m_s", c0, "artery = 1\n"),
    )
}

#[test]
fn corner_inputs_run_or_fail_as_recorded_samples() {
    let nominal = case::resolve("inflow").expect("the inflow case");
    let net = &nominal.scenario.network;
    let c0_1 = net.vessels[0].c0_at(0.5 * net.vessels[0].length_m, net.blood.rho);
    let (s_lo, s_hi) = ScanParam::Stiffness.range();
    let (q_lo, q_hi) = (90.0, 110.0);
    // The smallest Qmax that still has a phase at Qmean (1 ppm above the bound, which the
    // loader checks on the worst corner of the box).
    let qmax_min = |qmean: f64| min_ratio() * qmean * (1.0 + 1e-6);
    let (_, qmax_max) = ScanParam::QMax.range();
    let corners = [
        ("a", 0.86 * 0.8, q_hi, qmax_min(q_hi), c0_1 * s_lo.sqrt()),
        ("b", 0.86 * 1.2, q_lo, qmax_max, c0_1 * s_hi.sqrt()),
        ("c", 0.86 * 0.8, q_lo, qmax_max, c0_1 * s_hi.sqrt()),
        ("d", 0.86 * 1.2, q_hi, qmax_min(q_hi), c0_1 * s_lo.sqrt()),
    ];
    let root = std::env::temp_dir().join(format!("pulsescope-corners-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    let mut outcomes = Vec::new();
    for (tag, t, qm, qx, c0) in corners {
        let text = corner_case(tag, t, qm, qx, c0);
        let case = case::parse(&text, &format!("corner-{tag}.toml"), None)
            .unwrap_or_else(|e| panic!("corner {tag} is a valid case: {e}\n{text}"));
        let study = Study::new(case, None).expect("a one-point study");
        assert_eq!(study.grid.len(), 1);
        let dir = root.join(tag);
        let (mut store, _, _) =
            Store::open(&dir, &study.case, study.level, 1, None).expect("a fresh store");
        let (tx, rx) = mpsc::channel();
        let cancel = AtomicBool::new(false);
        let (summary, _) = run(&study, Vec::new(), &mut store, 1, &tx, &cancel)
            .unwrap_or_else(|e| panic!("corner {tag} aborted the study: {e}"));
        drop(tx);
        drop(store);
        assert!(summary.outcome != Outcome::Cancelled, "corner {tag}");
        assert_eq!(
            (summary.ran, summary.total),
            (1, 1),
            "corner {tag}: {summary:?}"
        );
        let events: Vec<StudyEvent> = rx.iter().collect();
        assert!(
            matches!(events.last(), Some(StudyEvent::Finished { .. })),
            "corner {tag}: the study finishes"
        );
        let (samples, _) = read_samples(&dir).expect("a valid store");
        assert_eq!(samples.len(), 1, "corner {tag}: one record");
        let rec = &samples[0];
        match rec.reason.as_deref().filter(|_| !rec.is_ok()) {
            Some(reason) => {
                assert!(!reason.trim().is_empty(), "corner {tag}: a reason");
                assert_eq!(summary.failed, 1, "corner {tag}");
            }
            None if rec.is_ok() => {
                assert!(rec.cycles.is_some_and(|c| c >= 1), "corner {tag}: {rec:?}");
                assert_eq!(summary.failed, 0, "corner {tag}");
            }
            None => panic!("corner {tag}: a failed record without a reason: {rec:?}"),
        }
        outcomes.push(format!(
            "{tag}: T={t:.3} s Qmean={qm} Qmax={qx:.2} ml/s c0_1={c0:.3} m/s -> {}",
            if rec.is_ok() {
                "ok".to_string()
            } else {
                format!("failed: {}", rec.reason.clone().unwrap_or_default())
            }
        ));
    }
    eprintln!("{}", outcomes.join("\n"));
    let _ = std::fs::remove_dir_all(&root);
}
