//! Fuzzed command lines (proptest, fixed seed), parsed by the real clap parser
//! ([`Cli::try_parse_from`]) and then checked by the commands' own validation that runs before
//! any solver work: the case and level ([`StudyTarget::resolve`]), `--shard`
//! ([`Shard::parse`]), `--param` ([`parse_sweep`]) and the run overrides ([`apply_overrides`]).
//!
//! Mutated: levels, thread counts, `--param` values, shard specs, Slurm durations, inflow
//! values, paths (missing, empty, non-UTF-8), unknown flags and values of the wrong kind.
//! Every case: no panic, and a refusal names the option and the value given (clap: `invalid
//! value 'V' for '--opt'`; the commands: `--opt V: ...` / `--param `V`: ...`) and what is
//! allowed.

#[path = "common/fuzz.rs"]
mod fuzz;

use fuzz::no_panic;
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use pulsescope::cli::{run_cmd, scan_cmd, Cli, Command};
use pulsescope::study::Shard;
use std::ffi::OsString;

/// Numbers as a user might type them, right or wrong.
fn number_text() -> impl Strategy<Value = String> {
    prop_oneof![
        (0usize..12).prop_map(|n| n.to_string()),
        (-5i64..0).prop_map(|n| n.to_string()),
        Just("0".to_string()),
        Just("".to_string()),
        Just(" 3".to_string()),
        Just("1e3".to_string()),
        Just("2.5".to_string()),
        Just("18446744073709551616".to_string()),
        Just("NaN".to_string()),
        Just("inf".to_string()),
        Just("٣".to_string()),
        "[a-z]{1,4}",
    ]
}

fn float_text() -> impl Strategy<Value = String> {
    prop_oneof![
        (-2.0f64..2.0).prop_map(|x| format!("{x}")),
        (0.0f64..2000.0).prop_map(|x| format!("{x:.1}")),
        Just("nan".to_string()),
        Just("-inf".to_string()),
        Just("1e308".to_string()),
        Just("-0".to_string()),
        Just("0".to_string()),
        Just("".to_string()),
        "[a-z]{1,3}",
    ]
}

fn shard_text() -> impl Strategy<Value = String> {
    prop_oneof![
        (0usize..6, 0usize..6).prop_map(|(k, n)| format!("{k}/{n}")),
        Just("/".to_string()),
        Just("1".to_string()),
        Just("-1/4".to_string()),
        Just("99999999999999999999/1".to_string()),
        Just("1/2/3".to_string()),
        Just(" 0 / 2 ".to_string()),
        "[a-z0-9/]{0,5}",
    ]
}

fn duration_text() -> impl Strategy<Value = String> {
    prop_oneof![
        (0u32..100, 0u32..60, 0u32..60).prop_map(|(h, m, s)| format!("{h:02}:{m:02}:{s:02}")),
        (0u32..10, 0u32..24).prop_map(|(d, h)| format!("{d}-{h}")),
        (0u32..1000).prop_map(|m| m.to_string()),
        Just("1h".to_string()),
        Just("".to_string()),
        Just("::".to_string()),
        Just("1-".to_string()),
        Just("-5".to_string()),
        Just("02:00:00:00".to_string()),
        "[0-9:\\-a-z]{1,8}",
    ]
}

fn sweep_text() -> impl Strategy<Value = String> {
    let name = prop_oneof![
        Just("period-s"),
        Just("q-mean-ml-s"),
        Just("q-max-ml-s"),
        Just("stiffness"),
        Just("c0"),
        Just("bogus"),
        Just(""),
    ];
    let spec = prop_oneof![
        (float_text(), float_text(), number_text()).prop_map(|(a, b, n)| format!("{a}:{b}:{n}")),
        proptest::collection::vec(float_text(), 1..4).prop_map(|v| v.join(",")),
        float_text(),
        Just("1:2".to_string()),
        Just("1:2:3:4".to_string()),
    ];
    (name, spec, any::<bool>()).prop_map(|(n, s, eq)| {
        if eq {
            format!("{n}={s}")
        } else {
            format!("{n}{s}")
        }
    })
}

