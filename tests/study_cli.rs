//! End-to-end tests of `pulsescope study` and `pulsescope report` on the built binary, with
//! small cases (coarse mesh: 5 elements per metre, periodic tolerance 1e-2, low levels).

use pulsescope::uq::pce::Projector;
use pulsescope::uq::{Basis, Rule, SparseGrid};
use std::path::{Path, PathBuf};
use std::process::{Output, Stdio};
use std::time::{Duration, Instant};

const SOLVER: &str = "
[solver]
elements_per_m = 5.0
periodic_tolerance = 1e-2
max_cycles = 8
";

mod common;
use common::{bin, run, text};

fn inflow3(name: &str, level: usize) -> String {
    common::small_inflow_case(name, level, 3, 3, r#""pp", "rm", "af""#, 16)
}

/// A one-input case (heart period only), Gauss-Patterson level 5: 31 points.
fn period_only() -> String {
    format!(
        r#"name = "period-only"
network = "network55"
[grid]
level = 5
[pce]
order = 3
[output]
quantities = ["pp", "ad"]
waveform_samples = 16
[[input]]
name = "T"
parameter = "period_s"
mean = 0.86
half_width_percent = 20.0
{SOLVER}"#
    )
}

fn tmp(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("study_cli");
    std::fs::create_dir_all(&dir).expect("temp dir");
    let p = dir.join(name);
    let _ = std::fs::remove_dir_all(&p);
    let _ = std::fs::remove_file(&p);
    p
}

fn write_case(name: &str, text: &str) -> String {
    let p = tmp(name);
    std::fs::write(&p, text).expect("write case");
    p.display().to_string()
}

fn study(case: &str, out: &Path, threads: usize) -> Output {
    let o = run(&[
        "study",
        "--case",
        case,
        "--out",
        &out.display().to_string(),
        "--threads",
        &threads.to_string(),
        "--quiet",
    ]);
    assert!(
        o.status.success(),
        "study failed: {}\n{}",
        text(&o.stdout),
        text(&o.stderr)
    );
    o
}

fn report_json(dir: &Path) -> serde_json::Value {
    let o = run(&["report", &dir.display().to_string(), "--format", "json"]);
    assert!(o.status.success(), "report failed: {}", text(&o.stderr));
    serde_json::from_slice(&o.stdout).expect("report JSON")
}

/// `N` of the summary's `ran N samples`.
fn resumed_ran(out: &str) -> usize {
    out.split("ran ")
        .nth(1)
        .and_then(|t| t.split(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or(usize::MAX)
}

fn lines(path: &Path) -> usize {
    std::fs::read(path)
        .map(|b| b.iter().filter(|&&c| c == b'\n').count())
        .unwrap_or(0)
}

/// Thread-count invariance: `--threads 1` and `--threads 2` give byte-identical statistics
/// (results are reduced in grid order, the solver is deterministic). Also checks the report's
/// CSV columns (path distance, generation) and the group view.
#[test]
fn statistics_do_not_depend_on_the_thread_count() {
    let case = write_case("inflow3.toml", &inflow3("inflow3", 2));
    let (d1, d2) = (tmp("threads1"), tmp("threads2"));
    study(&case, &d1, 1);
    let o = study(&case, &d2, 2);
    assert!(text(&o.stdout).contains("Complete"), "{}", text(&o.stdout));
    // Level 2's six points start from the level-1 point's state (warm starts are exercised).
    assert!(
        text(&o.stdout).contains("6 of 7 samples warm-started"),
        "{}",
        text(&o.stdout)
    );
    let (r1, r2) = (report_json(&d1), report_json(&d2));
    let s1 = serde_json::to_string(&r1["statistics"]).expect("json");
    let s2 = serde_json::to_string(&r2["statistics"]).expect("json");
    assert_eq!(s1, s2, "statistics differ between 1 and 2 threads");
    assert_eq!(r1["statistics"]["level"], 2);
    // Level 2 of a 3-D Gauss-Patterson grid (7 points) resolves total order 1 only.
    assert_eq!(r1["statistics"]["order"], 1);
    assert!(r1["status"].as_str().unwrap_or("").starts_with("finished"));

    let csv = run(&[
        "report",
        &d1.display().to_string(),
        "--format",
        "csv",
        "--qoi",
        "pp",
    ]);
    assert!(csv.status.success(), "{}", text(&csv.stderr));
    let body = text(&csv.stdout);
    let header = body.lines().next().unwrap_or("");
    for col in [
        "path_distance_m",
        "generation",
        "S1_T",
        "S2_T_Qmax",
        "ST_Qmax",
        "rho_T",
        "change_mean",
    ] {
        assert!(
            header.split(',').any(|c| c == col),
            "missing column {col}: {header}"
        );
    }
    assert_eq!(body.lines().count(), 1 + 55, "one row per artery");
    let grp = run(&["report", &d1.display().to_string(), "--by", "group"]);
    assert!(
        text(&grp.stdout).contains("left lower limb"),
        "{}",
        text(&grp.stdout)
    );
}

/// kill -9 in the middle of a study, a torn last record, resume: every sample is in the store
/// exactly once and the statistics are byte-identical to an uninterrupted run's. Also: the
/// report of the stopped study says so; the level-4 -> level-5 change of a 1-input study is
/// small (spectral convergence of a smooth response); the report's statistics equal a
/// projection computed with `uq` directly from the stored samples.
#[test]
fn kill_resume_equals_an_uninterrupted_run() {
    let case = write_case("period.toml", &period_only());
    let (killed, clean) = (tmp("killed"), tmp("clean"));
    let records = killed.join("samples.jsonl");
    let mut child = bin()
        .args([
            "study",
            "--case",
            &case,
            "--out",
            &killed.display().to_string(),
            "--threads",
            "2",
            "--quiet",
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("spawn study");
    let t0 = Instant::now();
    while lines(&records) < 5 && t0.elapsed() < Duration::from_secs(120) {
        std::thread::sleep(Duration::from_millis(10));
    }
    child.kill().expect("kill -9"); // SIGKILL on Unix
    let _ = child.wait();
    let before = lines(&records);
    assert!((5..31).contains(&before), "killed after {before} records");
    // A torn record, as a kill during a write leaves it.
    let mut bytes = std::fs::read(&records).expect("records");
    bytes.extend_from_slice(br#"{"index":7,"key":"63-"#);
    std::fs::write(&records, bytes).expect("torn record");

    let partial = report_json(&killed);
    let status = partial["status"].as_str().unwrap_or("");
    assert!(status.contains("NOT FINISHED"), "{status}");
    assert_eq!(partial["samples"]["torn_discarded"], 1);

    let resumed = study(&case, &killed, 2);
    let err = text(&resumed.stderr);
    assert!(err.contains("resuming") && err.contains("torn"), "{err}");
    assert_eq!(
        lines(&records),
        31,
        "every sample exactly once after the resume"
    );
    let o = study(&case, &clean, 1);
    // Every point above level 1 starts warm, in the resumed run from donors read back from
    // the store.
    let out = text(&o.stdout);
    assert!(out.contains("30 of 31 samples warm-started"), "{out}");
    let ran = resumed_ran(&text(&resumed.stdout));
    let resumed_out = text(&resumed.stdout);
    assert!(
        resumed_out.contains(&format!("{ran} of {ran} samples warm-started")),
        "{resumed_out}"
    );
    let (a, b) = (report_json(&killed), report_json(&clean));
    assert_eq!(
        serde_json::to_string(&a["statistics"]).expect("json"),
        serde_json::to_string(&b["statistics"]).expect("json"),
        "resumed statistics differ from the uninterrupted run's"
    );

    // Convergence in 1-D: PP at the aortic root (artery 1), level 5 vs level 4.
    let row = b["statistics"]["rows"]
        .as_array()
        .and_then(|r| r.iter().find(|r| r["id"] == 1 && r["qoi"] == "pp"))
        .expect("row of artery 1")
        .clone();
    let (mean, std) = (
        row["mean"].as_f64().unwrap_or(0.0),
        row["std"].as_f64().unwrap_or(0.0),
    );
    let (dm, ds) = (
        row["change_mean"].as_f64().unwrap_or(f64::NAN),
        row["change_std"].as_f64().unwrap_or(f64::NAN),
    );
    assert!(mean > 5.0 && std > 0.1, "PP mean {mean} std {std} mmHg");
    assert!(
        dm < 1e-3 * mean,
        "level 4 -> 5 change of the mean {dm} vs mean {mean}"
    );
    assert!(
        ds < 1e-2 * std,
        "level 4 -> 5 change of the std {ds} vs std {std}"
    );

    // The same statistics straight from `uq`, from the stored samples (artery 1 = vessel 0).
    let grid = SparseGrid::new(1, 5, Rule::GaussPatterson).expect("grid");
    let keys: Vec<String> = grid.keys().iter().map(|k| k.to_string()).collect();
    let mut pp = vec![f64::NAN; grid.len()];
    for line in std::fs::read_to_string(&records).expect("records").lines() {
        let v: serde_json::Value = serde_json::from_str(line).expect("record");
        let k = keys
            .iter()
            .position(|k| v["key"] == k.as_str())
            .expect("key in grid");
        let q = v["quantities"].as_array().expect("quantities");
        let p = q.iter().find(|q| q["qoi"] == "pp").expect("pp");
        pp[k] = p["values"][0].as_f64().expect("value") / pulsescope::units::PA_PER_MMHG;
    }
    let pr = Projector::for_grid(Basis::total_degree(1, 3).expect("basis"), &grid).expect("proj");
    let st = pr
        .project(faer::MatRef::from_column_major_slice(&pp, pp.len(), 1))
        .expect("pce")
        .statistics();
    assert!(
        (st[0].mean - mean).abs() <= 1e-12 * mean,
        "{} vs {mean}",
        st[0].mean
    );
    assert!(
        (st[0].std - std).abs() <= 1e-10 * std,
        "{} vs {std}",
        st[0].std
    );
}

/// A directory made from another case is refused, naming both; a level above the case's
/// max_level is refused, naming the allowed range; a bad case file names file, field, value.
#[test]
fn bad_input_is_refused_clearly() {
    let a = write_case("case_a.toml", &inflow3("case-a", 1));
    let b = write_case("case_b.toml", &inflow3("case-b", 1));
    let dir = tmp("refuse");
    study(&a, &dir, 1);
    let o = run(&["study", "--case", &b, "--out", &dir.display().to_string()]);
    assert_eq!(o.status.code(), Some(2));
    let e = text(&o.stderr);
    assert!(
        e.contains("case-a") && e.contains("case-b") && e.contains("differs"),
        "{e}"
    );

    let o = run(&[
        "study",
        "--case",
        &a,
        "--level",
        "4",
        "--out",
        &dir.display().to_string(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let e = text(&o.stderr);
    assert!(
        e.contains("--level") && e.contains("from 1 to 3") && e.contains(" 4 "),
        "{e}"
    );

    let bad = write_case(
        "bad.toml",
        &inflow3("bad", 1).replace("\"q_max_ml_s\"", "\"qmax\""),
    );
    let o = run(&["study", "--case", &bad]);
    assert_eq!(o.status.code(), Some(2));
    let e = text(&o.stderr);
    assert!(
        e.contains("bad.toml")
            && e.contains("input[2].parameter")
            && e.contains("\"qmax\"")
            && e.contains("q_max_ml_s"),
        "{e}"
    );

    let o = run(&["report", &tmp("nothing-here").display().to_string()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("not a study directory"));

    // `--batch` (issue 22): its range, and not with `--shard` (the batches would depend on the
    // shard count); nothing is created.
    let fresh = tmp("batch-refused");
    let out = fresh.display().to_string();
    for (k, wanted) in [("0", "1..=64"), ("65", "at most 64"), ("x", "1..=64")] {
        let o = run(&["study", "--case", &a, "--batch", k, "--out", &out]);
        assert_eq!(o.status.code(), Some(2), "--batch {k}");
        let e = text(&o.stderr);
        assert!(
            e.contains("--batch") && e.contains(wanted),
            "--batch {k}: {e}"
        );
    }
    let o = run(&[
        "study", "--case", &a, "--batch", "4", "--shard", "0/2", "--out", &out,
    ]);
    assert_eq!(o.status.code(), Some(2));
    let e = text(&o.stderr);
    assert!(e.contains("--batch 4") && e.contains("--shard 0/2"), "{e}");
    assert!(!fresh.exists(), "a refused study creates nothing");
}

/// A study started with `--cold` is not resumed warm (nor a warm one cold): the resume is
/// refused with the directory, both start modes and what to do, and nothing is appended;
/// resumed as it was started, it goes on.
#[test]
fn a_resume_keeps_the_start_mode() {
    let case = write_case("startmode.toml", &inflow3("startmode", 2));
    let dir = tmp("startmode");
    let d = dir.display().to_string();
    let args = |extra: &[&str]| {
        let mut v = vec![
            "study",
            "--case",
            &case,
            "--out",
            &d,
            "--threads",
            "2",
            "--quiet",
        ];
        v.extend_from_slice(extra);
        v.iter().map(|s| s.to_string()).collect::<Vec<_>>()
    };
    let o = bin().args(args(&["--cold"])).output().unwrap();
    assert!(o.status.success(), "{}", text(&o.stderr));
    let before = lines(&dir.join("samples.jsonl"));
    assert_eq!(before, 7, "level 2 of a 3-input grid");
    let o = bin().args(args(&["--level", "3"])).output().unwrap();
    assert_eq!(
        o.status.code(),
        Some(2),
        "a warm resume of a cold study is refused"
    );
    let e = text(&o.stderr);
    assert!(
        e.contains(&d) && e.contains("cold (`--cold`)") && e.contains("would start them warm"),
        "{e}"
    );
    assert_eq!(
        lines(&dir.join("samples.jsonl")),
        before,
        "nothing appended"
    );
    let o = bin()
        .args(args(&["--level", "3", "--cold"]))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert_eq!(lines(&dir.join("samples.jsonl")), 31);
}
