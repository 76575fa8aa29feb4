//! `pulsescope report`'s statistics (issue 23): values a level does not define are `–` in the
//! table, `null` in JSON and empty in CSV, never `0.000`. Synthetic stores (no solver run)
//! with analytic statistics:
//!
//! - `p_mean = 13 000 + 10 a + 500 xi1 + 200 xi2` Pa (a: vessel index) is linear: its exact
//!   first-order index of T is 500^2 / (500^2 + 200^2) = 25/29 and its correlation with T is
//!   500 / sqrt(500^2 + 200^2) = 0.928 (Sudret 2008, §3: xi uniform on [-1, 1]); the level-1
//!   chaos (one run, at the centre) has mean 13 000 + 10 a and no spread.
//! - `af = 1` at every run has zero variance: its std is 0, its indices 0/0.

mod common;
#[path = "common/synthetic.rs"]
mod synthetic;

use common::{run, text};
use pulsescope::study::Qoi;
use pulsescope::units::pa_to_mmhg;
use std::path::PathBuf;

fn tmp(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("report_table");
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir.join(name)
}

fn model(q: Qoi, a: usize, xi: &[f64]) -> f64 {
    let a = a as f64;
    match q {
        Qoi::PMean => 13_000.0 + 10.0 * a + 500.0 * xi[0] + 200.0 * xi[1],
        Qoi::Af => 1.0,
        Qoi::Pp | Qoi::Ad | Qoi::Rm | Qoi::PSys | Qoi::PDia | Qoi::RmRms => f64::NAN,
    }
}

/// A store of `levels` complete levels of a level-2, order-1 case keeping p_mean and af.
fn store(name: &str, levels: usize) -> PathBuf {
    let dir = tmp(name);
    let case = synthetic::two_input_case(name, 2, 1, r#""p_mean", "af""#);
    synthetic::write_store(&dir, &case, levels, &model);
    dir
}

fn out(args: &[&str]) -> String {
    let o = run(args);
    assert!(o.status.success(), "{args:?}: {}", text(&o.stderr));
    text(&o.stdout)
}

fn json(dir: &std::path::Path) -> serde_json::Value {
    let d = dir.display().to_string();
    serde_json::from_str(&out(&["report", &d, "--format", "json"])).expect("JSON")
}

fn row<'a>(j: &'a serde_json::Value, id: u64, qoi: &str) -> &'a serde_json::Value {
    j["statistics"]["rows"]
        .as_array()
        .expect("rows")
        .iter()
        .find(|r| r["id"] == id && r["qoi"] == qoi)
        .unwrap_or_else(|| panic!("no row of artery {id}, {qoi}"))
}

/// The words of a line with the character column just after each.
fn words(line: &str) -> Vec<(String, usize)> {
    let mut out: Vec<(String, usize)> = Vec::new();
    let mut cur = String::new();
    for (col, c) in line.chars().chain([' ']).enumerate() {
        if c == ' ' {
            if !cur.is_empty() {
                out.push((std::mem::take(&mut cur), col));
            }
        } else {
            cur.push(c);
        }
    }
    out
}

/// The cell under `label` in the row of artery `id` of a right-aligned table (the table may
/// be printed in blocks, each with its own header line starting with `id`).
fn cell(table: &str, label: &str, id: u32) -> Option<String> {
    let lines: Vec<&str> = table.lines().collect();
    let id = id.to_string();
    for (k, head) in lines.iter().enumerate() {
        let w = words(head);
        if w.first().map(|x| x.0.as_str()) != Some("id") {
            continue;
        }
        let Some(&(_, end)) = w.iter().find(|x| x.0 == label) else {
            continue;
        };
        let line = lines[k + 1..]
            .iter()
            .take_while(|l| !l.trim().is_empty() && words(l)[0].0 != "id")
            .find(|l| words(l)[0].0 == id)?;
        return words(line).into_iter().find(|x| x.1 == end).map(|x| x.0);
    }
    None
}

