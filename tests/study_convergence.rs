//! The convergence verdict of `study::convergence`: thresholds applied as stated, a verdict
//! that flips where an analytic index change crosses its threshold, and the per-quantity
//! summary over arteries (smooth, kinked and constant outputs).

use pulsescope::analysis::Qoi;
use pulsescope::study::convergence::{
    fits, last_step, steps, study_steps, summarize, Check, IndexVerdicts, OutputConvergence,
    SobolIndex, Status, Step, Thresholds, Verdict,
};
use pulsescope::study::stats::{ArteryInfo, PointResult, StatsContext};
use pulsescope::study::StudyId;
use pulsescope::uq::pce::Projector;
use pulsescope::uq::{Basis, OutputStatistics, Rule, SparseGrid};

fn stats(mean: f64, std: f64, first: [f64; 2], total: [f64; 2]) -> OutputStatistics {
    OutputStatistics {
        mean,
        variance: std * std,
        std,
        first: first.to_vec(),
        second: vec![
            vec![0.0, total[0] - first[0]],
            vec![total[0] - first[0], 0.0],
        ],
        total: total.to_vec(),
        correlation: vec![0.5, 0.5],
    }
}

/// Each check compares the stated quantity with the stated threshold: the verdict is yes just
/// below it and no just above it.
#[test]
fn thresholds_are_applied_as_stated() {
    let th = Thresholds::DEFAULT;
    let fine = stats(100.0, 10.0, [0.60, 0.30], [0.70, 0.40]);
    // mean change 0.99 (0.0099 |E|), std change 0.49 (0.049 sd), S_1 change 0.049
    let near = stats(100.99, 10.49, [0.649, 0.30], [0.749, 0.40]);
    let o = OutputConvergence::new(&near, &fine, 0.99);
    assert!((o.value(Check::Holdout) - 0.099).abs() < 1e-12);
    assert!((o.value(Check::Mean) - 0.0099).abs() < 1e-12);
    assert!((o.value(Check::Std) - 0.049).abs() < 1e-12);
    assert!((o.value(Check::First) - 0.049).abs() < 1e-12);
    assert_eq!(o.overall(&th), Verdict::Converged, "{}", o.explain(&th));
    assert_eq!(o.index_verdict(0, false, &th), Verdict::Converged);
    // just above each threshold, one at a time
    let far = stats(101.01, 10.0, [0.60, 0.30], [0.70, 0.40]);
    let o = OutputConvergence::new(&far, &fine, 0.5);
    assert_eq!(o.verdict(Check::Mean, &th), Verdict::NotConverged);
    assert_eq!(o.verdict(Check::First, &th), Verdict::Converged);
    let o = OutputConvergence::new(&stats(100.0, 10.51, [0.6, 0.3], [0.7, 0.4]), &fine, 0.5);
    assert_eq!(o.verdict(Check::Std, &th), Verdict::NotConverged);
    let o = OutputConvergence::new(&stats(100.0, 10.0, [0.6, 0.351], [0.7, 0.4]), &fine, 0.5);
    assert_eq!(o.verdict(Check::First, &th), Verdict::NotConverged);
    assert_eq!(o.index_verdict(0, false, &th), Verdict::Converged);
    assert_eq!(o.index_verdict(1, false, &th), Verdict::NotConverged);
    let o = OutputConvergence::new(&fine, &fine, 1.01);
    assert_eq!(o.verdict(Check::Holdout, &th), Verdict::NotConverged);
    assert_eq!(
        o.verdict(Check::Total, &th),
        Verdict::NotConverged,
        "hold-out gates all"
    );
    assert!(o
        .explain(&th)
        .contains("hold-out RMS error / std 0.101 > 0.1"));
    // a NaN never passes
    let o = OutputConvergence::new(&fine, &fine, f64::NAN);
    assert_eq!(o.overall(&th), Verdict::NotConverged);
    // a constant output (std 1e-12 of |E|, e.g. AF at its own reference artery) is not judged
    let c = stats(1.0, 1e-12, [0.9, 0.1], [0.9, 0.1]);
    let o = OutputConvergence::new(&stats(1.0, 2e-12, [0.1, 0.9], [0.1, 0.9]), &c, 1e-13);
    assert_eq!(o.overall(&th), Verdict::Constant);
    assert!(o.failures(&th).is_empty());
}

