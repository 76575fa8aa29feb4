//! `pulsescope predict` and the study surrogate (`study::surrogate`).
//!
//! References: (1) analytic — outputs that are polynomials of total degree <= the projected
//! order are reproduced exactly by the Legendre chaos (Gauss-Patterson Smolyak quadrature is
//! exact for the projection's integrands at a level that resolves the order); (2) the model
//! itself — the surrogate of a real inflow study against a deterministic `pulsescope run` at
//! an off-grid point.

mod common;

use common::{assert_close, run, text};
use pulsescope::study::case;
use pulsescope::study::stats::PointResult;
use pulsescope::study::surrogate::{Surrogate, SurrogateError};
use pulsescope::study::{FailedPoint, Study};
use std::path::PathBuf;

fn tmp(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("predict");
    std::fs::create_dir_all(&dir).expect("temp dir");
    let p = dir.join(name);
    let _ = std::fs::remove_dir_all(&p);
    p
}

/// A cubic in the three reference inputs, different for every output column.
fn poly(xi: &[f64], col: usize) -> f64 {
    let c = 1.0 + col as f64 * 0.01;
    c * (2.0 + 0.7 * xi[0] - 0.3 * xi[1] * xi[2] + 0.25 * xi[0].powi(3) + 0.1 * xi[2] * xi[2])
}

fn synthetic_points(study: &Study) -> Vec<PointResult> {
    let m = study.ctx.n_outputs();
    (0..study.grid.len())
        .map(|k| PointResult::Ok((0..m).map(|j| poly(study.grid.point(k), j)).collect()))
        .collect()
}

/// Analytic reference: a cubic output is reproduced at off-grid points to round-off, and the
/// physical -> reference map is the uniform one (T in [0.688, 1.032] s -> xi1 = -1..1).
#[test]
fn the_surrogate_reproduces_a_cubic_at_off_grid_points() {
    let study = Study::new(case::resolve("inflow").expect("inflow case"), Some(4)).unwrap();
    let sur = Surrogate::from_points(&study, &synthetic_points(&study)).unwrap();
    assert_eq!((sur.level, sur.order), (4, 3), "level 4 resolves order 3");
    let na = sur.arteries.len();
    for (t, qm, qx) in [
        (0.70, 92.0, 700.0),
        (1.0, 109.0, 590.0),
        (0.86, 100.0, 650.0),
    ] {
        let p = sur
            .predict(&[
                ("period-s".into(), t),
                ("Qmean".into(), qm),
                ("q-max-ml-s".into(), qx),
            ])
            .unwrap();
        let xi = [
            (t - 0.86) / (0.2 * 0.86),
            (qm - 100.0) / 10.0,
            (qx - 650.0) / 65.0,
        ];
        for (a, b) in p.xi.iter().zip(&xi) {
            assert_close(*a, *b, 0.0, 1e-12);
        }
        for q in 0..sur.quantities.len() {
            for a in 0..na {
                let want = poly(&xi, q * na + a);
                let got = p.values[q][a];
                assert_close(got, want, 1e-9, 0.0);
            }
        }
    }
}

/// Inputs outside the range, unknown names, duplicates and a study with no complete level are
/// refused with the input, the value and what is allowed.
#[test]
fn bad_inputs_are_refused_with_what_is_allowed() {
    let study = Study::new(case::resolve("inflow").expect("inflow case"), Some(2)).unwrap();
    let sur = Surrogate::from_points(&study, &synthetic_points(&study)).unwrap();
    let e = sur.predict(&[("T".into(), 1.2)]).unwrap_err().to_string();
    assert!(
        e.contains("T = 1.2 s") && e.contains("[0.688, 1.032]"),
        "{e}"
    );
    let e = sur
        .predict(&[("heart-rate".into(), 70.0)])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("heart-rate") && e.contains("T (period-s)") && e.contains("Qmax"),
        "{e}"
    );
    let e = sur
        .predict(&[("T".into(), 0.8), ("period-s".into(), 0.9)])
        .unwrap_err();
    assert!(matches!(e, SurrogateError::Duplicate { .. }), "{e}");
    let e = sur.predict(&[("Qmax".into(), f64::NAN)]).unwrap_err();
    assert!(matches!(e, SurrogateError::NotFinite { .. }), "{e}");
    let mut pts = synthetic_points(&study);
    pts[0] = PointResult::Missing;
    let e = Surrogate::from_points(&study, &pts)
        .unwrap_err()
        .to_string();
    assert!(e.contains("no level of the study is complete"), "{e}");
    // A failed point of level 1: no level can ever be complete, and the message says why.
    let mut pts = synthetic_points(&study);
    pts[0] = PointResult::Failed(FailedPoint {
        index: 0,
        key: study.key_text(0),
        level: 1,
        inputs: vec![0.86, 100.0, 650.0],
        reason: "did not converge".into(),
    });
    let e = Surrogate::from_points(&study, &pts)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("none can be") && e.contains("did not converge"),
        "{e}"
    );
    let e = sur
        .predict_physical(&[0.86, 100.0])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("2 input values given, the study has 3 inputs (T, Qmean, Qmax)"),
        "{e}"
    );
    // Level 1 is complete when only level-2 points are missing: the surrogate is the level-1 one.
    let mut pts = synthetic_points(&study);
    pts[3] = PointResult::Missing;
    assert_eq!(Surrogate::from_points(&study, &pts).unwrap().level, 1);
}

