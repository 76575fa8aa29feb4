//! `pulsescope study --shard K/N` and `pulsescope slurm --dry-run` on the built binary, with a
//! small case (coarse mesh, level 2 of a 3-input grid: 7 points).

use std::path::{Path, PathBuf};
use std::process::Output;

mod common;
use common::{run, text};

fn inflow3(level: usize) -> String {
    common::small_inflow_case("inflow3-shard", level, 3, 3, r#""pp", "rm", "af""#, 16)
}

fn tmp(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("study_shard");
    std::fs::create_dir_all(&dir).expect("temp dir");
    let p = dir.join(name);
    let _ = std::fs::remove_dir_all(&p);
    let _ = std::fs::remove_file(&p);
    p
}

fn study(case: &str, out: &Path, shard: Option<&str>) -> Output {
    let out = out.display().to_string();
    let mut args = vec!["study", "--case", case, "--out", &out, "--threads", "2"];
    args.push("--quiet");
    if let Some(s) = shard {
        args.extend(["--shard", s]);
    }
    let o = run(&args);
    assert!(
        o.status.success(),
        "study {shard:?} failed: {}\n{}",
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

fn stats(v: &serde_json::Value) -> String {
    serde_json::to_string(&v["statistics"]).expect("json")
}

/// The per-artery means of two reports agree to `rel` relative (`rel_rm` for RM, a ratio of
/// two wave amplitudes, whose bound is twice that of PP and AD: tests/warm_start.rs).
fn assert_means_close(a: &serde_json::Value, b: &serde_json::Value, rel: f64, rel_rm: f64) {
    let rows = |v: &serde_json::Value| {
        v["statistics"]["rows"]
            .as_array()
            .cloned()
            .unwrap_or_default()
    };
    let (ra, rb) = (rows(a), rows(b));
    assert!(
        !ra.is_empty() && ra.len() == rb.len(),
        "{} vs {} rows",
        ra.len(),
        rb.len()
    );
    for (x, y) in ra.iter().zip(&rb) {
        assert_eq!((&x["id"], &x["qoi"]), (&y["id"], &y["qoi"]));
        let (m, n) = (
            x["mean"].as_f64().unwrap_or(f64::NAN),
            y["mean"].as_f64().unwrap_or(0.0),
        );
        let rel = if x["qoi"] == "rm" { rel_rm } else { rel };
        assert!(
            (m - n).abs() <= rel * n.abs(),
            "artery {} {}: {m} vs {n}",
            x["id"],
            x["qoi"]
        );
    }
}

fn lines(path: &Path) -> usize {
    std::fs::read(path)
        .map(|b| b.iter().filter(|&&c| c == b'\n').count())
        .unwrap_or(0)
}

#[test]
fn bad_shards_are_refused_naming_the_value() {
    for (shard, want) in [
        ("4/4", "K must be in 0..=3"),
        ("0/0", "at least 1"),
        ("x/4", "expected K/N"),
        ("3", "expected K/N"),
    ] {
        let o = run(&["study", "--case", "inflow", "--shard", shard, "--quiet"]);
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "--shard {shard}: {err}");
        assert!(
            err.contains(shard) && err.contains(want),
            "--shard {shard}: {err}"
        );
    }
    let o = run(&["slurm", "--case", "inflow", "--shards", "0", "--dry-run"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    assert!(
        text(&o.stderr).contains("--shards 0"),
        "{}",
        text(&o.stderr)
    );
}

/// Two shards run one after the other into one directory give the statistics of the same two
/// shards run in the other order, and of one unsharded run within the periodic tolerance (warm
/// starts differ); a duplicate record across shard files counts once and a torn last line is
/// discarded; a shard run again runs nothing; `slurm --dry-run` lists only unfinished shards.
#[test]
fn shards_merge_into_the_unsharded_statistics() {
    let case = tmp("inflow3.toml");
    std::fs::write(&case, inflow3(2)).expect("case");
    let case = case.display().to_string();
    let (sharded, whole) = (tmp("sharded"), tmp("whole"));

    // A dry run before anything ran: every task, absolute paths.
    let o = run(&[
        "slurm",
        "--case",
        &case,
        "--out",
        &sharded.display().to_string(),
        "--shards",
        "2",
        "--partition",
        "debug",
        "--time",
        "00:10:00",
        "--cpus-per-task",
        "2",
        "--sbatch-opt=--mem=1G",
        "--dry-run",
    ]);
    let script = text(&o.stdout);
    assert!(o.status.success(), "{}", text(&o.stderr));
    for want in [
        "#SBATCH --array=0-1\n",
        "#SBATCH --partition=debug\n",
        "#SBATCH --time=00:10:00\n",
        "#SBATCH --cpus-per-task=2\n",
        "#SBATCH --mem=1G\n",
        &format!("#SBATCH --output={}/slurm-%A_%a.out\n", sharded.display()),
        &format!("--case {case} --level 2 --out {}", sharded.display()),
        "--shard \"${SLURM_ARRAY_TASK_ID}/2\"",
        env!("CARGO_BIN_EXE_pulsescope"),
    ] {
        assert!(script.contains(want), "no `{want}` in\n{script}");
    }
    assert!(!sharded.exists(), "a dry run writes nothing");

    let o = study(&case, &sharded, Some("0/2"));
    assert!(
        text(&o.stderr).contains("shard 0/2 (4 points)"),
        "{}",
        text(&o.stderr)
    );
    assert_eq!(lines(&sharded.join("samples-0-of-2.jsonl")), 4);
    let partial = report_json(&sharded);
    assert!(
        partial["status"]
            .as_str()
            .unwrap_or("")
            .contains("NOT FINISHED"),
        "{}",
        partial["status"]
    );
    let o = run(&[
        "slurm",
        "--case",
        &case,
        "--out",
        &sharded.display().to_string(),
        "--shards",
        "2",
        "--dry-run",
    ]);
    assert!(
        text(&o.stdout).contains("#SBATCH --array=1\n"),
        "{}",
        text(&o.stdout)
    );

    study(&case, &sharded, Some("1/2"));
    assert_eq!(lines(&sharded.join("samples-1-of-2.jsonl")), 3);
    // The same shards in the other order: byte-identical statistics (a shard's warm starts
    // come from its own lower-level points, so its records do not depend on the other's).
    let reversed = tmp("reversed");
    study(&case, &reversed, Some("1/2"));
    study(&case, &reversed, Some("0/2"));
    let a = report_json(&sharded);
    assert_eq!(
        stats(&a),
        stats(&report_json(&reversed)),
        "shard order matters"
    );
    // Unsharded, every level-2 point starts from the level-1 point's state, in the sharded
    // run only shard 0's do: the samples, hence the means, agree within the periodic
    // tolerance (1e-2 here; 2 tol relative, 4 tol for RM, see tests/warm_start.rs).
    study(&case, &whole, None);
    let b = report_json(&whole);
    assert_means_close(&a, &b, 2e-2, 4e-2);
    assert!(a["status"].as_str().unwrap_or("").starts_with("finished"));
    assert_eq!(a["samples"]["records"], 7);

    // A point recorded twice (in two shard files) and a torn last line.
    let first = std::fs::read_to_string(sharded.join("samples-0-of-2.jsonl")).expect("records");
    let first = first.lines().next().expect("a record").to_string();
    let path1 = sharded.join("samples-1-of-2.jsonl");
    let mut bytes = std::fs::read(&path1).expect("records");
    bytes.extend_from_slice(first.as_bytes());
    bytes.push(b'\n');
    bytes.extend_from_slice(&first.as_bytes()[..first.len() / 2]);
    std::fs::write(&path1, bytes).expect("write");
    let c = report_json(&sharded);
    assert_eq!(
        stats(&c),
        stats(&a),
        "a duplicate or torn record changed the statistics"
    );
    assert_eq!(c["samples"]["records"], 7);
    assert_eq!(c["samples"]["duplicates_skipped"], 1);
    assert_eq!(c["samples"]["torn_discarded"], 1);

    // Everything is in: a shard runs nothing (and cuts its torn line), slurm submits nothing.
    let o = study(&case, &sharded, Some("1/2"));
    assert!(
        text(&o.stdout).contains("ran 0 samples"),
        "{}",
        text(&o.stdout)
    );
    assert_eq!(lines(&path1), 4);
    assert_eq!(report_json(&sharded)["samples"]["torn_discarded"], 0);
    let o = run(&[
        "slurm",
        "--case",
        &case,
        "--out",
        &sharded.display().to_string(),
        "--shards",
        "2",
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(
        text(&o.stdout).contains("nothing to submit"),
        "{}",
        text(&o.stdout)
    );
}