fn path_arg() -> impl Strategy<Value = OsString> {
    use std::os::unix::ffi::OsStringExt;
    prop_oneof![
        Just(OsString::from("/nonexistent/dir")),
        Just(OsString::from("")),
        Just(OsString::from("/dev/null")),
        Just(OsString::from_vec(vec![b'd', 0xff, b'x'])),
        "[a-z/]{1,10}".prop_map(OsString::from),
    ]
}

/// One mutated command line; `(flag, value)` is the option whose value was mutated.
#[derive(Clone, Debug)]
struct Line {
    args: Vec<OsString>,
    flag: &'static str,
    value: OsString,
}

fn line(head: &[&str], flag: &'static str, value: OsString, tail: &[&str]) -> Line {
    let mut args: Vec<OsString> = std::iter::once("pulsescope")
        .chain(head.iter().copied())
        .map(OsString::from)
        .collect();
    args.push(flag.into());
    args.push(value.clone());
    args.extend(tail.iter().map(OsString::from));
    Line { args, flag, value }
}

fn lines() -> impl Strategy<Value = Line> {
    let study = ["study", "--case", "inflow"];
    prop_oneof![
        number_text().prop_map(move |v| line(&study, "--level", v.into(), &[])),
        number_text().prop_map(move |v| line(&study, "--threads", v.into(), &[])),
        shard_text().prop_map(move |v| line(&study, "--shard", v.into(), &[])),
        prop_oneof![
            Just("inflow"),
            Just("proximal"),
            Just("nope"),
            Just(""),
            Just("/nonexistent.toml"),
            Just("presets/network55.toml"),
        ]
        .prop_map(|v| line(&["study"], "--case", v.into(), &[])),
        prop_oneof![Just("network55"), Just("nope"), Just("stent"), Just("")]
            .prop_map(move |v| line(&study, "--network", v.into(), &[])),
        path_arg()
            .prop_map(|v| line(&["report"], "--format", "table".into(), &[]).with_positional(v)),
        duration_text().prop_map(|v| line(
            &["slurm", "--case", "inflow", "--shards", "2", "--dry-run"],
            "--time",
            v.into(),
            &[]
        )),
        number_text().prop_map(|v| line(
            &["slurm", "--case", "inflow", "--shards", "2", "--dry-run"],
            "--cpus-per-task",
            v.into(),
            &[]
        )),
        sweep_text().prop_map(|v| line(&["scan"], "--param", v.into(), &[])),
        (
            prop_oneof![
                Just("--period-s"),
                Just("--q-mean-ml-s"),
                Just("--q-max-ml-s")
            ],
            float_text()
        )
            .prop_map(|(f, v)| line(&["run"], f, v.into(), &[])),
        number_text().prop_map(|v| line(&["run"], "--order", v.into(), &[])),
        float_text().prop_map(|v| line(&["run"], "--elements-per-m", v.into(), &[])),
        number_text().prop_map(|v| line(&["tui"], "--threads", v.into(), &[])),
        path_arg().prop_map(|v| line(&["tui"], "--watch", v, &[])),
        "[a-z]{1,6}".prop_map(|v| line(&["study", "--case", "inflow"], "--bogus", v.into(), &[])),
        number_text().prop_map(|v| line(&["design", "--dim", "2"], "--level", v.into(), &[])),
    ]
}

impl Line {
    /// A line whose mutated value is the positional argument (e.g. `report DIR`).
    fn with_positional(mut self, v: OsString) -> Line {
        self.args.push(v.clone());
        self.flag = "DIR";
        self.value = v;
        self
    }
}