#[test]
fn one_run_defines_no_spread_no_index_and_no_correlation() {
    let dir = store("one-run", 1);
    let d = dir.display().to_string();
    let t = out(&["report", &d, "--qoi", "p_mean"]);
    for label in [
        "std", "S1_T", "S1_Qmean", "ST_T", "ST_Qmean", "r_T", "r_Qmean",
    ] {
        assert_eq!(
            cell(&t, label, 1).as_deref(),
            Some("–"),
            "{label} of artery 1 at one run:\n{t}"
        );
    }
    assert!(
        !t.contains("0.000 "),
        "no undefined value printed as 0:\n{t}"
    );
    // The mean is the run's own value, 13 000 Pa at artery 1 (vessel 0).
    let mean: f64 = cell(&t, "mean", 1).expect("mean").parse().expect("number");
    assert!((mean - pa_to_mmhg(13_000.0)).abs() <= 0.06, "{mean}");

    let j = json(&dir);
    assert_eq!(j["statistics"]["order"], 0);
    let r = row(&j, 1, "p_mean");
    assert!(r["std"].is_null(), "{r}");
    for list in ["first", "second", "total", "correlation"] {
        let v = r[list].as_array().expect(list);
        assert!(!v.is_empty(), "{list}");
        assert!(v.iter().all(|p| p[1].is_null()), "{list}: {r}");
    }
    let mean = r["mean"].as_f64().expect("mean");
    assert!((mean - pa_to_mmhg(13_000.0)).abs() <= 1e-9, "{mean}");

    let csv = out(&["report", &d, "--format", "csv", "--qoi", "p_mean"]);
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let first: Vec<&str> = lines.next().expect("a row").split(',').collect();
    for col in ["std", "S1_T", "ST_Qmean", "rho_T", "change_std"] {
        let k = header.iter().position(|h| *h == col).expect(col);
        assert_eq!(first[k], "", "{col} is empty in CSV: {csv}");
    }
}

#[test]
fn two_levels_define_indices_but_not_of_a_constant() {
    let dir = store("two-levels", 2);
    let d = dir.display().to_string();
    let j = json(&dir);
    assert_eq!(j["statistics"]["order"], 1, "level 2 resolves order 1");
    let r = row(&j, 1, "p_mean");
    let s1 = r["first"][0][1].as_f64().expect("S1_T defined at order 1");
    assert!(
        (s1 - 25.0 / 29.0).abs() <= 1e-9,
        "S1_T = {s1}, analytic 25/29"
    );
    let rho = r["correlation"][0][1].as_f64().expect("rho_T");
    let want = 500.0 / 290_000f64.sqrt();
    assert!((rho - want).abs() <= 1e-9, "rho_T = {rho}, analytic {want}");
    // The change from the one-run level 1: the mean's is defined (0: the centre value is
    // the mean of a linear function), the spread's and the indices' are not.
    let dm = r["change_mean"].as_f64().expect("change_mean");
    assert!(dm.abs() <= 1e-9, "{dm}");
    for k in ["change_std", "change_first", "change_total"] {
        assert!(r[k].is_null(), "{k} from an order-0 level: {r}");
    }
    // AF = 1: std 0, indices and correlations 0/0.
    let af = row(&j, 1, "af");
    assert!(af["std"].as_f64().expect("std of a constant").abs() <= 1e-12);
    assert!(
        af["first"][0][1].is_null() && af["correlation"][1][1].is_null(),
        "{af}"
    );

    let t = out(&["report", &d, "--qoi", "p_mean"]);
    let s1: f64 = cell(&t, "S1_T", 1).expect("S1_T").parse().expect("number");
    assert!((s1 - 25.0 / 29.0).abs() <= 0.005, "{s1}\n{t}");
    let t = out(&["report", &d, "--qoi", "af"]);
    assert_eq!(cell(&t, "S1_T", 1).as_deref(), Some("–"), "{t}");
    let std: f64 = cell(&t, "std", 1).expect("std").parse().expect("number");
    assert_eq!(std, 0.0, "{t}");
}

/// `--compare` of the one-run store with the two-level one: A's std and indices are null
/// (not 0), so are the differences; B's S1_T is 25/29 and the means agree (the centre value
/// of a linear function is its mean).
#[test]
fn compare_leaves_what_one_run_does_not_define_empty() {
    let (a, b) = (store("cmp-one", 1), store("cmp-two", 2));
    let (da, db) = (a.display().to_string(), b.display().to_string());
    let j: serde_json::Value = serde_json::from_str(&out(&[
        "report",
        &da,
        "--compare",
        &db,
        "--format",
        "json",
        "--qoi",
        "p_mean",
    ]))
    .expect("JSON");
    let r = &j["rows"][0];
    assert_eq!(r["id"], 1);
    assert!(
        r["std"]["a"].is_null() && r["std"]["difference"].is_null(),
        "{r}"
    );
    assert!(r["std"]["b"].as_f64().expect("B's std") > 0.0);
    let t = &r["first"][0];
    assert_eq!(t["input"], "T");
    assert!(t["a"].is_null() && t["difference"].is_null(), "{t}");
    let s1 = t["b"].as_f64().expect("B's S1_T");
    assert!((s1 - 25.0 / 29.0).abs() <= 1e-9, "{s1}");
    let dm = r["mean"]["difference"].as_f64().expect("mean difference");
    assert!(dm.abs() <= 1e-9, "{dm}");
}