/// `u = x1 + b x2^2` on U(-1, 1)^2. The order-1 chaos of level 2 has S_2 = 0 exactly (a
/// symmetric rule gives x2^2 no linear part); the order-2 chaos of level 3 is exact, with
/// `S_2 = b^2 (4/45) / (1/3 + b^2 (4/45))` (Var x1 = 1/3, Var x2^2 = 1/5 - 1/9). So the level
/// change of S_2 (and of S_1, S_T1, S_T2) is that S_2, and the first-order check flips at
/// `b^2 = 15 S / (4 (1 - S))` with S = 0.05.
#[test]
fn index_verdict_flips_where_the_analytic_change_crosses_the_threshold() {
    let g = SparseGrid::new(2, 3, Rule::GaussPatterson).expect("grid");
    let rule = |l: usize| {
        let order = l - 1;
        let gl = SparseGrid::new(2, l, Rule::GaussPatterson)?;
        let p = Projector::for_grid(Basis::total_degree(2, order)?, &gl)?;
        p.ensure_resolved()?;
        Ok((l >= 2).then_some((order, p)))
    };
    let th = Thresholds::DEFAULT;
    for (s2, verdict) in [
        (0.045f64, Verdict::Converged),
        (0.055, Verdict::NotConverged),
    ] {
        let b = (15.0 * s2 / (4.0 * (1.0 - s2))).sqrt();
        let vals: Vec<Vec<f64>> = (0..g.len())
            .map(|k| {
                let x = g.point(k);
                vec![x[0] + b * x[1] * x[1]]
            })
            .collect();
        let rows: Vec<Option<&[f64]>> = vals.iter().map(|v| Some(v.as_slice())).collect();
        let f = fits(&g, &rows, 1, &rule).expect("fits");
        let st = steps(&g, &rows, &f).expect("steps");
        assert_eq!(st.len(), 1);
        assert_eq!((st[0].from_order, st[0].order), (1, 2));
        let o = &st[0].outputs[0];
        assert!(
            (o.first_by_input[1] - s2).abs() < 1e-12,
            "{:?}",
            o.first_by_input
        );
        assert!((o.value(Check::First) - s2).abs() < 1e-12);
        assert!((o.value(Check::Total) - s2).abs() < 1e-12);
        assert_eq!(o.passes(Check::First, &th), verdict == Verdict::Converged);
        assert_eq!(o.passes(Check::Total, &th), verdict == Verdict::Converged);
    }
}

fn artery(vessel: usize, id: u32) -> ArteryInfo {
    ArteryInfo {
        vessel,
        id,
        name: format!("a{id}"),
        group: "g".into(),
        path_distance_m: 0.0,
        generation: 0,
    }
}

/// Three arteries of one quantity on a 2-input order-3 study: a cubic (in the span: round-off
/// hold-out), `|x1| + x2` (kinked: a hold-out error of order 0.1-0.3 of its std, not
/// converged) and a constant (not judged). The summary names the kinked artery as the worst
/// and counts one unconverged artery.
#[test]
fn summary_names_the_kinked_artery() {
    let grid = SparseGrid::new(2, 6, Rule::GaussPatterson).expect("grid");
    let ctx = StatsContext {
        study: StudyId(1),
        inputs: vec!["x1".into(), "x2".into()],
        quantities: vec![Qoi::Pp],
        arteries: vec![artery(0, 11), artery(1, 12), artery(2, 13)],
        groups: Vec::new(),
        order: 3,
        grid: grid.clone(),
        adaptive: None,
    };
    let points: Vec<PointResult> = (0..grid.len())
        .map(|k| {
            let x = grid.point(k);
            PointResult::Ok(vec![
                1.0 + x[0] * x[1] * x[1] + 0.3 * x[1].powi(3),
                x[0].abs() + x[1],
                2.0,
            ])
        })
        .collect();
    let st = study_steps(&ctx, &points).expect("steps");
    let last = st.last().expect("steps");
    assert_eq!((last.from_level, last.level, last.order), (5, 6, 3));
    let th = Thresholds::DEFAULT;
    assert_eq!(last.outputs[0].overall(&th), Verdict::Converged);
    assert!(last.outputs[0].holdout < 1e-12);
    assert_eq!(last.outputs[1].overall(&th), Verdict::NotConverged);
    let e = last.outputs[1].holdout;
    assert!(e > 0.05 && e < 0.5, "kinked hold-out {e}");
    assert_eq!(last.outputs[2].overall(&th), Verdict::Constant);
    let s = &summarize(&ctx, last, &th)[0];
    assert_eq!(
        (s.worst_holdout_artery, s.not_converged, s.arteries),
        (12, 1, 3)
    );
    assert!(!s.converged);
    assert!((s.worst_holdout - e).abs() < 1e-15);
    // the report's step (the last one, from its two fits only) is the same
    assert_eq!(last_step(&ctx, &points).expect("step").as_ref(), Some(last));
    // the study stops at an incomplete level: no step into it
    let mut partial = points.clone();
    partial[grid.new_at_level(6).start] = PointResult::Missing;
    let st = study_steps(&ctx, &partial).expect("steps");
    assert_eq!(st.last().map(|s| s.level), Some(5));
    let ls = last_step(&ctx, &partial)
        .expect("step")
        .expect("levels 4, 5");
    assert_eq!((ls.from_level, ls.level), (4, 5));
    assert_eq!(
        last_step(&ctx, &points[..1]).expect("step"),
        None,
        "one level only"
    );
}