/// The checks a command makes before any work, on a parsed command line.
fn validate(cli: Cli) -> Result<(), String> {
    match cli.command {
        Some(Command::Study(a)) => {
            if let Some(s) = &a.shard {
                Shard::parse(s).map_err(|e| format!("--shard: {e}"))?;
            }
            a.target.resolve().map(|_| ()).map_err(|e| e.message)
        }
        Some(Command::Slurm(a)) => a.target.resolve().map(|_| ()).map_err(|e| e.message),
        Some(Command::Scan(a)) => {
            for p in &a.params {
                scan_cmd::parse_sweep(p).map_err(|e| e.message)?;
            }
            Ok(())
        }
        Some(Command::Run(a)) => {
            let mut sc = pulsescope::preset::resolve(&a.preset).map_err(|e| e.to_string())?;
            run_cmd::apply_overrides(&mut sc, &a).map_err(|e| e.message)
        }
        _ => Ok(()),
    }
}

fn fail(what: &str, msg: &str, l: &Line) -> TestCaseError {
    TestCaseError::fail(format!("{what}\nmessage: {msg}\nargs: {:?}", l.args))
}

#[test]
fn fuzz_cli_values() {
    fuzz::run_all("cli", 3000, &lines(), |l| {
        let shown = format!("{:?}", l.args);
        let parsed = no_panic("Cli::try_parse_from", &shown, || {
            <Cli as clap::Parser>::try_parse_from(l.args.clone())
        })?;
        let value = l.value.to_string_lossy().into_owned();
        let msg = match parsed {
            Ok(cli) => match no_panic("validation", &shown, || validate(cli))? {
                Ok(()) => return Ok(()),
                Err(m) => m,
            },
            Err(e) => {
                let msg = e.to_string();
                // clap names the option (or the unknown argument) and the value.
                let flag = l.flag.trim_start_matches('-');
                if !msg.contains(flag) && !msg.contains(&value) {
                    return Err(fail("no option or value", &msg, &l));
                }
                if matches!(
                    e.kind(),
                    clap::error::ErrorKind::ValueValidation | clap::error::ErrorKind::InvalidValue
                ) && !value.trim().is_empty()
                    && !msg.contains(value.trim())
                    && !msg.contains(&value)
                {
                    return Err(fail("no value", &msg, &l));
                }
                if e.kind() == clap::error::ErrorKind::ValueValidation
                    && !(msg.contains("expected") || msg.contains("allowed"))
                {
                    return Err(fail("not what is allowed", &msg, &l));
                }
                return Ok(());
            }
        };
        // A command's own refusal names the option or the value and what is allowed.
        let named = msg.contains(l.flag.trim_start_matches('-'))
            || (!value.is_empty() && msg.contains(&value));
        if !named {
            return Err(fail("no option or value", &msg, &l));
        }
        let allowed = ["expected", "allowed", "must", "one of", "built-in"]
            .iter()
            .any(|w| msg.contains(w));
        if !allowed {
            return Err(fail("not what is allowed", &msg, &l));
        }
        Ok(())
    });
}

/// `--threads 0` is refused (it used to be taken silently as 1) and says what is allowed.
#[test]
fn zero_threads_are_refused() {
    let e = <Cli as clap::Parser>::try_parse_from([
        "pulsescope",
        "study",
        "--case",
        "inflow",
        "--threads",
        "0",
    ])
    .expect_err("0 threads refused")
    .to_string();
    assert!(
        e.contains("--threads") && e.contains("'0'") && e.contains(">= 1"),
        "{e}"
    );
    let e = <Cli as clap::Parser>::try_parse_from([
        "pulsescope",
        "slurm",
        "--case",
        "inflow",
        "--shards",
        "2",
        "--time",
        "2h",
    ])
    .expect_err("a time that sbatch would refuse")
    .to_string();
    assert!(
        e.contains("--time") && e.contains("2h") && e.contains("HOURS:MINUTES:SECONDS"),
        "{e}"
    );
}
