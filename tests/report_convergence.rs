//! The convergence section of `pulsescope report` (issue 19 §1), read through the CLI's JSON
//! and table from synthetic stores whose verdicts are known analytically:
//!
//! - `p_mean = 13 000 + 10 a + 500 xi1 + 200 xi2` Pa (a: vessel index) is linear, in the span
//!   of every chaos of order >= 1: the level-3 chaos predicts the points level 4 adds to
//!   round-off, every statistic is the same at both levels, so it is converged; its exact
//!   first-order index of T is 500^2 / (500^2 + 200^2) = 25/29.
//! - `pp = 4 000 + 10 a + 1 000 |xi1|` Pa has a kink: the L2 error of the order-3 (= order-2,
//!   |x| is even) Legendre projection of |x| is sqrt(1/3 - 1/4 - 5/64) = 0.0722, 0.25 of its
//!   std sqrt(1/12) (closed form), far above the 0.10 hold-out threshold: not converged.

mod common;
#[path = "common/synthetic.rs"]
mod synthetic;

use common::{run, text};
use pulsescope::study::Qoi;
use std::path::PathBuf;

fn tmp(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("report_convergence");
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir.join(name)
}

fn model(q: Qoi, a: usize, xi: &[f64]) -> f64 {
    let a = a as f64;
    match q {
        Qoi::PMean => 13_000.0 + 10.0 * a + 500.0 * xi[0] + 200.0 * xi[1],
        Qoi::Pp => 4_000.0 + 10.0 * a + 1_000.0 * xi[0].abs(),
        Qoi::Ad | Qoi::Rm | Qoi::Af | Qoi::PSys | Qoi::PDia | Qoi::RmRms => f64::NAN,
    }
}

fn case() -> String {
    synthetic::two_input_case("conv-synthetic", 4, 3, r#""p_mean", "pp""#)
}

fn report(dir: &std::path::Path, json: bool) -> String {
    let d = dir.display().to_string();
    let args: Vec<&str> = if json {
        vec!["report", &d, "--format", "json"]
    } else {
        vec!["report", &d]
    };
    let o = run(&args);
    assert!(o.status.success(), "report failed: {}", text(&o.stderr));
    text(&o.stdout)
}

fn quantity<'a>(c: &'a serde_json::Value, q: &str) -> &'a serde_json::Value {
    c["quantities"]
        .as_array()
        .expect("quantities")
        .iter()
        .find(|x| x["qoi"] == q)
        .unwrap_or_else(|| panic!("no {q} in {c}"))
}

#[test]
fn a_linear_quantity_converges_and_a_kinked_one_does_not() {
    let dir = tmp("four-levels");
    synthetic::write_store(&dir, &case(), 4, &model);
    let j: serde_json::Value = serde_json::from_str(&report(&dir, true)).expect("JSON");
    let c = &j["convergence"];
    assert_eq!(c["status"], "judged", "{c}");
    assert_eq!(
        (c["from_level"].as_u64(), c["level"].as_u64()),
        (Some(3), Some(4))
    );
    assert_eq!(c["thresholds"]["holdout"], 0.1);
    assert_eq!(c["converged"], false);

    let p = quantity(c, "p_mean");
    assert_eq!(p["converged"], true, "{p}");
    assert_eq!(p["not_converged"], 0);
    let h = p["worst_holdout"].as_f64().expect("hold-out");
    assert!(h < 1e-9, "linear p_mean: hold-out {h}, expected round-off");
    // The statistics beside it: S1 of T at artery 1 is 25/29 exactly.
    let row = j["statistics"]["rows"]
        .as_array()
        .expect("rows")
        .iter()
        .find(|r| r["qoi"] == "p_mean" && r["id"] == 1)
        .expect("p_mean at A1");
    let s1 = row["first"][0][1].as_f64().expect("S1_T");
    assert!(
        (s1 - 25.0 / 29.0).abs() < 1e-12,
        "S1_T = {s1}, analytic 25/29"
    );

    let pp = quantity(c, "pp");
    assert_eq!(pp["converged"], false, "{pp}");
    assert_eq!(pp["arteries"], 55);
    assert_eq!(pp["not_converged"], 55, "every artery has the same kink");
    assert_eq!(pp["failing"]["holdout"], 55, "{pp}");
    let h = pp["worst_holdout"].as_f64().expect("hold-out");
    assert!(
        (0.125..=0.5).contains(&h),
        "kinked pp: hold-out {h}, expected within a factor 2 of the L2 projection error 0.25"
    );

    let t = report(&dir, false);
    assert!(t.contains("convergence: level 3 -> 4"), "{t}");
    assert!(
        t.contains("converged when at every artery: hold-out RMS error / std <= 0.1"),
        "{t}"
    );
    let line = |q: &str| {
        t.lines()
            .find(|l| l.starts_with(&format!("{q:<7} ")) && l.contains('('))
            .unwrap_or_else(|| panic!("no {q} line in {t}"))
            .to_string()
    };
    assert!(line("p_mean").contains(" yes "), "{t}");
    assert!(
        line("pp").contains(" no ") && line("pp").contains("holdout 55"),
        "{t}"
    );
}

#[test]
fn one_level_cannot_be_judged() {
    let dir = tmp("one-level");
    synthetic::write_store(&dir, &case(), 1, &model);
    let j: serde_json::Value = serde_json::from_str(&report(&dir, true)).expect("JSON");
    let c = &j["convergence"];
    assert_eq!(c["status"], "one_level", "{c}");
    assert_eq!(c["note"], "cannot be judged: one level");
    assert!(
        c["converged"].is_null(),
        "never `converged` with one level: {c}"
    );
    assert_eq!(c["quantities"].as_array().map(Vec::len), Some(0));
    let t = report(&dir, false);
    assert!(
        t.contains("convergence: cannot be judged: one level"),
        "{t}"
    );
    assert!(!t.contains("converged when"), "{t}");
}
