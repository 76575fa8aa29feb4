//! `pulsescope run` and `pulsescope validate` end to end through the binary.

mod common;

use common::{run, text};
use std::process::Output;

#[test]
fn run_json_has_every_artery_and_the_convergence() {
    let o = run(&["run", "--format", "json"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
    assert_eq!(v["preset"], "network55");
    assert_eq!(v["converged"], true);
    let arteries = v["arteries"].as_array().expect("arteries");
    assert_eq!(arteries.len(), 55);
    assert_eq!(arteries[0]["name"], "Ascending Aorta");
    let p = arteries[0]["p_mean_mmhg"].as_f64().expect("number");
    assert!((80.0..110.0).contains(&p), "{p}");
    assert!(arteries[4]["af_pp"].as_f64() == Some(1.0));
}

#[test]
fn run_csv_and_waveforms_file() {
    let dir = std::env::temp_dir().join(format!("pulsescope-run-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("tmp dir");
    let wf = dir.join("w.csv");
    let o = run(&[
        "run",
        "--preset",
        "boileau-common-carotid",
        "--format",
        "csv",
        "--waveforms",
        wf.to_str().expect("utf-8 path"),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    let mut lines = out.lines();
    assert!(lines
        .next()
        .expect("header")
        .starts_with("id,name,group,p_mean_mmhg,"));
    assert_eq!(lines.count(), 1);
    let w = std::fs::read_to_string(&wf).expect("waveforms written");
    let mut wl = w.lines();
    assert_eq!(
        wl.next(),
        Some("artery_id,t_s,p_pa,q_m3_per_s,a_m2,u_m_per_s")
    );
    assert!(wl.count() > 100);
}

#[test]
fn run_overrides_change_the_inflow() {
    let base = run(&["run", "--format", "json"]);
    let fast = run(&["run", "--format", "json", "--period-s", "0.7"]);
    assert!(base.status.success() && fast.status.success());
    let pp = |o: &Output| -> f64 {
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
        v["arteries"][0]["pp_mmhg"].as_f64().expect("pp")
    };
    // A shorter period at the same mean flow and peak changes the aortic PP.
    assert!((pp(&base) - pp(&fast)).abs() > 0.1);
}

#[test]
fn bad_command_line_values_are_named() {
    let cases: &[(&[&str], &[&str])] = &[
        (
            &["run", "--period-s", "-1"],
            &["--period-s", "-1", "positive"],
        ),
        (
            &["run", "--q-max-ml-s", "200"],
            &["no phase angle", "200.000", "4.77"],
        ),
        (&["run", "--order", "0"], &["--order 0", "1 to 8"]),
        (
            &["run", "--elements-per-m", "0"],
            &["--elements-per-m", "positive"],
        ),
        (&["run", "--preset", "no-such-preset"], &["no-such-preset"]),
        (
            &["run", "--preset", "stent", "--period-s", "1"],
            &["Stevens"],
        ),
        (
            &["validate", "--case", "nope"],
            &["nope", "allowed", "boileau-aortic-bifurcation"],
        ),
    ];
    for (args, needles) in cases {
        let o = run(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", text(&o.stderr));
        let e = text(&o.stderr);
        for n in *needles {
            assert!(e.contains(n), "{args:?}: `{n}` not in {e}");
        }
    }
}

#[test]
fn validate_passes_and_prints_every_location() {
    let o = run(&["validate", "--format", "csv"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    // 3 + 3 locations x 2 sources... : 6 (bifurcation) + 2 (carotid) + 2 (thoracic) rows of
    // 3 variables each.
    assert_eq!(out.lines().count(), 1 + 30);
    assert!(out.lines().skip(1).all(|l| l.ends_with(",true")), "{out}");
}
