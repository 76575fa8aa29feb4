//! `pulsescope scan`: argument errors name the value and what is allowed; a small sweep prints
//! one row per value and artery.

use std::process::Command;

fn scan(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_pulsescope"))
        .arg("scan")
        .args(args)
        .output()
        .expect("the binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn bad_parameters_are_named() {
    let cases: [(&[&str], &str); 7] = [
        (
            &["--param", "heart=1"],
            "unknown parameter `heart`; allowed: period-s, q-mean-ml-s, q-max-ml-s, stiffness",
        ),
        (&["--param", "period-s"], "expected NAME=LO:HI:N"),
        (
            &["--param", "period-s=0.6:1.1"],
            "expected a range LO:HI:N (three fields) or values V1,V2,..., got 2 fields",
        ),
        (&["--param", "period-s=0.6:x:3"], "`x` is not a number"),
        (
            &["--param", "period-s=0.6:1.1:0"],
            "the count 0 must be from 1 to 10000",
        ),
        (&["--param", "period-s=-1"], "must be positive"),
        (
            &["--param", "period-s=1", "--param", "period-s=2"],
            "given twice",
        ),
    ];
    for (args, msg) in cases {
        let (code, _, err) = scan(args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(msg), "{args:?}: {err}");
    }
    let (code, _, err) = scan(&["--param", "stiffness=1.2", "--stiffness-of", "99"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("--stiffness-of 99: preset `network55` has no artery with that id"),
        "{err}"
    );
    // A Stevens triple without a phase is refused before anything runs.
    let (code, _, err) = scan(&["--param", "q-max-ml-s=101"]);
    assert_eq!(code, 2);
    assert!(err.contains("q-max-ml-s=101"), "{err}");
}

#[test]
fn a_two_value_sweep_as_csv() {
    let (code, out, err) = scan(&[
        "--param",
        "period-s=0.8,1.0",
        "--artery",
        "1,8",
        "--format",
        "csv",
    ]);
    assert_eq!(code, 0, "{err}");
    let rows: Vec<&str> = out.lines().collect();
    assert_eq!(
        rows[0],
        "period_s,id,name,group,p_mean_mmhg,pp_mmhg,ad_percent,rm,af_pp"
    );
    assert_eq!(rows.len(), 5, "{out}");
    assert!(rows[1].starts_with("0.8,1,Ascending Aorta,aorta,"));
    assert!(rows[4].starts_with("1,8,R. Radial,right upper limb,"));
    // Physics check (Brault et al. 2017, §4.2: upper-aorta PP falls with heart rate, i.e.
    // rises with T): PP at the ascending aorta is larger at T = 1.0 s than at 0.8 s.
    let pp = |r: &str| -> f64 {
        r.split(',')
            .nth(5)
            .and_then(|v| v.parse().ok())
            .expect("a PP value")
    };
    assert!(pp(rows[3]) > pp(rows[1]), "{out}");
}

const LIMBS10: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/presets/cases/limbs10.toml");

#[test]
fn case_inputs_are_parameters_with_case() {
    // Without --case a case input is unknown, and the message says how to get it.
    let (code, _, err) = scan(&["--param", "R_lleg=1.1"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("unknown parameter `R_lleg`") && err.contains("--case NAME|FILE adds"),
        "{err}"
    );
    // With it, the case's inputs are listed (T, Qmean, Qmax are the scan's own parameters).
    let (code, _, err) = scan(&["--case", LIMBS10, "--param", "nosuch=1"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains(
            "an input of case `limbs10`: beta_aorta, R_rarm, R_larm, R_lleg, R_rleg, C_p, mu"
        ),
        "{err}"
    );
    // A value the parameter cannot take is refused before anything runs, naming it.
    let (code, _, err) = scan(&["--case", LIMBS10, "--param", "mu=-1"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("mu=-1"), "{err}");
    let (code, _, err) = scan(&["--case", "nosuch-case", "--param", "T=1"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--case nosuch-case: "), "{err}");
}

#[test]
fn a_case_input_sweep_prints_its_values_as_written() {
    let (code, out, err) = scan(&[
        "--case",
        LIMBS10,
        "--param",
        "R_lleg=0.9,1.2",
        "--artery",
        "1",
        "--format",
        "csv",
    ]);
    assert_eq!(code, 0, "{err}");
    let rows: Vec<&str> = out.lines().collect();
    assert_eq!(
        rows[0],
        "R_lleg,id,name,group,p_mean_mmhg,pp_mmhg,ad_percent,rm,af_pp"
    );
    assert_eq!(rows.len(), 3, "{out}");
    assert!(rows[1].starts_with("0.9,1,"), "{out}");
    assert!(rows[2].starts_with("1.2,1,"), "{out}");
    // Physics check (steady flow: mean pressure = mean flow x total resistance + venous
    // pressure): a larger resistance of the left leg's outlets, at the same cardiac output,
    // raises the mean pressure at the aortic root.
    let p = |r: &str| -> f64 {
        r.split(',')
            .nth(4)
            .and_then(|v| v.parse().ok())
            .expect("a p_mean value")
    };
    assert!(p(rows[2]) > p(rows[1]), "{out}");
}
