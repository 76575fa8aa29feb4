//! End-to-end tests of `pulsescope design` and `pulsescope analyze` on the built binary.
#![allow(clippy::needless_range_loop)] // index notation mirrors the formulas

mod common;

use common::run;
use std::f64::consts::PI;
use std::path::PathBuf;
use std::process::Output;

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn tmp(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("uq_cli");
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir.join(name)
}

fn write(name: &str, text: &str) -> String {
    let p = tmp(name);
    std::fs::write(&p, text).expect("write temp file");
    p.to_string_lossy().into_owned()
}

/// Runs design and saves it to a file; returns (path, parsed rows, header).
fn design_file(name: &str, args: &[&str]) -> (String, Vec<Vec<String>>, Vec<String>) {
    let mut a = vec!["design"];
    a.extend_from_slice(args);
    let o = run(&a);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let path = write(name, &text);
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .expect("header")
        .split(',')
        .map(String::from)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (path, rows, header)
}

fn expect_input_error(o: &Output, needles: &[&str]) {
    assert_eq!(o.status.code(), Some(2), "stderr: {}", stderr(o));
    let e = stderr(o);
    for n in needles {
        assert!(e.contains(n), "stderr `{e}` lacks `{n}`");
    }
}

#[test]
fn design_csv_counts_and_columns() {
    // SPEC §3: d = 3, l = 5 has 351 points; d = 6, l = 4 has 545
    let (_, rows, header) = design_file("d3l5.csv", &["--dim", "3", "--level", "5"]);
    assert_eq!(header, ["k", "level", "key", "xi1", "xi2", "xi3", "weight"]);
    assert_eq!(rows.len(), 351);
    assert_eq!(rows[0][2], "63-63-63");
    let sum: f64 = rows
        .iter()
        .map(|r| r[6].parse::<f64>().expect("number"))
        .sum();
    assert!((sum - 1.0).abs() < 1e-12);
    let (_, rows, _) = design_file("d6l4.csv", &["--dim", "6", "--level", "4"]);
    assert_eq!(rows.len(), 545);
    // Gauss-Legendre tensor: 4^2 points
    let (_, rows, _) = design_file(
        "gl.csv",
        &["--dim", "2", "--level", "4", "--rule", "gauss-legendre"],
    );
    assert_eq!(rows.len(), 16);
}

#[test]
fn design_physical_bounds_and_json() {
    let (_, rows, header) = design_file(
        "bounds.csv",
        &["--dim", "2", "--level", "3", "--bounds", "-2:2,10:20"],
    );
    assert_eq!(
        header,
        ["k", "level", "key", "xi1", "xi2", "x1", "x2", "weight"]
    );
    for r in &rows {
        let xi1: f64 = r[3].parse().expect("number");
        let xi2: f64 = r[4].parse().expect("number");
        let x1: f64 = r[5].parse().expect("number");
        let x2: f64 = r[6].parse().expect("number");
        assert!((x1 - 2.0 * xi1).abs() < 1e-14);
        assert!((x2 - (15.0 + 5.0 * xi2)).abs() < 1e-13);
    }
    let o = run(&["design", "--dim", "2", "--level", "2", "--format", "json"]);
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("valid JSON");
    assert_eq!(v["n_points"], 5);
    assert_eq!(v["points"][0]["key"], "63-63");
    let o = run(&["design", "--dim", "2", "--level", "2", "--format", "table"]);
    assert!(stdout(&o).contains("5 points"));
}

#[test]
fn design_errors() {
    expect_input_error(
        &run(&["design", "--dim", "3", "--level", "8"]),
        &["level 8", "allowed 1..=7"],
    );
    expect_input_error(
        &run(&["design", "--dim", "0", "--level", "2"]),
        &["dimension 0"],
    );
    expect_input_error(
        &run(&["design", "--dim", "2", "--level", "2", "--bounds", "0:1"]),
        &["1 pair(s) given, --dim is 2"],
    );
    expect_input_error(
        &run(&[
            "design", "--dim", "2", "--level", "2", "--bounds", "0:1,a:2",
        ]),
        &["pair 2", "`a` is not a finite number"],
    );
    expect_input_error(
        &run(&["design", "--dim", "1", "--level", "2", "--bounds", "3:1"]),
        &["need a < b"],
    );
    expect_input_error(
        &run(&["design", "--dim", "1", "--level", "2", "--bounds", "3"]),
        &["not of the form a:b"],
    );
}