/// Model reference: the surrogate of a real inflow study (level 3, 31 runs, order 2) against
/// a deterministic run at an off-grid point near the range's edge (T = 0.72 s, Qmax = 700
/// ml/s). Tolerance: 8 % of PP and 0.04 of RM at every artery — the level-3 surrogate's
/// error measured here is at most 3.7 % of PP and 0.018 of RM; the surrogate read at the
/// wrong period (T = 1.0 s) is 71 % off at some artery, so a wrong input map fails.
#[test]
fn the_surrogate_of_a_real_study_is_close_to_a_run() {
    let dir = tmp("inflow3");
    let d = dir.display().to_string();
    let o = run(&[
        "study",
        "--case",
        "inflow",
        "--level",
        "3",
        "--out",
        &d,
        "--threads",
        "2",
        "--quiet",
    ]);
    assert!(o.status.success(), "study: {}", text(&o.stderr));
    let o = run(&[
        "predict",
        &d,
        "--param",
        "T=0.72",
        "--param",
        "q-max-ml-s=700",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "predict: {}", text(&o.stderr));
    let p: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(p["level"], 3);
    assert_eq!(p["points"], 31);
    let o = run(&[
        "run",
        "--period-s",
        "0.72",
        "--q-max-ml-s",
        "700",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "run: {}", text(&o.stderr));
    let r: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let (pa, ra) = (
        p["arteries"].as_array().unwrap(),
        r["arteries"].as_array().unwrap(),
    );
    assert_eq!(pa.len(), 55);
    for (s, m) in pa.iter().zip(ra) {
        assert_eq!(s["id"], m["id"]);
        let (sp, mp) = (
            s["pp_mmhg"].as_f64().unwrap(),
            m["pp_mmhg"].as_f64().unwrap(),
        );
        assert!(
            (sp - mp).abs() < 0.08 * mp,
            "artery {}: PP {sp} vs run {mp}",
            s["id"]
        );
        let (sr, mr) = (s["rm"].as_f64().unwrap(), m["rm"].as_f64().unwrap());
        assert!(
            (sr - mr).abs() < 0.04,
            "artery {}: RM {sr} vs run {mr}",
            s["id"]
        );
    }
    // The table says it is a surrogate; CSV has one row per artery.
    let o = run(&["predict", &d, "--param", "T=0.72"]);
    assert!(
        text(&o.stdout).starts_with("SURROGATE"),
        "{}",
        text(&o.stdout)
    );
    let o = run(&["predict", &d, "--format", "csv"]);
    let csv = text(&o.stdout);
    assert_eq!(csv.lines().count(), 56, "{csv}");
    assert!(csv.lines().next().unwrap().contains("pp_mmhg"));
    // Errors name the directory, the input and the range; exit code 2.
    let o = run(&["predict", &d, "--param", "Qmean=150"]);
    assert_eq!(o.status.code(), Some(2));
    let e = text(&o.stderr);
    assert!(
        e.contains(&d) && e.contains("Qmean = 150") && e.contains("[90, 110]"),
        "{e}"
    );
    let o = run(&["predict", &d, "--param", "T=1e400"]);
    assert!(
        text(&o.stderr).contains("\"1e400\" is not a finite number"),
        "{}",
        text(&o.stderr)
    );
    let o = run(&["predict", &d, "--param", "Qmean"]);
    assert!(
        text(&o.stderr).contains("NAME=VALUE"),
        "{}",
        text(&o.stderr)
    );
}
