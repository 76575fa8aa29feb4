//! Runs batched across samples (`solver::simulate_batch`, `study --batch`) against the same
//! runs one by one. Reference: the point-by-point runs of the same scenarios. The tolerance
//! is the runs' periodic tolerance `tol` (the largest cycle-to-cycle change of a midpoint
//! pressure, relative to its pulse pressure, at which a run stops): a run stopped by it is
//! within about `tol` of its periodic state, so two runs of one scenario (alone and batched,
//! with different time steps) are within `2 tol` of each other, every recorded quantity
//! relative to its range over the cycle.

mod common;

use pulsescope::analysis::qoi::network_quantities;
use pulsescope::preset::{self, Scenario, StevensEdit};
use pulsescope::solver::simulate::resample;
use pulsescope::solver::{simulate, simulate_batch, BatchRun, Simulation, SolverError};
use pulsescope::study::case;
use pulsescope::study::stats::{LevelStatistics, PointResult};
use pulsescope::study::store::{NullSink, Store};
use pulsescope::study::{run, Study, StudyStatistics};
use pulsescope::units::mls_to_m3s;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::sync::mpsc;

/// The 55-artery network on a coarse mesh (5 elements/m as `tests/common`'s study cases) at
/// the period 0.86 s, with mean and peak inflow `(qmean, qmax)` [ml/s] and every beta
/// scaled by `stiffness`.
fn scenario(qmean: f64, qmax: f64, stiffness: f64) -> Scenario {
    let mut sc = preset::load_builtin("network55").expect("preset");
    sc.solver.elements_per_m = 5.0;
    sc.set_stevens(StevensEdit {
        period_s: None,
        q_mean_m3_s: Some(mls_to_m3s(qmean)),
        q_max_m3_s: Some(mls_to_m3s(qmax)),
    })
    .expect("Stevens inflow");
    let all: Vec<usize> = (0..sc.network.vessels.len()).collect();
    sc.network.scale_beta(&all, stiffness).expect("beta factor");
    sc
}

/// The largest difference between the series `b` and the reference `a` over one cycle, both
/// resampled on 100 phases, relative to the range of `a`.
fn relative_change(ta: &[f64], a: &[f64], tb: &[f64], b: &[f64], period: f64) -> f64 {
    let ra = resample(ta, a, 0.0, period, 100);
    let rb = resample(tb, b, 0.0, period, 100);
    let (mx, mn) = ra
        .iter()
        .fold((f64::MIN, f64::MAX), |(x, n), &v| (x.max(v), n.min(v)));
    let d = ra
        .iter()
        .zip(&rb)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
    d / (mx - mn).max(1e-300)
}

/// The largest relative difference of any midpoint series (p, u, A, Q) and of the inlet flow
/// between a batched run `b` and the run alone `a`.
fn largest_change(a: &Simulation, b: &Simulation) -> f64 {
    let mut worst = relative_change(&a.t, &a.inlet_q, &b.t, &b.inlet_q, a.period_s);
    for (sa, sb) in a.midpoints.iter().zip(&b.midpoints) {
        for (xa, xb) in [(&sa.p, &sb.p), (&sa.u, &sb.u), (&sa.a, &sb.a)] {
            worst = worst.max(relative_change(&a.t, xa, &b.t, xb, a.period_s));
        }
        let (qa, qb) = (sa.q(), sb.q());
        worst = worst.max(relative_change(&a.t, &qa, &b.t, &qb, a.period_s));
    }
    worst
}