// Ishigami (a = 7, b = 0.1, inputs U(-pi, pi); Ishigami & Homma 1990, Sobol' 1993):
// V = a^2/8 + b pi^4/5 + b^2 pi^8/18 + 1/2, S1 = (b pi^4/5 + b^2 pi^8/50 + 1/2)/V,
// S2 = (a^2/8)/V, S13 = (b^2 pi^8/18 - b^2 pi^8/50)/V. On level 6 with order 8 the library
// tests observe errors ~1e-4 (tolerance 3e-4 here); the values file goes through text.
#[test]
fn analyze_ishigami_end_to_end() {
    let (design, rows, _) = design_file(
        "ishigami_design.csv",
        &[
            "--dim",
            "3",
            "--level",
            "6",
            "--bounds=-3.141592653589793:3.141592653589793,-3.141592653589793:3.141592653589793,-3.141592653589793:3.141592653589793",
        ],
    );
    let mut values = String::from("ishigami,linear\n");
    for r in &rows {
        let x: Vec<f64> = (6..9).map(|j| r[j].parse().expect("number")).collect();
        let f = x[0].sin() + 7.0 * x[1].sin().powi(2) + 0.1 * x[2].powi(4) * x[0].sin();
        values.push_str(&format!("{f},{}\n", 2.0 * x[0] + x[1]));
    }
    let values = write("ishigami_values.csv", &values);
    let o = run(&[
        "analyze", "--design", &design, "--values", &values, "--order", "8", "--format", "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("valid JSON");
    let (a, b) = (7.0, 0.1);
    let var = a * a / 8.0 + b * PI.powi(4) / 5.0 + b * b * PI.powi(8) / 18.0 + 0.5;
    let s1 = (b * PI.powi(4) / 5.0 + b * b * PI.powi(8) / 50.0 + 0.5) / var;
    let s2 = a * a / 8.0 / var;
    let s13 = (b * b * PI.powi(8) / 18.0 - b * b * PI.powi(8) / 50.0) / var;
    let out = &v["outputs"][0];
    let num = |x: &serde_json::Value| x.as_f64().expect("number");
    assert_eq!(out["name"], "ishigami");
    assert!((num(&out["mean"]) - a / 2.0).abs() < 1e-10);
    assert!((num(&out["std"]) / var.sqrt() - 1.0).abs() < 3e-4);
    assert!((num(&out["first"][0]) - s1).abs() < 3e-4);
    assert!((num(&out["first"][1]) - s2).abs() < 3e-4);
    assert!(num(&out["first"][2]).abs() < 3e-4);
    assert!((num(&out["second"][0][2]) - s13).abs() < 3e-4);
    assert!((num(&out["total"][2]) - s13).abs() < 3e-4);
    // linear output 2 x1 + x2: Var = (4 + 1) pi^2/3, S1 = 0.8, S2 = 0.2, rho = 2/sqrt5, 1/sqrt5
    let lin = &v["outputs"][1];
    assert!((num(&lin["first"][0]) - 0.8).abs() < 1e-10);
    assert!((num(&lin["correlation"][0]) - 2.0 / 5f64.sqrt()).abs() < 1e-10);
    assert!((num(&lin["correlation"][1]) - 1.0 / 5f64.sqrt()).abs() < 1e-10);
    assert_eq!(v["terms"], 165);

    let o = run(&[
        "analyze", "--design", &design, "--values", &values, "--order", "8",
    ]);
    assert!(o.status.success());
    let t = stdout(&o);
    assert!(t.contains("ishigami: mean 3.5"), "{t}");
    assert!(t.contains("S_ij:"));
    let o = run(&[
        "analyze", "--design", &design, "--values", &values, "--order", "3", "--format", "csv",
    ]);
    assert!(o.status.success());
    let c = stdout(&o);
    let mut lines = c.lines();
    assert_eq!(
        lines.next(),
        Some(
            "output,mean,std,S1_x1,S1_x2,S1_x3,S2_x1_x2,S2_x1_x3,S2_x2_x3,ST_x1,ST_x2,ST_x3,rho_x1,rho_x2,rho_x3"
        )
    );
    assert_eq!(lines.count(), 2);
}

#[test]
fn analyze_errors() {
    let (design, _, _) = design_file("err_design.csv", &["--dim", "2", "--level", "3"]);
    // 17 points
    let good: String = std::iter::once("y,z\n".to_string())
        .chain((0..17).map(|k| format!("{k},1\n")))
        .collect();
    let good_path = write("err_good.csv", &good);
    let o = run(&[
        "analyze", "--design", &design, "--values", &good_path, "--order", "2",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));

    let short = write("err_short.csv", "y\n1\n2\n");
    expect_input_error(
        &run(&["analyze", "--design", &design, "--values", &short]),
        &[
            "err_short.csv has 2 data rows",
            "17 points",
            "one row per design point",
        ],
    );
    let missing = good.replacen("\n3,1\n", "\n3,\n", 1);
    let missing = write("err_missing.csv", &missing);
    expect_input_error(
        &run(&[
            "analyze", "--design", &design, "--values", &missing, "--order", "2",
        ]),
        &["err_missing.csv", "line 5", "column `z`", "missing value"],
    );
    let nonnum = good.replacen("\n3,1\n", "\nabc,1\n", 1);
    let nonnum = write("err_nonnum.csv", &nonnum);
    expect_input_error(
        &run(&[
            "analyze", "--design", &design, "--values", &nonnum, "--order", "2",
        ]),
        &[
            "err_nonnum.csv",
            "line 5",
            "column `y`",
            "`abc` is not a finite number",
        ],
    );
    let wide = good.replacen("\n3,1\n", "\n3,1,4\n", 1);
    let wide = write("err_wide.csv", &wide);
    expect_input_error(
        &run(&[
            "analyze", "--design", &design, "--values", &wide, "--order", "2",
        ]),
        &["line 5 has 3 fields but the header has 2"],
    );
    // level 3 in 2D cannot resolve order 5: the Gram test names the level it needs
    expect_input_error(
        &run(&[
            "analyze", "--design", &design, "--values", &good_path, "--order", "5",
        ]),
        &["err_design.csv", "total order 5", "needs level 4"],
    );
    let nodesign = write("err_nodesign.csv", "a,b\n1,2\n");
    expect_input_error(
        &run(&["analyze", "--design", &nodesign, "--values", &good_path]),
        &["no column `xi1`"],
    );
    let badw = write("err_badw.csv", "xi1,weight\n0,0.5\n");
    let one = write("err_one.csv", "y\n1\n");
    expect_input_error(
        &run(&[
            "analyze", "--design", &badw, "--values", &one, "--order", "0",
        ]),
        &["weights sum to 0.5"],
    );
    let outside = write("err_outside.csv", "xi1,weight\n1.5,1\n");
    expect_input_error(
        &run(&[
            "analyze", "--design", &outside, "--values", &one, "--order", "0",
        ]),
        &["line 2", "column `xi1`", "outside [-1, 1]"],
    );
    expect_input_error(
        &run(&[
            "analyze",
            "--design",
            "/nonexistent/d.csv",
            "--values",
            &one,
        ]),
        &["cannot read /nonexistent/d.csv"],
    );
    let empty = write("err_empty.csv", "");
    expect_input_error(
        &run(&["analyze", "--design", &design, "--values", &empty]),
        &["empty file"],
    );
}
