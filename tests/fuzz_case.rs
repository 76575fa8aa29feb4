//! Fuzzed study cases (proptest, fixed seed): the built-in cases with one key set to a wrong
//! type or a bad number, removed, or joined by an unknown key; a network that does not exist;
//! truncated texts and non-UTF-8 bytes in a case file. Parsing and validation only (the case
//! and its network preset are loaded, the KL field decomposed; no solver run).
//!
//! Every case: no panic (caught, and the input printed); a rejection names the file and the
//! key and the value as written (or toml's `line:column` with the offending line); a removed
//! key is named (or its table); a file that is not UTF-8 is refused at its line and column.

#[path = "common/fuzz.rs"]
mod fuzz;

use fuzz::{check, has_position, no_panic, render};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use pulsescope::study::case;

const FILE: &str = "fuzzed-case.toml";

fn bases() -> Vec<(&'static str, toml::Table)> {
    case::BUILTIN
        .iter()
        .map(|n| {
            let text = case::builtin(n).expect("built-in case");
            (*n, toml::from_str(text).expect("a built-in case is TOML"))
        })
        .collect()
}

fn parse(text: &str) -> Result<Option<String>, TestCaseError> {
    let r = no_panic("case::parse", text, || case::parse(text, FILE, None))?;
    Ok(r.err().map(|e| e.to_string()))
}

/// The case files to mutate, with their parser.
fn target() -> fuzz::Target<'static> {
    fuzz::Target {
        file: FILE,
        bases: bases(),
        parse: &parse,
    }
}

/// One key set to a wrong type or a bad number (or, for `network`, a preset that is not there).
#[test]
fn fuzz_case_values() {
    fuzz::fuzz_values(&target(), "case values", 1500, &|_, _| false);
}

/// One key removed, or an unknown key added next to it.
#[test]
fn fuzz_case_missing_and_extra_keys() {
    fuzz::fuzz_keys(&target(), "case keys", 1000);
}

/// Truncated case files and case files with a non-UTF-8 byte, loaded from disk as
/// `study --case FILE` does.
#[test]
fn fuzz_case_truncated_and_non_utf8() {
    let dir = std::env::temp_dir().join(format!("pulsescope-fuzz-case-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    let path = dir.join(FILE);
    let shown = path.display().to_string();
    let texts: Vec<&str> = case::BUILTIN
        .iter()
        .map(|n| case::builtin(n).expect("built-in"))
        .collect();
    let strategy = (
        0..texts.len(),
        any::<prop::sample::Index>(),
        prop_oneof![Just(0xffu8), Just(0xc3), Just(0x80), Just(0xfe)],
        any::<bool>(),
    );
    fuzz::run_all(
        "case truncated / non-UTF-8",
        500,
        &strategy,
        |(b, at, byte, truncate)| {
            let text = texts[b];
            let cut = at.index(text.len());
            let bytes = if truncate {
                text.as_bytes()[..cut].to_vec()
            } else {
                let mut v = text.as_bytes().to_vec();
                v.insert(cut, byte);
                v
            };
            std::fs::write(&path, &bytes).expect("write the fuzzed file");
            let r = no_panic("case::resolve", &shown, || case::resolve(&shown))?;
            let msg = match r {
                Ok(_) if truncate => return Ok(()),
                Ok(_) => {
                    return Err(TestCaseError::fail(format!(
                        "a non-UTF-8 case file was accepted\n  mutation: byte {byte:#x} at {cut}"
                    )))
                }
                Err(e) => e.to_string(),
            };
            let tail = if truncate {
                format!("{}: cut at {cut}", case::BUILTIN[b])
            } else {
                format!("{}: byte {byte:#x} at {cut}", case::BUILTIN[b])
            };
            check(msg.contains(&shown), "no file name", &msg, &tail)?;
            let not_utf8 = std::str::from_utf8(&bytes).is_err();
            if not_utf8 {
                check(
                    has_position(&msg, &shown),
                    "no file:line:column",
                    &msg,
                    &tail,
                )?;
                check(msg.contains("UTF-8"), "no reason (UTF-8)", &msg, &tail)?;
            }
            Ok(())
        },
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// The bases load, so a failure above is the mutation's.
#[test]
fn fuzz_case_bases_load() {
    for (name, t) in bases() {
        case::parse(&render(&t), FILE, None).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
}
