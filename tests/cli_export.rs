//! `pulsescope export DIR --what samples|waveforms|band`: the columns and their units, and a
//! round trip to the report's numbers on a tiny study (the inflow case's three inputs at
//! level 2, 7 runs, order 1, on a coarse mesh; issue 23).
//!
//! References: the report's mean is the sparse-grid quadrature `sum_k w_k y_k` (the chaos
//! coefficient of the constant polynomial), and at order 1 its variance is
//! `sum_i (sum_k w_k sqrt(3) xi_ki y_k)^2` (the orthonormal Legendre polynomial of degree 1 on
//! the uniform measure of [-1, 1] is sqrt(3) xi; Sudret 2008, eq. 12-15). Both are evaluated here
//! from the exported rows alone and compared with `report --format json` and the band.

mod common;

use common::{run, text};
use pulsescope::study::Qoi;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// Relative tolerance of a quantity recomputed from the exported text (the values are written
/// with the shortest text that reads back to the same double, so only the sums' rounding
/// differs).
const TOL: f64 = 1e-9;

fn close(a: f64, b: f64, what: &str) {
    let scale = a.abs().max(b.abs()).max(1e-300);
    assert!((a - b).abs() <= TOL * scale, "{what}: {a} vs {b}");
}

/// The tiny study, run once per test binary.
fn study() -> PathBuf {
    static DIR: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    DIR.get_or_init(|| {
        let root = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli_export");
        let _ = std::fs::remove_dir_all(&root);
        std::fs::create_dir_all(&root).expect("dir");
        let case = root.join("tiny.toml");
        let text_ = common::small_inflow_case("tiny", 2, 2, 1, r#""p_mean", "pp", "ad""#, 16);
        std::fs::write(&case, text_).expect("case");
        let dir = root.join("study");
        let o = run(&[
            "study",
            "--case",
            &case.display().to_string(),
            "--out",
            &dir.display().to_string(),
            "--quiet",
        ]);
        assert!(o.status.success(), "{}", text(&o.stderr));
        dir
    })
    .clone()
}

/// An export as a header and rows of fields.
fn export(dir: &Path, what: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let out = dir.parent().expect("root").join(format!("{what}.csv"));
    let o = run(&[
        "export",
        &dir.display().to_string(),
        "--what",
        what,
        "--format",
        "csv",
        "--out",
        &out.display().to_string(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let mut r = csv::Reader::from_path(&out).expect("csv");
    let head = r
        .headers()
        .expect("header")
        .iter()
        .map(String::from)
        .collect();
    let rows = r
        .records()
        .map(|x| x.expect("row").iter().map(String::from).collect())
        .collect();
    (head, rows)
}

/// A column's index.
fn col(head: &[String], name: &str) -> usize {
    head.iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name} in {head:?}"))
}

fn f(s: &str) -> f64 {
    s.parse()
        .unwrap_or_else(|_| panic!("`{s}` is not a number"))
}

/// A stored waveform value: written from an f32, read back as that f32.
fn f32v(s: &str) -> f64 {
    f64::from(
        s.parse::<f32>()
            .unwrap_or_else(|_| panic!("`{s}` is not a number")),
    )
}

/// Mean and std (report units) by artery id and quantity name.
type Moments = HashMap<(u64, String), (f64, f64)>;

/// The report's statistics, and the order of its chaos.
fn report(dir: &Path) -> (Moments, u64) {
    let o = run(&["report", &dir.display().to_string(), "--format", "json"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
    let s = &v["statistics"];
    let mut out = HashMap::new();
    for r in s["rows"].as_array().expect("rows") {
        let key = (
            r["id"].as_u64().expect("id"),
            r["qoi"].as_str().expect("qoi").to_string(),
        );
        out.insert(
            key,
            (
                r["mean"].as_f64().expect("mean"),
                r["std"].as_f64().expect("std"),
            ),
        );
    }
    (out, s["order"].as_u64().expect("order"))
}

/// Mean and order-1 std of values `y[k]` with weights `w[k]` and coordinates `xi[k]`.
fn moments(w: &[f64], xi: &[Vec<f64>], y: &[f64]) -> (f64, f64) {
    let mean: f64 = w.iter().zip(y).map(|(w, y)| w * y).sum();
    let var: f64 = (0..xi[0].len())
        .map(|i| {
            let c: f64 = (0..y.len())
                .map(|k| w[k] * 3f64.sqrt() * xi[k][i] * y[k])
                .sum();
            c * c
        })
        .sum();
    (mean, var.sqrt())
}

#[test]
fn samples_have_named_columns_and_give_back_the_reports_statistics() {
    let dir = study();
    let (head, rows) = export(&dir, "samples");
    let mut expected: Vec<String> = [
        "point",
        "key",
        "level",
        "status",
        "reason",
        "converged",
        "cycles",
        "weight",
        "xi_T",
        "xi_Qmean",
        "xi_Qmax",
        "T_s",
        "Qmean_ml_s",
        "Qmax_ml_s",
        "artery_id",
        "artery",
        "group",
    ]
    .map(String::from)
    .to_vec();
    expected.extend([Qoi::PMean, Qoi::Pp, Qoi::Ad].map(|q| q.column_name()));
    assert_eq!(head, expected);
    assert!(head.contains(&"pp_mmhg".to_string()));
    assert_eq!(rows.len(), 7 * 55, "7 runs x 55 arteries");
    let (rep, order) = report(&dir);
    assert_eq!(order, 1, "the level-2 grid resolves the case's order 1");
    let weight_sum: f64 = rows
        .iter()
        .filter(|r| r[col(&head, "artery_id")] == "1")
        .map(|r| f(&r[col(&head, "weight")]))
        .sum();
    close(weight_sum, 1.0, "the weights of a level sum to 1");
    for id in [1u64, 21, 41] {
        let mine: Vec<&Vec<String>> = rows
            .iter()
            .filter(|r| r[col(&head, "artery_id")] == id.to_string())
            .collect();
        assert_eq!(mine.len(), 7);
        let w: Vec<f64> = mine.iter().map(|r| f(&r[col(&head, "weight")])).collect();
        let xi: Vec<Vec<f64>> = mine
            .iter()
            .map(|r| {
                ["xi_T", "xi_Qmean", "xi_Qmax"]
                    .iter()
                    .map(|c| f(&r[col(&head, c)]))
                    .collect()
            })
            .collect();
        for q in [Qoi::PMean, Qoi::Pp, Qoi::Ad] {
            let y: Vec<f64> = mine
                .iter()
                .map(|r| f(&r[col(&head, &q.column_name())]))
                .collect();
            let (mean, std) = moments(&w, &xi, &y);
            let (rm, rs) = rep[&(id, q.name().to_string())];
            close(mean, rm, &format!("mean of {} at artery {id}", q.name()));
            close(std, rs, &format!("std of {} at artery {id}", q.name()));
        }
    }
    // The inputs are in the case's units: T within 0.86 s +- 20 %.
    for r in &rows {
        let t = f(&r[col(&head, "T_s")]);
        assert!((0.688 - 1e-12..=1.032 + 1e-12).contains(&t), "{t}");
    }
}

#[test]
fn waveforms_and_band_are_in_si_units_and_agree() {
    let dir = study();
    let (wh, wrows) = export(&dir, "waveforms");
    assert_eq!(
        wh,
        [
            "point",
            "key",
            "artery_id",
            "artery",
            "phase",
            "t_s",
            "p_pa",
            "q_m3_per_s",
            "a_m2"
        ]
    );
    assert_eq!(wrows.len(), 7 * 55 * 16, "7 runs x 55 arteries x 16 phases");
    let (sh, srows) = export(&dir, "samples");
    // Units: the cycle mean of p [Pa] at 16 phases against the run's p_mean [mmHg]
    // (133.322 Pa/mmHg); the trapezoid rule of a smooth periodic wave at 16 phases is within
    // 1 % of the solver's own cycle mean (an uncertainty of the resampling, not of the units:
    // a wrong unit is off by a factor >= 100).
    let p_mean_col = Qoi::PMean.column_name();
    for point in ["0", "3"] {
        let s = srows
            .iter()
            .find(|r| r[col(&sh, "point")] == point && r[col(&sh, "artery_id")] == "1")
            .expect("the sample row");
        let p: Vec<f64> = wrows
            .iter()
            .filter(|r| r[0] == point && r[2] == "1")
            .map(|r| f32v(&r[6]))
            .collect();
        assert_eq!(p.len(), 16);
        let mean_mmhg = p.iter().sum::<f64>() / 16.0 / 133.322_387_415;
        let reported = f(&s[col(&sh, &p_mean_col)]);
        assert!(
            (mean_mmhg - reported).abs() < 0.01 * reported,
            "{mean_mmhg} vs {reported} mmHg"
        );
        // t_s is the phase times the run's own period T.
        let t = f(&s[col(&sh, "T_s")]);
        let row1 = wrows
            .iter()
            .find(|r| r[0] == point && r[2] == "1" && f(&r[4]) == 1.0 / 16.0)
            .expect("phase 1/16");
        close(f(&row1[5]), t / 16.0, "t_s of phase 1/16");
    }

    let (bh, brows) = export(&dir, "band");
    let mut expected: Vec<String> = ["level", "order", "artery_id", "artery", "phase"]
        .map(String::from)
        .to_vec();
    for c in ["p_pa", "q_m3_per_s", "a_m2"] {
        expected.push(format!("{c}_mean"));
        expected.push(format!("{c}_std"));
    }
    assert_eq!(bh, expected);
    assert_eq!(brows.len(), 55 * 16);
    // The band from the waveforms and the samples' weights and coordinates.
    let weights: HashMap<String, (f64, Vec<f64>)> = srows
        .iter()
        .filter(|r| r[col(&sh, "artery_id")] == "1")
        .map(|r| {
            let xi = ["xi_T", "xi_Qmean", "xi_Qmax"]
                .iter()
                .map(|c| f(&r[col(&sh, c)]))
                .collect();
            (r[0].clone(), (f(&r[col(&sh, "weight")]), xi))
        })
        .collect();
    for (id, phase) in [("1", 0usize), ("1", 5), ("37", 11)] {
        let mut w = Vec::new();
        let mut xi = Vec::new();
        let mut by_var: [Vec<f64>; 3] = Default::default();
        for point in 0..7 {
            let r = wrows
                .iter()
                .filter(|r| r[0] == point.to_string() && r[2] == id)
                .nth(phase)
                .expect("a waveform row");
            let (wk, xk) = &weights[&point.to_string()];
            w.push(*wk);
            xi.push(xk.clone());
            for (v, c) in by_var.iter_mut().zip(6..9) {
                v.push(f32v(&r[c]));
            }
        }
        let b = brows
            .iter()
            .filter(|r| r[2] == id)
            .nth(phase)
            .expect("a band row");
        assert_eq!(f(&b[4]), phase as f64 / 16.0);
        for (v, y) in by_var.iter().enumerate() {
            let (mean, std) = moments(&w, &xi, y);
            close(
                f(&b[5 + 2 * v]),
                mean,
                &format!("band mean {v} at {id}/{phase}"),
            );
            close(
                f(&b[6 + 2 * v]),
                std,
                &format!("band std {v} at {id}/{phase}"),
            );
        }
    }
}

#[test]
fn a_directory_that_is_not_a_study_is_named() {
    let o = run(&["export", "/nonexistent/study", "--what", "band"]);
    assert_eq!(o.status.code(), Some(2));
    let e = text(&o.stderr);
    assert!(
        e.contains("/nonexistent/study") && e.contains("not a study directory"),
        "{e}"
    );
}
