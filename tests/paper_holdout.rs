//! The paper comparison's hold-out criterion on a store (issue 19 §1: "whether the indices a
//! finding rests on are converged"), from a synthetic inflow store (T, Qmean, Qmax; values
//! given by functions whose verdicts are known analytically, tests/common/synthetic.rs) read by
//! the loader the document's generator uses (`paper::load::studies`):
//!
//! - PP, p_mean, AD, AF are linear in the inputs: the level-2 chaos predicts the runs level 3
//!   adds to round-off (hold-out error < 1e-9).
//! - `RM = 0.5 + 0.1 |xi1|` has a kink and no linear part: the order-1 chaos of level 2 is
//!   its mean, whose L2 error is the whole std (closed form; relative error 1.0), far above
//!   0.10. The hold-out points are not a sample of the measure: a factor 2 either way.

mod common;
#[path = "common/synthetic.rs"]
mod synthetic;

use pulsescope::paper::convergence::Criterion;
use pulsescope::paper::load::{self, Dirs};
use pulsescope::paper::{markdown, score};
use pulsescope::study::Qoi;
use std::path::PathBuf;

fn model(q: Qoi, a: usize, xi: &[f64]) -> f64 {
    let lin = 1.0 + 0.05 * xi[0] + 0.02 * xi[1] + 0.03 * xi[2] + 0.001 * a as f64;
    match q {
        Qoi::PMean => 12_000.0 * lin,
        Qoi::Pp | Qoi::PSys | Qoi::PDia => 5_000.0 * lin,
        Qoi::Ad => 0.05 * lin,
        Qoi::Af => lin,
        Qoi::Rm | Qoi::RmRms => 0.5 + 0.1 * xi[0].abs(),
    }
}

#[test]
fn the_holdout_criterion_marks_the_kinked_quantity() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("paper_holdout-inflow");
    let case =
        common::small_inflow_case("inflow", 3, 3, 2, r#""p_mean", "pp", "ad", "rm", "af""#, 16);
    synthetic::write_store(&dir, &case, 3, &model);
    let loaded = load::studies(&Dirs {
        reference: Some(dir),
        ..Dirs::default()
    })
    .expect("the generator's loader reads the store");
    let r = loaded.studies.reference.as_ref().expect("ref");
    let l = r.scoring();
    assert_eq!(l.level, 3);
    let a1 = l.artery(1).expect("A1");
    let pp = a1
        .stat(Qoi::Pp)
        .and_then(|s| s.holdout)
        .expect("PP hold-out");
    assert!(pp < 1e-9, "linear PP: hold-out {pp}");
    assert_eq!(
        l.previous,
        Some((2, 1)),
        "level 2 resolves order 1 in 3 dimensions"
    );
    let rm = a1
        .stat(Qoi::Rm)
        .and_then(|s| s.holdout)
        .expect("RM hold-out");
    assert!((0.5..=2.0).contains(&rm), "kinked RM: hold-out {rm}");

    let card = score(&loaded.studies);
    let holdout = |n: u8| {
        let f = card
            .findings
            .iter()
            .find(|f| f.number == n)
            .expect("finding");
        let a = f.convergence.scoring.as_ref().expect("assessed");
        let c = a
            .criteria
            .iter()
            .find(|c| c.criterion == Criterion::Holdout)
            .expect("hold-out criterion")
            .clone();
        (a.converged, c)
    };
    // F33 reads RM: not converged by the hold-out error, which its worst row shows.
    let (conv, c) = holdout(33);
    assert_eq!((conv, c.pass), (Some(false), Some(false)));
    assert!(
        c.worst[0].value > 0.1 && c.worst[0].what.contains("RM"),
        "{:?}",
        c.worst
    );
    // F20 reads PP only: the hold-out criterion passes.
    let (_, c) = holdout(20);
    assert_eq!(c.pass, Some(true), "{:?}", c.worst);

    let mut table = String::new();
    markdown::findings_table(&mut table, &card);
    assert!(table
        .lines()
        .next()
        .unwrap_or("")
        .ends_with("| hold-out error (RMS / std <= 0.1) |"));
    let f33 = table
        .lines()
        .find(|l| l.starts_with("| F33 |"))
        .expect("F33 row");
    assert!(f33.contains("**no**: holdout RMS/sd"), "{f33}");
}
