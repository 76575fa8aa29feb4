//! `pulsescope predict` on a study whose last complete level is level 1 (issue 23): the
//! order-0 chaos of one run is a constant, so a prediction at any input is that run's value
//! and stderr says so; at order 1 no such warning. Synthetic stores (no solver run):
//! `p_mean = 13 000 + 500 xi1 + 200 xi2` Pa, whose order-1 chaos is exact (linear).

mod common;
#[path = "common/synthetic.rs"]
mod synthetic;

use common::{run, text};
use pulsescope::study::Qoi;
use pulsescope::units::pa_to_mmhg;
use std::path::PathBuf;

fn model(q: Qoi, _a: usize, xi: &[f64]) -> f64 {
    match q {
        Qoi::PMean => 13_000.0 + 500.0 * xi[0] + 200.0 * xi[1],
        Qoi::Pp | Qoi::Ad | Qoi::Rm | Qoi::Af | Qoi::PSys | Qoi::PDia | Qoi::RmRms => f64::NAN,
    }
}

fn store(name: &str, levels: usize) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("cli_predict")
        .join(name);
    std::fs::create_dir_all(dir.parent().expect("parent")).expect("temp dir");
    let case = synthetic::two_input_case(name, 2, 1, r#""p_mean""#);
    synthetic::write_store(&dir, &case, levels, &model);
    dir
}

/// `predict DIR --param T=<T at xi1 = 1>`: (stderr, p_mean of artery 1 in mmHg).
fn predict(dir: &std::path::Path) -> (String, f64) {
    // The case's T: mean 0.86 s, ±20 %: xi1 = 1 at 1.032 s.
    let o = run(&[
        "predict",
        &dir.display().to_string(),
        "--param",
        "T=1.032",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    let v = j["arteries"][0]["p_mean_mmhg"].as_f64().expect("p_mean");
    (text(&o.stderr), v)
}

#[test]
fn an_order_0_surrogate_warns_that_it_is_constant() {
    let (e, v) = predict(&store("one-run", 1));
    assert!(
        e.contains("warning") && e.contains("surrogate is constant") && e.contains("order 0"),
        "{e}"
    );
    // The one run (the centre) whatever T is asked.
    assert!((v - pa_to_mmhg(13_000.0)).abs() <= 1e-9, "{v}");

    let (e, v) = predict(&store("two-levels", 2));
    assert!(!e.contains("constant"), "no warning at order 1: {e}");
    // The exact linear model at xi = (1, 0).
    assert!((v - pa_to_mmhg(13_500.0)).abs() <= 1e-6, "{v}");
}