/// The per-index verdicts a front end reads (`IndexVerdicts`): from a hand-made step whose
/// index changes are known by construction (S1 of input 1 moves by 0.051 > 0.05, every other
/// index by at most 0.049), each index gets its own verdict with the numbers in its reason;
/// from a study, the kinked and constant arteries of the summary above are marked, and a study
/// of one complete level cannot be judged.
#[test]
fn index_verdicts_mark_each_bar() {
    let th = Thresholds::DEFAULT;
    let fine = stats(100.0, 10.0, [0.60, 0.30], [0.70, 0.40]);
    let coarse = stats(100.0, 10.0, [0.649, 0.351], [0.749, 0.40]);
    let ctx = StatsContext {
        study: StudyId(2),
        inputs: vec!["x1".into(), "x2".into()],
        quantities: vec![Qoi::Rm],
        arteries: vec![artery(0, 7)],
        groups: Vec::new(),
        order: 3,
        grid: SparseGrid::new(2, 3, Rule::GaussPatterson).expect("grid"),
        adaptive: None,
    };
    let step = Step {
        from_level: 2,
        from_order: 1,
        from_points: 5,
        level: 3,
        order: 3,
        points: 17,
        outputs: vec![OutputConvergence::new(&coarse, &fine, 0.5)],
    };
    let v = IndexVerdicts::from_step(&ctx, Status::Judged, Some(&step), &th);
    assert_eq!(v.level(), Some(3));
    let s1_x1 = v.get(0, Qoi::Rm, 0, SobolIndex::First);
    assert!(s1_x1.converged, "{}", s1_x1.reason);
    assert_eq!(
        s1_x1.reason,
        "level 2 -> 3: S1_x1 change 0.049 <= 0.05; hold-out RMS error / std 0.050 <= 0.1"
    );
    let s1_x2 = v.get(0, Qoi::Rm, 1, SobolIndex::First);
    assert!(!s1_x2.converged);
    assert!(
        s1_x2.reason.contains("S1_x2 change 0.051 > 0.05"),
        "{}",
        s1_x2.reason
    );
    assert!(v.get(0, Qoi::Rm, 0, SobolIndex::Total).converged);
    assert!(v.get(0, Qoi::Rm, 1, SobolIndex::Total).converged);
    // what the study does not have is named, not a panic
    assert!(v
        .get(0, Qoi::Pp, 0, SobolIndex::First)
        .reason
        .contains("does not keep pp"));
    assert!(!v.get(1, Qoi::Rm, 0, SobolIndex::First).converged);
    assert!(!v.get(0, Qoi::Rm, 2, SobolIndex::First).converged);
    // the hold-out error gates every index of its output
    let gated = OutputConvergence::new(&fine, &fine, 1.2);
    let step = Step {
        outputs: vec![gated],
        ..step
    };
    let v = IndexVerdicts::from_step(&ctx, Status::Judged, Some(&step), &th);
    let r = v.get(0, Qoi::Rm, 0, SobolIndex::Total);
    assert!(
        !r.converged && r.reason.contains("hold-out RMS error / std 0.120 > 0.1"),
        "{}",
        r.reason
    );

    // From a study: the cubic, |x1| + x2 and constant arteries of `summary_names_the_kinked_artery`.
    let grid = SparseGrid::new(2, 6, Rule::GaussPatterson).expect("grid");
    let ctx = StatsContext {
        quantities: vec![Qoi::Pp],
        arteries: vec![artery(0, 11), artery(1, 12), artery(2, 13)],
        grid: grid.clone(),
        ..ctx
    };
    let points: Vec<PointResult> = (0..grid.len())
        .map(|k| {
            let x = grid.point(k);
            PointResult::Ok(vec![1.0 + x[0] * x[1] * x[1], x[0].abs() + x[1], 2.0])
        })
        .collect();
    let v = IndexVerdicts::of_study(&ctx, &points, &th).expect("verdicts");
    assert_eq!(v.level(), Some(6));
    for i in 0..2 {
        for k in [SobolIndex::First, SobolIndex::Total] {
            assert!(v.get(0, Qoi::Pp, i, k).converged, "cubic {i} {k:?}");
            let kinked = v.get(1, Qoi::Pp, i, k);
            assert!(
                !kinked.converged && kinked.reason.contains("hold-out"),
                "{}",
                kinked.reason
            );
            let c = v.get(2, Qoi::Pp, i, k);
            assert!(
                !c.converged && c.reason.contains("constant"),
                "{}",
                c.reason
            );
        }
    }
    let one = IndexVerdicts::of_study(&ctx, &points[..1], &th).expect("verdicts");
    assert_eq!(one.level(), None);
    let r = one.get(0, Qoi::Pp, 0, SobolIndex::First);
    assert!(!r.converged);
    assert_eq!(r.reason, "cannot be judged: one level");
}
