//! Numbers that would hang the solver or exhaust memory, names that would escape `studies/`
//! or reach the terminal raw, and options that would break a script line are refused before
//! anything runs, naming the value and what is allowed (issue 24).
//!
//! Each command gets a deadline (the code's own work here is milliseconds): one that is still
//! running then is killed and the test fails as a hang.

mod common;

use common::text;
use std::path::PathBuf;
use std::process::{Output, Stdio};
use std::time::Duration;

/// The most a refusal may take before it counts as a hang.
const DEADLINE: Duration = Duration::from_secs(120);

fn tmp(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("input_bounds");
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir.join(name)
}

/// Runs the program with `args` in `cwd` (the test's temp dir by default); fails the test if
/// it is still running at [`DEADLINE`].
fn run_in(cwd: Option<&std::path::Path>, args: &[&str]) -> Output {
    let mut c = common::bin();
    c.args(args)
        .current_dir(cwd.map_or_else(|| tmp(""), |d| d.to_path_buf()))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    let child = c.spawn().expect("the binary runs");
    let pid = child.id();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(child.wait_with_output());
    });
    match rx.recv_timeout(DEADLINE) {
        Ok(o) => o.expect("output"),
        Err(_) => {
            let _ = std::process::Command::new("kill")
                .args(["-9", &pid.to_string()])
                .status();
            panic!("{args:?} hangs");
        }
    }
}

fn refused(args: &[&str], words: &[&str]) {
    let o = run_in(None, args);
    let e = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
    for w in words {
        assert!(e.contains(w), "{args:?}: `{w}` not in {e}");
    }
}

/// network55 with `edit` applied to its text, as a preset file.
fn preset(name: &str, edit: impl Fn(&str) -> String) -> String {
    let base = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/presets/network55.toml"
    ))
    .expect("network55.toml");
    let p = tmp(&format!("{name}.toml"));
    std::fs::write(&p, edit(&base)).expect("preset");
    p.display().to_string()
}

/// The first artery's length set to `value`.
fn first_length(value: &str) -> impl Fn(&str) -> String + '_ {
    move |t: &str| t.replacen("length_m = 0.04", &format!("length_m = {value}"), 1)
}

#[test]
fn a_period_that_would_hang_the_solver_is_refused() {
    refused(
        &["run", "--period-s", "1e4"],
        &["--period-s 10000", "time steps per cycle", "1.000e7"],
    );
    let p = preset("period", |t| {
        t.replacen("period_s = 0.86", "period_s = 1e300", 1)
    });
    refused(
        &["run", "--preset", &p],
        &["inflow.stevens.period_s = 1e300", "time steps per cycle"],
    );
    refused(
        &["scan", "--param", "period-s=0.5:1e4:3"],
        &["period-s=5000.25", "is not allowed", "time steps per cycle"],
    );
}

#[test]
fn lengths_that_would_hang_or_exhaust_memory_are_refused() {
    for tiny in ["1e-6", "1e-300"] {
        let p = preset(&format!("short-{tiny}"), first_length(tiny));
        refused(
            &["run", "--preset", &p],
            &[
                "artery[id=1].length_m",
                "time steps per cycle",
                "Ascending Aorta",
            ],
        );
    }
    let p = preset("long", first_length("1e6"));
    refused(
        &["run", "--preset", &p],
        &[
            "artery[id=1].length_m = 1000000",
            "200000 elements",
            "1.300e7",
        ],
    );
}

