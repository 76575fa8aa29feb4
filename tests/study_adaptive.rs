//! Adaptive studies (issue 20, "Adaptive grids"): the `[grid] rule = "adaptive"` keys and
//! their errors, a study run generation by generation into a store, resumed, on 1 or 2
//! threads, and its statistics against the library's own chaos of the index set.

mod common;

use pulsescope::study::adaptive_run::replay;
use pulsescope::study::case;
use pulsescope::study::stats::PointResult;
use pulsescope::study::store::{self, Store};
use pulsescope::study::{run, run_shard, Outcome, Shard, Study, StudyEvent};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;

/// The small inflow case of `tests/common` (coarse mesh) on an adaptive grid.
fn adaptive_text(tolerance: &str, budget: &str) -> String {
    let text = common::small_inflow_case("adapt", 2, 2, 1, r#""pp", "p_mean""#, 8);
    let grid = "[grid]\nlevel = 2\nmax_level = 2\n[pce]\norder = 1\n";
    assert!(text.contains(grid));
    text.replace(
        grid,
        &format!("[grid]\nrule = \"adaptive\"\ntolerance = {tolerance}\nbudget = {budget}\n"),
    )
}

fn parse(text: &str) -> Result<case::Case, String> {
    case::parse(text, "adapt.toml", None).map_err(|e| e.to_string())
}

/// The error names the file, the key, the value as written and what is allowed.
fn assert_names(err: &str, key: &str, value: &str, allowed: &str) {
    for part in ["adapt.toml", key, value, allowed] {
        assert!(err.contains(part), "`{part}` not in: {err}");
    }
}

/// Good settings load; every bad one is refused with its key, its value and what is allowed.
#[test]
fn adaptive_grid_keys_and_their_errors() {
    let c = parse(&adaptive_text("0.01", "40")).expect("adaptive case");
    let s = c.adaptive.expect("adaptive settings");
    assert_eq!((s.tolerance, s.budget), (0.01, 40));
    assert_eq!((c.level, c.max_level, c.order), (1, 1, 0));
    for (tol, budget, key, value, allowed) in [
        ("0.0", "40", "grid.tolerance", "0", "a finite number > 0"),
        (
            "-1e-3",
            "40",
            "grid.tolerance",
            "-0.001",
            "a finite number > 0",
        ),
        ("nan", "40", "grid.tolerance", "NaN", "a finite number > 0"),
        ("inf", "40", "grid.tolerance", "inf", "a finite number > 0"),
        ("0.01", "0", "grid.budget", "0", "1..=1000000"),
        ("0.01", "2000000", "grid.budget", "2000000", "1..=1000000"),
    ] {
        let err = parse(&adaptive_text(tol, budget)).expect_err("bad setting");
        assert_names(&err, key, value, allowed);
    }
    // A negative budget is not a number of runs (the TOML reader's error, with the line).
    let neg = parse(&adaptive_text("0.01", "-3")).expect_err("negative budget");
    assert!(
        neg.contains("adapt.toml") && neg.contains("budget = -3"),
        "{neg}"
    );
    let text = adaptive_text("0.01", "40");
    let missing = |line: &str| parse(&text.replace(line, "")).expect_err("missing key");
    assert!(missing("tolerance = 0.01\n").contains("grid.tolerance"));
    assert!(missing("budget = 40\n").contains("grid.budget"));
    let with = |extra: &str| {
        parse(&text.replace("[grid]\n", &format!("[grid]\n{extra}\n"))).expect_err("refused")
    };
    assert_names(
        &with("level = 3"),
        "grid.level",
        "3",
        "nothing with rule = \"adaptive\"",
    );
    assert_names(
        &with("max_level = 4"),
        "grid.max_level",
        "4",
        "nothing with rule = \"adaptive\"",
    );
    let order = parse(&text.replace("[output]", "[pce]\norder = 2\n[output]")).expect_err("order");
    assert_names(
        &order,
        "pce.order",
        "2",
        "nothing with grid.rule = \"adaptive\"",
    );
    // The adaptive keys on a level grid, and an unknown rule.
    let iso = common::small_inflow_case("adapt", 2, 2, 1, r#""pp""#, 8);
    let tol = parse(&iso.replace("[grid]\n", "[grid]\ntolerance = 0.1\n")).expect_err("tol");
    assert_names(&tol, "grid.tolerance", "0.1", "rule = \"adaptive\"");
    let rule = parse(&iso.replace("[grid]\n", "[grid]\nrule = \"smolyak\"\n")).expect_err("rule");
    assert_names(&rule, "grid.rule", "\"smolyak\"", "\"adaptive\"");
    // `--level` has no meaning for an adaptive case.
    let c = parse(&adaptive_text("0.01", "40")).expect("case");
    let err = Study::new(c, Some(2)).expect_err("--level").to_string();
    assert!(err.contains("--level") && err.contains("adaptive"), "{err}");
}

fn fresh_dir(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("study_adaptive_{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// What a finished adaptive study gives: its index set (sorted), its points (keys, in
/// generation order) and the mean, std and first-order indices of every output.
type StudyResult = (Vec<Vec<u8>>, Vec<String>, Vec<Vec<f64>>);

fn study_into(dir: &Path, threads: usize, cancel_after: Option<usize>) -> Outcome {
    let c = parse(&adaptive_text("1e-4", "12")).expect("case");
    let study = Study::new(c, None).expect("study");
    let (mut st, _, _) =
        Store::open(dir, &study.case, study.level, study.grid.len(), None).expect("store");
    let (tx, rx) = mpsc::channel();
    let cancel = AtomicBool::new(false);
    let (summary, _) = std::thread::scope(|s| {
        let cancel = &cancel;
        s.spawn(move || {
            let mut n = 0;
            for e in rx {
                if matches!(e, StudyEvent::SampleFinished { .. }) {
                    n += 1;
                    if cancel_after == Some(n) {
                        cancel.store(true, Ordering::Relaxed);
                    }
                }
            }
        });
        let r = run(&study, Vec::new(), &mut st, threads, &tx, cancel).expect("run");
        drop(tx);
        r
    });
    summary.outcome
}

fn result_of(dir: &Path) -> StudyResult {
    let d = store::open(dir).expect("open the adaptive store");
    assert_eq!(d.manifest.rule, "adaptive");
    let contents = d.read().expect("read");
    let r = replay(&d.study.case, &contents.samples).expect("replay");
    let set: Vec<Vec<u8>> = r.grid.index_set().iter().map(<[u8]>::to_vec).collect();
    let keys = d.study.grid.keys().iter().map(|k| k.to_string()).collect();
    let st = d.study.statistics(&contents.points).expect("statistics");
    let stats = st.statistics.expect("a complete generation");
    assert_eq!(
        stats.level, d.study.level,
        "the last generation is complete"
    );
    let per_output = stats
        .arteries
        .iter()
        .flat_map(|a| a.quantities.iter())
        .map(|q| {
            let mut v = vec![q.stats.mean, q.stats.std];
            v.extend(&q.stats.first);
            v
        })
        .collect();
    (set, keys, per_output)
}

/// One study uninterrupted on 1 thread, the same on 2 threads, and the same cancelled after
/// its 5th sample then resumed: the same index set, the same points and bit-identical
/// statistics (the refinement is a function of the values; warm starts use only earlier
/// generations; a resumed run reads its donors' states back as a fresh one uses them).
#[test]
fn resumed_and_threaded_studies_match_an_uninterrupted_one() {
    let (a, b, c) = (fresh_dir("one"), fresh_dir("two"), fresh_dir("resumed"));
    assert_eq!(study_into(&a, 1, None), Outcome::Complete);
    assert_eq!(study_into(&b, 2, None), Outcome::Complete);
    assert_eq!(study_into(&c, 1, Some(5)), Outcome::Cancelled);
    let partial = store::read_samples(&c).expect("partial store").0.len();
    assert!((5..12).contains(&partial), "{partial} samples kept");
    assert_eq!(study_into(&c, 2, None), Outcome::Complete);
    let (ra, rb, rc) = (result_of(&a), result_of(&b), result_of(&c));
    assert!(ra.0.len() >= 3, "refined beyond the root: {:?}", ra.0);
    assert!(ra.1.len() <= 12, "within the budget: {} runs", ra.1.len());
    assert_eq!(ra, rb, "1 vs 2 threads");
    assert_eq!(ra, rc, "uninterrupted vs cancelled and resumed");
}

/// The study's statistics (the index set's projection map through the stats context) are
/// those of the library's chaos of the same grid ([`AdaptiveGrid::pce`], tested against the
/// isotropic Smolyak grid and exact polynomials in tests/uq_adaptive.rs): mean and std of
/// every output to 1e-10 relative (the two differ only in the order of their sums).
/// The workbench's look at a hidden adaptive case's store (`tui::on_disk::complete`, its tab's
/// ✓): complete only once the refinement has stopped, not as soon as the points of the grid
/// it started from (the root) are on disk.
#[test]
fn an_adaptive_store_is_complete_only_when_the_refinement_stopped() {
    let dir = fresh_dir("peek");
    let spec = dir.with_extension("toml");
    std::fs::write(&spec, adaptive_text("1e-4", "12")).expect("case file");
    let spec = spec.to_str().expect("utf-8 path").to_string();
    let complete = || pulsescope::tui::on_disk::complete(&spec, None, &dir, None);
    assert!(!complete(), "no store yet");
    assert_eq!(study_into(&dir, 1, Some(3)), Outcome::Cancelled);
    assert!(!complete(), "three points of a refinement that goes on");
    assert_eq!(study_into(&dir, 1, None), Outcome::Complete);
    assert!(complete(), "the finished study");
}

#[test]
fn statistics_are_the_adaptive_grids_chaos() {
    let dir = fresh_dir("pce");
    assert_eq!(study_into(&dir, 2, None), Outcome::Complete);
    let d = store::open(&dir).expect("open");
    let contents = d.read().expect("read");
    let r = replay(&d.study.case, &contents.samples).expect("replay");
    let lib = r.grid.pce().expect("chaos").statistics();
    let st = d.study.statistics(&contents.points).expect("statistics");
    let stats = st.statistics.clone().expect("statistics");
    assert!(
        stats.order >= 2,
        "order of the index set's terms: {}",
        stats.order
    );
    let listed = st.levels.last().map(|l| l.order);
    assert_eq!(
        listed,
        Some(stats.order),
        "the level list's order is the chaos's"
    );
    let mut checked = 0;
    for (a, art) in stats.arteries.iter().enumerate() {
        for (q, qs) in art.quantities.iter().enumerate() {
            let col = d.study.ctx.artery_column(q, a);
            let want = &lib[col];
            let close = |x: f64, y: f64| (x - y).abs() <= 1e-10 * y.abs().max(1e-300);
            assert!(close(qs.stats.mean, want.mean), "{a} {q} mean");
            assert!(close(qs.stats.std, want.std), "{a} {q} std");
            checked += 1;
        }
    }
    assert_eq!(checked, 2 * d.study.case.scenario.network.vessels.len());
    // Every point of the grid ran (no failure), and the manifest says the grid is adaptive.
    assert!(contents
        .points
        .iter()
        .all(|p| matches!(p, PointResult::Ok(_))));
}

/// A run that fails stops the refinement: with Qmax widened to [100, 1200] ml/s (past the
/// loader's check, as tests/study_runner.rs does) the first generation's points at
/// xi_3 = +-sqrt(3/5) include Qmax = 224 ml/s, which admits no Stevens phase. The study ends
/// complete with failures after that generation, its statistics those of generation 1 (the
/// root), and the failure is in the events with its reason.
#[test]
fn a_failed_run_stops_the_refinement() {
    let mut c = parse(&adaptive_text("1e-4", "12")).expect("case");
    c.inputs[2].distribution = pulsescope::uq::Distribution::uniform(100.0, 1200.0).expect("u");
    let study = Study::new(c, None).expect("study");
    let (tx, rx) = mpsc::channel();
    let cancel = AtomicBool::new(false);
    let (summary, points) =
        run(&study, Vec::new(), &mut store::NullSink, 2, &tx, &cancel).expect("run");
    drop(tx);
    let events: Vec<StudyEvent> = rx.iter().collect();
    let failed: Vec<String> = events
        .iter()
        .filter_map(|e| match e {
            StudyEvent::SampleFailed { failure, .. } => Some(failure.reason.clone()),
            _ => None,
        })
        .collect();
    assert_eq!(failed.len(), 1, "{failed:?}");
    assert!(failed[0].contains("no phase angle"), "{}", failed[0]);
    assert_eq!(summary.outcome, Outcome::CompleteWithFailures);
    assert_eq!(summary.last_complete_level, Some(1));
    assert_eq!(
        points.len(),
        7,
        "the root and the first generation, nothing after"
    );
    let last = events.iter().rev().find_map(|e| match e {
        StudyEvent::LevelCompleted {
            level,
            failures,
            statistics,
            ..
        } => Some((*level, failures.len(), statistics.as_ref().map(|s| s.level))),
        _ => None,
    });
    assert_eq!(last, Some((2, 1, Some(1))));
}

/// What a generation adds, as the progress line and the report write it.
#[test]
fn index_sets_as_users_read_them() {
    use pulsescope::study::adaptive_run::{adding_text, index_text};
    assert_eq!(index_text(&[2, 1, 7]), "(2,1,7)");
    assert_eq!(adding_text(&[]), "");
    assert_eq!(adding_text(&[vec![1, 3]]), "adding (1,3)");
    let three = [vec![2, 1, 1], vec![1, 2, 1], vec![1, 1, 2]];
    assert_eq!(adding_text(&three), "adding (2,1,1) +2 more");
}

/// `--shard` on an adaptive case is refused before anything runs, and says why.
#[test]
fn an_adaptive_study_is_not_sharded() {
    let c = parse(&adaptive_text("0.01", "12")).expect("case");
    let study = Study::new(c, None).expect("study");
    let (tx, _rx) = mpsc::channel();
    let cancel = AtomicBool::new(false);
    let shard = Shard::new(1, 2).expect("shard");
    let err = run_shard(
        &study,
        Vec::new(),
        &mut store::NullSink,
        1,
        &tx,
        &cancel,
        Some(shard),
    )
    .expect_err("refused")
    .to_string();
    assert!(
        err.contains("cannot be sharded") && err.contains("depend on every value"),
        "{err}"
    );
}

/// `pulsescope study` and `report` on an adaptive case file: the announce and the summary
/// name the grid, a second `study` resumes everything (0 runs), `report` has the grid's line;
/// `--shard` and `--level` are refused and leave no directory behind.
#[test]
fn the_command_line_runs_resumes_and_reports_an_adaptive_study() {
    let root = fresh_dir("cli");
    std::fs::create_dir_all(&root).expect("dir");
    let file = root.join("adapt.toml");
    std::fs::write(&file, adaptive_text("1e-4", "12")).expect("case file");
    let (case, out) = (file.to_str().expect("path"), root.join("st"));
    let out_s = out.to_str().expect("path");
    let first = common::run(&["study", "--case", case, "--out", out_s, "--threads", "1"]);
    let err = common::text(&first.stderr);
    assert!(first.status.success(), "{err}");
    assert!(
        err.contains("adaptive grid (tolerance 1e-4, budget 12 runs)"),
        "{err}"
    );
    assert!(
        err.contains("stopped: the next refinement would pass the budget"),
        "{err}"
    );
    let again = common::run(&["study", "--case", case, "--out", out_s, "--threads", "2"]);
    let text = common::text(&again.stdout);
    assert!(
        again.status.success() && text.contains("ran 0 samples"),
        "{text}"
    );
    let report = common::run(&["report", out_s]);
    let rep = common::text(&report.stdout);
    assert!(
        report.status.success() && rep.contains("adaptive grid ("),
        "{rep}"
    );
    for (flag, value, says) in [
        ("--shard", "0/2", "cannot be sharded"),
        ("--level", "2", "--level"),
    ] {
        let other = root.join(format!("refused{}", flag.trim_start_matches('-')));
        let o = common::run(&[
            "study",
            "--case",
            case,
            "--out",
            other.to_str().expect("p"),
            flag,
            value,
        ]);
        let e = common::text(&o.stderr);
        assert!(!o.status.success() && e.contains(says), "{flag}: {e}");
        assert!(!other.exists(), "{flag}: {} was created", other.display());
    }
}

/// The workbench's engine on an adaptive case (issue 20, "streams into the workbench like a
/// level-by-level study"): after the last generation, the surrogate it sends (the E[q | input]
/// pane's fit) is the one of the grid the records replay to — as many points as the finished
/// study's grid (`adaptive_run::replay` of its store, the reference) — not the root's one
/// point.
#[test]
fn the_workbench_fits_the_grid_an_adaptive_study_reached() {
    use pulsescope::tui::data::StudyMsg;
    use pulsescope::tui::engine::{StudyConfig, Workers};
    use pulsescope::tui::{channel, open_cases, Effect, Engine, Event};
    use std::sync::Arc;
    use std::time::{Duration, Instant};
    let root = fresh_dir("engine");
    std::fs::create_dir_all(&root).expect("root");
    let spec = root.join("adapt.toml");
    std::fs::write(&spec, adaptive_text("1e-4", "12")).expect("case file");
    let spec = spec.display().to_string();
    let cases = open_cases::resolve(std::slice::from_ref(&spec), None, &root.join("studies"))
        .expect("case");
    let sc = Arc::new(pulsescope::preset::resolve("network55").expect("preset"));
    let config = StudyConfig {
        root: root.join("studies"),
        level: None,
        threads: 1,
        network: None,
    };
    let (tx, rx) = channel();
    let mut w = Workers::for_cases(tx, sc, config, &cases);
    w.apply(Effect::RunStudy { case: 0, id: 3 });
    let (t0, mut last_fit, mut finished) = (Instant::now(), None, false);
    while !finished && t0.elapsed() < Duration::from_secs(120) {
        if let Ok(Event::Study(_, m)) = rx.recv_timeout(Duration::from_millis(200)) {
            match m {
                StudyMsg::Surrogate(f) => last_fit = Some(f.0.points),
                StudyMsg::Finished => finished = true,
                StudyMsg::Error(e) => panic!("{e}"),
                _ => {}
            }
        }
    }
    assert!(finished, "the study finished");
    let d = store::open(&cases[0].dir).expect("store");
    let stored = d.read().expect("read").samples;
    let reference = replay(&d.study.case, &stored).expect("replay");
    assert!(
        reference.study.grid.len() > 1,
        "the refinement went past the root"
    );
    assert_eq!(last_fit, Some(reference.study.grid.len()));
}