/// Three scenarios of one period (different inflows and stiffnesses, so different time
/// steps and convergence) batched equal the three runs alone within `2 tol` (module docs):
/// every midpoint waveform (p, u, A, Q) and the inlet flow, every artery's pressures (PP,
/// mean, systolic, diastolic) relative to its PP, the net volume in over the last cycle
/// relative to the volume in (measured: at most 1.2e-3 for u, 9e-4 for p, tol = 1e-3); and each batched run
/// is itself periodic to the tolerance.
#[test]
fn a_batch_equals_its_runs_alone() {
    let scs = [
        scenario(90.0, 600.0, 0.9),
        scenario(100.0, 650.0, 1.0),
        scenario(110.0, 700.0, 1.15),
    ];
    let tol = scs[0].solver.periodic_tolerance;
    let alone: Vec<Simulation> = (scs.iter())
        .map(|sc| simulate(&sc.network, &sc.inflow, &sc.solver).expect("run alone"))
        .collect();
    let runs: Vec<BatchRun> = (scs.iter())
        .map(|sc| BatchRun {
            net: &sc.network,
            inflow: &sc.inflow,
            start: None,
        })
        .collect();
    let batch = simulate_batch(&runs, &scs[0].solver, &|| false).expect("batch");
    assert_eq!(batch.len(), 3);
    for ((sc, a), b) in scs.iter().zip(&alone).zip(&batch) {
        assert!(a.converged && b.converged, "{} {}", a.cycles, b.cycles);
        assert!(b.periodic_error < tol, "{}", b.periodic_error);
        let change = largest_change(a, b);
        eprintln!(
            "cycles alone {} batched {}, largest waveform change {change:.2e} (tolerance {tol})",
            a.cycles, b.cycles
        );
        assert!(
            change < 2.0 * tol,
            "waveforms differ by {change:.3e} >= 2 x {tol}"
        );
        let (qa, qb) = (
            network_quantities(a, &sc.network),
            network_quantities(b, &sc.network),
        );
        for (x, y) in qa.iter().zip(&qb) {
            let (x, y) = (&x.midpoint, &y.midpoint);
            for (u, v) in [(x.pp, y.pp), (x.p_mean, y.p_mean), (x.p_sys, y.p_sys)] {
                common::assert_close(v, u, 0.0, 2.0 * tol * x.pp);
            }
            common::assert_close(y.p_dia, x.p_dia, 0.0, 2.0 * tol * x.pp);
        }
        let net_in = |s: &Simulation| s.volume_in - s.volume_out;
        common::assert_close(net_in(b), net_in(a), 0.0, 2.0 * tol * a.volume_in);
    }
}

/// The cold batch run of `sc`.
fn run_of(sc: &Scenario) -> BatchRun<'_> {
    BatchRun {
        net: &sc.network,
        inflow: &sc.inflow,
        start: None,
    }
}

/// Runs of different periods or meshes do not share a batch: the error names the member.
#[test]
fn a_batch_refuses_runs_that_cannot_step_together() {
    let a = scenario(100.0, 650.0, 1.0);
    let mut b = scenario(100.0, 650.0, 1.0);
    b.set_stevens(StevensEdit {
        period_s: Some(0.9),
        ..StevensEdit::default()
    })
    .expect("period");
    let err =
        simulate_batch(&[run_of(&a), run_of(&b)], &a.solver, &|| false).expect_err("two periods");
    assert!(
        matches!(&err, SolverError::Setup(m) if m.contains("batch member 1") && m.contains("period")),
        "{err}"
    );
    let mut c = scenario(100.0, 650.0, 1.0);
    c.network.vessels[0].length_m *= 2.0;
    let err =
        simulate_batch(&[run_of(&a), run_of(&c)], &a.solver, &|| false).expect_err("two meshes");
    assert!(
        matches!(&err, SolverError::Setup(m) if m.contains("batch member 1")),
        "{err}"
    );
}