#[test]
fn meshes_and_samples_that_would_exhaust_memory_are_refused() {
    refused(
        &["run", "--elements-per-m", "1e9"],
        &["--elements-per-m 1e9", "200000 elements", "7.341e9"],
    );
    let p = preset("samples", |t| {
        t.replacen(
            "samples_per_cycle = 100",
            "samples_per_cycle = 1000000000000",
            1,
        )
    });
    refused(
        &["run", "--preset", &p],
        &["solver.samples_per_cycle", "1000000000000", "2 to 100000"],
    );
    // A case's own solver table, and its largest run (the longest period of its range).
    let case = tmp("big-case.toml");
    std::fs::write(
        &case,
        common::small_inflow_case("big-case", 1, 2, 1, r#""pp""#, 8)
            .replace("elements_per_m = 5.0", "elements_per_m = 1e9"),
    )
    .expect("case");
    let c = case.display().to_string();
    refused(&["study", "--case", &c], &["elements_per_m", "200000"]);
    std::fs::write(
        &case,
        common::small_inflow_case("big-case", 1, 2, 1, r#""pp""#, 8)
            .replace("mean = 0.86", "mean = 2000.0"),
    )
    .expect("case");
    refused(
        &["study", "--case", &c],
        &["period_s", "largest run", "time steps per cycle"],
    );
}

#[test]
fn thread_counts_far_beyond_the_cores_are_refused() {
    refused(
        &["study", "--case", "inflow", "--threads", "10000"],
        &["--threads", "10000", "per core"],
    );
    refused(&["tui", "--threads", "10000"], &["--threads", "per core"]);
}

/// A case name becomes `studies/<name>` only from a safe set of characters: `../../x`, an
/// absolute path and an empty name are refused, and nothing is created outside `studies/`.
#[test]
fn case_names_cannot_escape_the_studies_directory() {
    let cwd = tmp("names");
    let _ = std::fs::remove_dir_all(&cwd);
    std::fs::create_dir_all(&cwd).expect("dir");
    for (k, name) in ["../../x", "/tmp/pulsescope-escape", "", "a b", "x\u{1b}[2J"]
        .iter()
        .enumerate()
    {
        let case = cwd.join(format!("case{k}.toml"));
        let body = common::small_inflow_case("NAME", 1, 1, 1, r#""pp""#, 8)
            .replace("name = \"NAME\"", &format!("name = {}", toml_string(name)));
        std::fs::write(&case, body).expect("case");
        let o = run_in(
            Some(&cwd),
            &["study", "--case", &case.display().to_string()],
        );
        let e = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{name:?}: {e}");
        assert!(
            e.contains("name") && e.contains("ASCII letters"),
            "{name:?}: {e}"
        );
        assert!(
            !e.contains('\u{1b}'),
            "an escape reached the terminal: {e:?}"
        );
    }
    assert!(!cwd.join("studies").exists(), "a directory was made");
    assert!(!PathBuf::from("/tmp/pulsescope-escape").exists());
}

/// A TOML basic string of `s`.
fn toml_string(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if c.is_control() => out.push_str(&format!("\\u{:04X}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// Control characters in a preset's names are refused (they would reach the terminal raw).
#[test]
fn control_characters_in_preset_names_are_refused() {
    let p = preset("escape-name", |t| {
        t.replacen(
            "name = \"Ascending Aorta\"",
            "name = \"Ascending\\u001b[31m Aorta\"",
            1,
        )
    });
    let o = run_in(None, &["run", "--preset", &p]);
    let e = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("artery[id=1].name") && e.contains("U+001B") && !e.contains('\u{1b}'),
        "{e:?}"
    );
}

/// The preset's own name and a group name are refused as an artery name is (issue 24: every
/// name that reaches the terminal), and so is a case input's name.
#[test]
fn control_characters_in_every_name_are_refused() {
    for (tag, from, to, field) in [
        (
            "escape-preset",
            "name = \"network55\"",
            "name = \"network\\u000755\"",
            "name",
        ),
        (
            "escape-group",
            "\"organs\", ",
            "\"org\\u001bans\", ",
            "groups",
        ),
    ] {
        let p = preset(tag, |t| t.replacen(from, to, 1));
        let o = run_in(None, &["run", "--preset", &p]);
        let e = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{tag}: {e}");
        assert!(
            e.contains(field)
                && e.contains("U+00")
                && !e.contains('\u{1b}')
                && !e.contains('\u{7}'),
            "{tag}: {e:?}"
        );
    }
    let case = tmp("escape-input.toml");
    let text_case = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/presets/cases/inflow.toml"
    ))
    .expect("inflow case")
    .replacen("name = \"T\"", "name = \"T\\u001b[2J\"", 1);
    assert!(text_case.contains("T\\u001b"), "the case names its input T");
    std::fs::write(&case, text_case).expect("case");
    let o = run_in(
        None,
        &[
            "study",
            "--case",
            &case.display().to_string(),
            "--level",
            "1",
        ],
    );
    let e = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("U+001B") && !e.contains('\u{1b}'), "{e:?}");
}

/// A newline in a Slurm option would start another line of the script: refused.
#[test]
fn a_newline_in_a_slurm_option_is_refused() {
    let out = tmp("slurm-newline").display().to_string();
    refused(
        &[
            "slurm",
            "--case",
            "inflow",
            "--out",
            &out,
            "--shards",
            "2",
            "--dry-run",
            "--sbatch-opt=--mem=2G\n#SBATCH --uid=0",
        ],
        &["--sbatch-opt", "control characters"],
    );
    refused(
        &[
            "slurm",
            "--case",
            "inflow",
            "--out",
            &out,
            "--shards",
            "2",
            "--dry-run",
            "--partition",
            "a\nb",
        ],
        &["--partition", "control characters"],
    );
}
