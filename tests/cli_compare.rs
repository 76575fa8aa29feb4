//! `pulsescope report A --compare B` on two tiny studies of different cases and networks:
//! A is the inflow case's three inputs on network55, B the same without Qmean on
//! network55-paper-beta (level 2 each: 7 and 5 runs on a coarse mesh). Each side's numbers
//! are those of its own `report --format json`, the difference is B - A, and an input only A
//! has is null on B's side (issue 23).

mod common;

use common::{run, text};
use std::path::{Path, PathBuf};

fn study(name: &str, case_text: String, network: Option<&str>) -> PathBuf {
    let root = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli_compare");
    std::fs::create_dir_all(&root).expect("dir");
    let case = root.join(format!("{name}.toml"));
    std::fs::write(&case, case_text).expect("case");
    let dir = root.join(name);
    let _ = std::fs::remove_dir_all(&dir);
    let (c, d) = (case.display().to_string(), dir.display().to_string());
    let mut args = vec!["study", "--case", &c, "--out", &d, "--quiet"];
    if let Some(n) = network {
        args.extend(["--network", n]);
    }
    let o = run(&args);
    assert!(o.status.success(), "{}", text(&o.stderr));
    dir
}

/// The two studies, run once per test binary.
fn studies() -> (PathBuf, PathBuf) {
    static DIRS: std::sync::OnceLock<(PathBuf, PathBuf)> = std::sync::OnceLock::new();
    DIRS.get_or_init(|| {
        let a = common::small_inflow_case("cmp-a", 2, 2, 1, r#""pp", "rm""#, 8);
        let qmean = "[[input]]\nname = \"Qmean\"\nparameter = \"q_mean_ml_s\"\nmean = 100.0\nhalf_width_percent = 10.0\n";
        assert!(a.contains(qmean), "the case text has its Qmean input");
        let b = a.replace(qmean, "").replace("cmp-a", "cmp-b");
        (
            study("cmp-a", a, None),
            study("cmp-b", b, Some("network55-paper-beta")),
        )
    })
    .clone()
}

fn json(args: &[&str]) -> serde_json::Value {
    let o = run(args);
    assert!(o.status.success(), "{args:?}: {}", text(&o.stderr));
    serde_json::from_slice(&o.stdout).expect("json")
}

/// The report row of artery `id` and quantity `qoi`.
fn report_row(dir: &Path, id: u64, qoi: &str) -> serde_json::Value {
    let v = json(&["report", &dir.display().to_string(), "--format", "json"]);
    v["statistics"]["rows"]
        .as_array()
        .expect("rows")
        .iter()
        .find(|r| r["id"].as_u64() == Some(id) && r["qoi"] == qoi)
        .cloned()
        .expect("the report row")
}

/// The value of input `name` in a report's `[name, value]` list.
fn index_of(list: &serde_json::Value, name: &str) -> Option<f64> {
    list.as_array()?
        .iter()
        .find(|p| p[0] == name)
        .and_then(|p| p[1].as_f64())
}

#[test]
fn json_puts_each_reports_numbers_side_by_side() {
    let (a, b) = studies();
    let (da, db) = (a.display().to_string(), b.display().to_string());
    let v = json(&["report", &da, "--compare", &db, "--format", "json"]);
    assert_eq!(v["a"]["network"], "network55");
    assert_eq!(v["b"]["network"], "network55-paper-beta");
    assert_eq!(v["a"]["points"], 7);
    assert_eq!(v["b"]["points"], 5);
    let rows = v["rows"].as_array().expect("rows");
    assert_eq!(rows.len(), 55 * 2, "55 arteries x 2 quantities");
    for (id, qoi) in [(1u64, "pp"), (22, "rm"), (41, "pp")] {
        let row = rows
            .iter()
            .find(|r| r["id"].as_u64() == Some(id) && r["qoi"] == qoi)
            .expect("a comparison row");
        let (ra, rb) = (report_row(&a, id, qoi), report_row(&b, id, qoi));
        for stat in ["mean", "std"] {
            let (x, y) = (ra[stat].as_f64().expect("a"), rb[stat].as_f64().expect("b"));
            assert_eq!(row[stat]["a"].as_f64(), Some(x), "{id} {qoi} {stat}");
            assert_eq!(row[stat]["b"].as_f64(), Some(y), "{id} {qoi} {stat}");
            assert_eq!(row[stat]["difference"].as_f64(), Some(y - x));
        }
        for (list, key) in [("first", "first"), ("total", "total")] {
            let inputs = row[list].as_array().expect("indices");
            let names: Vec<&str> = inputs
                .iter()
                .map(|i| i["input"].as_str().expect("name"))
                .collect();
            assert_eq!(names, ["T", "Qmean", "Qmax"]);
            for i in inputs {
                let n = i["input"].as_str().expect("name");
                assert_eq!(
                    i["a"].as_f64(),
                    index_of(&ra[key], n),
                    "{id} {qoi} {list} {n}"
                );
                assert_eq!(
                    i["b"].as_f64(),
                    index_of(&rb[key], n),
                    "{id} {qoi} {list} {n}"
                );
            }
            let qmean = &inputs[1];
            assert!(
                qmean["b"].is_null() && qmean["difference"].is_null(),
                "{qmean}"
            );
            assert!(qmean["a"].is_f64());
        }
    }
}

#[test]
fn table_and_csv_show_a_b_and_the_difference() {
    let (a, b) = studies();
    let (da, db) = (a.display().to_string(), b.display().to_string());
    let o = run(&["report", &da, "--compare", &db]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let t = text(&o.stdout);
    for needle in [
        "A: ",
        "B: ",
        "network55-paper-beta",
        "pp [mmHg]",
        "B - A",
        "S1_T",
        "ST_Qmax",
    ] {
        assert!(t.contains(needle), "`{needle}` not in\n{t}");
    }
    let qmean = t
        .lines()
        .find(|l| l.contains("S1_Qmean"))
        .expect("a line of Qmean");
    assert!(qmean.trim_end().ends_with('-'), "B has no Qmean: {qmean}");

    let o = run(&[
        "report",
        &da,
        "--compare",
        &db,
        "--format",
        "csv",
        "--qoi",
        "pp",
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let c = text(&o.stdout);
    let mut lines = c.lines();
    assert_eq!(
        lines.next(),
        Some("scope,id,name,group,qoi,unit,statistic,a,b,difference")
    );
    // mean, std, and S1 and ST of three inputs: 8 lines per artery.
    assert_eq!(lines.count(), 55 * 8);
    assert!(
        c.contains("artery,1,Ascending Aorta,aorta,pp,mmHg,mean,"),
        "{c}"
    );
}

#[test]
fn a_quantity_neither_keeps_is_refused() {
    let (a, b) = studies();
    let o = run(&[
        "report",
        &a.display().to_string(),
        "--compare",
        &b.display().to_string(),
        "--qoi",
        "ad",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let e = text(&o.stderr);
    assert!(e.contains("--qoi ad") && e.contains("pp, rm"), "{e}");
}
