//! `pulsescope run`: physiologically impossible inflow values are refused before the run
//! (naming the value, the range and the likely unit slip; `--force` runs them), and the JSON
//! result records what produced it (issue 23).

mod common;

use common::{run, text};

/// FNV-1a 64 (Fowler, Noll & Vo; offset basis 0xcbf29ce484222325, prime 0x100000001b3), written
/// out here from its definition so that the hash the program prints is checked independently.
fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

fn refused(args: &[&str], needles: &[&str]) {
    let o = run(args);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {}", text(&o.stderr));
    let e = text(&o.stderr);
    for n in needles {
        assert!(e.contains(n), "{args:?}: `{n}` not in {e}");
    }
}

#[test]
fn milliseconds_typed_as_seconds_are_refused_with_the_range() {
    // 860 s is past the solver's step bound too: both are said, the range first.
    refused(
        &["run", "--period-s", "860"],
        &[
            "--period-s 860",
            "not physiological",
            "0.3 to 2 s",
            "30 to 200 beats/min",
            "milliseconds, that is 0.86 s",
            "--force",
            "time steps per cycle",
        ],
    );
    // 86 s fits the solver's bounds (it would run for minutes): refused for the range alone.
    refused(
        &["run", "--period-s", "86"],
        &["--period-s 86", "0.3 to 2 s", "--force"],
    );
    refused(
        &["run", "--q-mean-ml-s", "5", "--q-max-ml-s", "40"],
        &[
            "--q-mean-ml-s 5",
            "20 to 300 ml/s",
            "l/min, that is 83.33 ml/s",
            "--q-max-ml-s 40",
            "100 to 2000 ml/s",
        ],
    );
}

#[test]
fn force_runs_an_implausible_value_and_the_result_says_so() {
    let o = run(&[
        "run",
        "--period-s",
        "2.2",
        "--elements-per-m",
        "5",
        "--force",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
    assert_eq!(v["inputs"]["period_s"], 2.2);
    assert_eq!(v["inputs"]["forced"], true);
    assert_eq!(v["inputs"]["solver"]["elements_per_m"], 5.0);
}

#[test]
fn the_json_result_records_its_inputs() {
    let o = run(&["run", "--format", "json"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
    let i = &v["inputs"];
    let preset = std::fs::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/presets/network55.toml"
    ))
    .expect("the preset file");
    assert_eq!(i["preset"], "network55");
    assert_eq!(i["preset_origin"], "builtin:network55");
    assert_eq!(i["preset_hash"], format!("{:016x}", fnv1a64(&preset)));
    // The preset's Stevens inflow (presets/network55.toml: T = 0.86 s, 100 and 650 ml/s) and
    // the solver's default mesh (order 3, 13 elements per metre).
    assert_eq!(i["inflow"], "stevens");
    assert_eq!(i["period_s"], 0.86);
    assert_eq!(i["q_mean_ml_s"], 100.0);
    assert_eq!(i["q_max_ml_s"], 650.0);
    assert_eq!(i["solver"]["order"], 3);
    assert_eq!(i["solver"]["elements_per_m"], 13.0);
    assert_eq!(i["options"], serde_json::json!([]));
    assert_eq!(i["forced"], false);
    assert_eq!(i["program_version"], env!("CARGO_PKG_VERSION"));

    let o = run(&[
        "run",
        "--format",
        "json",
        "--period-s",
        "0.7",
        "--order",
        "2",
        "--elements-per-m",
        "6",
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
    let i = &v["inputs"];
    assert_eq!(i["period_s"], 0.7);
    assert_eq!(i["solver"]["order"], 2);
    assert_eq!(
        i["options"],
        serde_json::json!(["--period-s 0.7", "--elements-per-m 6", "--order 2"])
    );
}

#[test]
fn the_table_names_its_inputs() {
    let o = run(&["run", "--preset", "boileau-common-carotid"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    let line = out
        .lines()
        .find(|l| l.starts_with("inputs: "))
        .unwrap_or_else(|| panic!("no inputs line in\n{out}"));
    assert!(
        line.contains("preset builtin:boileau-common-carotid (fnv1a64 "),
        "{line}"
    );
    // A quick run prints no progress: stderr is not a terminal and the run is short.
    assert!(
        !text(&o.stderr).contains("still running"),
        "{}",
        text(&o.stderr)
    );
}