/// The small inflow study of `tests/common` (level 3, 31 points, 3 inputs) run with
/// `threads` threads, points `batch` at a time.
fn small_study(batch: usize, threads: usize) -> (Study, StudyStatistics) {
    let text = common::small_inflow_case("small", 3, 3, 2, r#""pp""#, 8);
    let c = case::parse(&text, "small.toml", None).expect("case");
    let mut study = Study::new(c, None).expect("study");
    study.batch = batch;
    let (tx, _rx) = mpsc::channel();
    let cancel = AtomicBool::new(false);
    let (_, points) = run(&study, Vec::new(), &mut NullSink, threads, &tx, &cancel).expect("run");
    assert!(points.iter().all(|p| matches!(p, PointResult::Ok(_))));
    let st = study.statistics(&points).expect("statistics");
    (study, st)
}

/// A study batched 4 points at a time gives the statistics of the study run point by point:
/// every artery's PP mean within the periodic tolerance (1e-2 in this case) of the mean, its
/// standard deviation within the tolerance times the mean (the samples move by at most
/// about that), and its first-order Sobol' indices within 0.01 (measured: 1.2e-3).
/// `b`'s first quantity against the reference `a` at every artery: the mean within `tol`
/// relative, the std within `tol` of the mean, the first-order Sobol' indices within 0.01.
fn assert_same_statistics(a: &LevelStatistics, b: &LevelStatistics, tol: f64) {
    let mut worst_sobol: f64 = 0.0;
    for (a, b) in a.arteries.iter().zip(&b.arteries) {
        let (sa, sb) = (&a.quantities[0].stats, &b.quantities[0].stats);
        common::assert_close(sb.mean, sa.mean, tol, 0.0);
        common::assert_close(sb.std, sa.std, 0.0, tol * sa.mean);
        for (x, y) in sa.first.iter().zip(&sb.first) {
            worst_sobol = worst_sobol.max((x - y).abs());
        }
    }
    eprintln!("largest first-order Sobol' difference {worst_sobol:.2e}");
    assert!(worst_sobol < 0.01, "{worst_sobol}");
}

#[test]
fn a_batched_study_has_the_statistics_of_a_point_by_point_one() {
    let (study, one) = small_study(1, 2);
    let (_, four) = small_study(4, 2);
    let tol = study.case.scenario.solver.periodic_tolerance;
    let (one, four) = (
        one.statistics.expect("statistics"),
        four.statistics.expect("statistics"),
    );
    assert_eq!(one.level, 3);
    assert_same_statistics(&one, &four, tol);
}

/// A batched study's statistics are bit-identical for one and for two threads (the batches
/// are a function of the grid alone).
#[test]
fn a_batched_study_does_not_depend_on_the_thread_count() {
    let (_, one) = small_study(4, 1);
    let (_, two) = small_study(4, 2);
    assert_eq!(
        format!("{:?}", one.statistics),
        format!("{:?}", two.statistics)
    );
}

/// The batched small study (4 a batch, 2 threads) run into the store at `dir` (resuming what
/// it holds) to the end.
fn batched_into(dir: &Path) -> StudyStatistics {
    let text = common::small_inflow_case("small", 3, 3, 2, r#""pp""#, 8);
    let mut s =
        Study::new(case::parse(&text, "small.toml", None).expect("case"), None).expect("study");
    s.batch = 4;
    let (mut st, stored, _) = Store::open(dir, &s.case, s.level, s.grid.len(), None).expect("open");
    let prior = s.points_from_store(&stored).expect("prior");
    let (tx, _rx) = mpsc::channel();
    let (_, points) = run(&s, prior, &mut st, 2, &tx, &AtomicBool::new(false)).expect("run");
    s.statistics(&points).expect("statistics")
}

fn tmp(name: &str) -> PathBuf {
    let p = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("solver_batch")
        .join(name);
    let _ = std::fs::remove_dir_all(&p);
    std::fs::create_dir_all(p.parent().expect("parent")).expect("temp dir");
    p
}

/// A batched study resumed after its first 12 records (levels 1 and 2, and 5 of level 3's
/// 24 points: a batch of level 3 part-way) ends with the statistics of the study run through
/// at once, to the bit (a batch with a missing point runs whole, with the same members).
#[test]
fn a_resumed_batched_study_equals_one_run_through() {
    let reference_dir = tmp("reference");
    let reference = batched_into(&reference_dir);
    assert!(reference.finished);
    let dir = tmp("resumed");
    std::fs::create_dir_all(&dir).expect("dir");
    for entry in std::fs::read_dir(&reference_dir).expect("reference dir") {
        let path = entry.expect("entry").path();
        if !path.is_file() {
            continue;
        }
        let name = path.file_name().expect("name").to_owned();
        let mut bytes = std::fs::read(&path).expect("file");
        if name == "samples.jsonl" {
            let text = String::from_utf8(bytes).expect("utf-8");
            let kept: Vec<&str> = text.lines().take(12).collect();
            bytes = (kept.join("\n") + "\n").into_bytes();
        }
        std::fs::write(dir.join(name), bytes).expect("copy");
    }
    let resumed = batched_into(&dir);
    assert_eq!(resumed, reference);
}

/// The small inflow study (level 3, tolerance 1e-2) with the first-cycle test
/// (`solver::periodic`, `SolverConfig::first_cycle_test`): fewer cycles (some warm runs stop
/// after their first), and the statistics of the cycle-to-cycle test alone within the
/// tolerance (means within tol of the mean, stds within tol times the mean, first-order
/// Sobol' indices within 0.01), the bounds of the batched study above.
#[test]
fn the_first_cycle_test_keeps_the_statistics() {
    let text = common::small_inflow_case("small", 3, 3, 2, r#""pp""#, 8);
    let statistics = |first_cycle: bool| {
        let mut s =
            Study::new(case::parse(&text, "small.toml", None).expect("case"), None).expect("study");
        s.case.scenario.solver.first_cycle_test = first_cycle;
        let (tx, _rx) = mpsc::channel();
        let cancel = AtomicBool::new(false);
        let (summary, points) = run(&s, Vec::new(), &mut NullSink, 2, &tx, &cancel).expect("run");
        let st = s.statistics(&points).expect("statistics");
        (summary.cycles, st.statistics.expect("statistics"), s)
    };
    let (cycles_two, two, study) = statistics(false);
    let (cycles_one, one, _) = statistics(true);
    eprintln!("cycles: cycle-to-cycle test {cycles_two}, with the first-cycle test {cycles_one}");
    assert!(cycles_one < cycles_two, "{cycles_one} vs {cycles_two}");
    let tol = study.case.scenario.solver.periodic_tolerance;
    assert_same_statistics(&two, &one, tol);
}
