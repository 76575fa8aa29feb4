//! `pulsescope run --show-parameters`: every row names a parameter and a target that a case
//! file accepts, with the network's nominal value.

mod common;

use common::{run, text};
use pulsescope::study::case;
use pulsescope::study::case::nominal::nominal_rows;

#[test]
fn show_parameters_lists_nominal_values_by_case_name() {
    let o = run(&["run", "--show-parameters", "--format", "json"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
    let rows = v.as_array().expect("rows");
    // Reference: the network's own values (network55, artery 1 the ascending aorta).
    let sc = pulsescope::preset::load_builtin("network55").expect("network55");
    let beta1 = sc.network.vessels[0]
        .stiffness
        .beta_at(0.5 * sc.network.vessels[0].length_m);
    let row = rows
        .iter()
        .find(|r| r["parameter"] == "beta_factor" && r["target"] == "artery = 1")
        .expect("beta of artery 1");
    let got = row["value"].as_f64().expect("number");
    assert!((got / beta1 - 1.0).abs() < 1e-12, "{got} vs {beta1}");
    assert!(rows
        .iter()
        .any(|r| r["parameter"] == "blood_viscosity_mpa_s"));
}

/// Each listed factor, with its listed target, is a case input that loads.
#[test]
fn every_listed_name_and_target_is_accepted_by_a_case() {
    let sc = pulsescope::preset::load_builtin("network55").expect("network55");
    let mut tried = 0;
    for r in nominal_rows(&sc) {
        for p in r.parameter.split(", ") {
            if !p.ends_with("_factor") || r.target.is_empty() || p.contains(' ') {
                continue;
            }
            let text = format!(
                "name = \"t\"\n[grid]\nlevel = 1\n[pce]\norder = 0\n\
                 [[input]]\nname = \"x\"\nparameter = \"{p}\"\n{}\nmin = 0.95\nmax = 1.05\n",
                r.target
            );
            case::parse(&text, "t.toml", None)
                .unwrap_or_else(|e| panic!("{p} with {}: {e}", r.target));
            tried += 1;
        }
    }
    // 55 arteries x 5 factors, 26 RCR outlets x 4 factors, and the groups' rows are skipped.
    assert!(tried >= 55 * 5 + 4 * 20, "{tried}");
}
