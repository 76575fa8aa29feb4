//! The CLI's small confusions of issue 23: `study`'s summary names its Sobol' indices,
//! `report` of a missing directory says so and suggests a whole `study` command, `scan` takes
//! the short input names and lists its parameters, a one-point range is refused, and an
//! unknown `figures --arteries` id is answered with the ids as a range.

mod common;

use common::{run, text};
use std::path::PathBuf;

fn tmp(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli_polish");
    std::fs::create_dir_all(&dir).expect("temp dir");
    let p = dir.join(name);
    let _ = std::fs::remove_dir_all(&p);
    p
}

#[test]
fn report_of_a_missing_directory_says_so_and_gives_a_whole_command() {
    let missing = tmp("nosuchdir");
    let m = missing.display().to_string();
    let o = run(&["report", &m]);
    assert_eq!(o.status.code(), Some(2));
    let e = text(&o.stderr);
    for needle in [
        "not a study directory",
        "no such directory",
        &format!("pulsescope study --case inflow --out {m}"),
        "inflow, proximal, proximal-distal or a case file",
    ] {
        assert!(e.contains(needle), "`{needle}` not in {e}");
    }
    // A directory named like a built-in case suggests that case.
    let named = tmp("proximal");
    let o = run(&["predict", &named.display().to_string()]);
    assert_eq!(o.status.code(), Some(2));
    let e = text(&o.stderr);
    assert!(
        e.contains(&format!("study --case proximal --out {}", named.display())),
        "{e}"
    );
    // An existing directory without a manifest.
    let empty = tmp("empty");
    std::fs::create_dir_all(&empty).expect("dir");
    let e = text(&run(&["report", &empty.display().to_string()]).stderr);
    assert!(e.contains("it has no manifest.json"), "{e}");
}

#[test]
fn scan_takes_the_short_names_and_lists_the_parameters() {
    let o = run(&[
        "scan", "--param", "T=0.8", "--artery", "1", "--format", "csv",
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    assert!(out.starts_with("period_s,id,name,"), "{out}");
    assert!(
        out.lines().nth(1).is_some_and(|l| l.starts_with("0.8,1,")),
        "{out}"
    );

    // The help as one line (clap wraps it at the terminal's width).
    let help = text(&run(&["scan", "--help"]).stdout)
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    for needle in [
        "period-s (T, 0.3-2 s)",
        "q-mean-ml-s (Qmean, 20-300 ml/s)",
        "q-max-ml-s (Qmax, 100-2000 ml/s)",
        "stiffness (stiff",
    ] {
        assert!(help.contains(needle), "`{needle}` not in\n{help}");
    }
}

#[test]
fn scan_refuses_a_one_point_range_and_implausible_values() {
    let o = run(&["scan", "--param", "period-s=0.6:1.1:1"]);
    assert_eq!(o.status.code(), Some(2));
    let e = text(&o.stderr);
    assert!(
        e.contains("period-s=0.6:1.1:1") && e.contains("N >= 2") && e.contains("period-s=0.6"),
        "{e}"
    );
    let o = run(&["scan", "--param", "Qmean=5,100"]);
    assert_eq!(o.status.code(), Some(2));
    let e = text(&o.stderr);
    assert!(
        e.contains("Qmean=5,100") && e.contains("20 to 300 ml/s") && e.contains("--force"),
        "{e}"
    );
}

#[test]
fn study_summary_names_the_indices_and_figures_name_the_id_range() {
    let root = tmp("one-point");
    std::fs::create_dir_all(&root).expect("dir");
    let case = root.join("one.toml");
    std::fs::write(
        &case,
        common::small_inflow_case("one", 1, 1, 1, r#""pp""#, 8),
    )
    .expect("case");
    let dir = root.join("study");
    let d = dir.display().to_string();
    let o = run(&[
        "study",
        "--case",
        &case.display().to_string(),
        "--out",
        &d,
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    let line = out
        .lines()
        .find(|l| l.trim_start().starts_with("aorta "))
        .unwrap_or_else(|| panic!("no aorta group line in\n{out}"));
    for name in ["S1_T ", "S1_Qmean ", "S1_Qmax "] {
        assert!(line.contains(name), "`{name}` not in {line}");
    }

    let o = run(&["figures", &d, "--arteries", "1,99"]);
    assert_eq!(o.status.code(), Some(2));
    let e = text(&o.stderr);
    assert!(e.contains("--arteries = 99") && e.contains("1..55"), "{e}");
    assert!(!e.contains("2, 3, 4"), "{e}");
}