/// A six-input case (the inflow's three, viscosity, peripheral compliance, total
/// resistance), level 2 (13 runs) at order 1, keeping p_mean and af.
fn six_inputs(name: &str) -> PathBuf {
    let mut case = synthetic::two_input_case(name, 2, 1, r#""p_mean", "af""#);
    for (n, p, mean, target) in [
        ("Qmax", "q_max_ml_s", "650.0", ""),
        ("mu", "blood_viscosity_mpa_s", "4.0", ""),
        ("C_p", "peripheral_compliance_ml_mmhg", "0.5", ""),
        ("R_t", "r_total_factor", "1.0", "all = true\n"),
    ] {
        let input = format!(
            "[[input]]\nname = \"{n}\"\nparameter = \"{p}\"\n{target}mean = {mean}\n\
             half_width_percent = 10.0\n"
        );
        case = case.replace("[solver]", &format!("{input}[solver]"));
    }
    let dir = tmp(name);
    let six = |q: Qoi, a: usize, xi: &[f64]| match q {
        Qoi::PMean => {
            13_000.0 + 10.0 * a as f64 + (1..=6).map(|k| k as f64 * 100.0 * xi[k - 1]).sum::<f64>()
        }
        _ => model(q, a, xi),
    };
    let study = synthetic::write_store(&dir, &case, 2, &six);
    assert_eq!(study.case.dim(), 6);
    dir
}

/// The table's lines: the header lines (first word `id`) and the rows (first word a number
/// or `–`).
fn table_lines(t: &str) -> Vec<&str> {
    t.lines()
        .filter(|l| {
            let w = l.split_whitespace().next().unwrap_or("");
            w == "id" || w == "–" || (!w.is_empty() && w.chars().all(|c| c.is_ascii_digit()))
        })
        .collect()
}

/// `--columns N` bounds every line of the table and repeats id and name in every block;
/// `--columns 0` puts a row on one line (wider than 150 characters for six inputs: 18
/// index and correlation columns); a width below 40 is refused naming the option, the value
/// and what is allowed. One format per kind: mean and std in mmHg to 0.1 (Qoi::decimals),
/// AF to 0.01, indices and correlations to 0.01.
#[test]
fn columns_bound_the_table_and_each_kind_has_one_format() {
    let dir = six_inputs("six");
    let d = dir.display().to_string();
    let names = ["T", "Qmean", "Qmax", "mu", "C_p", "R_t"];
    for width in ["60", "100", "0"] {
        let t = out(&["report", &d, "--qoi", "p_mean", "--columns", width]);
        let lines = table_lines(&t);
        let headers = lines.iter().filter(|l| l.starts_with(" id ")).count();
        let rows_of_1 = lines.iter().filter(|l| l.starts_with("  1 ")).count();
        assert_eq!(
            headers, rows_of_1,
            "artery 1 in every block (--columns {width}):\n{t}"
        );
        let longest = lines.iter().map(|l| l.chars().count()).max().unwrap_or(0);
        match width {
            "0" => {
                assert_eq!(headers, 1, "{t}");
                assert!(longest > 150, "{longest}");
            }
            w => {
                let w: usize = w.parse().expect("width");
                assert!(headers > 1 && longest <= w, "{longest} > {w}:\n{t}");
            }
        }
        for n in names {
            for label in [format!("S1_{n}"), format!("ST_{n}"), format!("r_{n}")] {
                let c = cell(&t, &label, 1).unwrap_or_else(|| panic!("{label}:\n{t}"));
                let ok = c.len() == 4 && c.as_bytes()[1] == b'.' || c.starts_with('-');
                assert!(ok, "{label} = {c}: two decimals");
                // S1 of input k: (100 k)^2 / sum_j (100 j)^2 = k^2 / 91 (exact, linear).
                let k = names.iter().position(|x| *x == n).expect("input") as f64 + 1.0;
                if !label.starts_with('r') {
                    let v: f64 = c.parse().expect("number");
                    assert!((v - k * k / 91.0).abs() <= 0.005, "{label} = {v}");
                }
            }
        }
        for label in ["mean", "std"] {
            let c = cell(&t, label, 1).expect(label);
            assert_eq!(c.split('.').nth(1).map(str::len), Some(1), "{label} = {c}");
        }
    }
    let t = out(&["report", &d, "--qoi", "af"]);
    assert_eq!(cell(&t, "mean", 1).as_deref(), Some("1.00"), "{t}");

    let o = run(&["report", &d, "--columns", "10"]);
    assert_eq!(o.status.code(), Some(2));
    let e = text(&o.stderr);
    assert!(
        e.contains("--columns 10") && e.contains("at least 40") && e.contains("0 ("),
        "{e}"
    );
}
